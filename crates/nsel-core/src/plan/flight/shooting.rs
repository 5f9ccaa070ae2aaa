//! The command iteration shared by every leg a plan flies: one solve for feedback; for shooting, a
//! fixed-point iteration on the commanded change, `de_cmd <- de_cmd + (target - achieved)`, flying
//! the burns on the exact trajectory each time until the achieved elements match the target. It
//! is generic over the rows of B: the five elements of one correction orbit, or the six of a
//! horizon with its phase row.

use alloc::vec::Vec;

use nalgebra::SVector;

use crate::plan::flight::config::{PlanConfig, Strategy};
use crate::plan::flight::placement::Placement;
use crate::plan::flight::two_body::Waypoint;
use crate::plan::problem::ImpulseSolution;
use crate::{Error, Result, ShootingStop};

/// Relative error in a, and absolute error in the other rows, within the round-off of an orbit
/// flown through Cartesian states (a few hundred epsilons).
const ROUND_OFF_A: f64 = 1e-13;
const ROUND_OFF_ELEMENTS: f64 = 1e-13;

/// The shooting error (in units of its tolerances) within which a stalled iteration continues
/// along its active burns instead of re-solving.
const CONTINUE_WITHIN: f64 = 1e6;

/// The accepted iterate of a leg.
pub(crate) struct Shot<const M: usize> {
    /// The solution that was flown.
    pub solution: ImpulseSolution,
    /// The command it was solved for.
    pub commanded: SVector<f64, M>,
    /// Solves performed.
    pub iterations: usize,
    /// target - achieved at the end of the leg (row 0 a in m, then the other rows).
    pub residual: SVector<f64, M>,
    /// Where the leg ends.
    pub end: Waypoint,
}

/// Solves `min sum ||dv_j|| s.t. B dv = commanded` with `placed` (the leg's burns, under the
/// plan's limits) and flies it with `fly` (given the burns' longitudes and dv), which returns
/// where the leg ends, its residual and the times its slots were flown at (s since the plan's
/// start); with [`Strategy::Shooting`], iterates until row 0 is within `tol_a` and the others
/// within `tol_elements`. `target_a` (m) scales the round-off test.
///
/// The time windows hold at the flown times: after each flight, the slots flown outside them are
/// closed ([`Placement::retime`]), and a plan that burned in one is solved again for the same
/// command and flown again, in feedback too. Slots only close, so this ends (at worst with
/// [`Error::Limited`] naming `windows_utc`).
///
/// # Errors
/// The errors of the solver and of `fly`; [`Error::ShootingNotConverged`] at the iteration cap.
pub(crate) fn shoot<const M: usize>(
    placed: &mut dyn Placement<M>,
    mut commanded: SVector<f64, M>,
    config: &PlanConfig,
    target_a: f64,
    mut fly: impl FnMut(&[f64], &[[f64; 3]]) -> Result<(Waypoint, SVector<f64, M>, Vec<f64>)>,
) -> Result<Shot<M>> {
    let mut iterations = 0;
    let mut best_error = f64::INFINITY;
    let mut continuing = false;
    let mut solution = placed.solve(&commanded, None)?;
    loop {
        iterations += 1;
        let (end, residual, times) = fly(placed.longitudes(), &solution.dv)?;
        if placed.retime(&times, &solution.dv, &commanded)? {
            solution = placed.solve(&commanded, Some(&solution))?;
            continue;
        }
        let shooting = &config.shooting;
        let others = residual.rows(1, M - 1).amax();
        let converged = residual[0].abs() < shooting.tol_a && others < shooting.tol_elements;
        if config.strategy == Strategy::Feedback || converged {
            return Ok(Shot {
                solution,
                commanded,
                iterations,
                residual,
                end,
            });
        }
        // The error in units of the tolerances; an iteration that does not halve the best error so
        // far has stalled (at round-off, or on a change too large), rather than being slow.
        let error = (residual[0].abs() / shooting.tol_a).max(others / shooting.tol_elements);
        if iterations >= shooting.max_iterations {
            return Err(Error::ShootingNotConverged {
                iterations,
                residual_a_m: residual[0].abs(),
                residual_max: others,
                tol_a_m: shooting.tol_a,
                tol_elements: shooting.tol_elements,
                stop: if error <= 0.5 * best_error {
                    ShootingStop::StillConverging
                } else if error <= 100.0
                    || (residual[0].abs() <= ROUND_OFF_A * target_a && others <= ROUND_OFF_ELEMENTS)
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
