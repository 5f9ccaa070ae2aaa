//! One SOCP over the whole remaining horizon (every revolution's burns), flown through the same
//! [`Dynamics`] seam, in two cases:
//! * a phase target: the revolutions are coupled by the phase row of
//!   [`crate::plan::control::phase`] (six rows);
//! * operational limits under which one orbit cannot make the change: one problem over the
//!   remaining revolutions spreads it over them (five rows; see [`crate::plan::plan_with`]).
//!
//! * [`Strategy::Feedback`] re-plans at the start of each revolution over the remaining horizon
//!   (receding horizon) and flies that revolution's burns only.
//! * [`Strategy::Shooting`] iterates the command over the whole horizon, flying every revolution
//!   each time, until the end of the horizon matches the target's five elements (and, with a
//!   phase target, its mean longitude there).
//!
//! Each revolution's report carries the solve that planned it, restricted to its own burns: cost
//! is theirs, and the lower bound is the horizon's certified bound less the cost of the horizon's
//! other burns (what this revolution must cost at least, given those), so each revolution carries
//! the horizon's duality gap.

use alloc::vec::Vec;
use core::ops::ControlFlow;

use nalgebra::{SVector, Vector5};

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

/// The M rows of a horizon problem: the five elements, then (M = 6) the phase.
fn rows<const M: usize>(five: &Vector5<f64>, phase: f64) -> SVector<f64, M> {
    SVector::from_fn(|i, _| if i < PHASE_ROW { five[i] } else { phase })
}

/// target - achieved at `end` over the horizon's rows: (a, xi, eta, zeta, psi), then with a phase
/// target (`l0`, its mean longitude at t = 0) the negated phase error (target minus achieved mean
/// longitude at `end.t`, wrapped to (-pi, pi]).
fn residual<const M: usize>(
    target: &TargetElements,
    l0: Option<f64>,
    end: &Waypoint,
    mu: f64,
) -> Result<SVector<f64, M>> {
    let achieved = unwrapped_elements(end, mu)?;
    let phase = match l0 {
        Some(l0) => {
            let l_target = l0 + target.elements().mean_motion(mu) * end.t;
            wrap_pi(l_target - mean_longitude(&achieved)?)
        }
        None => 0.0,
    };
    Ok(rows(&target.error_from(&achieved), phase))
}

/// Flies the revolutions from `revolutions.len()` to `config.revolutions` towards `target` as one
/// horizon, appending the burns and one report per revolution; `observer` is called after each
/// revolution is reported. With `M = 6`, `l0` is the target's phase (its mean longitude at
/// t = 0, rad); with `M = 5` the phase is free and `l0` is `None`. The first leg of a horizon
/// from the plan's start commands its error plus `warm` (see [`crate::plan::plan_with_warm_start`]).
///
/// # Errors
/// As [`crate::plan::plan_with`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn fly_horizon<const M: usize>(
    here: &mut Waypoint,
    burns: &mut Vec<Burn>,
    revolutions: &mut Vec<RevolutionReport>,
    target: &TargetElements,
    l0: Option<f64>,
    warm: SVector<f64, M>,
    config: &PlanConfig,
    dynamics: &dyn Dynamics,
    observer: &mut dyn FnMut(&RevolutionReport) -> ControlFlow<()>,
) -> Result<()> {
    debug_assert_eq!(M, PHASE_ROW + usize::from(l0.is_some()));
    if config.burn_locations == BurnLocations::Free {
        return Err(Error::Unsupported {
            what: "free burn locations with a phase target (use the grid)",
        });
    }
    let mu = config.mu;
    let negligible = rows::<M>(&config.tolerance.rows(), config.tolerance.elements);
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
        let phase = l0.map_or(0.0, |l0| {
            let l_target = l0 + target.elements().mean_motion(mu) * (here.t + horizon.duration());
            wrap_pi(l_target - horizon.free_mean_longitude)
        });
        let mut commanded = rows::<M>(&target.error_from(&start), phase);
        if first == 0 {
            commanded += warm;
        }
        // Without a phase target, the phase row is dropped.
        let b = horizon.b.rows(0, M).into_owned();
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
            &b,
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
                Ok((end, residual::<M>(target, l0, &end, mu)?, times))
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
/// the horizon's less the cost of its other burns, and never below 0 (a revolution without burns
/// is certified at 0, not a round-off below it; the revolutions' bounds still sum to at most the
/// horizon's).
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
        lower_bound: (solution.lower_bound - (horizon_cost - cost)).max(0.0),
        dual: solution.dual.clone(),
        ..solution.clone()
    }
}
