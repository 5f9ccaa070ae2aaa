//! Execution of a planned orbit through a [`Dynamics`]: coast to each burn's true longitude
//! (Eq 95) of the orbit actually being flown, rotate dv from the local frame to inertial, add it,
//! go on. The loop is the same whatever the model.

use alloc::vec::Vec;
use core::ops::ControlFlow;

use crate::frames::{FrameVector, Hill, HillFrame};
use crate::plan::flight::dynamics::Dynamics;
use crate::plan::flight::report::Burn;
use crate::{CartesianState, Error, NonsingularElements, Result};

/// Where a flight stands: the state, its time since the start, and its true longitude unwrapped
/// (so that burn longitudes increase across orbits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Waypoint {
    pub state: CartesianState,
    pub t: f64,
    pub longitude: f64,
}

/// Flies burns `dv` (local frame) at true longitudes `longitudes` from `start` through `dynamics`,
/// appending the burns
/// to `burns` (which the caller clears between tries), and returns where the orbit ends. Each burn
/// is executed as `dynamics` executes it ([`Dynamics::execute_burn`]), or exactly as commanded
/// when `as_commanded` (a shooting prediction).
///
/// The optimum burns at a few slots of the grid and leaves the others at zero or at a solver
/// residue far below the rounding of the velocity, so most slots leave the state as it is. Each
/// coast therefore runs from one burn that changes the state to the next
/// ([`Dynamics::coast_through_true_longitudes`]), visiting the slots in between on the way (every
/// slot is still reported, at its time and state). Only a burn that changes the state has its
/// orbit converted to elements and checked, and the first slot if it does not: under two-body
/// motion, every orbit that checking after each slot would check.
///
/// # Errors
/// [`Error::Escaped`] when a burn leaves the elliptic regime; [`Error::SubSurface`] when an orbit
/// after a burn has its perigee below `min_radius`; the errors of `dynamics`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn fly(
    start: &Waypoint,
    revolution: usize,
    longitudes: &[f64],
    dv: &[[f64; 3]],
    dynamics: &dyn Dynamics,
    mu: f64,
    min_radius: f64,
    burns: &mut Vec<Burn>,
    as_commanded: bool,
) -> Result<Waypoint> {
    let slots = longitudes.len().min(dv.len());
    let mut here = *start;
    let mut flown = 0;
    let mut checked = false;
    while flown < slots {
        let from = here;
        let before_coast = flown;
        let mut visit = |t: f64, before: &CartesianState| -> Result<ControlFlow<()>> {
            let j = flown;
            let d = dv[j];
            let commanded_local = FrameVector::<Hill>::new(d[0], d[1], d[2]);
            let dv_local = if as_commanded {
                commanded_local
            } else {
                dynamics.execute_burn(revolution, j + 1, commanded_local)
            };
            let dv_inertial = HillFrame::of(before)?.to_inertial(dv_local);
            let after = before.with_impulse(dv_inertial);
            // Bit for bit, so that going on from `before` is going on from `after`.
            let unchanged = after
                .v
                .iter()
                .zip(&before.v)
                .all(|(a, b)| a.to_bits() == b.to_bits());
            if !(unchanged && checked) {
                let current = after
                    .to_nonsingular(mu)
                    .map_err(|_| Error::Escaped { revolution })?;
                require_perigee(&current, min_radius, "flown orbit", Some(revolution))?;
                checked = true;
            }
            here = Waypoint {
                state: after,
                t,
                longitude: longitudes[j],
            };
            burns.push(Burn {
                revolution,
                index: j + 1,
                longitude: here.longitude,
                t,
                commanded_local,
                dv_local,
                dv_inertial,
                state_before: *before,
            });
            flown += 1;
            Ok(if unchanged {
                ControlFlow::Continue(())
            } else {
                ControlFlow::Break(())
            })
        };
        dynamics.coast_through_true_longitudes(
            &from.state,
            from.t,
            from.longitude,
            &longitudes[before_coast..slots],
            &mut visit,
        )?;
        if flown == before_coast {
            return Err(Error::Dynamics {
                model: dynamics.name(),
                message: "a coast through the burn longitudes visited none of them".into(),
            });
        }
    }
    Ok(here)
}

/// Checks that the perigee radius a (1 - e) of `n` is at least `min_radius`.
///
/// # Errors
/// [`Error::SubSurface`] naming `what` (and the revolution, for a flown orbit).
pub(crate) fn require_perigee(
    n: &NonsingularElements,
    min_radius: f64,
    what: &'static str,
    revolution: Option<usize>,
) -> Result<()> {
    let e = crate::math::hypot(n.xi, n.eta);
    let perigee = n.a * (1.0 - e);
    if perigee < min_radius {
        return Err(Error::SubSurface {
            what,
            revolution,
            perigee_radius_m: perigee,
            min_radius_m: min_radius,
        });
    }
    Ok(())
}
