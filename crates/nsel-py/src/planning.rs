//! Scenarios and plans: the same `nsel_scenario::Scenario` and JSON report as the `nsel` command
//! line, so a plan made here and one made by `nsel plan FILE --format json` are the same numbers.

use std::f64::consts::PI;
use std::path::PathBuf;

use std::ops::ControlFlow;

use nsel_core::plan::{
    BurnLocations, ElementErrors, HistorySample, Limits, Plan, PlanConfig, SolverKind, Strategy,
    TargetElements, burn_count,
};
use nsel_core::{CartesianState, MU_EARTH};
use nsel_scenario::messages::{creation_date_now, plan_oem, plan_opm};
use nsel_scenario::report::plan_json;
use nsel_scenario::{DEFAULT_MIN_BURN_M_S, Epoch, Initial, Scenario, Spacecraft};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyBytes;

use crate::arrays::{StateArrays, int_out, matrix, matrix_out, vec_out, vector, vector_of};
use crate::elements::classical;
use crate::errors::{CoreError, CoreResultExt, invalid_input, scenario_error};
use crate::limits::PyLimits;
use crate::propagation::{PyDynamics, PySpacecraft};

/// Degrees to radians, written as the scenario files are read (`spacing_deg * DEG_TO_RAD`), so the same
/// spacing in degrees gives the same radians bit for bit.
const DEG_TO_RAD: f64 = PI / 180.0;

fn parse_solver(s: &str) -> PyResult<SolverKind> {
    s.parse().map_err(|e| invalid_input(format!("{s:?}: {e}")))
}

fn parse_burn_locations(s: &str) -> PyResult<BurnLocations> {
    s.parse().map_err(|e| invalid_input(format!("{s:?}: {e}")))
}

fn parse_strategy(s: &str) -> PyResult<Strategy> {
    s.parse().map_err(|e| invalid_input(format!("{s:?}: {e}")))
}

/// A count given as any Python int: one that does not fit in 64 bits, or is below `min`, is an
/// InvalidInputError naming `name` (not an OverflowError).
pub(crate) fn count(value: &Bound<'_, PyAny>, name: &str, min: i64) -> PyResult<usize> {
    let n: i64 = value
        .extract()
        .map_err(|_| invalid_input(format!("{name} must be an integer >= {min}, got {value}")))?;
    if n < min {
        return Err(invalid_input(format!(
            "{name} must be at least {min}, got {n}"
        )));
    }
    Ok(usize::try_from(n).unwrap_or(usize::MAX))
}

/// A message's CREATION_DATE: the caller's, or now.
pub(crate) fn created(text: Option<&str>) -> PyResult<Epoch> {
    match text {
        Some(t) => Epoch::parse(t).map_err(|e| invalid_input(format!("creation_date: {e}"))),
        None => creation_date_now().map_err(message_error),
    }
}

/// A message that cannot be written: bad input (InvalidInputError), or the core's own error.
fn message_error(e: nsel_scenario::ScenarioError) -> PyErr {
    match e {
        nsel_scenario::ScenarioError::Core(e) => CoreError::from(e).into(),
        other => invalid_input(other.to_string()),
    }
}

/// What `__reduce__` returns: the class's `_from_bytes` and its argument.
type Reduced<'py> = (Bound<'py, PyAny>, (Bound<'py, PyBytes>,));

/// `(type(obj)._from_bytes, (bytes,))` for a value encoded with postcard.
fn reduce<'py, T: serde::Serialize>(
    obj: &Bound<'py, impl pyo3::PyClass>,
    value: &T,
) -> PyResult<Reduced<'py>> {
    let bytes = postcard::to_allocvec(value)
        .map_err(|e| invalid_input(format!("cannot encode for pickling: {e}")))?;
    let from = obj.as_any().get_type().getattr("_from_bytes")?;
    Ok((from, (PyBytes::new(obj.py(), &bytes),)))
}

/// A value decoded from `reduce`'s bytes.
fn from_bytes<T: serde::de::DeserializeOwned>(data: &[u8]) -> PyResult<T> {
    postcard::from_bytes(data).map_err(|e| invalid_input(format!("not an nsel pickle: {e}")))
}

fn state_out<'py>(py: Python<'py>, s: &CartesianState) -> StateArrays<'py> {
    (
        vec_out(py, s.r.iter().copied().collect()),
        vec_out(py, s.v.iter().copied().collect()),
    )
}

/// `base` (the mass and Isp arguments) with the solar-pressure properties of `given`; a mass in
/// both must agree.
fn with_spacecraft(base: Spacecraft, given: Option<&PySpacecraft>) -> PyResult<Spacecraft> {
    let Some(given) = given.map(|g| &g.inner) else {
        return Ok(base);
    };
    let mass_kg = match (base.mass_kg, given.mass_kg) {
        (Some(a), Some(b)) if a != b => {
            return Err(invalid_input(format!(
                "mass_kg: {a} kg and spacecraft.mass_kg {b} kg disagree (give one)"
            )));
        }
        (a, b) => a.or(b),
    };
    Ok(Spacecraft {
        mass_kg,
        srp_area_m2: given.srp_area_m2,
        cr: given.cr,
        ..base
    })
}

/// The target with its phase: the true longitude `lambda0` at the start (a sixth target entry,
/// rad), or `dlambda` (rad), the target's mean longitude minus the initial orbit's at the start.
fn phased(
    target: TargetElements,
    lambda0: Option<f64>,
    dlambda: Option<f64>,
    initial: &nsel_core::ClassicalElements,
) -> PyResult<TargetElements> {
    match (lambda0, dlambda) {
        (Some(_), Some(_)) => Err(invalid_input(
            "give the phase as a sixth target entry or as dlambda, not both",
        )),
        (None, None) => Ok(target),
        (Some(lambda0), None) => target.with_true_longitude(lambda0).py_context("target"),
        (None, Some(dlambda)) => initial
            .to_nonsingular()
            .and_then(|n| nsel_core::kepler::mean_longitude(&n))
            .and_then(|l0| target.with_mean_longitude(l0 + dlambda))
            .py_context("dlambda"),
    }
}

/// A correction problem: initial state, target, burn spacing, revolutions, strategy and mu, in SI
/// units. Made from a scenario file (`Scenario.from_file`, the command line's format), one of the
/// paper's examples (`Scenario.paper_example`), or from arrays:
///
/// Scenario(initial, target, burn_spacing_deg, revolutions, mu=MU_EARTH, strategy="feedback",
/// name=None, ..., dynamics=None, spacecraft=None, dlambda=None, burn_locations="grid", limits=None)
///
/// Parameters
/// ----------
/// initial : array_like, (6,)
///     Initial osculating classical elements (a [m], e, i [rad], raan [rad], argp [rad], f [rad]).
/// target : array_like, (5,) or (6,)
///     Target classical elements (a [m], e, i [rad], raan [rad], argp [rad]). A sixth entry is the
///     target's true longitude at the start [rad]: the target is then a virtual satellite on its
///     own Kepler orbit, and the plan also matches its mean longitude at the end of the horizon
///     (one SOCP over every revolution). With five entries the phase is free.
/// burn_spacing_deg : float
///     True-longitude step between burns, deg; must divide 360.
/// revolutions : int
///     Correction orbits, >= 1; each is re-planned from the state actually reached.
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
/// strategy : {"feedback", "shooting"}, optional
///     "feedback" (the paper's: command target - current once per orbit) or "shooting" (iterate
///     each orbit on the exact trajectory until it ends on the target).
/// name : str or None, optional
///     A name for reports.
/// epoch : str or None, optional
///     The epoch of the start, ISO 8601 with its time scale ("2027-01-01T00:00:00 UTC"; UTC, TAI,
///     TT, TDB or GPST): needed by `Plan.to_opm` and `Plan.to_oem`.
/// mass_kg, isp_s : float or None, optional
///     The spacecraft's mass at the start [kg] and its thrusters' specific impulse [s]: needed by
///     `Plan.to_opm` (MAN_DELTA_MASS).
/// dynamics : Dynamics or None, optional
///     The model the plan is flown through (None: two-body with `mu`). "perturbed" needs the
///     epoch, mu = MU_EARTH and, with SRP, the spacecraft's mass, area and Cr; the planner stays
///     two-body, the burns are executed (and the history and OEM sampled) through the model.
/// spacecraft : Spacecraft or None, optional
///     Mass, area facing the Sun and Cr for solar radiation pressure (a mass given both here and
///     as `mass_kg` must agree).
/// dlambda : float or None, optional
///     The phase as a change [rad]: the target's mean longitude minus the initial orbit's at the
///     start (a relocation by dlambda when a is unchanged). Not with a six-entry target.
/// burn_locations : {"grid", "free"}, optional
///     "grid" (the paper's burns every burn_spacing_deg) or "free" (anywhere on the orbit).
/// limits : Limits or None, optional
///     Operational limits (per-burn cap, axes, per-axis caps, windows), applied in every
///     revolution and shooting iteration; a target they cannot reach raises InfeasibleError with
///     the binding limit and, for a cap, the smallest feasible one. Not with "free" locations.
///
/// Raises
/// ------
/// InvalidInputError
///     Any invalid argument.
#[pyclass(frozen, module = "nsel", name = "Scenario")]
pub(crate) struct PyScenario {
    pub(crate) inner: Scenario,
}

impl PyScenario {
    /// Plans and executes the scenario with the interpreter released. Between correction orbits
    /// it takes the interpreter back for a moment to check for signals, so Ctrl-C raises
    /// KeyboardInterrupt within one orbit.
    pub(crate) fn run(&self, py: Python<'_>) -> PyResult<PyPlan> {
        let scenario = self.inner.clone();
        let (scenario, plan, signal) = py.detach(move || {
            let mut signal = None;
            let plan =
                scenario.plan_observed(&mut |_| match Python::attach(|py| py.check_signals()) {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(e) => {
                        signal = Some(e);
                        ControlFlow::Break(())
                    }
                });
            (scenario, plan, signal)
        });
        if let Some(e) = signal {
            return Err(e);
        }
        Ok(PyPlan::new(scenario, plan.py()?))
    }
}

#[pymethods]
impl PyScenario {
    #[new]
    #[pyo3(signature = (initial, target, burn_spacing_deg, revolutions, mu = MU_EARTH, strategy = "feedback", solver = "structured", name = None, epoch = None, mass_kg = None, isp_s = None, dynamics = None, spacecraft = None, dlambda = None, burn_locations = "grid", limits = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        initial: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
        burn_spacing_deg: f64,
        revolutions: &Bound<'_, PyAny>,
        mu: f64,
        strategy: &str,
        solver: &str,
        name: Option<String>,
        epoch: Option<&str>,
        mass_kg: Option<f64>,
        isp_s: Option<f64>,
        dynamics: Option<PyRef<'_, PyDynamics>>,
        spacecraft: Option<PyRef<'_, PySpacecraft>>,
        dlambda: Option<f64>,
        burn_locations: &str,
        limits: Option<PyRef<'_, PyLimits>>,
    ) -> PyResult<Self> {
        let epoch = epoch
            .map(|text| Epoch::parse(text).map_err(|e| invalid_input(format!("epoch: {e}"))))
            .transpose()?;
        for (key, value) in [("mass_kg", mass_kg), ("isp_s", isp_s)] {
            if value.is_some_and(|x| !(x.is_finite() && x > 0.0)) {
                return Err(invalid_input(format!(
                    "{key} must be finite and > 0, got {value:?}"
                )));
            }
        }
        let revolutions = count(revolutions, "revolutions", 1)?;
        let config = PlanConfig {
            mu,
            strategy: parse_strategy(strategy)?,
            burn_locations: parse_burn_locations(burn_locations)?,
            limits: limits.map_or(Ok(Limits::NONE), |l| l.at_epoch(epoch))?,
            ..PlanConfig::new(burn_spacing_deg * DEG_TO_RAD, revolutions)
        }
        .with_solver(parse_solver(solver)?);
        // mu, the spacing and the burn cap, as the planner checks them.
        config.validate().py()?;
        let initial = classical(&vector(initial, "initial")?).py_context("initial")?;
        // The state must have an orbit under this mu (as a scenario file's initial state must).
        CartesianState::from_classical(&initial, mu)
            .and_then(|s| s.to_nonsingular(mu))
            .py_context("initial")?;
        let t = vector_of(target, "target", &[5, 6])?;
        let target = phased(
            TargetElements::from_classical(t[0], t[1], t[2], t[3], t[4]).py_context("target")?,
            t.get(5).copied(),
            dlambda,
            &initial,
        )?;
        let spacecraft = with_spacecraft(
            Spacecraft {
                mass_kg,
                isp_s,
                ..Spacecraft::default()
            },
            spacecraft.as_deref(),
        )?;
        let scenario = Scenario {
            name,
            epoch,
            spacecraft,
            dynamics: dynamics.map_or_else(nsel_scenario::Dynamics::default, |d| d.inner),
            min_burn_m_s: DEFAULT_MIN_BURN_M_S,
            errors: nsel_scenario::Errors::default(),
            initial: Initial::Classical(initial),
            target,
            config,
        };
        // What the model needs (the epoch, SRP's spacecraft data, GM = MU_EARTH), up front, as
        // a scenario file's `[dynamics]` is checked when it is read.
        nsel_scenario::flown::Replay::of(&scenario).map_err(|e| match e {
            nsel_core::Error::Dynamics { message, .. } => {
                invalid_input(format!("dynamics: {message}"))
            }
            other => CoreError::from(other).into(),
        })?;
        Ok(Self { inner: scenario })
    }

    /// Reads a scenario file of the `nsel` command line: TOML, or JSON if the name ends in .json
    /// (see examples/scenarios/).
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///
    /// Raises
    /// ------
    /// ScenarioNotFoundError
    ///     The file does not exist (a FileNotFoundError).
    /// ScenarioReadError
    ///     The file cannot be read (an OSError).
    /// ScenarioFileError
    ///     Bad content: syntax, an unknown or missing key, a value out of range (an
    ///     InvalidInputError, so a ValueError).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Scenario::from_path(&path)
            .map(|inner| Self { inner })
            .map_err(scenario_error)
    }

    /// The paper's Example k (Sec IV.B): 1 (Table 2, inclination change, 10 deg spacing, one
    /// orbit), 2 (Table 3, circularising at GEO, 30 deg, three orbits) or 3 (Table 4, general
    /// transfer, 5 deg, three orbits).
    ///
    /// Raises
    /// ------
    /// InvalidInputError
    ///     k other than 1, 2 or 3.
    #[staticmethod]
    fn paper_example(k: i64) -> PyResult<Self> {
        let k = u32::try_from(k)
            .map_err(|_| invalid_input(format!("example must be 1, 2 or 3, got {k}")))?;
        Scenario::paper_example(k).map(|inner| Self { inner }).py()
    }

    /// The same scenario with another strategy ("feedback" or "shooting").
    fn with_strategy(&self, strategy: &str) -> PyResult<Self> {
        let mut inner = self.inner.clone();
        inner.config.strategy = parse_strategy(strategy)?;
        Ok(Self { inner })
    }

    /// The same scenario with another solver ("structured" or "clarabel").
    fn with_solver(&self, solver: &str) -> PyResult<Self> {
        let mut inner = self.inner.clone();
        inner.config = inner.config.with_solver(parse_solver(solver)?);
        Ok(Self { inner })
    }

    /// Plans and executes the scenario (the interpreter is released meanwhile).
    ///
    /// Returns
    /// -------
    /// Plan
    ///
    /// Raises
    /// ------
    /// InfeasibleError
    ///     The burns cannot produce the change (too few burns per orbit).
    /// SolverError
    ///     The conic solver failed; ShootingError if shooting did not converge.
    fn plan(&self, py: Python<'_>) -> PyResult<PyPlan> {
        self.run(py)
    }

    /// Pickle support (also behind copy.copy and copy.deepcopy): a compact binary encoding.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        reduce(slf, &slf.get().inner)
    }

    /// The scenario of `__reduce__`'s bytes.
    #[staticmethod]
    fn _from_bytes(data: &[u8]) -> PyResult<Self> {
        Ok(Self {
            inner: from_bytes(data)?,
        })
    }

    /// The scenario's name, or None.
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.name.clone()
    }

    /// The seed of the scenario's `[errors]` table (0 without one), for `nsel.batch.monte_carlo`.
    #[getter]
    fn errors_seed(&self) -> u64 {
        self.inner.errors.seed
    }

    /// Gravitational parameter, m^3/s^2.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.config.mu
    }

    /// Burn spacing in true longitude, deg: 360 / burns_per_revolution (the spacing given, which
    /// divides 360 deg, without the round-off of its conversion to radians and back).
    #[getter]
    fn burn_spacing_deg(&self) -> PyResult<f64> {
        Ok(360.0 / burn_count(self.inner.config.burn_spacing).py()? as f64)
    }

    /// Burns per correction orbit, 360 / burn_spacing_deg.
    #[getter]
    fn burns_per_revolution(&self) -> PyResult<usize> {
        burn_count(self.inner.config.burn_spacing).py()
    }

    /// Correction orbits.
    #[getter]
    fn revolutions(&self) -> usize {
        self.inner.config.revolutions
    }

    /// "feedback" or "shooting".
    #[getter]
    fn strategy(&self) -> &'static str {
        self.inner.config.strategy.as_str()
    }

    /// "structured" or "clarabel".
    #[getter]
    fn solver(&self) -> &'static str {
        self.inner.config.solver.kind.as_str()
    }

    /// The initial inertial state (r [m], v [m/s]), each (3,).
    #[getter]
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<StateArrays<'py>> {
        Ok(state_out(py, &self.inner.initial_state().py()?))
    }

    /// The controlled target elements (a [m], xi, eta, zeta, psi), (5,).
    #[getter]
    fn target<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.inner.target.to_vector().iter().copied().collect())
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Scenario(name={}, strategy='{}', burn_spacing_deg={}, revolutions={}, mu={:e})",
            s.name
                .as_ref()
                .map_or("None".to_string(), |n| format!("{n:?}")),
            s.config.strategy,
            burn_count(s.config.burn_spacing).map_or(f64::NAN, |n| 360.0 / n as f64),
            s.config.revolutions,
            s.config.mu
        )
    }
}

/// A planned and executed maneuver sequence, from `nsel.plan(...)` or `Scenario.plan()`.
///
/// Per revolution (R correction orbits): `revolution_costs`, `lower_bounds`, `gaps`, `statuses`,
/// `iterations`, `shooting_iterations`, `residuals`, `certificates`, `primer_max`. Per burn (N burns in all): `burn_revolution`,
/// `burn_index`, `burn_longitude`, `burn_time`, `dv_rtn`, `dv_inertial`, `dv_magnitude`. Along the
/// trajectory: `history_time`, `history_classical`, `history_nonsingular`, `history_error`.
/// `to_json()` is exactly the command line's `--format json`; `plot()` draws its figures.
#[pyclass(frozen, module = "nsel", name = "Plan")]
pub(crate) struct PyPlan {
    scenario: Scenario,
    plan: Plan,
    json: PyOnceLock<String>,
    history: PyOnceLock<Vec<HistorySample>>,
}

impl PyPlan {
    fn new(scenario: Scenario, plan: Plan) -> Self {
        Self {
            scenario,
            plan,
            json: PyOnceLock::new(),
            history: PyOnceLock::new(),
        }
    }

    /// The element history at the scenario's step, sampled on first use.
    fn history(&self, py: Python<'_>) -> PyResult<&[HistorySample]> {
        self.history
            .get_or_try_init(py, || {
                nsel_scenario::flown::history(&self.scenario, &self.plan).py()
            })
            .map(Vec::as_slice)
    }

    fn per_revolution(&self, pick: impl Fn(&nsel_core::plan::RevolutionReport) -> f64) -> Vec<f64> {
        self.plan.revolutions.iter().map(pick).collect()
    }

    fn per_burn(&self, pick: impl Fn(&nsel_core::plan::Burn) -> f64) -> Vec<f64> {
        self.plan.burns.iter().map(pick).collect()
    }

    fn json(&self, py: Python<'_>) -> PyResult<&str> {
        self.json
            .get_or_try_init(py, || plan_json(&self.scenario, &self.plan).py())
            .map(String::as_str)
    }
}

#[pymethods]
impl PyPlan {
    /// Total velocity change, m/s.
    #[getter]
    fn total_dv(&self) -> f64 {
        self.plan.total_dv()
    }

    /// Each burn's propellant, kg, (N,), by the rocket equation with the mass decreasing burn by
    /// burn (from the scenario's mass_kg and isp_s; the JSON's `propellant_kg`); None without
    /// them. Reported, not optimised: the least dv is the least propellant for impulses.
    #[getter]
    fn propellant<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.scenario
            .spacecraft
            .propellant_kg(&self.plan)
            .map(|p| vec_out(py, p))
    }

    /// Sum of the per-revolution certified lower bounds on the optimal cost, m/s.
    #[getter]
    fn total_lower_bound(&self) -> f64 {
        self.plan.total_lower_bound()
    }

    /// Cost of each correction orbit, m/s, (R,).
    #[getter]
    fn revolution_costs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.per_revolution(|r| r.cost()))
    }

    /// Certified lower bound on each orbit's optimal cost (the dual objective), m/s, (R,).
    #[getter]
    fn lower_bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.per_revolution(|r| r.lower_bound()))
    }

    /// Duality gap of each orbit's solve, m/s, (R,).
    #[getter]
    fn gaps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.per_revolution(|r| r.solution.gap()))
    }

    /// What each orbit's lower bound covers: "grid" or "continuous" (free burn locations).
    #[getter]
    fn certificates(&self) -> Vec<&'static str> {
        self.plan
            .revolutions
            .iter()
            .map(|r| r.burn_locations.certificate())
            .collect()
    }

    /// Largest primer-vector magnitude over each flown orbit (free locations with shooting: at
    /// most 1 at a nonlinear optimum), NaN where not checked, (R,).
    #[getter]
    fn primer_max<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(
            py,
            self.per_revolution(|r| r.primer.map_or(f64::NAN, |p| p.max_norm)),
        )
    }

    /// Solver status of each orbit ("solved", ...).
    #[getter]
    fn statuses(&self) -> Vec<&'static str> {
        self.plan
            .revolutions
            .iter()
            .map(|r| r.status().as_str())
            .collect()
    }

    /// Solver iterations of each orbit's (final) solve, int64 (R,).
    #[getter]
    fn iterations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        int_out(
            py,
            self.plan
                .revolutions
                .iter()
                .map(|r| r.solution.iterations as usize),
        )
    }

    /// Solves per orbit: 1 for feedback, the iteration count for shooting, int64 (R,).
    #[getter]
    fn shooting_iterations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        int_out(
            py,
            self.plan.revolutions.iter().map(|r| r.shooting_iterations),
        )
    }

    /// Error left at the end of each orbit, target - achieved, over (a [m], xi, eta, zeta, psi),
    /// (R, 5).
    #[getter]
    fn residuals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let r = &self.plan.revolutions;
        matrix_out(py, r.len(), 5, |i, j| r[i].residual[j])
    }

    /// Burns per correction orbit.
    #[getter]
    fn burns_per_revolution(&self) -> PyResult<usize> {
        burn_count(self.scenario.config.burn_spacing).py()
    }

    /// Revolution of each burn, from 0, int64 (N,).
    #[getter]
    fn burn_revolution<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        int_out(py, self.plan.burns.iter().map(|b| b.revolution))
    }

    /// Index of each burn within its revolution, from 1 (j of Eq 95), int64 (N,).
    #[getter]
    fn burn_index<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        int_out(py, self.plan.burns.iter().map(|b| b.index))
    }

    /// Planned true longitude of each burn, rad, not wrapped (increasing across orbits), (N,).
    #[getter]
    fn burn_longitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.per_burn(|b| b.longitude))
    }

    /// Time of each burn since the start, s, (N,).
    #[getter]
    fn burn_time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.per_burn(|b| b.t))
    }

    /// Each burn's dv in the local radial / in-track / cross-track frame, m/s, (N, 3).
    #[getter]
    fn dv_rtn<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let b = &self.plan.burns;
        matrix_out(py, b.len(), 3, |i, j| b[i].dv_local.to_array()[j])
    }

    /// Each burn's dv in the inertial frame, m/s, (N, 3).
    #[getter]
    fn dv_inertial<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let b = &self.plan.burns;
        matrix_out(py, b.len(), 3, |i, j| b[i].dv_inertial.to_array()[j])
    }

    /// |dv| of each burn, m/s, (N,).
    #[getter]
    fn dv_magnitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.per_burn(|b| b.magnitude()))
    }

    /// Final classical errors, achieved - target, as in the JSON report: keys a_m, e, i_deg,
    /// raan_deg, argp_deg, and lambda_deg (the mean-longitude error at the end of the horizon,
    /// wrapped to (-180, 180]) when the phase is targeted. An angle the target leaves undefined is 0
    /// (argp for e = 0, raan for i = 0).
    #[getter]
    fn final_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py)?.get_item("final_error")
    }

    /// Final nonsingular errors, achieved - target, as in the JSON report: keys a_m, xi, eta,
    /// zeta, psi, and lambda [rad] when the phase is targeted.
    #[getter]
    fn final_error_nonsingular<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py)?.get_item("final_error_nonsingular")
    }

    /// The inertial state after the last burn (r [m], v [m/s]), each (3,).
    #[getter]
    fn final_state<'py>(&self, py: Python<'py>) -> StateArrays<'py> {
        state_out(py, &self.plan.final_state)
    }

    /// Time of the last burn since the start, s.
    #[getter]
    fn final_time(&self) -> f64 {
        self.plan.final_time
    }

    /// Whether every final error is within the plan's tolerance (|da| <= 1 m, 1e-9 in xi, eta,
    /// zeta, psi by default); a feedback plan with too few orbits ends outside it.
    #[getter]
    fn converged(&self) -> bool {
        self.plan.converged()
    }

    /// Times of the history samples since the start, s, (n,): the start, after every burn, and
    /// in between at most 5 deg of mean longitude apart.
    #[getter]
    fn history_time<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(vec_out(py, self.history(py)?.iter().map(|h| h.t).collect()))
    }

    /// Osculating classical elements along the trajectory (a [m], e, i, raan, argp, f [rad]),
    /// (n, 6).
    #[getter]
    fn history_classical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let h = self.history(py)?;
        Ok(matrix_out(py, h.len(), 6, |i, j| {
            let c = &h[i].classical;
            [c.a, c.e, c.i, c.raan, c.argp, c.f][j]
        }))
    }

    /// Osculating nonsingular elements along the trajectory (a [m], xi, eta, zeta, psi,
    /// lambda [rad]), (n, 6).
    #[getter]
    fn history_nonsingular<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let h = self.history(py)?;
        Ok(matrix_out(py, h.len(), 6, |i, j| {
            h[i].nonsingular.to_array()[j]
        }))
    }

    /// Mean-longitude (phase) error along the trajectory, achieved - target (the virtual
    /// target's mean longitude at each sample's time), rad, wrapped to (-pi, pi], (n,); None when
    /// the phase is free.
    #[getter]
    fn history_phase_error<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        if self.plan.target.mean_longitude().is_none() {
            return Ok(None);
        }
        let target = &self.plan.target;
        let phase = self
            .history(py)?
            .iter()
            .map(|h| {
                target
                    .phase_error(&h.nonsingular, h.t, self.plan.mu)
                    .map(|p| p.unwrap_or(0.0))
            })
            .collect::<nsel_core::Result<Vec<f64>>>()
            .py()?;
        Ok(Some(vec_out(py, phase)))
    }

    /// Classical element errors along the trajectory, achieved - target (a [m], e, i, raan,
    /// argp [rad]; angles wrapped to (-pi, pi], undefined ones 0), (n, 5): the data of the
    /// command line's errors figure.
    #[getter]
    fn history_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let target = self.plan.target.to_classical().py()?;
        let errors: Vec<ElementErrors> = self
            .history(py)?
            .iter()
            .map(|h| ElementErrors::between(&h.classical, &target))
            .collect();
        Ok(matrix_out(py, errors.len(), 5, |i, j| {
            let e = &errors[i];
            [e.a, e.e, e.i, e.raan, e.argp][j]
        }))
    }

    /// The scenario the plan was made from.
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario {
            inner: self.scenario.clone(),
        }
    }

    /// Pickle support (also behind copy.copy and copy.deepcopy): a compact binary encoding of
    /// the scenario and the plan, not their JSON.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        reduce(slf, &(&this.scenario, &this.plan))
    }

    /// The plan of `__reduce__`'s bytes.
    #[staticmethod]
    fn _from_bytes(data: &[u8]) -> PyResult<Self> {
        let (scenario, plan) = from_bytes(data)?;
        Ok(Self::new(scenario, plan))
    }

    /// The plan as a CCSDS OPM (KVN 3.0), byte for byte `nsel plan SCENARIO --format opm`: the
    /// initial state in EME2000 and UTC, and one maneuver block per burn (RTN, km/s) with its
    /// MAN_DELTA_MASS from the rocket equation.
    ///
    /// Parameters
    /// ----------
    /// creation_date : str or None, optional
    ///     CREATION_DATE with its time scale (default: SOURCE_DATE_EPOCH when set, else now).
    ///
    /// Raises
    /// ------
    /// InvalidInputError
    ///     No epoch, no mass_kg or isp_s, or a bad creation date.
    #[pyo3(signature = (creation_date = None))]
    fn to_opm(&self, creation_date: Option<&str>) -> PyResult<String> {
        plan_opm(&self.scenario, &self.plan, created(creation_date)?).map_err(message_error)
    }

    /// The executed trajectory as a CCSDS OEM (KVN 3.0, EME2000, UTC), byte for byte
    /// `nsel plan SCENARIO --format oem --step-s STEP`: one segment per coast arc between burns.
    ///
    /// Parameters
    /// ----------
    /// step_s : float, optional
    ///     Sample step [s] (default 600).
    /// creation_date : str or None, optional
    ///     CREATION_DATE with its time scale (default: SOURCE_DATE_EPOCH when set, else now).
    ///
    /// Raises
    /// ------
    /// InvalidInputError
    ///     No epoch, a step outside 1 ms to 1e7 s, or a bad creation date.
    #[pyo3(signature = (step_s = 600.0, creation_date = None))]
    fn to_oem(&self, step_s: f64, creation_date: Option<&str>) -> PyResult<String> {
        plan_oem(&self.scenario, &self.plan, step_s, created(creation_date)?).map_err(message_error)
    }

    /// The JSON report, exactly as `nsel plan SCENARIO --format json` prints it (without the
    /// final newline). Units are in the keys.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        Ok(self.json(py)?.to_string())
    }

    /// The JSON report as a dict (`json.loads(plan.to_json())`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.json(py)?,))
    }

    /// Draws the command line's two figures with matplotlib: the burn sequence (dv radial,
    /// in-track and cross-track [m/s] against true longitude since the start [deg], as stems) and
    /// the classical element errors, achieved - target, against time [h] (a [m], e, i, raan,
    /// argp [deg]).
    ///
    /// Returns
    /// -------
    /// (burns, errors) : tuple of matplotlib.figure.Figure
    ///
    /// Raises
    /// ------
    /// ImportError
    ///     matplotlib is not installed (install the extra: pip install 'nsel[plot]').
    fn plot<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("nsel.plotting")?
            .call_method1("plot_plan", (slf,))
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan(name={}, strategy='{}', revolutions={}, burns={}, total_dv={:.9} m/s)",
            self.scenario
                .name
                .as_ref()
                .map_or("None".to_string(), |n| format!("{n:?}")),
            self.scenario.config.strategy,
            self.plan.revolutions.len(),
            self.plan.burns.len(),
            self.plan.total_dv()
        )
    }
}

/// Plans and executes a correction from classical elements, as `Scenario(...).plan()`.
///
/// Parameters
/// ----------
/// initial : array_like, (6,)
///     Initial osculating classical elements (a [m], e, i [rad], raan [rad], argp [rad], f [rad]).
/// target : array_like, (5,) or (6,)
///     Target classical elements (a [m], e, i [rad], raan [rad], argp [rad]), and optionally the
///     target's true longitude at the start [rad] (see `Scenario`).
/// burn_spacing_deg : float
///     True-longitude step between burns, deg; must divide 360.
/// revolutions : int
///     Correction orbits, >= 1.
/// mu : float, optional
///     Gravitational parameter, m^3/s^2 (default MU_EARTH).
/// strategy : {"feedback", "shooting"}, optional
/// solver : {"structured", "clarabel"}, optional
/// epoch : str or None, optional
///     The epoch of the start with its time scale, for `Plan.to_opm` and `Plan.to_oem`.
/// mass_kg, isp_s : float or None, optional
///     Mass at the start [kg] and specific impulse [s], for `Plan.to_opm`.
/// dynamics : Dynamics or None, optional
///     The model the plan is flown through, as `nsel plan` flies a scenario's `[dynamics]`
///     (None: two-body); "perturbed" needs `epoch`.
/// spacecraft : Spacecraft or None, optional
///     Mass, area and Cr for solar radiation pressure.
/// dlambda : float or None, optional
///     The target's mean longitude minus the initial orbit's at the start [rad] (see `Scenario`).
/// burn_locations : {"grid", "free"}, optional
///     "grid" (the paper's burns every burn_spacing_deg) or "free" (anywhere on the orbit, by an
///     exchange method started from that grid, certified over the continuum).
/// limits : Limits or None, optional
///     Operational limits (per-burn cap, axes, per-axis caps, windows), applied in every
///     revolution and shooting iteration; a target they cannot reach raises InfeasibleError with
///     the binding limit and, for a cap, the smallest feasible one. Not with "free" locations.
///
/// Returns
/// -------
/// Plan
///
/// Raises
/// ------
/// InvalidInputError
///     Any invalid argument (non-finite, out of domain, wrong shape, bad spacing, revolutions < 1,
///     unknown strategy).
/// InfeasibleError
///     The burns cannot produce the change (e.g. one burn per orbit for a five-element change).
/// SolverError
///     The conic solver failed; ShootingError if shooting did not converge.
#[pyfunction]
#[pyo3(signature = (initial, target, burn_spacing_deg, revolutions, mu = MU_EARTH, strategy = "feedback", solver = "structured", epoch = None, mass_kg = None, isp_s = None, dynamics = None, spacecraft = None, dlambda = None, burn_locations = "grid", limits = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan(
    py: Python<'_>,
    initial: &Bound<'_, PyAny>,
    target: &Bound<'_, PyAny>,
    burn_spacing_deg: f64,
    revolutions: &Bound<'_, PyAny>,
    mu: f64,
    strategy: &str,
    solver: &str,
    epoch: Option<&str>,
    mass_kg: Option<f64>,
    isp_s: Option<f64>,
    dynamics: Option<PyRef<'_, PyDynamics>>,
    spacecraft: Option<PyRef<'_, PySpacecraft>>,
    dlambda: Option<f64>,
    burn_locations: &str,
    limits: Option<PyRef<'_, PyLimits>>,
) -> PyResult<PyPlan> {
    PyScenario::new(
        initial,
        target,
        burn_spacing_deg,
        revolutions,
        mu,
        strategy,
        solver,
        None,
        epoch,
        mass_kg,
        isp_s,
        dynamics,
        spacecraft,
        dlambda,
        burn_locations,
        limits,
    )?
    .run(py)
}

/// The burns, their cost and its certified lower bound: `(dv (N, 3), cost, lower_bound)`.
type ImpulsesOut<'py> = (Bound<'py, PyArray2<f64>>, f64, f64);

/// Solves min sum_j ||dv_j|| s.t. B dv = de (Eq 92) for your own B.
///
/// Parameters
/// ----------
/// b : array_like, (m, 3N)
///     Control matrix (Eq 90): column block [:, 3j:3j+3] maps burn j's dv (radial, in-track,
///     cross-track) [m/s] to the change in (a [m], xi, eta, zeta, psi), m = 5; any m from 1 to 6
///     rows is solved the same way (a sixth row such as the mean longitude, or fewer rows).
/// de : array_like, (m,)
///     Required change in the rows of b.
/// solver : {"structured", "clarabel"}, optional
///     The back end (default "structured").
///
/// Returns
/// -------
/// dv : numpy.ndarray of float64, (N, 3)
///     The burns, m/s.
/// cost : float
///     sum_j ||dv_j||, m/s.
/// lower_bound : float
///     A certified lower bound on the optimal cost (the dual objective), m/s.
///
/// Raises
/// ------
/// InvalidInputError
///     Wrong shapes, non-finite values, unknown solver.
/// InfeasibleError
///     de is outside the range of B.
/// SolverError
///     The solver failed.
#[pyfunction]
#[pyo3(signature = (b, de, solver = "structured"))]
pub(crate) fn solve_impulses<'py>(
    py: Python<'py>,
    b: &Bound<'py, PyAny>,
    de: &Bound<'py, PyAny>,
    solver: &str,
) -> PyResult<ImpulsesOut<'py>> {
    let b = matrix(b, "b")?;
    let de = vector_of(de, "de", &[b.nrows()])?;
    let kind = parse_solver(solver)?;
    let solution = py
        .detach(move || nsel_core::plan::solve_impulses(&b, &de, kind))
        .py()?;
    let n = solution.dv.len();
    let dv = matrix_out(py, n, 3, |i, j| solution.dv[i][j]);
    Ok((dv, solution.cost, solution.lower_bound))
}
