//! numpy in and out: float64 arrays read with their shapes checked, and results written as new
//! float64 (or int64) arrays.
//!
//! numpy arrays are row-major and nalgebra matrices column-major: every matrix is copied entry by
//! entry through `(row, column)` indices, never through its storage.

use numpy::ndarray::{Array1, Array2};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLikeDyn};
use pyo3::prelude::*;

use crate::errors::invalid_input;

/// Any array-like converted to a float64 array (lists, tuples, int arrays ...).
type ArrayIn<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// An inertial state as numpy arrays (r [m], v [m/s]), each (3,).
pub(crate) type StateArrays<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The shape of a batch of `K`-vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    /// A single vector, shape (K,).
    Single,
    /// n vectors, shape (n, K).
    Batch,
}

/// `ob` as a float64 array, or an `InvalidInputError` naming the argument. Only real numbers are
/// read: numpy would cast complex values to their real part (and strings to numbers) silently, so
/// an array whose dtype is not float or integer is refused.
fn read<'py>(ob: &Bound<'py, PyAny>, name: &str) -> PyResult<ArrayIn<'py>> {
    let cannot =
        |e: PyErr| invalid_input(format!("{name}: cannot be read as a float64 array: {e}"));
    let kind: String = ob
        .py()
        .import("numpy")?
        .call_method1("asarray", (ob,))
        .and_then(|a| a.getattr("dtype")?.getattr("kind")?.extract())
        .map_err(cannot)?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        return Err(invalid_input(format!(
            "{name}: expected real numbers, got an array of numpy dtype kind '{kind}' (complex, boolean, string and object arrays are refused)"
        )));
    }
    ob.extract::<ArrayIn<'py>>().map_err(cannot)
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The rows of a (K,) or (n, K) array, in order, and which of the two it was.
pub(crate) fn rows<const K: usize>(
    ob: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<(Vec<[f64; K]>, Shape)> {
    let array = read(ob, name)?;
    let view = array.as_array();
    let shape = match view.shape() {
        [k] if *k == K => Shape::Single,
        [_, k] if *k == K => Shape::Batch,
        other => {
            return Err(invalid_input(format!(
                "{name} must have shape ({K},) or (n, {K}), got {}",
                shape_text(other)
            )));
        }
    };
    // `iter` visits the elements in logical (row-major) order whatever the memory layout.
    let flat: Vec<f64> = view.iter().copied().collect();
    let rows = flat
        .chunks_exact(K)
        .map(|c| std::array::from_fn(|j| c[j]))
        .collect();
    Ok((rows, shape))
}

/// A 2-D array with any number of rows, as a (column-major) nalgebra matrix.
pub(crate) fn matrix(
    ob: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<nsel_core::nalgebra::DMatrix<f64>> {
    let array = read(ob, name)?;
    let view = array.as_array();
    match view.shape() {
        &[rows, cols] => Ok(nsel_core::nalgebra::DMatrix::from_fn(rows, cols, |i, j| {
            view[[i, j]]
        })),
        other => Err(invalid_input(format!(
            "{name} must be a 2-D array, got shape {}",
            shape_text(other)
        ))),
    }
}

/// A vector of shape exactly (K,).
pub(crate) fn vector<const K: usize>(ob: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; K]> {
    vector_of(ob, name, &[K]).map(|v| std::array::from_fn(|j| v[j]))
}

/// A 1-D vector whose length is one of `lengths`.
pub(crate) fn vector_of(
    ob: &Bound<'_, PyAny>,
    name: &str,
    lengths: &[usize],
) -> PyResult<Vec<f64>> {
    let array = read(ob, name)?;
    let view = array.as_array();
    match view.shape() {
        [n] if lengths.contains(n) => Ok(view.iter().copied().collect()),
        other => {
            let expected = lengths
                .iter()
                .map(|n| format!("({n},)"))
                .collect::<Vec<_>>()
                .join(" or ");
            Err(invalid_input(format!(
                "{name} must have shape {expected}, got {}",
                shape_text(other)
            )))
        }
    }
}

/// The context of row `k` of argument `name` in error messages.
pub(crate) fn row_context(name: &str, k: usize, shape: Shape) -> String {
    match shape {
        Shape::Single => name.to_string(),
        Shape::Batch => format!("{name}[{k}]"),
    }
}

/// Rows as a (K,) array for a single vector or an (n, K) array for a batch.
pub(crate) fn rows_out<'py, const K: usize>(
    py: Python<'py>,
    rows: &[[f64; K]],
    shape: Shape,
) -> Bound<'py, PyAny> {
    match (shape, rows) {
        (Shape::Single, [row]) => PyArray1::from_slice(py, row).into_any(),
        _ => Array2::from_shape_fn((rows.len(), K), |(i, j)| rows[i][j])
            .into_pyarray(py)
            .into_any(),
    }
}

/// A float64 1-D array.
pub(crate) fn vec_out(py: Python<'_>, values: Vec<f64>) -> Bound<'_, PyArray1<f64>> {
    Array1::from(values).into_pyarray(py)
}

/// An int64 1-D array of counts or indices.
pub(crate) fn int_out(
    py: Python<'_>,
    values: impl Iterator<Item = usize>,
) -> Bound<'_, PyArray1<i64>> {
    let values: Vec<i64> = values
        .map(|v| i64::try_from(v).unwrap_or(i64::MAX))
        .collect();
    Array1::from(values).into_pyarray(py)
}

/// A float64 (rows x cols) array with entry (i, j) = `at(i, j)`.
pub(crate) fn matrix_out(
    py: Python<'_>,
    rows: usize,
    cols: usize,
    at: impl Fn(usize, usize) -> f64,
) -> Bound<'_, PyArray2<f64>> {
    Array2::from_shape_fn((rows, cols), |(i, j)| at(i, j)).into_pyarray(py)
}
