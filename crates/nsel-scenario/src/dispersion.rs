//! The `[errors]` table and the dispersed Monte Carlo runs of a scenario.
//!
//! Run k with seed s plans on its estimated state and flies its burns with their execution errors
//! through the scenario's `[dynamics]` ([`nsel_core::plan::dispersion`] has the error model). Each
//! run draws from its own counter-based streams keyed by (s, k), so a run's result does not depend
//! on which worker computes it, nor on the order or the chunking of the runs.

use std::path::Path;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use nsel_core::Num;
use nsel_core::plan::dispersion::{Dispersed, Dispersion, ExecutionErrors};
use nsel_core::plan::{Dynamics, Plan, plan_with};

use crate::file::ErrorsTable;
use crate::{Scenario, ScenarioError};

/// Runs a local-pool worker claims at a time.
const POOL_CHUNK: u64 = 16;

/// The validated `[errors]` table.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Errors {
    /// The 1-sigma dispersions (SI: relative, rad, m, m/s).
    pub sigmas: ExecutionErrors,
    /// The Monte Carlo's seed (default 0).
    pub seed: u64,
}

impl Errors {
    /// The table's values: each sigma finite and >= 0 (absent keys are 0), the seed a
    /// non-negative integer.
    pub(crate) fn from_table(
        table: Option<&ErrorsTable>,
        path: &Path,
    ) -> Result<Self, ScenarioError> {
        let Some(t) = table else {
            return Ok(Self::default());
        };
        let sigma = |key: &str, value: Option<f64>| match value {
            None => Ok(0.0),
            Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
            Some(x) => Err(ScenarioError::Value {
                path: path.to_path_buf(),
                key: format!("errors.{key}"),
                problem: format!(
                    "{} is out of range: a 1-sigma value, finite and >= 0",
                    Num(x)
                ),
            }),
        };
        let seed = match t.seed {
            None => 0,
            Some(s) => u64::try_from(s).map_err(|_| ScenarioError::Value {
                path: path.to_path_buf(),
                key: "errors.seed".into(),
                problem: format!("{s} is out of range: must be >= 0"),
            })?,
        };
        Ok(Self {
            sigmas: ExecutionErrors {
                dv_magnitude_sigma: sigma("dv_magnitude_sigma", t.dv_magnitude_sigma)?,
                dv_pointing_sigma: sigma("dv_pointing_sigma_deg", t.dv_pointing_sigma_deg)?
                    .to_radians(),
                position_sigma: sigma("position_sigma_m", t.position_sigma_m)?,
                velocity_sigma: sigma("velocity_sigma_m_s", t.velocity_sigma_m_s)?,
            },
            seed,
        })
    }
}

/// The outcomes of consecutive Monte Carlo runs, as columns. A failed run (infeasible, shooting
/// not converged, ...) has its message in `error`, NaN in its numbers and `converged` false; a
/// run that succeeded has an empty `error`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MonteCarloRuns {
    /// Index of the first run.
    pub start: u64,
    /// Total commanded velocity change of each run (the sum of its solves' costs), m/s.
    pub total_dv: Vec<f64>,
    /// Final nonsingular errors, achieved minus target, row-major with `columns` values per run
    /// (a \[m\], xi, eta, zeta, psi, and with a phase target the mean longitude, rad).
    pub final_error: Vec<f64>,
    /// Values per run in `final_error`: 5, or 6 with a phase target.
    pub columns: usize,
    /// Whether each run ended within the scenario's tolerance.
    pub converged: Vec<bool>,
    /// Each run's error message, empty where it succeeded.
    pub error: Vec<String>,
}

/// Columns of the final error of a plan whose phase is free.
const COLUMNS: usize = 5;

/// The names of the summarised quantities, with units: total dv, then the final errors, the
/// last (the phase) only with a phase target ([`MonteCarloRuns::names`]).
pub const SUMMARY_NAMES: [&str; 2 + COLUMNS] = [
    "total_dv (m/s)",
    "error a (m)",
    "error xi",
    "error eta",
    "error zeta",
    "error psi",
    "error lambda (rad)",
];

/// Statistics of one quantity over the runs that succeeded.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Statistic {
    /// The quantity, with its unit ([`SUMMARY_NAMES`]).
    pub name: &'static str,
    /// Mean, over the runs that succeeded.
    pub mean: f64,
    /// Standard deviation (population, ddof = 0).
    pub sigma: f64,
    /// 99th percentile of |x| (linear interpolation between order statistics, numpy's default).
    pub p99: f64,
    /// Largest |x|.
    pub worst: f64,
}

impl Statistic {
    /// The statistics of `values` (NaN for none).
    fn of(name: &'static str, values: &[f64]) -> Self {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sigma = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let mut abs: Vec<f64> = values.iter().map(|x| x.abs()).collect();
        abs.sort_by(f64::total_cmp);
        let p99 = match abs.len() {
            0 => f64::NAN,
            len => {
                let rank = 0.99 * (len - 1) as f64;
                let (lo, frac) = (rank.floor() as usize, rank - rank.floor());
                let hi = (lo + 1).min(len - 1);
                abs[lo] + (abs[hi] - abs[lo]) * frac
            }
        };
        Self {
            name,
            mean,
            sigma,
            p99,
            worst: abs.last().copied().unwrap_or(f64::NAN),
        }
    }
}

impl MonteCarloRuns {
    /// No runs yet of `scenario`'s Monte Carlo, from run `start`.
    fn new(scenario: &Scenario, start: u64, count: usize) -> Self {
        let columns = COLUMNS + usize::from(scenario.target.mean_longitude().is_some());
        Self {
            start,
            total_dv: Vec::with_capacity(count),
            final_error: Vec::with_capacity(count * columns),
            columns,
            converged: Vec::with_capacity(count),
            error: Vec::with_capacity(count),
        }
    }

    /// The names of the total dv and of each column of `final_error` ([`SUMMARY_NAMES`]).
    pub fn names(&self) -> &'static [&'static str] {
        &SUMMARY_NAMES[..=self.columns]
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.total_dv.len()
    }

    /// Whether there are no runs.
    pub fn is_empty(&self) -> bool {
        self.total_dv.is_empty()
    }

    /// Number of failed runs.
    pub fn failures(&self) -> usize {
        self.error.iter().filter(|e| !e.is_empty()).count()
    }

    /// Statistics of the total dv and of each final error over the runs that succeeded.
    pub fn summary(&self) -> Vec<Statistic> {
        let ok: Vec<usize> = (0..self.len())
            .filter(|&k| self.error[k].is_empty())
            .collect();
        self.names()
            .iter()
            .enumerate()
            .map(|(column, name)| {
                let values: Vec<f64> = ok
                    .iter()
                    .map(|&k| match column {
                        0 => self.total_dv[k],
                        c => self.final_error[k * self.columns + c - 1],
                    })
                    .collect();
                Statistic::of(name, &values)
            })
            .collect()
    }

    fn push(&mut self, outcome: nsel_core::Result<Plan>) {
        match outcome {
            Ok(plan) => match plan.final_phase_error() {
                Ok(phase) => {
                    self.total_dv.push(plan.total_dv());
                    self.final_error
                        .extend_from_slice(&plan.final_error_nonsingular());
                    self.final_error
                        .extend(phase.into_iter().take(self.columns - COLUMNS));
                    self.converged.push(plan.converged());
                    self.error.push(String::new());
                }
                Err(e) => self.fail(&e.to_string()),
            },
            Err(e) => self.fail(&e.to_string()),
        }
    }

    fn fail(&mut self, message: &str) {
        self.total_dv.push(f64::NAN);
        self.final_error
            .extend(core::iter::repeat_n(f64::NAN, self.columns));
        self.converged.push(false);
        self.error.push(message.to_owned());
    }

    fn append(&mut self, mut other: Self) {
        self.total_dv.append(&mut other.total_dv);
        self.final_error.append(&mut other.final_error);
        self.converged.append(&mut other.converged);
        self.error.append(&mut other.error);
    }
}

impl Scenario {
    /// Run `run` of the Monte Carlo with seed `seed`: the plan flown with that run's navigation
    /// and execution errors (the scenario's `[errors]` sigmas) through its `[dynamics]`. With zero
    /// sigmas it is [`Scenario::plan`], bit for bit.
    ///
    /// # Errors
    /// As [`Scenario::plan`].
    pub fn plan_dispersed(&self, seed: u64, run: u64) -> nsel_core::Result<Plan> {
        self.with_dynamics(|model| self.fly_dispersed(model, seed, run))
    }

    fn fly_dispersed(&self, model: &dyn Dynamics, seed: u64, run: u64) -> nsel_core::Result<Plan> {
        let dispersed = Dispersed {
            model,
            dispersion: Dispersion {
                errors: self.errors.sigmas,
                seed,
                run,
            },
        };
        let initial = self.initial_state()?;
        plan_with(
            &initial,
            &self.target,
            &self.config,
            &dispersed,
            &mut |_| core::ops::ControlFlow::Continue(()),
        )
    }

    fn runs_with(
        &self,
        model: &dyn Dynamics,
        seed: u64,
        start: u64,
        count: usize,
    ) -> MonteCarloRuns {
        let mut out = MonteCarloRuns::new(self, start, count);
        for run in start..start + count as u64 {
            out.push(self.fly_dispersed(model, seed, run));
        }
        out
    }

    /// Runs `start .. start + count` of the Monte Carlo with seed `seed`, serially. A failure to
    /// build the execution model fails every run with its message.
    pub fn monte_carlo_chunk(&self, seed: u64, start: u64, count: usize) -> MonteCarloRuns {
        self.with_dynamics(|model| Ok(self.runs_with(model, seed, start, count)))
            .unwrap_or_else(|e| {
                let mut out = MonteCarloRuns::new(self, start, count);
                (0..count).for_each(|_| out.fail(&e.to_string()));
                out
            })
    }

    /// Runs `0 .. runs` of the Monte Carlo with seed `seed` on `workers` threads (at least 1),
    /// calling `progress` with the number of runs done after each chunk. The result is the same,
    /// bit for bit, for any number of workers.
    pub fn monte_carlo(
        &self,
        seed: u64,
        runs: usize,
        workers: usize,
        progress: &(dyn Fn(usize) + Sync),
    ) -> MonteCarloRuns {
        let pool = |model: &dyn Dynamics| {
            let next = AtomicU64::new(0);
            let done = AtomicUsize::new(0);
            let mut chunks: Vec<MonteCarloRuns> = std::thread::scope(|scope| {
                let handles: Vec<_> = (0..workers.max(1))
                    .map(|_| {
                        scope.spawn(|| {
                            let mut mine = Vec::new();
                            loop {
                                let start = next.fetch_add(POOL_CHUNK, Ordering::Relaxed);
                                if start >= runs as u64 {
                                    return mine;
                                }
                                let count = POOL_CHUNK.min(runs as u64 - start) as usize;
                                mine.push(self.runs_with(model, seed, start, count));
                                progress(done.fetch_add(count, Ordering::Relaxed) + count);
                            }
                        })
                    })
                    .collect();
                handles
                    .into_iter()
                    .flat_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
                    .collect()
            });
            chunks.sort_by_key(|c| c.start);
            let mut out = MonteCarloRuns::new(self, 0, runs);
            chunks.into_iter().for_each(|c| out.append(c));
            Ok(out)
        };
        self.with_dynamics(pool)
            .unwrap_or_else(|_| self.monte_carlo_chunk(seed, 0, runs))
    }
}

/// The JSON report of a Monte Carlo of `scenario`: its settings, the summary and, per run, the
/// total dv, convergence and error message (failed runs have `null` numbers).
pub fn monte_carlo_json(scenario: &Scenario, seed: u64, runs: &MonteCarloRuns) -> String {
    let number = |x: f64| {
        if x.is_finite() {
            serde_json::json!(x)
        } else {
            serde_json::Value::Null
        }
    };
    let sigmas = &scenario.errors.sigmas;
    serde_json::json!({
        "scenario": scenario.name,
        "runs": runs.len(),
        "seed": seed,
        "errors": {
            "dv_magnitude_sigma": sigmas.dv_magnitude_sigma,
            "dv_pointing_sigma_deg": sigmas.dv_pointing_sigma.to_degrees(),
            "position_sigma_m": sigmas.position_sigma,
            "velocity_sigma_m_s": sigmas.velocity_sigma,
        },
        "failures": runs.failures(),
        "converged": runs.converged.iter().filter(|&&c| c).count(),
        "summary": runs.summary().iter().map(|s| serde_json::json!({
            "name": s.name,
            "mean": number(s.mean),
            "sigma": number(s.sigma),
            "p99_abs": number(s.p99),
            "worst_abs": number(s.worst),
        })).collect::<Vec<_>>(),
        "total_dv_m_s": runs.total_dv.iter().map(|&x| number(x)).collect::<Vec<_>>(),
        "run_converged": runs.converged,
        "run_error": runs.error,
    })
    .to_string()
}
