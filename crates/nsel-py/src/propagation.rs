//! Free drift from Python: `propagate`, its `Dynamics` and `Spacecraft` settings, and the
//! `Trajectory` it returns. The same Rust code as `nsel propagate`
//! (`nsel_scenario::propagate::propagate_state`).

use nsel_ccsds::{Epoch, TimeSystem};
use nsel_core::{CartesianState, MU_EARTH};
use nsel_scenario::propagate::{Trajectory, propagate_state};
use nsel_scenario::{Dynamics, Model, Spacecraft};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{matrix_out, vec_out, vector};
use crate::errors::{invalid_input, propagation_error};

/// The dynamical model of a propagation: "perturbed" (nsel-sim: EIGEN-6S geopotential of degree
/// and order `gravity`, Sun and Moon point masses, cannonball solar radiation pressure with a
/// conical shadow) or "two-body". The force switches apply to "perturbed" only.
///
/// Parameters
/// ----------
/// model : {"perturbed", "two-body"}
/// gravity : tuple of int
///     (degree, order), order <= degree <= 12; (0, 0) is the central term alone.
/// sun, moon, srp : bool
/// ut1_minus_utc_s : float
///     UT1 - UTC [s], |value| < 0.9.
#[pyclass(frozen, eq, module = "nsel", name = "Dynamics")]
#[derive(Clone, PartialEq)]
pub(crate) struct PyDynamics {
    pub(crate) inner: Dynamics,
}

#[pymethods]
impl PyDynamics {
    #[new]
    #[pyo3(signature = (model = "perturbed", gravity = (8, 8), sun = true, moon = true, srp = true, ut1_minus_utc_s = 0.0))]
    #[pyo3(
        text_signature = "(model='perturbed', gravity=(8, 8), sun=True, moon=True, srp=True, ut1_minus_utc_s=0.0)"
    )]
    fn new(
        model: &str,
        gravity: (i64, i64),
        sun: bool,
        moon: bool,
        srp: bool,
        ut1_minus_utc_s: f64,
    ) -> PyResult<Self> {
        let model = model
            .parse::<Model>()
            .map_err(|e| invalid_input(format!("model {model:?}: {e}")))?;
        let as_usize = |x: i64| usize::try_from(x).unwrap_or(usize::MAX);
        let gravity = (as_usize(gravity.0), as_usize(gravity.1));
        if let Some(problem) = Dynamics::gravity_problem(gravity) {
            return Err(invalid_input(format!("gravity: {problem}")));
        }
        if ut1_minus_utc_s.is_nan() || ut1_minus_utc_s.abs() >= 0.9 {
            return Err(invalid_input(format!(
                "ut1_minus_utc_s: {ut1_minus_utc_s} is out of range: |UT1 - UTC| < 0.9 s"
            )));
        }
        Ok(Self {
            inner: Dynamics {
                model,
                gravity,
                sun,
                moon,
                srp,
                ut1_minus_utc_s,
            },
        })
    }

    /// "perturbed" or "two-body".
    #[getter]
    fn model(&self) -> &'static str {
        self.inner.model.as_str()
    }

    /// Geopotential (degree, order).
    #[getter]
    fn gravity(&self) -> (usize, usize) {
        self.inner.gravity
    }

    /// Sun point mass.
    #[getter]
    fn sun(&self) -> bool {
        self.inner.sun
    }

    /// Moon point mass.
    #[getter]
    fn moon(&self) -> bool {
        self.inner.moon
    }

    /// Solar radiation pressure.
    #[getter]
    fn srp(&self) -> bool {
        self.inner.srp
    }

    /// UT1 - UTC [s].
    #[getter]
    fn ut1_minus_utc_s(&self) -> f64 {
        self.inner.ut1_minus_utc_s
    }

    fn __repr__(&self) -> String {
        let d = &self.inner;
        let b = |x: bool| if x { "True" } else { "False" };
        format!(
            "Dynamics(model={:?}, gravity=({}, {}), sun={}, moon={}, srp={}, ut1_minus_utc_s={:?})",
            d.model.as_str(),
            d.gravity.0,
            d.gravity.1,
            b(d.sun),
            b(d.moon),
            b(d.srp),
            d.ut1_minus_utc_s
        )
    }
}

/// The spacecraft properties that solar radiation pressure needs; each is optional until a model
/// needs it.
///
/// Parameters
/// ----------
/// mass_kg : float, optional
///     Mass [kg], > 0.
/// srp_area_m2 : float, optional
///     Area facing the Sun [m^2], >= 0.
/// cr : float, optional
///     Radiation-pressure coefficient, > 0.
#[pyclass(frozen, eq, module = "nsel", name = "Spacecraft")]
#[derive(Clone, PartialEq)]
pub(crate) struct PySpacecraft {
    pub(crate) inner: Spacecraft,
}

#[pymethods]
impl PySpacecraft {
    #[new]
    #[pyo3(signature = (mass_kg = None, srp_area_m2 = None, cr = None))]
    fn new(mass_kg: Option<f64>, srp_area_m2: Option<f64>, cr: Option<f64>) -> PyResult<Self> {
        let check = |name: &str, v: Option<f64>, ok: fn(f64) -> bool, expected: &str| match v {
            Some(x) if !ok(x) => Err(invalid_input(format!(
                "{name}: {x} is out of range: {expected}"
            ))),
            _ => Ok(v),
        };
        Ok(Self {
            inner: Spacecraft {
                mass_kg: check(
                    "mass_kg",
                    mass_kg,
                    |x| x > 0.0 && x.is_finite(),
                    "must be > 0",
                )?,
                srp_area_m2: check(
                    "srp_area_m2",
                    srp_area_m2,
                    |x| x >= 0.0 && x.is_finite(),
                    "must be >= 0",
                )?,
                cr: check("cr", cr, |x| x > 0.0 && x.is_finite(), "must be > 0")?,
                ..Spacecraft::default()
            },
        })
    }

    /// Mass [kg], or None.
    #[getter]
    fn mass_kg(&self) -> Option<f64> {
        self.inner.mass_kg
    }

    /// Area facing the Sun [m^2], or None.
    #[getter]
    fn srp_area_m2(&self) -> Option<f64> {
        self.inner.srp_area_m2
    }

    /// Radiation-pressure coefficient, or None.
    #[getter]
    fn cr(&self) -> Option<f64> {
        self.inner.cr
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        let o = |x: Option<f64>| x.map_or_else(|| "None".to_string(), |v| format!("{v:?}"));
        format!(
            "Spacecraft(mass_kg={}, srp_area_m2={}, cr={})",
            o(s.mass_kg),
            o(s.srp_area_m2),
            o(s.cr)
        )
    }
}

/// A sampled free drift: n samples, the first at the start.
#[pyclass(frozen, module = "nsel", name = "Trajectory")]
pub(crate) struct PyTrajectory {
    inner: Trajectory,
}

impl PyTrajectory {
    fn column(
        &self,
        pick: impl Fn(&nsel_scenario::propagate::TrajectorySample) -> f64,
    ) -> Vec<f64> {
        self.inner.samples.iter().map(pick).collect()
    }
}

#[pymethods]
impl PyTrajectory {
    /// "two-body" or "perturbed".
    #[getter]
    fn model(&self) -> &'static str {
        self.inner.model.as_str()
    }

    /// GM of the elements [m^3/s^2].
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu
    }

    /// Time since the start [s], (n,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.t_s))
    }

    /// EME2000 positions [m], (n, 3).
    #[getter]
    fn r<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = &self.inner.samples;
        matrix_out(py, s.len(), 3, |i, j| s[i].state.r[j])
    }

    /// EME2000 velocities [m/s], (n, 3).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = &self.inner.samples;
        matrix_out(py, s.len(), 3, |i, j| s[i].state.v[j])
    }

    /// Sub-satellite east longitude [deg], in (-180, 180], (n,).
    #[getter]
    fn longitude_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.longitude_deg))
    }

    /// Sub-satellite geocentric latitude [deg], (n,).
    #[getter]
    fn latitude_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.column(|s| s.latitude_deg))
    }

    /// The sample epochs, ISO 8601 UTC to the millisecond.
    #[getter]
    fn epochs(&self) -> Vec<String> {
        self.inner
            .samples
            .iter()
            .map(|s| s.epoch.format(TimeSystem::Utc, 3))
            .collect()
    }

    /// Osculating classical elements (a [m], e, i, raan, argp, f [rad]), (n, 6).
    #[getter]
    fn classical<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = &self.inner.samples;
        matrix_out(py, s.len(), 6, |i, j| {
            let c = &s[i].classical;
            [c.a, c.e, c.i, c.raan, c.argp, c.f][j]
        })
    }

    /// Osculating nonsingular elements (a [m], xi, eta, zeta, psi, lambda [rad]), (n, 6).
    #[getter]
    fn nonsingular<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = &self.inner.samples;
        matrix_out(py, s.len(), 6, |i, j| s[i].nonsingular.to_array()[j])
    }

    /// Mean longitude drift rate over the span [deg/day].
    #[getter]
    fn mean_longitude_drift_deg_day(&self) -> f64 {
        self.inner.mean_longitude_drift_deg_day()
    }

    fn __len__(&self) -> usize {
        self.inner.samples.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory(model={:?}, samples={})",
            self.inner.model.as_str(),
            self.inner.samples.len()
        )
    }
}

/// The free drift (no burns) of an EME2000 state from `epoch`, sampled every `step_s`.
///
/// Parameters
/// ----------
/// r, v : array_like, (3,)
///     EME2000 position [m] and velocity [m/s].
/// epoch : str
///     The start, with its time scale, e.g. "2027-01-01T00:00:00 UTC".
/// duration_s : float
///     Span [s], > 0 and at most 100 years.
/// step_s : float
///     Sample step [s], >= 1 (at most 1e7 samples).
/// dynamics : Dynamics, optional
///     The model; None is two-body with GM = MU_EARTH.
/// spacecraft : Spacecraft, optional
///     Mass, area and Cr, needed for solar radiation pressure.
///
/// Returns
/// -------
/// Trajectory
///
/// Raises
/// ------
/// InvalidInputError
///     Bad arguments, a state that is not a bound orbit, or SRP without mass, area or Cr.
/// NselError
///     An integration failure.
#[pyfunction]
#[pyo3(signature = (r, v, epoch, duration_s, step_s = 600.0, dynamics = None, spacecraft = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn propagate(
    py: Python<'_>,
    r: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    epoch: &str,
    duration_s: f64,
    step_s: f64,
    dynamics: Option<PyRef<'_, PyDynamics>>,
    spacecraft: Option<PyRef<'_, PySpacecraft>>,
) -> PyResult<PyTrajectory> {
    let state = CartesianState::new(vector::<3>(r, "r")?, vector::<3>(v, "v")?)
        .map_err(|e| invalid_input(format!("r, v: {e}")))?;
    let epoch = Epoch::parse(epoch).map_err(|e| invalid_input(format!("epoch: {e}")))?;
    let dynamics = dynamics.map_or_else(Dynamics::default, |d| d.inner);
    let spacecraft = spacecraft.map_or_else(Spacecraft::default, |s| s.inner.clone());
    let trajectory = py
        .detach(move || {
            propagate_state(
                &state,
                epoch,
                &dynamics,
                &spacecraft,
                MU_EARTH,
                duration_s,
                step_s,
            )
        })
        .map_err(propagation_error)?;
    Ok(PyTrajectory { inner: trajectory })
}
