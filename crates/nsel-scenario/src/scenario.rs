use std::path::{Path, PathBuf};

use nsel_core::plan::examples::paper_example;
use nsel_core::plan::{Plan, PlanConfig, SolverKind, Strategy, TargetElements, burn_count, plan};
use nsel_core::{CartesianState, ClassicalElements, MU_EARTH};

use crate::ScenarioError;
use crate::file::{ChangeTable, InitialTable, PlanTable, ScenarioFile, TargetTable};

/// The deputy's state at the start of the plan, as given in the scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Initial {
    /// Osculating classical elements (m, rad).
    Classical(ClassicalElements),
    /// Inertial position (m) and velocity (m/s).
    Cartesian(CartesianState),
}

/// A validated scenario, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Optional name.
    pub name: Option<String>,
    /// Gravitational parameter, m^3/s^2.
    pub mu: f64,
    /// Where the deputy starts.
    pub initial: Initial,
    /// The controlled target elements.
    pub target: TargetElements,
    /// Burn spacing in true longitude, rad.
    pub burn_spacing: f64,
    /// Correction orbits.
    pub revolutions: usize,
    /// Feedback or shooting.
    pub strategy: Strategy,
    /// The SOCP back end.
    pub solver: SolverKind,
}

const DEG: f64 = std::f64::consts::PI / 180.0;

impl Scenario {
    /// Reads a scenario file: JSON if the name ends in `.json`, TOML otherwise.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the file, the key and the problem.
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
            not_found: e.kind() == std::io::ErrorKind::NotFound,
        })?;
        let json = path
            .extension()
            .is_some_and(|x| x.eq_ignore_ascii_case("json"));
        Self::parse(&text, json, path)
    }

    /// Parses scenario text; `origin` names it in error messages.
    ///
    /// # Errors
    /// [`ScenarioError`] naming `origin`, the key and the problem.
    pub fn parse(text: &str, json: bool, origin: &Path) -> Result<Self, ScenarioError> {
        let syntax = |message: String| ScenarioError::Syntax {
            path: origin.to_path_buf(),
            message,
        };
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
            mu: MU_EARTH,
            initial: Initial::Classical(s.initial),
            target: s.target_elements()?,
            burn_spacing: s.burn_spacing,
            revolutions: s.revolutions,
            strategy: Strategy::Feedback,
            solver: SolverKind::default(),
        })
    }

    /// The initial inertial state.
    ///
    /// # Errors
    /// Never for a validated scenario.
    pub fn initial_state(&self) -> nsel_core::Result<CartesianState> {
        match self.initial {
            Initial::Classical(c) => CartesianState::from_classical(&c, self.mu),
            Initial::Cartesian(s) => Ok(s),
        }
    }

    /// The planner settings of this scenario.
    pub fn plan_config(&self) -> PlanConfig {
        PlanConfig {
            mu: self.mu,
            ..PlanConfig::new(self.burn_spacing, self.revolutions)
        }
        .with_strategy(self.strategy)
        .with_solver(self.solver)
    }

    /// Plans and executes the scenario.
    ///
    /// # Errors
    /// As [`nsel_core::plan::plan`].
    pub fn plan(&self) -> nsel_core::Result<Plan> {
        plan(&self.initial_state()?, &self.target, &self.plan_config())
    }
}

/// Parses the strategy names of scenario files, `feedback` and `shooting`.
pub fn parse_strategy(s: &str) -> Option<Strategy> {
    match s {
        "feedback" => Some(Strategy::Feedback),
        "shooting" => Some(Strategy::Shooting),
        _ => None,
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
            Err(self.value_error(key, format!("{v} is not a finite number")))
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
            Err(self.value_error(key, format!("{v} is out of range: {expected}")))
        }
    }

    fn build(&self, file: ScenarioFile) -> Result<Scenario, ScenarioError> {
        let mu = match file.mu_km3_s2 {
            None => MU_EARTH,
            Some(m) => self.ranged("mu_km3_s2", Some(m), |x| x > 0.0, "must be > 0")? * 1e9,
        };
        let initial_table = file
            .initial
            .ok_or_else(|| self.key_error("initial", "missing table [initial]"))?;
        let initial = self.initial(&initial_table, mu)?;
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
        let (burn_spacing, revolutions, strategy, solver) = self.plan(&plan)?;
        Ok(Scenario {
            name: file.name,
            mu,
            initial,
            target,
            burn_spacing,
            revolutions,
            strategy,
            solver,
        })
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
                return Err(self.value_error("initial", format!("{x} is not a finite number")));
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
            )? * DEG,
            raan: self.required("initial.raan_deg", t.raan_deg)? * DEG,
            argp: self.required("initial.argp_deg", t.argp_deg)? * DEG,
            f: self.required("initial.f_deg", t.f_deg)? * DEG,
        };
        c.to_nonsingular()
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
                )? * DEG,
                self.required("target.raan_deg", t.raan_deg)? * DEG,
                self.required("target.argp_deg", t.argp_deg)? * DEG,
            )
        };
        result.map_err(|e| self.value_error("target", e.to_string()))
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
            get("change.di_deg", c.di_deg)? * DEG,
            get("change.draan_deg", c.draan_deg)? * DEG,
            get("change.dargp_deg", c.dargp_deg)? * DEG,
        ];
        TargetElements::from_classical_change(initial, delta)
            .map_err(|e| self.value_error("change", format!("the target it gives is invalid: {e}")))
    }

    fn plan(&self, p: &PlanTable) -> Result<(f64, usize, Strategy, SolverKind), ScenarioError> {
        let spacing_deg = self.required("plan.burn_spacing_deg", p.burn_spacing_deg)?;
        burn_count(spacing_deg * DEG)
            .map_err(|e| self.value_error("plan.burn_spacing_deg", e.to_string()))?;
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
        // The burn cap, as the planner checks it.
        PlanConfig::new(spacing_deg * DEG, revolutions)
            .validate()
            .map_err(|e| self.value_error("plan.revolutions", e.to_string()))?;
        let strategy = match &p.strategy {
            None => Strategy::Feedback,
            Some(s) => parse_strategy(s).ok_or_else(|| {
                self.value_error(
                    "plan.strategy",
                    format!("unknown strategy {s:?}: use \"feedback\" or \"shooting\""),
                )
            })?,
        };
        let solver = match &p.solver {
            None => SolverKind::default(),
            Some(s) => SolverKind::parse(s).ok_or_else(|| {
                self.value_error(
                    "plan.solver",
                    format!("unknown solver {s:?}: use \"structured\" or \"clarabel\""),
                )
            })?,
        };
        Ok((spacing_deg * DEG, revolutions, strategy, solver))
    }
}
