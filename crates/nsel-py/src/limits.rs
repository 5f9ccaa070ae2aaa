//! `nsel.Limits`: the operational limits of a plan, the keys of a scenario's `[limits]` table
//! (read by the same code, `nsel_scenario::LimitsTable`).

use std::collections::BTreeMap;

use nsel_core::plan::{Axes, Limits};
use nsel_scenario::{Epoch, LimitsTable};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{matrix, matrix_out, vec_out, vector_of};
use crate::errors::{CoreResultExt, invalid_input};

/// Operational limits of the burns: a per-burn dv cap, the allowed thrust axes, per-axis caps,
/// true-longitude and time windows; each keeps the problem convex, so the plan stays optimal and
/// certified.
///
/// Limits(max_dv_per_burn_m_s=None, axes="rtn", axis_max_m_s=None, windows_deg=None, windows_utc=None)
///
/// Parameters
/// ----------
/// max_dv_per_burn_m_s : float or None, optional
///     Cap on every burn's |dv| [m/s], > 0.
/// axes : str or sequence of str, optional
///     The components a burn may use, letters of "rtn" (radial, in-track, cross-track): "tn" or
///     ["t", "n"]. The others are fixed at 0.
/// axis_max_m_s : dict or None, optional
///     Caps on single components [m/s], keyed "r", "t" or "n": {"n": 2.0, "t": 0.3}.
/// windows_deg : sequence of (start, end) or None, optional
///     True-longitude ranges of each orbit (mod 360, deg) in which burns may be placed.
/// windows_utc : sequence of (start, end) or None, optional
///     Time ranges in which burns may be placed, epochs with their time scale
///     ("2027-01-02T00:00:00 UTC"); converted to seconds since the Scenario's (or plan's) epoch,
///     which they need.
///
/// Raises
/// ------
/// InvalidInputError
///     A cap that is not finite and > 0, an unknown or repeated axis, a bad or overlapping window.
#[pyclass(frozen, eq, module = "nsel", name = "Limits")]
#[derive(Clone, PartialEq)]
pub(crate) struct PyLimits {
    /// The limits without the time windows (which need an epoch: see [`PyLimits::at_epoch`]).
    inner: Limits,
    /// The time windows as given.
    windows_utc: Vec<[String; 2]>,
}

impl PyLimits {
    /// The planner's limits, with the time windows in seconds since `epoch` (the plan's start).
    ///
    /// # Errors
    /// InvalidInputError naming `windows_utc` when there are time windows and no epoch.
    pub(crate) fn at_epoch(&self, epoch: Option<Epoch>) -> PyResult<Limits> {
        if self.windows_utc.is_empty() {
            return Ok(self.inner);
        }
        let table = LimitsTable {
            windows_utc: Some(self.windows_utc.clone()),
            ..LimitsTable::default()
        };
        let timed = table
            .limits(epoch)
            .map_err(|(key, problem)| invalid_input(format!("{key}: {problem}")))?;
        Ok(Limits {
            time_windows: timed.time_windows,
            ..self.inner
        })
    }
}

#[pymethods]
impl PyLimits {
    #[new]
    #[pyo3(signature = (max_dv_per_burn_m_s = None, axes = None, axis_max_m_s = None, windows_deg = None, windows_utc = None))]
    #[pyo3(
        text_signature = "(max_dv_per_burn_m_s=None, axes='rtn', axis_max_m_s=None, windows_deg=None, windows_utc=None)"
    )]
    fn new(
        max_dv_per_burn_m_s: Option<f64>,
        axes: Option<&Bound<'_, PyAny>>,
        axis_max_m_s: Option<BTreeMap<String, f64>>,
        windows_deg: Option<Vec<(f64, f64)>>,
        windows_utc: Option<Vec<(String, String)>>,
    ) -> PyResult<Self> {
        let axes = axes
            .map(|a| match a.extract::<String>() {
                Ok(letters) => Ok(vec![letters]),
                Err(_) => a
                    .extract::<Vec<String>>()
                    .map_err(|_| invalid_input("axes: expected a str or a sequence of str")),
            })
            .transpose()?;
        let table = LimitsTable {
            max_dv_per_burn_m_s,
            axes,
            axis_max_m_s,
            windows_deg: windows_deg.map(|w| w.into_iter().map(|(a, b)| [a, b]).collect()),
            windows_utc: None,
        };
        let inner = table
            .limits(None)
            .map_err(|(key, problem)| invalid_input(format!("{key}: {problem}")))?;
        let limits = Self {
            inner,
            windows_utc: windows_utc
                .unwrap_or_default()
                .into_iter()
                .map(|(a, b)| [a, b])
                .collect(),
        };
        // The windows are checked now (epochs, order, overlaps), against their first start; they
        // are converted when the epoch of the plan is known.
        if let Some([first, _]) = limits.windows_utc.first() {
            let reference =
                Epoch::parse(first).map_err(|e| invalid_input(format!("windows_utc: {e}")))?;
            limits.at_epoch(Some(reference))?;
        }
        Ok(limits)
    }

    /// Cap on every burn's |dv| [m/s], or None.
    #[getter]
    fn max_dv_per_burn_m_s(&self) -> Option<f64> {
        self.inner.max_dv_per_burn
    }

    /// The allowed components, letters of "rtn".
    #[getter]
    fn axes(&self) -> String {
        axes_letters(self.inner.axes)
    }

    /// Caps on single allowed components [m/s], keyed "r", "t" or "n".
    #[getter]
    fn axis_max_m_s(&self) -> BTreeMap<String, f64> {
        Axes::LETTERS
            .iter()
            .zip(self.inner.axis_max)
            .filter_map(|(l, u)| u.map(|u| (l.to_string(), u)))
            .collect()
    }

    /// The windows [(start, end)], deg, sorted by start; empty when every longitude is open.
    #[getter]
    fn windows_deg(&self) -> Vec<(f64, f64)> {
        self.inner
            .windows
            .spans()
            .iter()
            .map(|&[a, b]| (a.to_degrees(), b.to_degrees()))
            .collect()
    }

    /// The time windows [(start, end)] as given, epochs with their time scale; empty when every
    /// time is open.
    #[getter]
    fn windows_utc(&self) -> Vec<(String, String)> {
        self.windows_utc
            .iter()
            .map(|[a, b]| (a.clone(), b.clone()))
            .collect()
    }

    fn __repr__(&self) -> String {
        let cap = self
            .inner
            .max_dv_per_burn
            .map_or_else(|| "None".to_string(), |u| format!("{u:?}"));
        let caps: Vec<String> = self
            .axis_max_m_s()
            .iter()
            .map(|(k, u)| format!("'{k}': {u:?}"))
            .collect();
        let windows: Vec<String> = self
            .windows_deg()
            .iter()
            .map(|(a, b)| format!("({a:?}, {b:?})"))
            .collect();
        let timed = if self.windows_utc.is_empty() {
            String::new()
        } else {
            let w: Vec<String> = self
                .windows_utc
                .iter()
                .map(|[a, b]| format!("('{a}', '{b}')"))
                .collect();
            format!(", windows_utc=[{}]", w.join(", "))
        };
        format!(
            "Limits(max_dv_per_burn_m_s={cap}, axes='{}', axis_max_m_s={{{}}}, windows_deg=[{}]{timed})",
            self.axes(),
            caps.join(", "),
            windows.join(", ")
        )
    }
}

/// "rtn", or the allowed subset of it.
fn axes_letters(axes: Axes) -> String {
    Axes::LETTERS
        .iter()
        .enumerate()
        .filter(|&(k, _)| axes.contains(k))
        .map(|(_, l)| *l)
        .collect()
}

/// The smallest feasible cap with its evidence: `(cap, lower, ray, dv)`.
type MinCapOut<'py> = (
    f64,
    f64,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// The smallest per-burn cap u under which B dv = de is feasible at all: u = min max_j ||dv_j||
/// (nsel_core::plan::limits::min_feasible_cap, a certified bound from its dual).
///
/// Parameters
/// ----------
/// b : array_like, (m, 3N)
///     Control matrix, as for `solve_impulses` (1 to 6 rows).
/// de : array_like, (m,)
///     Required change in the rows of b.
/// axes : str, optional
///     The components the burns may use, letters of "rtn" (the others are fixed at 0).
///
/// Returns
/// -------
/// cap : float
///     A cap that is feasible [m/s]: the largest burn of `dv` (within about 1e-10 of `lower`).
/// lower : float
///     Certified lower bound [m/s]: every cap below it is infeasible.
/// ray : numpy.ndarray of float64, (m,)
///     The dual ray that certifies `lower`: sum_j ||B_j^T ray|| = 1 and ray.de = lower.
/// dv : numpy.ndarray of float64, (N, 3)
///     A plan with B dv = de whose largest burn is `cap`.
///
/// Raises
/// ------
/// InvalidInputError
///     Wrong shapes, non-finite values, unknown axes.
/// InfeasibleError
///     de is outside the range of B (no cap helps).
#[pyfunction]
#[pyo3(signature = (b, de, axes = "rtn"))]
pub(crate) fn min_feasible_cap<'py>(
    py: Python<'py>,
    b: &Bound<'py, PyAny>,
    de: &Bound<'py, PyAny>,
    axes: &str,
) -> PyResult<MinCapOut<'py>> {
    let b = matrix(b, "b")?;
    let de = vector_of(de, "de", &[b.nrows()])?;
    let axes = Axes::parse(axes).py_context("axes")?;
    let cap = py
        .detach(move || nsel_core::plan::min_feasible_cap(&b, &de, axes))
        .py()?;
    let dv = matrix_out(py, cap.dv.len(), 3, |i, j| cap.dv[i][j]);
    Ok((cap.value(), cap.lower, vec_out(py, cap.ray), dv))
}
