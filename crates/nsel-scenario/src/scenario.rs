use std::io::Read;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use nsel_ccsds::Epoch;
use nsel_core::plan::examples::paper_example;
use nsel_core::plan::{
    BurnLocations, Plan, PlanConfig, RevolutionReport, SolverKind, Strategy, TargetElements,
    TwoBody, plan_with,
};
use nsel_core::{CartesianState, ClassicalElements, MU_EARTH, Num};

use crate::ScenarioError;
use crate::dispersion::Errors;
use crate::dynamics::{Dynamics, Model};
use crate::file::{
    ChangeTable, DynamicsTable, InitialTable, PlanTable, ScenarioFile, SpacecraftTable, TargetTable,
};
use crate::spacecraft::Spacecraft;

/// The deputy's state at the start of the plan, as given in the scenario.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Initial {
    /// Osculating classical elements (m, rad).
    Classical(ClassicalElements),
    /// Inertial position (m) and velocity (m/s).
    Cartesian(CartesianState),
}

/// A validated scenario, in SI units (serialisable, for pickles and process pools).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scenario {
    /// Optional name.
    pub name: Option<String>,
    /// The epoch of the plan's start (t = 0), if the scenario has one: needed for OPM and OEM
    /// output, where every burn carries its epoch.
    #[serde(with = "crate::epoch_serde")]
    pub epoch: Option<Epoch>,
    /// The spacecraft: names, mass, thrusters, solar-pressure properties.
    pub spacecraft: Spacecraft,
    /// The `[dynamics]` table (default two-body): the model that `nsel propagate` drifts through
    /// and that plans are flown through (the planner itself stays two-body and linear).
    pub dynamics: Dynamics,
    /// Burns below this magnitude are left out of written OPMs, m/s (default 1e-6).
    pub min_burn_m_s: f64,
    /// The `[errors]` table: the dispersions and seed of a Monte Carlo (default: none, seed 0).
    pub errors: Errors,
    /// Where the deputy starts.
    pub initial: Initial,
    /// The controlled target elements.
    pub target: TargetElements,
    /// The planner settings (mu, spacing, revolutions, strategy, solver, tolerances), validated.
    pub config: PlanConfig,
}

const DEG_TO_RAD: f64 = std::f64::consts::PI / 180.0;

/// Burns below this magnitude (m/s) are left out of written OPMs unless `[plan] min_burn_m_s` says
/// otherwise.
pub const DEFAULT_MIN_BURN_M_S: f64 = 1e-6;

/// Largest scenario file read, bytes (1 MiB: a scenario is a few hundred bytes).
pub const MAX_SCENARIO_BYTES: u64 = 1 << 20;

impl Scenario {
    /// Reads a scenario file: JSON if the name ends in `.json`, TOML otherwise. At most
    /// [`MAX_SCENARIO_BYTES`] are read.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the file, the key and the problem.
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let (text, json) = read_scenario_text(path)?;
        Self::parse(&text, json, path)
    }

    /// Parses scenario text; `origin` names it in error messages. A leading UTF-8 byte-order mark
    /// is ignored, in TOML and JSON alike.
    ///
    /// # Errors
    /// [`ScenarioError`] naming `origin`, the key and the problem.
    pub fn parse(text: &str, json: bool, origin: &Path) -> Result<Self, ScenarioError> {
        let syntax = |message: String| ScenarioError::Syntax {
            path: origin.to_path_buf(),
            message,
        };
        if text.len() as u64 > MAX_SCENARIO_BYTES {
            return Err(syntax(format!(
                "the text is larger than {MAX_SCENARIO_BYTES} bytes, the limit for a scenario"
            )));
        }
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let file: ScenarioFile = if json {
            serde_json::from_str(text).map_err(|e| syntax(e.to_string()))?
        } else {
            toml::from_str(text).map_err(|e| syntax(e.to_string()))?
        };
        Builder {
            path: origin.to_path_buf(),
        }
        .build(file)
    }

    /// The paper's Example `k` (1, 2 or 3) as a scenario.
    ///
    /// # Errors
    /// `k` other than 1, 2 or 3.
    pub fn paper_example(k: u32) -> nsel_core::Result<Self> {
        let s = paper_example(k)?;
        Ok(Self {
            name: Some(format!("paper-example-{k}")),
            epoch: None,
            spacecraft: Spacecraft::default(),
            dynamics: Dynamics::default(),
            min_burn_m_s: DEFAULT_MIN_BURN_M_S,
            errors: Errors::default(),
            initial: Initial::Classical(s.initial),
            target: s.target_elements()?,
            config: PlanConfig::new(s.burn_spacing, s.revolutions),
        })
    }

    /// The initial inertial state.
    ///
    /// # Errors
    /// Never for a validated scenario.
    pub fn initial_state(&self) -> nsel_core::Result<CartesianState> {
        match self.initial {
            Initial::Classical(c) => CartesianState::from_classical(&c, self.config.mu),
            Initial::Cartesian(s) => Ok(s),
        }
    }

    /// Plans the scenario and flies it through its `[dynamics]` model: two-body (exact Kepler
    /// motion with the scenario's mu, as [`nsel_core::plan::plan`]) or perturbed (nsel-sim's
    /// GEO environment from the scenario's epoch, with GM = [`MU_EARTH`]).
    ///
    /// # Errors
    /// As [`nsel_core::plan::plan_with`]; [`nsel_core::Error::Dynamics`] if the perturbed model
    /// cannot be built (no epoch, SRP without the spacecraft's data, a mu other than
    /// [`MU_EARTH`]) or fails in flight.
    pub fn plan(&self) -> nsel_core::Result<Plan> {
        self.plan_observed(&mut |_| ControlFlow::Continue(()))
    }

    /// As [`Scenario::plan`], with an observer called after each correction orbit (see
    /// [`nsel_core::plan::plan_observed`]).
    ///
    /// # Errors
    /// As [`nsel_core::plan::plan_observed`].
    pub fn plan_observed(
        &self,
        observer: &mut dyn FnMut(&RevolutionReport) -> ControlFlow<()>,
    ) -> nsel_core::Result<Plan> {
        let initial = self.initial_state()?;
        self.with_dynamics(|dynamics| {
            plan_with(&initial, &self.target, &self.config, dynamics, observer)
        })
    }

    /// Calls `f` with the scenario's `[dynamics]` execution model, built once.
    ///
    /// # Errors
    /// As [`Scenario::plan`] when the model cannot be built, and those of `f`.
    pub(crate) fn with_dynamics<T>(
        &self,
        f: impl FnOnce(&dyn nsel_core::plan::Dynamics) -> nsel_core::Result<T>,
    ) -> nsel_core::Result<T> {
        match self.dynamics.model {
            Model::TwoBody => f(&TwoBody { mu: self.config.mu }),
            Model::Perturbed => f(&crate::propagate::perturbed_flight(self)?),
        }
    }
}

/// The text of a scenario file (at most [`MAX_SCENARIO_BYTES`]) and whether it is JSON (a name
/// ending in `.json`) rather than TOML.
///
/// # Errors
/// [`ScenarioError::Io`] or [`ScenarioError::Syntax`] naming the file.
pub(crate) fn read_scenario_text(path: &Path) -> Result<(String, bool), ScenarioError> {
    let io = |e: std::io::Error| ScenarioError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
        not_found: e.kind() == std::io::ErrorKind::NotFound,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENARIO_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SCENARIO_BYTES {
        return Err(ScenarioError::Syntax {
            path: path.to_path_buf(),
            message: format!(
                "the file is larger than {MAX_SCENARIO_BYTES} bytes, the limit for a scenario"
            ),
        });
    }
    let text = String::from_utf8(bytes).map_err(|e| ScenarioError::Syntax {
        path: path.to_path_buf(),
        message: format!("not UTF-8 text: {e}"),
    })?;
    let json = path
        .extension()
        .is_some_and(|x| x.eq_ignore_ascii_case("json"));
    Ok((text, json))
}

/// The scenario key that a planner-settings error is about, as `table.key`.
pub fn config_error_key(error: &nsel_core::Error, config: &PlanConfig) -> &'static str {
    use nsel_core::Error as E;
    match error {
        E::BurnSpacing { .. } => "plan.burn_spacing_deg",
        // One orbit's burns over the cap: the spacing is too fine, not the revolutions too many.
        E::TooManyBurns { .. } if config.revolutions == 1 => "plan.burn_spacing_deg",
        E::TooManyBurns { .. } | E::Revolutions { .. } => "plan.revolutions",
        E::OutOfDomain { field, .. } | E::NonFinite { field, .. } => match *field {
            "mu" => "mu_km3_s2",
            "min_radius" => "plan.min_radius_km",
            _ => "plan",
        },
        _ => "plan",
    }
}

/// Validation with the file's path at hand.
struct Builder {
    path: PathBuf,
}

impl Builder {
    fn key_error(&self, key: &str, problem: impl Into<String>) -> ScenarioError {
        ScenarioError::Key {
            path: self.path.clone(),
            key: key.into(),
            problem: problem.into(),
        }
    }

    fn value_error(&self, key: &str, problem: impl Into<String>) -> ScenarioError {
        ScenarioError::Value {
            path: self.path.clone(),
            key: key.into(),
            problem: problem.into(),
        }
    }

    fn required(&self, key: &str, value: Option<f64>) -> Result<f64, ScenarioError> {
        let v = value.ok_or_else(|| self.key_error(key, "missing key"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.value_error(key, format!("{} is not a finite number", Num(v))))
        }
    }

    /// A required value satisfying `ok`, else the error `expected`.
    fn ranged(
        &self,
        key: &str,
        value: Option<f64>,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64, ScenarioError> {
        let v = self.required(key, value)?;
        if ok(v) {
            Ok(v)
        } else {
            Err(self.value_error(key, format!("{} is out of range: {expected}", Num(v))))
        }
    }

    fn build(&self, file: ScenarioFile) -> Result<Scenario, ScenarioError> {
        let mut epoch = match &file.epoch {
            None => None,
            Some(text) => {
                Some(Epoch::parse(text).map_err(|e| self.value_error("epoch", e.to_string()))?)
            }
        };
        let scenario_mu = match file.mu_km3_s2 {
            None => None,
            Some(m) => Some(
                self.ranged(
                    "mu_km3_s2",
                    Some(m),
                    |x| x > 0.0 && (x * 1e9).is_finite(),
                    "must be > 0 and below 1e299",
                )? * 1e9,
            ),
        };
        let initial_table = file
            .initial
            .ok_or_else(|| self.key_error("initial", "missing table [initial]"))?;
        let mut spacecraft = self.spacecraft(file.spacecraft.as_ref())?;
        let mut mu = scenario_mu.unwrap_or(MU_EARTH);
        let initial = match &initial_table.opm {
            Some(opm_path) => {
                let opm = self.opm(&initial_table, opm_path)?;
                if let Some(gm) = opm.gm_m3_s2 {
                    if scenario_mu.is_some_and(|m| (m - gm).abs() > 1e-12 * gm) {
                        return Err(self.key_error(
                            "mu_km3_s2",
                            format!(
                                "differs from the OPM's GM = {} km^3/s^2: give one of the two",
                                gm * 1e-9
                            ),
                        ));
                    }
                    mu = gm;
                }
                match epoch {
                    Some(e) if e.seconds_since(opm.epoch).abs() > 1e-6 => {
                        return Err(self.key_error(
                            "epoch",
                            format!(
                                "{} differs from the OPM's EPOCH {}: give one of the two",
                                e.format_utc(),
                                opm.epoch.format_utc()
                            ),
                        ));
                    }
                    _ => epoch = Some(opm.epoch),
                }
                spacecraft.fill_from_opm(&opm);
                let (r, v) = opm.state_eme2000();
                let state = CartesianState {
                    r: r.into(),
                    v: v.into(),
                };
                state
                    .to_nonsingular(mu)
                    .map_err(|e| self.value_error("initial.opm", e.to_string()))?;
                Initial::Cartesian(state)
            }
            None => self.initial(&initial_table, mu)?,
        };
        let initial_classical = match initial {
            Initial::Classical(c) => c,
            Initial::Cartesian(s) => s
                .to_classical(mu)
                .map_err(|e| self.value_error("initial", e.to_string()))?,
        };
        let target = match (file.target, file.change) {
            (Some(_), Some(_)) => {
                return Err(self.key_error("change", "give [target] or [change], not both"));
            }
            (None, None) => {
                return Err(self.key_error("target", "missing table [target] (or [change])"));
            }
            (Some(t), None) => self.target(&t)?,
            (None, Some(c)) => self.change(&c, &initial_classical)?,
        };
        let plan = file
            .plan
            .ok_or_else(|| self.key_error("plan", "missing table [plan]"))?;
        let mut config = self.plan(&plan, mu)?;
        config.limits = crate::limits::limits(&self.path, file.limits.as_ref(), epoch)?;
        let min_burn_m_s = match plan.min_burn_m_s {
            None => DEFAULT_MIN_BURN_M_S,
            some => self.ranged("plan.min_burn_m_s", some, |x| x >= 0.0, "must be >= 0")?,
        };
        let dynamics = self.dynamics(file.dynamics.as_ref(), &spacecraft, epoch.is_some())?;
        let errors = Errors::from_table(file.errors.as_ref(), &self.path)?;
        Ok(Scenario {
            name: file.name,
            epoch,
            spacecraft,
            dynamics,
            min_burn_m_s,
            errors,
            initial,
            target,
            config,
        })
    }

    /// The OPM of `[initial] opm`, its path relative to the scenario file.
    fn opm(&self, table: &InitialTable, opm_path: &str) -> Result<nsel_ccsds::Opm, ScenarioError> {
        let other = [
            table.a_km,
            table.e,
            table.i_deg,
            table.raan_deg,
            table.argp_deg,
            table.f_deg,
        ]
        .iter()
        .any(Option::is_some)
            || table.r_km.is_some()
            || table.v_km_s.is_some();
        if other {
            return Err(self.key_error(
                "initial.opm",
                "give the OPM alone: not with classical elements or r_km/v_km_s",
            ));
        }
        let path = self
            .path
            .parent()
            .map_or_else(|| PathBuf::from(opm_path), |dir| dir.join(opm_path));
        nsel_ccsds::read_opm_file(&path).map_err(|e| match e {
            nsel_ccsds::Error::Io {
                message, not_found, ..
            } => ScenarioError::Io {
                path: path.clone(),
                message,
                not_found,
            },
            other => self.value_error("initial.opm", other.to_string()),
        })
    }

    /// The `[spacecraft]` table; each value, when given, in its range.
    fn spacecraft(&self, t: Option<&SpacecraftTable>) -> Result<Spacecraft, ScenarioError> {
        let Some(t) = t else {
            return Ok(Spacecraft::default());
        };
        let positive = |key: &str, v: Option<f64>| match v {
            None => Ok(None),
            some => self.ranged(key, some, |x| x > 0.0, "must be > 0").map(Some),
        };
        let text = |key: &str, v: &Option<String>| match v {
            Some(s) if s.trim().is_empty() || s.contains(['\n', '\r']) => {
                Err(self.value_error(key, "must be one non-empty line"))
            }
            other => Ok(other.clone()),
        };
        Ok(Spacecraft {
            object_name: text("spacecraft.object_name", &t.object_name)?,
            object_id: text("spacecraft.object_id", &t.object_id)?,
            mass_kg: positive("spacecraft.mass_kg", t.mass_kg)?,
            isp_s: positive("spacecraft.isp_s", t.isp_s)?,
            srp_area_m2: match t.srp_area_m2 {
                None => None,
                some => Some(self.ranged(
                    "spacecraft.srp_area_m2",
                    some,
                    |x| x >= 0.0,
                    "must be >= 0",
                )?),
            },
            cr: positive("spacecraft.cr", t.cr)?,
        })
    }

    /// The `[dynamics]` table, with what the model needs from the rest of the scenario.
    fn dynamics(
        &self,
        t: Option<&DynamicsTable>,
        spacecraft: &Spacecraft,
        has_epoch: bool,
    ) -> Result<Dynamics, ScenarioError> {
        let Some(t) = t else {
            return Ok(Dynamics::default());
        };
        let mut d = Dynamics::default();
        if let Some(m) = &t.model {
            d.model = m
                .parse::<Model>()
                .map_err(|e| self.value_error("dynamics.model", format!("{m:?}: {e}")))?;
        }
        if d.model == Model::TwoBody {
            let perturbed_only = [
                ("dynamics.gravity", t.gravity.is_some()),
                ("dynamics.sun", t.sun.is_some()),
                ("dynamics.moon", t.moon.is_some()),
                ("dynamics.srp", t.srp.is_some()),
            ];
            if let Some((key, _)) = perturbed_only.iter().find(|(_, given)| *given) {
                return Err(self.key_error(
                    key,
                    "applies to `model = \"perturbed\"` only (the model is two-body)",
                ));
            }
        }
        if let Some([n, m]) = t.gravity {
            let as_usize = |x: i64| usize::try_from(x).unwrap_or(usize::MAX);
            d.gravity = (as_usize(n), as_usize(m));
            if let Some(problem) = Dynamics::gravity_problem(d.gravity) {
                return Err(self.value_error("dynamics.gravity", problem));
            }
        }
        d.sun = t.sun.unwrap_or(d.sun);
        d.moon = t.moon.unwrap_or(d.moon);
        d.srp = t.srp.unwrap_or(d.srp);
        if let Some(x) = t.ut1_minus_utc_s {
            d.ut1_minus_utc_s = self.ranged(
                "dynamics.ut1_minus_utc_s",
                Some(x),
                |x| x.abs() < 0.9,
                "|UT1 - UTC| < 0.9 s",
            )?;
        }
        if d.model == Model::Perturbed {
            if !has_epoch {
                return Err(self.key_error(
                    "epoch",
                    "missing key: the perturbed model needs the epoch (the Sun, the Moon and the Earth's rotation depend on it); add `epoch = \"2027-01-01T00:00:00 UTC\"` at the top of the scenario, or start from an OPM",
                ));
            }
            d.force_selection(spacecraft).map_err(|key| {
                self.key_error(
                    key,
                    "missing key: solar radiation pressure needs the spacecraft's mass_kg, srp_area_m2 and cr in [spacecraft] (or set `srp = false` in [dynamics])",
                )
            })?;
        }
        Ok(d)
    }

    fn initial(&self, t: &InitialTable, mu: f64) -> Result<Initial, ScenarioError> {
        let classical = [t.a_km, t.e, t.i_deg, t.raan_deg, t.argp_deg, t.f_deg]
            .iter()
            .any(Option::is_some);
        let cartesian = t.r_km.is_some() || t.v_km_s.is_some();
        if classical && cartesian {
            return Err(self.key_error(
                "initial",
                "give either classical elements (a_km, e, i_deg, raan_deg, argp_deg, f_deg) or a Cartesian state (r_km, v_km_s), not both",
            ));
        }
        if cartesian {
            let r = t
                .r_km
                .ok_or_else(|| self.key_error("initial.r_km", "missing key"))?;
            let v = t
                .v_km_s
                .ok_or_else(|| self.key_error("initial.v_km_s", "missing key"))?;
            if let Some(x) = r.iter().chain(v.iter()).find(|x| !x.is_finite()) {
                return Err(
                    self.value_error("initial", format!("{} is not a finite number", Num(*x)))
                );
            }
            let state = CartesianState {
                r: (r.map(|x| x * 1e3)).into(),
                v: (v.map(|x| x * 1e3)).into(),
            };
            state
                .to_nonsingular(mu)
                .map_err(|e| self.value_error("initial", e.to_string()))?;
            return Ok(Initial::Cartesian(state));
        }
        let c = ClassicalElements {
            a: self.ranged("initial.a_km", t.a_km, |x| x > 0.0, "must be > 0")? * 1e3,
            e: self.ranged("initial.e", t.e, |x| (0.0..1.0).contains(&x), "0 <= e < 1")?,
            i: self.ranged(
                "initial.i_deg",
                t.i_deg,
                |x| (0.0..180.0).contains(&x),
                "0 <= i_deg < 180",
            )? * DEG_TO_RAD,
            raan: self.required("initial.raan_deg", t.raan_deg)? * DEG_TO_RAD,
            argp: self.required("initial.argp_deg", t.argp_deg)? * DEG_TO_RAD,
            f: self.required("initial.f_deg", t.f_deg)? * DEG_TO_RAD,
        };
        // The state itself, not only the elements: a valid orbit can still overflow in m and m/s.
        CartesianState::from_classical(&c, mu)
            .map_err(|e| self.value_error("initial", e.to_string()))?;
        Ok(Initial::Classical(c))
    }

    fn target(&self, t: &TargetTable) -> Result<TargetElements, ScenarioError> {
        let classical = [t.e, t.i_deg, t.raan_deg, t.argp_deg]
            .iter()
            .any(Option::is_some);
        let nonsingular = [t.xi, t.eta, t.zeta, t.psi].iter().any(Option::is_some);
        if classical && nonsingular {
            return Err(self.key_error(
                "target",
                "give either classical (a_km, e, i_deg, raan_deg, argp_deg) or nonsingular (a_km, xi, eta, zeta, psi) elements, not both",
            ));
        }
        let a = self.ranged("target.a_km", t.a_km, |x| x > 0.0, "must be > 0")? * 1e3;
        let result = if nonsingular {
            TargetElements::from_nonsingular(
                a,
                self.required("target.xi", t.xi)?,
                self.required("target.eta", t.eta)?,
                self.required("target.zeta", t.zeta)?,
                self.required("target.psi", t.psi)?,
            )
        } else {
            TargetElements::from_classical(
                a,
                self.ranged("target.e", t.e, |x| (0.0..1.0).contains(&x), "0 <= e < 1")?,
                self.ranged(
                    "target.i_deg",
                    t.i_deg,
                    |x| (0.0..180.0).contains(&x),
                    "0 <= i_deg < 180",
                )? * DEG_TO_RAD,
                self.required("target.raan_deg", t.raan_deg)? * DEG_TO_RAD,
                self.required("target.argp_deg", t.argp_deg)? * DEG_TO_RAD,
            )
        };
        let target = result.map_err(|e| self.value_error("target", e.to_string()))?;
        let phased = match (t.lambda_deg, t.mean_longitude_deg) {
            (Some(_), Some(_)) => {
                return Err(self.key_error(
                    "target",
                    "give the phase as lambda_deg or mean_longitude_deg, not both",
                ));
            }
            (None, None) => return Ok(target),
            (Some(_), None) => target.with_true_longitude(
                self.required("target.lambda_deg", t.lambda_deg)? * DEG_TO_RAD,
            ),
            (None, Some(_)) => target.with_mean_longitude(
                self.required("target.mean_longitude_deg", t.mean_longitude_deg)? * DEG_TO_RAD,
            ),
        };
        phased.map_err(|e| self.value_error("target", e.to_string()))
    }

    /// A change from the initial classical elements; absent keys mean no change in that element.
    fn change(
        &self,
        c: &ChangeTable,
        initial: &ClassicalElements,
    ) -> Result<TargetElements, ScenarioError> {
        let get = |key: &str, v: Option<f64>| match v {
            None => Ok(0.0),
            some => self.required(key, some),
        };
        let delta = [
            get("change.da_km", c.da_km)? * 1e3,
            get("change.de", c.de)?,
            get("change.di_deg", c.di_deg)? * DEG_TO_RAD,
            get("change.draan_deg", c.draan_deg)? * DEG_TO_RAD,
            get("change.dargp_deg", c.dargp_deg)? * DEG_TO_RAD,
        ];
        let invalid = |e: nsel_core::Error| {
            self.value_error("change", format!("the target it gives is invalid: {e}"))
        };
        let target = TargetElements::from_classical_change(initial, delta).map_err(invalid)?;
        match c.dlambda_deg {
            None => Ok(target),
            some => {
                // The target's mean longitude at the start: the initial orbit's plus dlambda.
                let dlambda = self.required("change.dlambda_deg", some)? * DEG_TO_RAD;
                let l0 = initial
                    .to_nonsingular()
                    .and_then(|n| nsel_core::kepler::mean_longitude(&n))
                    .map_err(invalid)?;
                target.with_mean_longitude(l0 + dlambda).map_err(invalid)
            }
        }
    }

    fn plan(&self, p: &PlanTable, mu: f64) -> Result<PlanConfig, ScenarioError> {
        let spacing_deg = self.required("plan.burn_spacing_deg", p.burn_spacing_deg)?;
        let revolutions = p
            .revolutions
            .ok_or_else(|| self.key_error("plan.revolutions", "missing key"))?;
        if revolutions < 1 {
            return Err(self.value_error(
                "plan.revolutions",
                format!("{revolutions} is out of range: must be >= 1"),
            ));
        }
        let revolutions = usize::try_from(revolutions).unwrap_or(usize::MAX);
        let mut config = PlanConfig {
            mu,
            ..PlanConfig::new(spacing_deg * DEG_TO_RAD, revolutions)
        };
        if let Some(s) = &p.strategy {
            config.strategy = s
                .parse::<Strategy>()
                .map_err(|e| self.value_error("plan.strategy", format!("{s:?}: {e}")))?;
        }
        if let Some(s) = &p.solver {
            config = config.with_solver(
                s.parse::<SolverKind>()
                    .map_err(|e| self.value_error("plan.solver", format!("{s:?}: {e}")))?,
            );
        }
        if let Some(s) = &p.burn_locations {
            config.burn_locations = s
                .parse::<BurnLocations>()
                .map_err(|e| self.value_error("plan.burn_locations", format!("{s:?}: {e}")))?;
        }
        config.burn_at_start = p.burn_at_start.unwrap_or(false);
        if let Some(r) = p.min_radius_km {
            config.min_radius =
                self.ranged("plan.min_radius_km", Some(r), |x| x >= 0.0, "must be >= 0")? * 1e3;
        }
        config
            .validate()
            .map_err(|e| self.value_error(config_error_key(&e, &config), e.to_string()))?;
        Ok(config)
    }
}
