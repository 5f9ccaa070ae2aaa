//! Feedback over correction orbits with exact execution (Sec IV.A-B, Examples 2 and 3).
//!
//! At the start of each revolution the current state is converted to nonsingular elements, the
//! remaining error over (a, xi, eta, zeta, psi) is formed, B is built at those elements (Eq 90) and
//! the SOCP of Eq (92) is solved. The plan is then flown through the execution model, a
//! [`Dynamics`]: exact two-body motion ([`TwoBody`], what [`plan`] uses) or any other, such as
//! nsel-sim's perturbed GEO environment ([`plan_with`]). The next revolution starts from the state
//! reached, so both strategies see the flown (for a perturbed model, perturbed) state at each
//! orbit. The loop never branches on the model.
//!
//! Two strategies share that loop:
//! * [`Strategy::Feedback`], the paper's: each orbit commands `de = target - current` once. The
//!   frozen-element model of Eqs (70)-(74) leaves a residual (kilometres in a after Example 3's
//!   first orbit) that the later orbits remove.
//! * [`Strategy::Shooting`]: within each orbit, a fixed-point iteration on the commanded change,
//!   `de_cmd <- de_cmd + (target - achieved)`, flying the plan on the exact trajectory each time,
//!   until the achieved elements match the target to tolerance. It reaches the target in one orbit
//!   and, since it hits the exact nonlinear target rather than over-correcting, spends less fuel.
//!   The problem is built once per orbit; each iteration only updates its right-hand side.
//!
//! The flown burns are appended once per accepted orbit, so a plan's time is linear in its
//! revolutions; the element history is computed on request ([`Plan::history`]).

mod config;
mod dynamics;
mod placement;
mod primer;
mod report;
mod two_body;

use alloc::vec::Vec;
use core::ops::ControlFlow;

pub use config::{
    BurnLocations, EARTH_RADIUS, MAX_BURNS, MAX_SHOOTING_ITERATIONS, PlanConfig, ShootingOptions,
    Strategy, TargetTolerance,
};
pub use dynamics::{Dynamics, TwoBody};
pub use primer::PrimerCheck;
pub use report::{Burn, ElementErrors, HistorySample, MAX_HISTORY_SAMPLES, Plan, RevolutionReport};
use two_body::{Waypoint, fly, require_perigee};

use crate::math::wrap_pi;
use crate::plan::target::TargetElements;
use crate::{CartesianState, Error, Result, ShootingStop};
use placement::placement;

/// Plans and executes `config.revolutions` correction orbits from `initial` towards `target`.
///
/// # Errors
/// Invalid state, target or settings ([`Error::BurnSpacing`], [`Error::Revolutions`],
/// [`Error::TooManyBurns`], [`Error::SubSurface`]); [`Error::Infeasible`] or
/// [`Error::Unreachable`] if the burns cannot produce the change; [`Error::Solver`] if a solve
/// fails; [`Error::Escaped`] if the flown orbit leaves the elliptic regime;
/// [`Error::ShootingNotConverged`] if shooting does not reach the target within its iteration cap.
pub fn plan(
    initial: &CartesianState,
    target: &TargetElements,
    config: &PlanConfig,
) -> Result<Plan> {
    plan_observed(initial, target, config, &mut |_| ControlFlow::Continue(()))
}

/// As [`plan`], calling `observer` after each correction orbit; a `Break` stops the plan with
/// [`Error::Interrupted`] (the Python bindings check for Ctrl-C there).
///
/// # Errors
/// As [`plan`], and [`Error::Interrupted`].
pub fn plan_observed(
    initial: &CartesianState,
    target: &TargetElements,
    config: &PlanConfig,
    observer: &mut dyn FnMut(&RevolutionReport) -> ControlFlow<()>,
) -> Result<Plan> {
    plan_with(
        initial,
        target,
        config,
        &TwoBody { mu: config.mu },
        observer,
    )
}

/// As [`plan_observed`], flying the burns through `dynamics` instead of exact two-body motion.
/// The planner itself stays two-body and linear (with `config.mu`); only the execution changes.
/// For a model other than [`TwoBody`], [`Plan::history`] is not the flown trajectory (see there).
///
/// # Errors
/// As [`plan_observed`], and the errors of `dynamics` ([`Error::Dynamics`]).
pub fn plan_with(
    initial: &CartesianState,
    target: &TargetElements,
    config: &PlanConfig,
    dynamics: &dyn Dynamics,
    observer: &mut dyn FnMut(&RevolutionReport) -> ControlFlow<()>,
) -> Result<Plan> {
    config.validate()?;
    let mu = config.mu;
    let start = initial.to_nonsingular(mu)?;
    require_perigee(&start, config.min_radius, "initial orbit", None)?;
    require_perigee(&target.elements(), config.min_radius, "target orbit", None)?;
    let mut here = Waypoint {
        state: *initial,
        t: 0.0,
        longitude: start.lambda,
    };
    let per_orbit = crate::plan::control::burn_count(config.burn_spacing)?;
    let mut burns = Vec::with_capacity(per_orbit * config.revolutions);
    let mut leg = Vec::with_capacity(per_orbit);
    let mut revolutions = Vec::with_capacity(config.revolutions);
    for revolution in 0..config.revolutions {
        let report = correction_orbit(&mut here, &mut leg, revolution, target, config, dynamics)?;
        burns.append(&mut leg);
        if observer(&report).is_break() {
            return Err(Error::Interrupted { revolution });
        }
        revolutions.push(report);
    }
    let final_elements = unwrapped_elements(&here, mu)?;
    Ok(Plan {
        revolutions,
        burns,
        initial_state: *initial,
        target: *target,
        final_state: here.state,
        final_elements,
        final_time: here.t,
        mu,
        tolerance: config.tolerance,
    })
}

/// The osculating elements at a waypoint, with the true longitude continued from its unwrapped
/// longitude.
fn unwrapped_elements(here: &Waypoint, mu: f64) -> Result<crate::NonsingularElements> {
    let osculating = here.state.to_nonsingular(mu)?;
    Ok(osculating.with_lambda(here.longitude + wrap_pi(osculating.lambda - here.longitude)))
}

/// Relative error in a, and absolute error in xi, eta, zeta, psi, within the round-off of an orbit
/// flown through Cartesian states (a few hundred epsilons).
const ROUND_OFF_A: f64 = 1e-13;
const ROUND_OFF_ELEMENTS: f64 = 1e-13;

/// The shooting error (in units of its tolerances) within which a stalled iteration continues
/// along its active burns instead of re-solving.
const CONTINUE_WITHIN: f64 = 1e6;

/// Plans one orbit from `here` with the configured strategy, flies it, leaves its burns in `leg`
/// and moves `here` to the end of the orbit.
fn correction_orbit(
    here: &mut Waypoint,
    leg: &mut Vec<Burn>,
    revolution: usize,
    target: &TargetElements,
    config: &PlanConfig,
    dynamics: &dyn Dynamics,
) -> Result<RevolutionReport> {
    let mu = config.mu;
    let start = unwrapped_elements(here, mu)?;
    let mut commanded = target.error_from(&start);
    let mut placed = placement(config, &start, &commanded)?;
    let mut iterations = 0;
    let mut best_error = f64::INFINITY;
    let mut continuing = false;
    let mut solution = placed.solve(&commanded, None)?;
    loop {
        iterations += 1;
        leg.clear();
        let end = fly(
            here,
            revolution,
            placed.longitudes(),
            &solution.dv,
            dynamics,
            mu,
            config.min_radius,
            leg,
        )?;
        let residual = target.error_from(&end.state.to_nonsingular(mu)?);
        let shooting = &config.shooting;
        let converged = residual[0].abs() < shooting.tol_a
            && residual.rows(1, 4).amax() < shooting.tol_elements;
        if config.strategy == Strategy::Feedback || converged {
            // The nonlinear optimality of a free placement, on the exact trajectory.
            let primer = if config.burn_locations == BurnLocations::Free
                && config.strategy == Strategy::Shooting
            {
                Some(PrimerCheck::of_orbit(
                    here,
                    placed.longitudes(),
                    &solution.dv,
                    config,
                )?)
            } else {
                None
            };
            let report = RevolutionReport {
                revolution,
                t_start: here.t,
                commanded: commanded.into(),
                solution,
                shooting_iterations: iterations,
                residual: residual.into(),
                burn_locations: config.burn_locations,
                primer,
            };
            *here = end;
            return Ok(report);
        }
        // The error in units of the tolerances; an iteration that does not halve the best error so
        // far has stalled (at round-off, or on a change too large), rather than being slow.
        let error = (residual[0].abs() / shooting.tol_a)
            .max(residual.rows(1, 4).amax() / shooting.tol_elements);
        if iterations >= shooting.max_iterations {
            return Err(Error::ShootingNotConverged {
                iterations,
                residual_a_m: residual[0].abs(),
                residual_max: residual.rows(1, 4).amax(),
                tol_a_m: shooting.tol_a,
                tol_elements: shooting.tol_elements,
                stop: if error <= 0.5 * best_error {
                    ShootingStop::StillConverging
                } else if error <= 100.0
                    || (residual[0].abs() <= ROUND_OFF_A * target.a()
                        && residual.rows(1, 4).amax() <= ROUND_OFF_ELEMENTS)
                {
                    ShootingStop::RoundOff
                } else {
                    ShootingStop::Stalled
                },
            });
        }
        // Near a degenerate optimum the optimal split can jump between neighbouring burns as de
        // moves, and the fixed-point iteration then cycles between two splits. Once it stalls
        // close to the target, it goes on with the split it has: dv moves along the active burns
        // only (Gauss-Newton on the flown orbit, with B restricted to them). The moves are then
        // tiny against the change, so the certificate stays tight to second order (see
        // `ImpulseProblem::shift_along`); far from the target, re-solving is the only safe step.
        continuing |= error > 0.5 * best_error && error <= CONTINUE_WITHIN;
        best_error = best_error.min(error);
        commanded += residual;
        solution = if continuing {
            placed.shift(&commanded, &residual, &solution)?
        } else {
            placed.solve(&commanded, Some(&solution))?
        };
    }
}
