//! Feedback over correction orbits with exact execution (Sec IV.A-B, Examples 2 and 3).
//!
//! At the start of each revolution the current state is converted to nonsingular elements, the
//! remaining error over (a, xi, eta, zeta, psi) is formed, B is built at those elements (Eq 90) and
//! the SOCP of Eq (92) is solved. The plan is then flown on the exact two-body trajectory: propagate
//! to each burn's true longitude (Eq 95) of the orbit actually being flown, rotate dv from the local
//! frame to inertial, add it, go on. The next revolution starts from the state reached.

use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::elements::validate_mu;
use crate::frames::{FrameVector, Hill, HillFrame, Inertial};
use crate::kepler::propagate_to_true_longitude;
use crate::math::{require_finite, wrap_pi};
use crate::plan::clarabel_backend::{ClarabelOptions, solve_clarabel};
use crate::plan::control::{burn_count, burn_longitudes, control_matrix};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::plan::target::TargetElements;
use crate::{
    CartesianState, ClassicalElements, Error, MU_EARTH, NonsingularElements, Result, SolverStatus,
};

/// Most burns (burns per orbit x revolutions) one plan may contain.
pub const MAX_BURNS: usize = 100_000;

/// Settings of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanConfig {
    /// True-longitude increment between burns, rad (Eq 95); must divide 2 pi.
    pub burn_spacing: f64,
    /// Number of correction orbits, each re-planned from the executed state.
    pub revolutions: usize,
    /// Gravitational parameter, m^3/s^2.
    pub mu: f64,
    /// Largest true-longitude step between samples of the element history, rad.
    pub history_step: f64,
    /// Clarabel tolerances.
    pub clarabel: ClarabelOptions,
}

impl PlanConfig {
    /// A configuration with the given spacing (rad) and revolutions, Earth's mu, history samples
    /// every 5 deg at most, and default solver tolerances.
    pub fn new(burn_spacing: f64, revolutions: usize) -> Self {
        Self {
            burn_spacing,
            revolutions,
            mu: MU_EARTH,
            history_step: 5.0 * PI / 180.0,
            clarabel: ClarabelOptions::default(),
        }
    }
}

/// Solver outcome of one correction orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct RevolutionReport {
    /// Revolution number, from 0.
    pub revolution: usize,
    /// Time at the start of the revolution, s.
    pub t_start: f64,
    /// The commanded element change (a [m], xi, eta, zeta, psi).
    pub commanded: [f64; 5],
    /// The SOCP solution of this revolution.
    pub solution: ImpulseSolution,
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
pub struct Burn {
    /// Revolution number, from 0.
    pub revolution: usize,
    /// Burn number within the revolution, from 1 (j of Eq 95).
    pub index: usize,
    /// Planned true longitude lambda_j, rad (Eq 95), not wrapped.
    pub longitude: f64,
    /// Time since the start of the plan, s.
    pub t: f64,
    /// Velocity change in the local radial / in-track / cross-track frame, m/s.
    pub dv_local: FrameVector<Hill>,
    /// The same velocity change in the inertial frame, m/s.
    pub dv_inertial: FrameVector<Inertial>,
}

impl Burn {
    /// Magnitude of the velocity change, m/s.
    pub fn magnitude(&self) -> f64 {
        self.dv_local.norm()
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
pub struct Plan {
    /// One report per correction orbit.
    pub revolutions: Vec<RevolutionReport>,
    /// Every burn, in execution order.
    pub burns: Vec<Burn>,
    /// Osculating elements along the trajectory: at the start, after every burn, and in between at
    /// most `history_step` apart in true longitude.
    pub history: Vec<HistorySample>,
    /// The target.
    pub target: TargetElements,
    /// The state after the last burn.
    pub final_state: CartesianState,
    /// Time of the last burn since the start, s.
    pub final_time: f64,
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

    /// Final nonsingular errors, achieved minus target, over (a [m], xi, eta, zeta, psi).
    pub fn final_error_nonsingular(&self) -> [f64; 5] {
        let last = self.history.last().map(|h| h.nonsingular);
        last.map_or([0.0; 5], |n| (-self.target.error_from(&n)).into())
    }

    /// Final classical errors, achieved minus target.
    ///
    /// # Errors
    /// Only for an invalid target.
    pub fn final_error(&self) -> Result<ElementErrors> {
        let target = self.target.to_classical()?;
        let last = self.history.last().map_or(target, |h| h.classical);
        Ok(ElementErrors::between(&last, &target))
    }
}

/// Plans and executes `config.revolutions` correction orbits from `initial` towards `target`.
///
/// # Errors
/// Invalid state, target or settings ([`Error::BurnSpacing`], [`Error::Revolutions`],
/// [`Error::TooManyBurns`]); [`Error::Infeasible`] if the burns cannot produce the change;
/// [`Error::Solver`] if a solve fails.
pub fn plan(
    initial: &CartesianState,
    target: &TargetElements,
    config: &PlanConfig,
) -> Result<Plan> {
    validate_config(config)?;
    TargetElements::from_nonsingular(target.a, target.xi, target.eta, target.zeta, target.psi)?;
    let mu = config.mu;
    let mut state = *initial;
    let mut t = 0.0;
    let mut history = Vec::new();
    let mut burns = Vec::new();
    let mut revolutions = Vec::with_capacity(config.revolutions);
    history.push(sample(&state.to_nonsingular(mu)?, t)?);
    for revolution in 0..config.revolutions {
        let start = state.to_nonsingular(mu)?;
        let commanded = target.error_from(&start);
        let b = control_matrix(&start, config.burn_spacing, mu)?;
        let solution = solve_clarabel(&ImpulseProblem::new(&b, &commanded)?, &config.clarabel)?;
        let longitudes = burn_longitudes(start.lambda, config.burn_spacing)?;
        let t_start = t;
        for (j, (&longitude, dv)) in longitudes.iter().zip(&solution.dv).enumerate() {
            let current = state.to_nonsingular(mu)?;
            let (dt, at) = propagate_to_true_longitude(&current, longitude, mu)?;
            record_between(&current, t, dt, config, &mut history)?;
            t += dt;
            let here = CartesianState::from_nonsingular(&at, mu)?;
            let dv_local = FrameVector::<Hill>::new(dv[0], dv[1], dv[2]);
            let dv_inertial = HillFrame::of(&here)?.to_inertial(dv_local);
            state = here.with_impulse(dv_inertial);
            history.push(sample(&state.to_nonsingular(mu)?, t)?);
            burns.push(Burn {
                revolution,
                index: j + 1,
                longitude,
                t,
                dv_local,
                dv_inertial,
            });
        }
        revolutions.push(RevolutionReport {
            revolution,
            t_start,
            commanded: commanded.into(),
            solution,
        });
    }
    Ok(Plan {
        revolutions,
        burns,
        history,
        target: *target,
        final_state: state,
        final_time: t,
    })
}

fn validate_config(config: &PlanConfig) -> Result<()> {
    validate_mu(config.mu)?;
    let n = burn_count(config.burn_spacing)?;
    if config.revolutions == 0 {
        return Err(Error::Revolutions { revolutions: 0 });
    }
    let burns = n.saturating_mul(config.revolutions);
    if burns > MAX_BURNS {
        return Err(Error::TooManyBurns {
            burns,
            max: MAX_BURNS,
        });
    }
    require_finite("history_step", config.history_step)?;
    if config.history_step <= 0.0 {
        return Err(Error::OutOfDomain {
            field: "history_step",
            value: config.history_step,
            expected: "> 0 rad",
        });
    }
    Ok(())
}

fn sample(n: &NonsingularElements, t: f64) -> Result<HistorySample> {
    Ok(HistorySample {
        t,
        nonsingular: *n,
        classical: ClassicalElements::from_nonsingular(n)?,
    })
}

/// Samples the coast from `from` (at time `t0`) over `dt` seconds, every `history_step` of mean
/// longitude at most; the end point is recorded by the caller after the burn.
fn record_between(
    from: &NonsingularElements,
    t0: f64,
    dt: f64,
    config: &PlanConfig,
    history: &mut Vec<HistorySample>,
) -> Result<()> {
    let sweep = dt * from.mean_motion(config.mu);
    let steps = (sweep / config.history_step) as usize;
    for k in 1..=steps {
        let tau = dt * k as f64 / (steps + 1) as f64;
        history.push(sample(
            &crate::kepler::propagate(from, tau, config.mu)?,
            t0 + tau,
        )?);
    }
    Ok(())
}
