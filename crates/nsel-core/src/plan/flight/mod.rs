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
mod horizon;
mod placement;
mod primer;
mod report;
mod shooting;
mod two_body;

use alloc::vec::Vec;
use core::ops::ControlFlow;

pub use config::{
    BurnLocations, EARTH_RADIUS, MAX_BURNS, MAX_SHOOTING_ITERATIONS, PlanConfig, ShootingOptions,
    Strategy, TargetTolerance,
};
pub use dynamics::{CoastVisit, Dynamics, TwoBody};
pub use primer::PrimerCheck;
pub use report::{Burn, ElementErrors, HistorySample, MAX_HISTORY_SAMPLES, Plan, RevolutionReport};
use two_body::{Waypoint, fly, require_perigee};

use crate::math::wrap_pi;
use crate::plan::target::TargetElements;
use crate::{CartesianState, Error, Result};
use nalgebra::{SVector, Vector5};
use placement::orbit_placement;
use shooting::shoot;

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
    plan_with_warm_start(initial, target, config, dynamics, [0.0; 6], observer)
}

/// As [`plan_with`], with the first solve commanding `target - start + warm_start` over
/// (a \[m\], xi, eta, zeta, psi, l \[rad\]) instead of `target - start`: the first correction
/// orbit's, or with a target with a mean longitude the first solve of its horizon, whose phase
/// row takes the sixth entry (ignored without a phase target). For a plan from the state of an
/// earlier one to a nearby target: the earlier plan's converged command minus its own first error
/// ([`RevolutionReport::commanded`] minus [`TargetElements::error_from`] the start) is what the
/// dynamics add over the orbit (the perturbations, the nonlinearity of the burns), so shooting
/// starts next to its answer and needs fewer flights. The iteration and its stopping rule are
/// those of [`plan_with`] (zero is [`plan_with`] exactly). The later orbits start from their own
/// error.
///
/// # Errors
/// As [`plan_with`].
pub fn plan_with_warm_start(
    initial: &CartesianState,
    target: &TargetElements,
    config: &PlanConfig,
    dynamics: &dyn Dynamics,
    warm_start: [f64; 6],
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
    if let Some(l0) = target.mean_longitude() {
        horizon::fly_horizon::<6>(
            &mut here,
            &mut burns,
            &mut revolutions,
            target,
            Some(l0),
            SVector::from(warm_start),
            config,
            dynamics,
            observer,
        )
        .map_err(|e| e.with_horizon(config.revolutions))?;
    }
    while revolutions.len() < config.revolutions {
        let revolution = revolutions.len();
        let remaining = config.revolutions - revolution;
        let warm = if revolution == 0 {
            Vector5::from_fn(|i, _| warm_start[i])
        } else {
            Vector5::zeros()
        };
        let report = match correction_orbit(
            &mut here, &mut leg, revolution, target, config, dynamics, warm,
        ) {
            Ok(report) => report,
            // The limits make this orbit infeasible: one problem over the remaining revolutions
            // spreads the change over them (and is infeasible only if no spread can make it).
            Err(Error::Limited { .. }) if remaining > 1 => {
                horizon::fly_horizon::<5>(
                    &mut here,
                    &mut burns,
                    &mut revolutions,
                    target,
                    None,
                    SVector::zeros(),
                    config,
                    dynamics,
                    observer,
                )
                .map_err(|e| e.with_horizon(remaining))?;
                continue;
            }
            // The time windows close the last revolution's burns after earlier ones burned: it
            // is flown without burns.
            Err(e) if may_coast(&e, revolution, config, &revolutions) => {
                coast(&mut here, &mut leg, revolution, target, config, dynamics)?
            }
            Err(e) => return Err(e.with_horizon(1)),
        };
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
pub(crate) fn unwrapped_elements(here: &Waypoint, mu: f64) -> Result<crate::NonsingularElements> {
    let osculating = here.state.to_nonsingular(mu)?;
    Ok(osculating.with_lambda(here.longitude + wrap_pi(osculating.lambda - here.longitude)))
}

/// Whether a revolution whose plan failed with `error` is flown without burns instead: when the
/// time windows (`windows_utc`) leave its burns unable to make the change, and a later revolution
/// may still make it or an earlier one has burned. Otherwise (the windows leave no burn in the whole
/// plan) the error stands.
pub(crate) fn may_coast(
    error: &Error,
    revolution: usize,
    config: &PlanConfig,
    flown: &[RevolutionReport],
) -> bool {
    matches!(
        error,
        Error::Limited {
            limit: "windows_utc",
            evidence: crate::LimitEvidence::Range { .. },
            ..
        }
    ) && (revolution + 1 < config.revolutions || flown.iter().any(|r| r.solution.cost > 0.0))
}

/// Flies one revolution from `here` without burns (the slots of the grid, all at zero dv), leaves
/// them in `leg` and moves `here` to its end: a revolution the time windows close. Its report
/// commands nothing and carries the zero solution.
pub(crate) fn coast(
    here: &mut Waypoint,
    leg: &mut Vec<Burn>,
    revolution: usize,
    target: &TargetElements,
    config: &PlanConfig,
    dynamics: &dyn Dynamics,
) -> Result<RevolutionReport> {
    let mu = config.mu;
    let lambda0 = unwrapped_elements(here, mu)?.lambda;
    let longitudes = crate::plan::control::burn_longitudes(lambda0, config.burn_spacing)?;
    let solution =
        crate::plan::ImpulseSolution::zero(longitudes.len(), 5, crate::plan::RowSet::EMPTY);
    leg.clear();
    let end = fly(
        here,
        revolution,
        &longitudes,
        &solution.dv,
        dynamics,
        mu,
        config.min_radius,
        leg,
        false,
    )?;
    let report = RevolutionReport {
        revolution,
        t_start: here.t,
        commanded: [0.0; 5],
        solution,
        shooting_iterations: 0,
        residual: target.error_from(&unwrapped_elements(&end, mu)?).into(),
        burn_locations: config.burn_locations,
        primer: None,
    };
    *here = end;
    Ok(report)
}

/// Plans one orbit from `here` with the configured strategy, its first command `warm` off the
/// error, flies it, leaves its burns in `leg` and moves `here` to the end of the orbit.
fn correction_orbit(
    here: &mut Waypoint,
    leg: &mut Vec<Burn>,
    revolution: usize,
    target: &TargetElements,
    config: &PlanConfig,
    dynamics: &dyn Dynamics,
    warm: nalgebra::Vector5<f64>,
) -> Result<RevolutionReport> {
    let mu = config.mu;
    // The planner sees the estimate (the true state unless navigation errors are modelled).
    // Feedback flies its one solve on the true trajectory; shooting iterates on predictions from
    // the estimate with the burns as commanded, then flies the accepted plan on the truth (the same
    // flight when the model executes as planned).
    let estimate = Waypoint {
        state: dynamics.estimate(revolution, &here.state)?,
        ..*here
    };
    let predicting = config.strategy == Strategy::Shooting && !dynamics.executes_as_planned();
    let from = if predicting { &estimate } else { &*here };
    let start = unwrapped_elements(&estimate, mu)?;
    let commanded = target.error_from(&start) + warm;
    let mut placed = orbit_placement(config, &start, estimate.t, &commanded)?;
    let fly_orbit = |from: &Waypoint,
                     longitudes: &[f64],
                     dv: &[[f64; 3]],
                     as_commanded: bool,
                     leg: &mut Vec<Burn>|
     -> Result<(Waypoint, nalgebra::Vector5<f64>)> {
        leg.clear();
        let end = fly(
            from,
            revolution,
            longitudes,
            dv,
            dynamics,
            mu,
            config.min_radius,
            leg,
            as_commanded,
        )?;
        Ok((end, target.error_from(&end.state.to_nonsingular(mu)?)))
    };
    let shot = shoot(
        &mut *placed,
        commanded,
        config,
        target.a(),
        |longitudes, dv| {
            let (end, residual) = fly_orbit(from, longitudes, dv, predicting, leg)?;
            Ok((end, residual, leg.iter().map(|b| b.t).collect()))
        },
    )?;
    let (end, residual) = if predicting {
        fly_orbit(here, placed.longitudes(), &shot.solution.dv, false, leg)?
    } else {
        (shot.end, shot.residual)
    };
    // The nonlinear optimality of a free placement, on the exact trajectory.
    let primer =
        if config.burn_locations == BurnLocations::Free && config.strategy == Strategy::Shooting {
            Some(PrimerCheck::of_orbit(
                here,
                placed.longitudes(),
                &shot.solution.dv,
                config,
            )?)
        } else {
            None
        };
    let report = RevolutionReport {
        revolution,
        t_start: here.t,
        commanded: shot.commanded.into(),
        solution: shot.solution,
        shooting_iterations: shot.iterations,
        residual: residual.into(),
        burn_locations: config.burn_locations,
        primer,
    };
    *here = end;
    Ok(report)
}
