//! Relative motion and the linear maps: the Hill state of a deputy, the map A(e_c) of Eq (35), the
//! GVE matrix of Eqs (56)-(61), the control matrix B of Eq (90), and the Sec II.D accuracy study.

use nsel_core::frames::state_inertial_to_hill;
use nsel_core::plan::MAX_BURNS;
use nsel_core::plan::burn_count;
use nsel_core::validation::{AccuracyReport, linear_map_accuracy as core_accuracy};
use nsel_core::{MU_EARTH, NonsingularElements};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{matrix_out, vec_out, vector};
use crate::elements::{classical, state};
use crate::errors::{CoreResultExt, invalid_input};

fn join(r: [f64; 3], v: [f64; 3]) -> [f64; 6] {
    [r[0], r[1], r[2], v[0], v[1], v[2]]
}

/// Exact relative state of a deputy in the chief's rotating Hill frame (Eq 2), by inertial
/// differencing: rho = C (r_d - r_c) and rho' = C (v_d - v_c - omega x (r_d - r_c)) with the frame's
/// angular velocity omega = h / |r_c|^2.
///
/// The axes are radial (r_c / |r_c|), in-track (o_c x o_r) and cross-track (h / |h|).
///
/// Parameters
/// ----------
/// r_chief, v_chief, r_deputy, v_deputy : array_like, each (3,)
///     Inertial positions (m) and velocities (m/s).
///
/// Returns
/// -------
/// numpy.ndarray of float64, (6,)
///     (x, y, z [m], x', y', z' [m/s]), the velocity seen in the rotating frame.
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, a chief at the origin or with r parallel to v, or a wrong shape.
#[pyfunction]
#[pyo3(signature = (r_chief, v_chief, r_deputy, v_deputy))]
pub(crate) fn hill_state<'py>(
    py: Python<'py>,
    r_chief: &Bound<'py, PyAny>,
    v_chief: &Bound<'py, PyAny>,
    r_deputy: &Bound<'py, PyAny>,
    v_deputy: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let chief = join(vector(r_chief, "r_chief")?, vector(v_chief, "v_chief")?);
    let deputy = join(vector(r_deputy, "r_deputy")?, vector(v_deputy, "v_deputy")?);
    let chief = state(&chief).py_context("chief")?;
    let deputy = state(&deputy).py_context("deputy")?;
    let x = state_inertial_to_hill(&chief, &deputy).py()?.to_vector();
    Ok(vec_out(py, x.iter().copied().collect()))
}

fn nonsingular(nse: &Bound<'_, PyAny>, name: &str) -> PyResult<NonsingularElements> {
    NonsingularElements::from_array(vector::<6>(nse, name)?).py_context(name)
}

/// The 6x6 matrix A(e_c) of Eq (35): the deputy's Hill state is approximately A @ de, with the
/// element difference de = e_deputy - e_chief = (da [m], dxi, deta, dzeta, dpsi, dlambda [rad]).
///
/// Parameters
/// ----------
/// nse_chief : array_like, (6,)
///     The chief's nonsingular elements (a [m], xi, eta, zeta, psi, lambda [rad]).
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// numpy.ndarray of float64, (6, 6)
///     Rows (x, y, z [m], x', y', z' [m/s]), columns (a [m], xi, eta, zeta, psi, lambda [rad]):
///     entry [i, j] is d(row i) / d(element j).
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, elements or mu outside the domain, or a wrong shape.
#[pyfunction]
#[pyo3(signature = (nse_chief, mu = MU_EARTH))]
pub(crate) fn hill_map<'py>(
    py: Python<'py>,
    nse_chief: &Bound<'py, PyAny>,
    mu: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = nsel_core::hill::hill_map(&nonsingular(nse_chief, "nse_chief")?, mu).py()?;
    Ok(matrix_out(py, 6, 6, |i, j| a[(i, j)]))
}

/// The 6x3 matrix G(e) of the Gauss variational equations (Eqs 56-61): the element change of a
/// small impulse dv = (radial, in-track, cross-track) [m/s] is approximately G @ dv (Eqs 62-67).
///
/// Parameters
/// ----------
/// nse : array_like, (6,)
///     Nonsingular elements (a [m], xi, eta, zeta, psi, lambda [rad]) at the impulse.
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// numpy.ndarray of float64, (6, 3)
///     Rows (a [m], xi, eta, zeta, psi, lambda [rad]) per m/s of (radial, in-track, cross-track).
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, elements or mu outside the domain, or a wrong shape.
#[pyfunction]
#[pyo3(signature = (nse, mu = MU_EARTH))]
pub(crate) fn gve_matrix<'py>(
    py: Python<'py>,
    nse: &Bound<'py, PyAny>,
    mu: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let g = nsel_core::gve::gve_matrix(&nonsingular(nse, "nse")?, mu).py()?;
    Ok(matrix_out(py, 6, 3, |i, j| g[(i, j)]))
}

/// The 5 x 3N control matrix B of Eq (90) for N = 2 pi / burn_spacing burns per orbit.
///
/// Burn j (j = 1..N) is at true longitude lambda_j = lambda + j burn_spacing (Eq 95); column block
/// [:, 3(j-1):3j] maps its dv (radial, in-track, cross-track) [m/s] to the change in
/// (a [m], xi, eta, zeta, psi), with the elements frozen at `nse` except r and lambda (Eqs 70-74).
///
/// Parameters
/// ----------
/// nse : array_like, (6,)
///     Nonsingular elements (a [m], xi, eta, zeta, psi, lambda [rad]) at the start of the orbit.
/// burn_spacing : float
///     True-longitude step between burns, rad, in (0, 2 pi]; must divide 2 pi (to 1e-9).
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// numpy.ndarray of float64, (5, 3N)
///
/// Raises
/// ------
/// InvalidInputError
///     A non-finite value, elements or mu outside the domain, a wrong shape, a spacing that does
///     not divide 2 pi, or more than 100000 burns.
#[pyfunction]
#[pyo3(signature = (nse, burn_spacing, mu = MU_EARTH))]
pub(crate) fn control_matrix<'py>(
    py: Python<'py>,
    nse: &Bound<'py, PyAny>,
    burn_spacing: f64,
    mu: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = nonsingular(nse, "nse")?;
    let burns = burn_count(burn_spacing).py()?;
    if burns > MAX_BURNS {
        return Err(invalid_input(format!(
            "burn_spacing {burn_spacing} rad gives {burns} burns, more than the cap of {MAX_BURNS}"
        )));
    }
    let b = py
        .detach(|| nsel_core::plan::control_matrix(&n, burn_spacing, mu))
        .py()?;
    Ok(matrix_out(py, b.nrows(), b.ncols(), |i, j| b[(i, j)]))
}

/// The accuracy of the linear map of Eq (35) and of HCW (Eq 36) against exact relative motion
/// (Sec II.D, Table 1): the result of `linear_map_accuracy`.
#[pyclass(frozen, module = "nsel", name = "AccuracyReport")]
pub(crate) struct PyAccuracyReport {
    report: AccuracyReport,
}

impl PyAccuracyReport {
    fn column(&self, pick: impl Fn(&nsel_core::validation::AccuracySample) -> f64) -> Vec<f64> {
        self.report.samples.iter().map(pick).collect()
    }
}

#[pymethods]
impl PyAccuracyReport {
    /// Sample times since the start, s, (samples + 1,).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.t))
    }

    /// Exact separation of the deputy from the chief, m, (samples + 1,).
    #[getter]
    fn separation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.separation_m))
    }

    /// Position error of the linear map, m, (samples + 1,).
    #[getter]
    fn linear_map_position_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.linear_map.position_m))
    }

    /// Velocity error of the linear map, m/s, (samples + 1,).
    #[getter]
    fn linear_map_velocity_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.linear_map.velocity_m_s))
    }

    /// Position error of HCW, m, (samples + 1,).
    #[getter]
    fn hcw_position_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.hcw.position_m))
    }

    /// Velocity error of HCW, m/s, (samples + 1,).
    #[getter]
    fn hcw_velocity_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.hcw.velocity_m_s))
    }

    /// Largest (position [m], velocity [m/s]) errors of the linear map over the span.
    #[getter]
    fn linear_map_max(&self) -> (f64, f64) {
        let m = self.report.linear_map_max;
        (m.position_m, m.velocity_m_s)
    }

    /// Largest (position [m], velocity [m/s]) errors of HCW over the span.
    #[getter]
    fn hcw_max(&self) -> (f64, f64) {
        let m = self.report.hcw_max;
        (m.position_m, m.velocity_m_s)
    }

    fn __repr__(&self) -> String {
        let (l, h) = (self.report.linear_map_max, self.report.hcw_max);
        format!(
            "AccuracyReport(samples={}, linear_map_max=({:.4e} m, {:.4e} m/s), hcw_max=({:.4e} m, {:.4e} m/s))",
            self.report.samples.len(),
            l.position_m,
            l.velocity_m_s,
            h.position_m,
            h.velocity_m_s
        )
    }
}

/// Propagates a chief and a deputy exactly for `orbits` chief periods and compares, at
/// `samples + 1` evenly spaced instants, the exact Hill state with the linear map of Eq (35)
/// (A(e_c(t)) (e_d(t) - e_c(t))) and with HCW (Eq 36) started from the exact initial Hill state
/// (Sec II.D, Table 1).
///
/// Parameters
/// ----------
/// chief, deputy : array_like, (6,)
///     Classical elements (a [m], e, i [rad], raan [rad], argp [rad], f [rad]).
/// orbits : float, optional
///     Span in chief periods (default 5).
/// samples : int, optional
///     Number of intervals (default 2000), 1 to 10,000,000.
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
///
/// Returns
/// -------
/// AccuracyReport
///
/// Raises
/// ------
/// InvalidInputError
///     Invalid elements, mu, orbits or samples, or a wrong shape.
#[pyfunction]
#[pyo3(signature = (chief, deputy, orbits = 5.0, samples = 2000, mu = MU_EARTH))]
pub(crate) fn linear_map_accuracy(
    py: Python<'_>,
    chief: &Bound<'_, PyAny>,
    deputy: &Bound<'_, PyAny>,
    orbits: f64,
    samples: i64,
    mu: f64,
) -> PyResult<PyAccuracyReport> {
    let chief = classical(&vector(chief, "chief")?).py_context("chief")?;
    let deputy = classical(&vector(deputy, "deputy")?).py_context("deputy")?;
    let samples = usize::try_from(samples)
        .map_err(|_| invalid_input(format!("samples must be at least 1, got {samples}")))?;
    let report = py
        .detach(|| core_accuracy(&chief, &deputy, orbits, samples, mu))
        .py()?;
    Ok(PyAccuracyReport { report })
}
