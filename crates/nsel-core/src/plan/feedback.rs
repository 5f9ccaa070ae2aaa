//! Feedback over correction orbits with exact execution (Sec IV.A-B, Examples 2 and 3).
//!
//! At the start of each revolution the current state is converted to nonsingular elements, the
//! remaining error over (a, xi, eta, zeta, psi) is formed, B is built at those elements (Eq 90) and
//! the SOCP of Eq (92) is solved. The plan is then flown on the exact two-body trajectory: propagate
//! to each burn's true longitude (Eq 95) of the orbit actually being flown, rotate dv from the local
//! frame to inertial, add it, go on. The next revolution starts from the state reached.
//!
//! Two strategies share that loop:
//! * [`Strategy::Feedback`], the paper's: each orbit commands `de = target - current` once. The
//!   frozen-element model of Eqs (70)-(74) leaves a residual (kilometres in a after Example 3's
//!   first orbit) that the later orbits remove.
//! * [`Strategy::Shooting`]: within each orbit, a fixed-point iteration on the commanded change,
//!   `de_cmd <- de_cmd + (target - achieved)`, flying the plan on the exact trajectory each time,
//!   until the achieved elements match the target to tolerance. It reaches the target in one orbit
//!   and, since it hits the exact nonlinear target rather than over-correcting, spends less fuel.

use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::elements::validate_mu;
use crate::frames::{FrameVector, Hill, HillFrame, Inertial};
use crate::kepler::propagate_to_true_longitude;
use crate::math::{require_finite, wrap_pi};
use crate::plan::control::{burn_count, burn_longitudes, control_matrix};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::plan::solve::{SolverKind, SolverOptions, solve};
use crate::plan::target::TargetElements;
use crate::{
    CartesianState, ClassicalElements, Error, MU_EARTH, NonsingularElements, Result, SolverStatus,
};

/// Most burns (burns per orbit x revolutions) one plan may contain.
pub const MAX_BURNS: usize = 100_000;

/// How each correction orbit chooses its commanded element change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strategy {
    /// The paper's method: command `target - current` once per orbit (Examples 2 and 3).
    #[default]
    Feedback,
    /// Shooting on the exact trajectory: iterate the command until the orbit ends on the target.
    Shooting,
}

/// Stopping rule of the shooting iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingOptions {
    /// Iteration cap per orbit.
    pub max_iterations: usize,
    /// Tolerance on |a_achieved - a_target|, m.
    pub tol_a: f64,
    /// Tolerance on the errors in xi, eta, zeta, psi.
    pub tol_elements: f64,
}

impl Default for ShootingOptions {
    /// 25 iterations, 1 mm in a, 1e-12 in the other elements.
    fn default() -> Self {
        Self {
            max_iterations: 25,
            tol_a: 1e-3,
            tol_elements: 1e-12,
        }
    }
}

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
    /// Feedback (the paper's) or shooting.
    pub strategy: Strategy,
    /// Stopping rule of the shooting strategy.
    pub shooting: ShootingOptions,
    /// The SOCP back end and its tolerances.
    pub solver: SolverOptions,
}

impl PlanConfig {
    /// A configuration with the given spacing (rad) and revolutions: Earth's mu, the feedback
    /// strategy, the structured solver, history samples every 5 deg at most, default tolerances.
    pub fn new(burn_spacing: f64, revolutions: usize) -> Self {
        Self {
            burn_spacing,
            revolutions,
            mu: MU_EARTH,
            history_step: 5.0 * PI / 180.0,
            strategy: Strategy::Feedback,
            shooting: ShootingOptions::default(),
            solver: SolverOptions::default(),
        }
    }

    /// Checks the settings: mu, a spacing that divides 2 pi, at least one revolution, at most
    /// [`MAX_BURNS`] burns in all, a positive history step and finite shooting tolerances.
    ///
    /// # Errors
    /// [`Error::BurnSpacing`], [`Error::Revolutions`], [`Error::TooManyBurns`], or
    /// [`Error::OutOfDomain`] / [`Error::NonFinite`] naming the field.
    pub fn validate(&self) -> Result<()> {
        validate_mu(self.mu)?;
        let n = burn_count(self.burn_spacing)?;
        if self.revolutions == 0 {
            return Err(Error::Revolutions { revolutions: 0 });
        }
        let burns = n.saturating_mul(self.revolutions);
        if burns > MAX_BURNS {
            return Err(Error::TooManyBurns {
                burns,
                max: MAX_BURNS,
            });
        }
        require_finite("history_step", self.history_step)?;
        require_finite("shooting tol_a", self.shooting.tol_a)?;
        require_finite("shooting tol_elements", self.shooting.tol_elements)?;
        if self.history_step <= 0.0 {
            return Err(Error::OutOfDomain {
                field: "history_step",
                value: self.history_step,
                expected: "> 0 rad",
            });
        }
        Ok(())
    }

    /// The same configuration with another strategy.
    pub fn with_strategy(self, strategy: Strategy) -> Self {
        Self { strategy, ..self }
    }

    /// The same configuration with another solver (default tolerances).
    pub fn with_solver(self, kind: SolverKind) -> Self {
        Self {
            solver: SolverOptions::new(kind),
            ..self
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
    /// The commanded element change (a [m], xi, eta, zeta, psi) of the solve that was flown.
    pub commanded: [f64; 5],
    /// The SOCP solution that was flown (for shooting, the final iteration's).
    pub solution: ImpulseSolution,
    /// Solves performed in this orbit: 1 for feedback, the iteration count for shooting.
    pub shooting_iterations: usize,
    /// Error left at the end of the orbit, target - achieved, over (a [m], xi, eta, zeta, psi).
    pub residual: [f64; 5],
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
/// [`Error::Solver`] if a solve fails; [`Error::ShootingNotConverged`] if shooting does not reach
/// the target within its iteration cap.
pub fn plan(
    initial: &CartesianState,
    target: &TargetElements,
    config: &PlanConfig,
) -> Result<Plan> {
    config.validate()?;
    TargetElements::from_nonsingular(target.a, target.xi, target.eta, target.zeta, target.psi)?;
    let mu = config.mu;
    let start = initial.to_nonsingular(mu)?;
    let mut flight = Flight {
        state: *initial,
        t: 0.0,
        longitude: start.lambda,
        burns: Vec::new(),
        history: alloc::vec![sample(&start, 0.0)?],
    };
    let mut revolutions = Vec::with_capacity(config.revolutions);
    for revolution in 0..config.revolutions {
        let (report, next) = correction_orbit(&flight, revolution, target, config)?;
        flight = next;
        revolutions.push(report);
    }
    let Flight {
        state,
        t,
        burns,
        history,
        ..
    } = flight;
    Ok(Plan {
        revolutions,
        burns,
        history,
        target: *target,
        final_state: state,
        final_time: t,
    })
}

/// The executed trajectory so far.
#[derive(Debug, Clone)]
struct Flight {
    state: CartesianState,
    t: f64,
    /// True longitude of the state, unwrapped so that burn longitudes increase across orbits.
    longitude: f64,
    burns: Vec<Burn>,
    history: Vec<HistorySample>,
}

/// Plans one orbit from the end of `flight` with the configured strategy and flies it.
fn correction_orbit(
    flight: &Flight,
    revolution: usize,
    target: &TargetElements,
    config: &PlanConfig,
) -> Result<(RevolutionReport, Flight)> {
    let mu = config.mu;
    let osculating = flight.state.to_nonsingular(mu)?;
    let start =
        osculating.with_lambda(flight.longitude + wrap_pi(osculating.lambda - flight.longitude));
    let b = control_matrix(&start, config.burn_spacing, mu)?;
    let longitudes = burn_longitudes(start.lambda, config.burn_spacing)?;
    let mut commanded = target.error_from(&start);
    let mut iterations = 0;
    let mut warm_start = None;
    loop {
        iterations += 1;
        // Each shooting iteration re-solves the same B with a nearby de: warm-start from its dual.
        let solution = solve(
            &ImpulseProblem::new(&b, &commanded)?,
            &config.solver,
            warm_start.as_ref(),
        )?;
        warm_start = Some(solution.dual);
        let flown = fly(flight, revolution, &longitudes, &solution.dv, config)?;
        let residual = target.error_from(&flown.state.to_nonsingular(mu)?);
        let converged = residual[0].abs() < config.shooting.tol_a
            && residual.rows(1, 4).amax() < config.shooting.tol_elements;
        if config.strategy == Strategy::Feedback || converged {
            let report = RevolutionReport {
                revolution,
                t_start: flight.t,
                commanded: commanded.into(),
                solution,
                shooting_iterations: iterations,
                residual: residual.into(),
            };
            return Ok((report, flown));
        }
        if iterations >= config.shooting.max_iterations.max(1) {
            return Err(Error::ShootingNotConverged {
                iterations,
                residual_a_m: residual[0].abs(),
                residual_max: residual.rows(1, 4).amax(),
            });
        }
        commanded += residual;
    }
}

/// Flies burns `dv` (local frame) at true longitudes `longitudes` from the end of `flight`, on the
/// exact two-body trajectory, recording burns and element history.
fn fly(
    flight: &Flight,
    revolution: usize,
    longitudes: &[f64],
    dv: &[[f64; 3]],
    config: &PlanConfig,
) -> Result<Flight> {
    let mu = config.mu;
    let mut out = flight.clone();
    for (j, (&longitude, dv)) in longitudes.iter().zip(dv).enumerate() {
        let current = out.state.to_nonsingular(mu)?;
        let (dt, at) = propagate_to_true_longitude(&current, longitude, mu)?;
        record_between(&current, out.t, dt, config, &mut out.history)?;
        out.t += dt;
        let here = CartesianState::from_nonsingular(&at, mu)?;
        let dv_local = FrameVector::<Hill>::new(dv[0], dv[1], dv[2]);
        let dv_inertial = HillFrame::of(&here)?.to_inertial(dv_local);
        out.state = here.with_impulse(dv_inertial);
        out.history
            .push(sample(&out.state.to_nonsingular(mu)?, out.t)?);
        out.burns.push(Burn {
            revolution,
            index: j + 1,
            longitude,
            t: out.t,
            dv_local,
            dv_inertial,
        });
        out.longitude = longitude;
    }
    Ok(out)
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
