//! Conversions between classical elements, nonsingular elements and inertial Cartesian states,
//! for one (6,) vector or an (n, 6) batch.

use nsel_core::{CartesianState, ClassicalElements, MU_EARTH, NonsingularElements};
use pyo3::prelude::*;

use crate::arrays::{Shape, row_context, rows, rows_out};
use crate::errors::{CoreError, invalid_input};

pub(crate) fn classical(c: &[f64; 6]) -> nsel_core::Result<ClassicalElements> {
    ClassicalElements::new(c[0], c[1], c[2], c[3], c[4], c[5])
}

fn classical_array(c: &ClassicalElements) -> [f64; 6] {
    [c.a, c.e, c.i, c.raan, c.argp, c.f]
}

fn state_array(s: &CartesianState) -> [f64; 6] {
    [s.r[0], s.r[1], s.r[2], s.v[0], s.v[1], s.v[2]]
}

pub(crate) fn state(x: &[f64; 6]) -> nsel_core::Result<CartesianState> {
    CartesianState::new([x[0], x[1], x[2]], [x[3], x[4], x[5]])
}

/// Applies `f` to every row, with the interpreter released; an error names the argument and row.
fn map_rows<const I: usize, const O: usize>(
    py: Python<'_>,
    input: Vec<[f64; I]>,
    shape: Shape,
    name: &str,
    f: impl Fn(&[f64; I]) -> nsel_core::Result<[f64; O]> + Sync,
) -> PyResult<Vec<[f64; O]>> {
    let out: Result<Vec<[f64; O]>, CoreError> = py.detach(|| {
        input
            .iter()
            .enumerate()
            .map(|(k, row)| {
                f(row).map_err(|e| CoreError::from(e).context(row_context(name, k, shape)))
            })
            .collect()
    });
    Ok(out?)
}

/// Splits rows (r, v) into an r array and a v array of the input's shape.
fn split_state<'py>(
    py: Python<'py>,
    out: &[[f64; 6]],
    shape: Shape,
) -> (Bound<'py, PyAny>, Bound<'py, PyAny>) {
    let r: Vec<[f64; 3]> = out.iter().map(|x| [x[0], x[1], x[2]]).collect();
    let v: Vec<[f64; 3]> = out.iter().map(|x| [x[3], x[4], x[5]]).collect();
    (rows_out(py, &r, shape), rows_out(py, &v, shape))
}

/// Rows (r, v) of a position and a velocity argument of the same shape, (3,) or (n, 3).
fn state_rows(r: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<(Vec<[f64; 6]>, Shape)> {
    let (r_rows, r_shape) = rows::<3>(r, "r")?;
    let (v_rows, v_shape) = rows::<3>(v, "v")?;
    if r_shape != v_shape || r_rows.len() != v_rows.len() {
        return Err(invalid_input(format!(
            "r and v must have the same shape, got {} and {} vectors{}",
            r_rows.len(),
            v_rows.len(),
            if r_shape == v_shape {
                ""
            } else {
                " (one is a batch, the other is not)"
            }
        )));
    }
    let rows = r_rows
        .iter()
        .zip(&v_rows)
        .map(|(r, v)| [r[0], r[1], r[2], v[0], v[1], v[2]])
        .collect();
    Ok((rows, r_shape))
}

/// Nonsingular elements of classical elements (Eq 1).
///
/// Parameters
/// ----------
/// coe : array_like, shape (6,) or (n, 6)
///     Classical elements (a [m], e, i [rad], raan [rad], argp [rad], f [rad]); 0 <= e < 1,
///     0 <= i < pi.
///
/// Returns
/// -------
/// numpy.ndarray of float64, the shape of `coe`
///     (a [m], xi, eta, zeta, psi, lambda [rad]) with xi = e sin(argp + raan),
///     eta = e cos(argp + raan), zeta = sin(i/2) sin(raan), psi = sin(i/2) cos(raan),
///     lambda = f + argp + raan wrapped to [0, 2 pi).
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, an element outside its domain or a wrong shape.
#[pyfunction]
#[pyo3(signature = (coe))]
pub(crate) fn nonsingular_from_classical<'py>(
    py: Python<'py>,
    coe: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (input, shape) = rows::<6>(coe, "coe")?;
    let out = map_rows(py, input, shape, "coe", |c| {
        Ok(classical(c)?.to_nonsingular()?.to_array())
    })?;
    Ok(rows_out(py, &out, shape))
}

/// Classical elements of nonsingular elements (inverse of Eq 1).
///
/// Where a classical angle is undefined: for i = 0, raan = 0 (argp is measured from the inertial x
/// axis); for e = 0, argp = 0 (f is the argument of latitude). Angles are in [0, 2 pi).
///
/// Parameters
/// ----------
/// nse : array_like, shape (6,) or (n, 6)
///     Nonsingular elements (a [m], xi, eta, zeta, psi, lambda [rad]); xi^2 + eta^2 < 1,
///     zeta^2 + psi^2 < 1.
///
/// Returns
/// -------
/// numpy.ndarray of float64, the shape of `nse`
///     (a [m], e, i [rad], raan [rad], argp [rad], f [rad]).
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, an element outside its domain or a wrong shape.
#[pyfunction]
#[pyo3(signature = (nse))]
pub(crate) fn classical_from_nonsingular<'py>(
    py: Python<'py>,
    nse: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (input, shape) = rows::<6>(nse, "nse")?;
    let out = map_rows(py, input, shape, "nse", |n| {
        Ok(classical_array(&ClassicalElements::from_nonsingular(
            &NonsingularElements::from_array(*n)?,
        )?))
    })?;
    Ok(rows_out(py, &out, shape))
}

/// Inertial position and velocity of classical elements.
///
/// Parameters
/// ----------
/// coe : array_like, shape (6,) or (n, 6)
///     Classical elements (a [m], e, i [rad], raan [rad], argp [rad], f [rad]).
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// (r, v) : tuple of numpy.ndarray of float64, each (3,) or (n, 3)
///     Position (m) and velocity (m/s) in the inertial frame.
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, an element or mu outside its domain, or a wrong shape.
#[pyfunction]
#[pyo3(signature = (coe, mu = MU_EARTH))]
pub(crate) fn cartesian_from_classical<'py>(
    py: Python<'py>,
    coe: &Bound<'py, PyAny>,
    mu: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (input, shape) = rows::<6>(coe, "coe")?;
    let out = map_rows(py, input, shape, "coe", |c| {
        Ok(state_array(&CartesianState::from_classical(
            &classical(c)?,
            mu,
        )?))
    })?;
    Ok(split_state(py, &out, shape))
}

/// Inertial position and velocity of nonsingular elements (exact at e = 0 and i = 0).
///
/// Parameters
/// ----------
/// nse : array_like, shape (6,) or (n, 6)
///     Nonsingular elements (a [m], xi, eta, zeta, psi, lambda [rad]).
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// (r, v) : tuple of numpy.ndarray of float64, each (3,) or (n, 3)
///     Position (m) and velocity (m/s) in the inertial frame.
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, an element or mu outside its domain, or a wrong shape.
#[pyfunction]
#[pyo3(signature = (nse, mu = MU_EARTH))]
pub(crate) fn cartesian_from_nonsingular<'py>(
    py: Python<'py>,
    nse: &Bound<'py, PyAny>,
    mu: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (input, shape) = rows::<6>(nse, "nse")?;
    let out = map_rows(py, input, shape, "nse", |n| {
        Ok(state_array(&CartesianState::from_nonsingular(
            &NonsingularElements::from_array(*n)?,
            mu,
        )?))
    })?;
    Ok(split_state(py, &out, shape))
}

/// Classical elements of an inertial state (conventions of `classical_from_nonsingular`).
///
/// Parameters
/// ----------
/// r, v : array_like, each (3,) or (n, 3)
///     Inertial position (m) and velocity (m/s).
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// numpy.ndarray of float64, (6,) or (n, 6)
///     (a [m], e, i [rad], raan [rad], argp [rad], f [rad]).
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, a state with no elliptic orbit (r = 0, r parallel to v, energy >= 0,
///     i = pi), a bad mu, or shapes that are wrong or differ.
#[pyfunction]
#[pyo3(signature = (r, v, mu = MU_EARTH))]
pub(crate) fn classical_from_cartesian<'py>(
    py: Python<'py>,
    r: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    mu: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (input, shape) = state_rows(r, v)?;
    let out = map_rows(py, input, shape, "state", |x| {
        Ok(classical_array(&state(x)?.to_classical(mu)?))
    })?;
    Ok(rows_out(py, &out, shape))
}

/// Nonsingular elements of an inertial state, through the equinoctial frame (never classical
/// angles, so exact at e = 0 and i = 0).
///
/// Parameters
/// ----------
/// r, v : array_like, each (3,) or (n, 3)
///     Inertial position (m) and velocity (m/s).
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// numpy.ndarray of float64, (6,) or (n, 6)
///     (a [m], xi, eta, zeta, psi, lambda [rad]).
///
/// Raises
/// ------
/// InvalidInputError
///     As `classical_from_cartesian`.
#[pyfunction]
#[pyo3(signature = (r, v, mu = MU_EARTH))]
pub(crate) fn nonsingular_from_cartesian<'py>(
    py: Python<'py>,
    r: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    mu: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (input, shape) = state_rows(r, v)?;
    let out = map_rows(py, input, shape, "state", |x| {
        Ok(state(x)?.to_nonsingular(mu)?.to_array())
    })?;
    Ok(rows_out(py, &out, shape))
}
