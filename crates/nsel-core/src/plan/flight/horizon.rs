//! Plans with a phase target: one SOCP over the whole horizon (every revolution's burns, coupled by
//! the phase row of [`crate::plan::control::phase`]), flown through the same [`Dynamics`] seam.
//!
//! * [`Strategy::Feedback`] re-plans at the start of each revolution over the remaining horizon
//!   (receding horizon) and flies that revolution's burns only.
//! * [`Strategy::Shooting`] iterates the six-element command over the whole horizon, flying every
//!   revolution each time, until the end of the horizon matches the target's five elements and its
//!   mean longitude there.
//!
//! Each revolution's report carries the solve that planned it, restricted to its own burns: cost
//! is theirs, and the lower bound is the horizon's certified bound less the cost of the horizon's
//! other burns (what this revolution must cost at least, given those), so each revolution carries
//! the horizon's duality gap.

use alloc::vec::Vec;
use core::ops::ControlFlow;

use nalgebra::{SVector, Vector6};

use crate::kepler::mean_longitude;
use crate::math::wrap_pi;
use crate::plan::control::phase::{PHASE_ROW, horizon_matrix};
use crate::plan::flight::config::{BurnLocations, PlanConfig, Strategy};
use crate::plan::flight::dynamics::Dynamics;
use crate::plan::flight::placement::GridPlacement;
use crate::plan::flight::report::{Burn, RevolutionReport};
use crate::plan::flight::shooting::shoot;
use crate::plan::flight::two_body::{Waypoint, fly};
use crate::plan::flight::{coast, may_coast, unwrapped_elements};
use crate::plan::problem::ImpulseSolution;
use crate::plan::target::TargetElements;
use crate::{Error, Result};

/// target - achieved over the six controlled elements at `end`: (a, xi, eta, zeta, psi), then the
/// negated phase error (target minus achieved mean longitude at `end.t`, wrapped to (-pi, pi]).
fn residual6(target: &TargetElements, l0: f64, end: &Waypoint, mu: f64) -> Result<Vector6<f64>> {
    let achieved = unwrapped_elements(end, mu)?;
    let five = target.error_from(&achieved);
    let l_target = l0 + target.elements().mean_motion(mu) * end.t;
    let phase = wrap_pi(l_target - mean_longitude(&achieved)?);
    Ok(Vector6::new(
        five[0], five[1], five[2], five[3], five[4], phase,
    ))
}

/// Flies `config.revolutions` revolutions towards `target`, whose phase is `l0` (its mean
/// longitude at t = 0, rad), appending the burns and one report per revolution; `observer` is
/// called after each revolution is reported.
///
/// # Errors
/// As [`crate::plan::plan_with`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn fly_horizon(
    here: &mut Waypoint,
    burns: &mut Vec<Burn>,
    revolutions: &mut Vec<RevolutionReport>,
    target: &TargetElements,
    l0: f64,
    config: &PlanConfig,
    dynamics: &dyn Dynamics,
    observer: &mut dyn FnMut(&RevolutionReport) -> ControlFlow<()>,
) -> Result<()> {
    if config.burn_locations == BurnLocations::Free {
        return Err(Error::Unsupported {
            what: "free burn locations with a phase target (use the grid)",
        });
    }
    let mu = config.mu;
    let five = config.tolerance.rows();
    let negligible = SVector::<f64, 6>::from_fn(|i, _| {
        if i < PHASE_ROW {
            five[i]
        } else {
            config.tolerance.elements
        }
    });
    let mut leg = Vec::new();
    // The waypoint at the end of each revolution of the leg flown last.
    let mut ends: Vec<Waypoint> = Vec::new();
    while revolutions.len() < config.revolutions {
        let first = revolutions.len();
        let remaining = config.revolutions - first;
        let flown = match config.strategy {
            Strategy::Feedback => 1,
            Strategy::Shooting => remaining,
        };
        // As in a correction orbit: plan on the estimate; shooting predicts from it with the burns as
        // commanded when the model does not execute them so, then flies the accepted plan on the
        // truth.
        let estimate = Waypoint {
            state: dynamics.estimate(first, &here.state)?,
            ..*here
        };
        let predicting = config.strategy == Strategy::Shooting && !dynamics.executes_as_planned();
        let from = if predicting { estimate } else { *here };
        let start = unwrapped_elements(&estimate, mu)?;
        let horizon = horizon_matrix(&start, config.burn_spacing, remaining, mu)?;
        let per_orbit = horizon.longitudes.len() / remaining;
        let mut commanded = Vector6::zeros();
        commanded
            .fixed_rows_mut::<5>(0)
            .copy_from(&target.error_from(&start));
        let l_target = l0 + target.elements().mean_motion(mu) * (here.t + horizon.duration());
        commanded[PHASE_ROW] = wrap_pi(l_target - horizon.free_mean_longitude);
        // Flies the first `flown` revolutions of the horizon from `from`, keeping each one's end.
        let fly_leg = |from: &Waypoint,
                       dv: &[[f64; 3]],
                       as_commanded: bool,
                       leg: &mut Vec<Burn>,
                       ends: &mut Vec<Waypoint>|
         -> Result<Waypoint> {
            leg.clear();
            ends.clear();
            let mut end = *from;
            for k in 0..flown {
                let slots = k * per_orbit..(k + 1) * per_orbit;
                end = fly(
                    &end,
                    first + k,
                    &horizon.longitudes[slots.clone()],
                    &dv[slots],
                    dynamics,
                    mu,
                    config.min_radius,
                    leg,
                    as_commanded,
                )?;
                ends.push(end);
            }
            Ok(end)
        };
        let shot = GridPlacement::new(
            config,
            &horizon.b,
            horizon.longitudes.clone(),
            &horizon.times,
            here.t,
            &commanded,
            negligible,
        )
        .and_then(|mut placed| {
            shoot(&mut placed, commanded, config, target.a(), |_, dv| {
                let end = fly_leg(&from, dv, predicting, &mut leg, &mut ends)?;
                let times = leg.iter().map(|b| b.t).collect();
                Ok((end, residual6(target, l0, &end, mu)?, times))
            })
        });
        // A receding horizon whose time windows close what it needs flies its first revolution
        // without burns, as a correction orbit does.
        let shot = match shot {
            Err(e)
                if config.strategy == Strategy::Feedback
                    && may_coast(&e, first, config, revolutions) =>
            {
                let report = coast(here, &mut leg, first, target, config, dynamics)?;
                burns.append(&mut leg);
                if observer(&report).is_break() {
                    return Err(Error::Interrupted { revolution: first });
                }
                revolutions.push(report);
                continue;
            }
            other => other?,
        };
        let end = if predicting {
            fly_leg(here, &shot.solution.dv, false, &mut leg, &mut ends)?
        } else {
            shot.end
        };
        let horizon_cost = shot.solution.cost;
        let mut t_start = here.t;
        for (k, end) in ends.iter().enumerate() {
            let slots = k * per_orbit..(k + 1) * per_orbit;
            let report = RevolutionReport {
                revolution: first + k,
                t_start,
                commanded: core::array::from_fn(|i| shot.commanded[i]),
                solution: restricted(&shot.solution, slots, horizon_cost),
                shooting_iterations: shot.iterations,
                residual: target.error_from(&unwrapped_elements(end, mu)?).into(),
                burn_locations: config.burn_locations,
                primer: None,
            };
            t_start = end.t;
            if observer(&report).is_break() {
                return Err(Error::Interrupted {
                    revolution: report.revolution,
                });
            }
            revolutions.push(report);
        }
        burns.append(&mut leg);
        *here = end;
    }
    Ok(())
}

/// The horizon's solution restricted to the burns in `slots`: their dv and cost, and as lower bound
/// the horizon's less the cost of its other burns.
fn restricted(
    solution: &ImpulseSolution,
    slots: core::ops::Range<usize>,
    horizon_cost: f64,
) -> ImpulseSolution {
    let dv: Vec<[f64; 3]> = solution.dv[slots].to_vec();
    let cost: f64 = dv
        .iter()
        .map(|d| crate::math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))
        .sum();
    ImpulseSolution {
        dv,
        cost,
        lower_bound: solution.lower_bound - (horizon_cost - cost),
        dual: solution.dual.clone(),
        ..solution.clone()
    }
}
