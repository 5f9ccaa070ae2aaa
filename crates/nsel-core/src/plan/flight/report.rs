//! What a plan returns: the solve of each correction orbit, the executed burns, the final state,
//! and the element history on request.

use alloc::vec::Vec;

use crate::frames::{FrameVector, Hill, Inertial};
use crate::kepler::propagate;
use crate::math::wrap_pi;
use crate::plan::flight::config::{BurnLocations, TargetTolerance};
use crate::plan::flight::primer::PrimerCheck;
use crate::plan::problem::ImpulseSolution;
use crate::plan::target::TargetElements;
use crate::{CartesianState, ClassicalElements, Error, NonsingularElements, Result, SolverStatus};

/// Most samples [`Plan::history`] returns.
pub const MAX_HISTORY_SAMPLES: usize = 10_000_000;

/// Solver outcome of one correction orbit.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RevolutionReport {
    /// Revolution number, from 0.
    pub revolution: usize,
    /// Time at the start of the revolution, s.
    pub t_start: f64,
    /// The commanded element change (a \[m\], xi, eta, zeta, psi) of the solve that was flown.
    pub commanded: [f64; 5],
    /// The SOCP solution that was flown (for shooting, the final iteration's).
    pub solution: ImpulseSolution,
    /// Solves performed in this orbit: 1 for feedback, the iteration count for shooting.
    pub shooting_iterations: usize,
    /// Error left at the end of the orbit, target - achieved, over (a \[m\], xi, eta, zeta, psi).
    pub residual: [f64; 5],
    /// Where the burns were placed; [`BurnLocations::certificate`] says what the lower bound
    /// covers (the grid, or every true longitude of the orbit).
    pub burn_locations: BurnLocations,
    /// The primer-vector check of the flown orbit (free locations with shooting), else `None`.
    pub primer: Option<PrimerCheck>,
}

impl RevolutionReport {
    /// Cost of the revolution, m/s.
    pub fn cost(&self) -> f64 {
        self.solution.cost
    }
    /// Certified lower bound on the revolution's optimal cost, m/s.
    pub fn lower_bound(&self) -> f64 {
        self.solution.lower_bound
    }
    /// Solver status.
    pub fn status(&self) -> SolverStatus {
        self.solution.status
    }
}

/// One executed burn.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Burn {
    /// Revolution number, from 0.
    pub revolution: usize,
    /// Burn number within the revolution, from 1: j of Eq (95) on the grid, the order within the
    /// orbit for free locations.
    pub index: usize,
    /// Planned true longitude lambda_j, rad (Eq 95, or the free location), not wrapped.
    pub longitude: f64,
    /// Time since the start of the plan, s.
    pub t: f64,
    /// The velocity change the planner commanded, local radial / in-track / cross-track frame,
    /// m/s (the solve's dv_j). Equal to `dv_local` unless execution errors are modelled.
    pub commanded_local: FrameVector<Hill>,
    /// The velocity change executed, in the local radial / in-track / cross-track frame, m/s.
    pub dv_local: FrameVector<Hill>,
    /// The executed velocity change in the inertial frame, m/s.
    pub dv_inertial: FrameVector<Inertial>,
    /// The inertial state just before the burn.
    pub state_before: CartesianState,
}

impl Burn {
    /// Magnitude of the executed velocity change, m/s.
    pub fn magnitude(&self) -> f64 {
        self.dv_local.norm()
    }

    /// The inertial state just after the burn.
    pub fn state_after(&self) -> CartesianState {
        self.state_before.with_impulse(self.dv_inertial)
    }
}

/// Osculating elements at one instant of the executed trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySample {
    /// Time since the start of the plan, s.
    pub t: f64,
    /// Nonsingular elements.
    pub nonsingular: NonsingularElements,
    /// Classical elements (conventions of [`ClassicalElements`]).
    pub classical: ClassicalElements,
}

impl HistorySample {
    /// The sample of elements `n` at time `t`.
    ///
    /// # Errors
    /// Elements without classical counterpart (never for a flown orbit).
    pub fn new(n: &NonsingularElements, t: f64) -> Result<Self> {
        Ok(Self {
            t,
            nonsingular: *n,
            classical: ClassicalElements::from_nonsingular(n)?,
        })
    }
}

/// Classical element errors, achieved minus target; angles wrapped to (-pi, pi]. Units: m, rad.
///
/// An angle the target leaves undefined is not an error: for a circular target (e = 0) any
/// argument of periapsis reaches it, so `argp` is 0; for an equatorial target (i = 0) any node
/// does, so `raan` is 0 and `argp` compares the longitudes of periapsis (raan + argp) instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementErrors {
    /// Semi-major axis error, m.
    pub a: f64,
    /// Eccentricity error.
    pub e: f64,
    /// Inclination error, rad.
    pub i: f64,
    /// Node error, rad (ill-conditioned when i is near 0).
    pub raan: f64,
    /// Argument of periapsis error, rad (ill-conditioned when e is near 0).
    pub argp: f64,
}

impl ElementErrors {
    /// Errors of `achieved` against `target`.
    pub fn between(achieved: &ClassicalElements, target: &ClassicalElements) -> Self {
        let raan = if target.i == 0.0 {
            0.0
        } else {
            wrap_pi(achieved.raan - target.raan)
        };
        let argp = if target.e == 0.0 {
            0.0
        } else if target.i == 0.0 {
            wrap_pi(achieved.argp + achieved.raan - target.argp - target.raan)
        } else {
            wrap_pi(achieved.argp - target.argp)
        };
        Self {
            a: achieved.a - target.a,
            e: achieved.e - target.e,
            i: achieved.i - target.i,
            raan,
            argp,
        }
    }
}

/// A planned and executed maneuver sequence.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Plan {
    /// One report per correction orbit.
    pub revolutions: Vec<RevolutionReport>,
    /// Every burn, in execution order.
    pub burns: Vec<Burn>,
    /// The state at the start.
    pub initial_state: CartesianState,
    /// The target.
    pub target: TargetElements,
    /// The state after the last burn.
    pub final_state: CartesianState,
    /// Its osculating elements (true longitude unwrapped along the flight).
    pub final_elements: NonsingularElements,
    /// Time of the last burn since the start, s.
    pub final_time: f64,
    /// Gravitational parameter of the flight, m^3/s^2.
    pub mu: f64,
    /// The tolerance against which [`Plan::converged`] judges the final errors.
    pub tolerance: TargetTolerance,
}

impl Plan {
    /// Total velocity change, m/s.
    pub fn total_dv(&self) -> f64 {
        self.revolutions.iter().map(RevolutionReport::cost).sum()
    }

    /// Sum of the per-revolution certified lower bounds, m/s.
    pub fn total_lower_bound(&self) -> f64 {
        self.revolutions
            .iter()
            .map(RevolutionReport::lower_bound)
            .sum()
    }

    /// Final nonsingular errors, achieved minus target, over (a \[m\], xi, eta, zeta, psi).
    pub fn final_error_nonsingular(&self) -> [f64; 5] {
        (-self.target.error_from(&self.final_elements)).into()
    }

    /// Final phase error, rad: the mean longitude reached minus the target's at the end of the
    /// horizon ([`Plan::final_time`]), wrapped to (-pi, pi]; `None` when the phase is free.
    ///
    /// # Errors
    /// Never in practice: the final elements are a flown orbit.
    pub fn final_phase_error(&self) -> Result<Option<f64>> {
        self.target
            .phase_error(&self.final_elements, self.final_time, self.mu)
    }

    /// Whether every final error is within [`Plan::tolerance`] (the phase error, when the phase is
    /// targeted, within its `elements` tolerance, in rad).
    pub fn converged(&self) -> bool {
        let phase = match self.final_phase_error() {
            Ok(phase) => phase.is_none_or(|p| p.abs() <= self.tolerance.elements),
            Err(_) => false,
        };
        phase && self.tolerance.contains(&self.final_error_nonsingular())
    }

    /// Final classical errors, achieved minus target.
    ///
    /// # Errors
    /// Only for an invalid target.
    pub fn final_error(&self) -> Result<ElementErrors> {
        let target = self.target.to_classical()?;
        let last = ClassicalElements::from_nonsingular(&self.final_elements)?;
        Ok(ElementErrors::between(&last, &target))
    }

    /// Osculating elements along the flown trajectory: at the start, after every burn, and on each
    /// coast in between at most `step` (rad) apart in mean longitude ([`Plan::history_times`]).
    /// Computed on request by exact propagation of the coasts, so planning itself never samples.
    ///
    /// The coasts are resampled with two-body motion (this plan's `mu`): exact for a plan flown
    /// with [`crate::plan::TwoBody`], but only an osculating approximation of the flown coasts for
    /// any other [`crate::plan::Dynamics`]; sample those through the model they were flown in
    /// (nsel-scenario's `flown::history` does, with the times of [`Plan::history_times`]).
    ///
    /// # Errors
    /// As [`Plan::history_times`].
    pub fn history(&self, step: f64) -> Result<Vec<HistorySample>> {
        let times = self.history_times(step)?;
        let mut out = Vec::with_capacity(1 + times.iter().map(|c| c.len() + 1).sum::<usize>());
        let mut elements = self.initial_state.to_nonsingular(self.mu)?;
        out.push(HistorySample::new(&elements, 0.0)?);
        let mut t = 0.0;
        for (burn, coast) in self.burns.iter().zip(&times) {
            for &tau in coast {
                out.push(HistorySample::new(
                    &propagate(&elements, tau, self.mu)?,
                    t + tau,
                )?);
            }
            elements = burn.state_after().to_nonsingular(self.mu)?;
            t = burn.t;
            out.push(HistorySample::new(&elements, t)?);
        }
        Ok(out)
    }

    /// The sample times of [`Plan::history`] inside each coast: entry k holds the offsets (s from
    /// the coast's start, increasing, strictly inside it) on the coast that ends at burn k and
    /// starts at the plan's start (k = 0) or after burn k - 1. The coast of duration dt gets
    /// floor(dt n / `step`) equally spaced samples, n the mean motion at its start, so that they
    /// are at most `step` (rad) apart in mean longitude.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] for a step that is not positive or that asks for more than
    /// [`MAX_HISTORY_SAMPLES`] samples in all.
    pub fn history_times(&self, step: f64) -> Result<Vec<Vec<f64>>> {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::OutOfDomain {
                field: "history step",
                value: step,
                expected: "finite and > 0 rad",
            });
        }
        let mut sweeps = Vec::with_capacity(self.burns.len());
        let mut state = self.initial_state;
        let mut t = 0.0;
        let mut count = 1.0 + self.burns.len() as f64;
        for burn in &self.burns {
            let from = state.to_nonsingular(self.mu)?;
            let dt = burn.t - t;
            let sweep = dt * from.mean_motion(self.mu) / step;
            count += crate::math::floor(sweep);
            sweeps.push((dt, sweep));
            state = burn.state_after();
            t = burn.t;
        }
        if count > MAX_HISTORY_SAMPLES as f64 {
            return Err(Error::OutOfDomain {
                field: "history step",
                value: step,
                expected: "large enough for at most 1e7 samples",
            });
        }
        Ok(sweeps
            .into_iter()
            .map(|(dt, sweep)| {
                let steps = sweep as usize;
                (1..=steps)
                    .map(|k| dt * k as f64 / (steps + 1) as f64)
                    .collect()
            })
            .collect())
    }
}
