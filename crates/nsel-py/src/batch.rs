//! The compiled half of `nsel.batch`: one chunk of a dispersed Monte Carlo, returned as arrays
//! (the Python side spreads chunks over a process pool or a Dask cluster).

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::matrix_out;
use crate::errors::invalid_input;
use crate::planning::PyScenario;

/// The arrays of a chunk: total dv (count,), final errors (count, 5), converged (count,) and
/// error messages (count,).
type ChunkArrays<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<bool>>,
    Vec<String>,
);

/// Runs `start .. start + count` of the dispersed Monte Carlo of `scenario` (its `[errors]`
/// table) serially, with the interpreter released. Run k with seed s is the same whoever runs it.
///
/// Parameters
/// ----------
/// scenario : Scenario
/// start, count : int
///     The first run and the number of runs (>= 0).
/// seed : int or None, optional
///     The Monte Carlo's seed (default: the scenario's `[errors] seed`).
///
/// Returns
/// -------
/// tuple
///     total_dv (count,) [m/s], final_error_nonsingular (count, 5) [m, -], converged (count,) bool,
///     error (list of count str, empty where the run succeeded; failed runs have NaN numbers).
///
/// Raises
/// ------
/// InvalidInputError
///     A negative start, count or seed.
#[pyfunction]
#[pyo3(signature = (scenario, start, count, seed = None))]
pub(crate) fn monte_carlo_chunk<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    start: i64,
    count: i64,
    seed: Option<i64>,
) -> PyResult<ChunkArrays<'py>> {
    let non_negative = |name: &str, x: i64| {
        u64::try_from(x).map_err(|_| invalid_input(format!("{name} must be >= 0, got {x}")))
    };
    let start = non_negative("start", start)?;
    let count = usize::try_from(non_negative("count", count)?)
        .map_err(|_| invalid_input("count is too large"))?;
    let seed = seed
        .map(|s| non_negative("seed", s))
        .transpose()?
        .unwrap_or(scenario.inner.errors.seed);
    let inner = scenario.inner.clone();
    let runs = py.detach(move || inner.monte_carlo_chunk(seed, start, count));
    let errors = matrix_out(py, runs.len(), runs.columns, |i, j| {
        runs.final_error[i * runs.columns + j]
    });
    Ok((
        PyArray1::from_vec(py, runs.total_dv),
        errors,
        PyArray1::from_vec(py, runs.converged),
        runs.error,
    ))
}
