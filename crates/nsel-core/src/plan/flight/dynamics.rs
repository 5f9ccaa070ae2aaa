//! The execution seam: how a coast between burns is flown. The flight loop calls a
//! [`Dynamics`] and never asks which one it is; [`TwoBody`] (exact Kepler motion, no_std) is the
//! planner's own model, and nsel-sim implements the perturbed one.

use core::ops::ControlFlow;

use crate::frames::{FrameVector, Hill};
use crate::kepler::{LongitudeCoast, propagate_to_true_longitude};
use crate::math::wrap_two_pi;
use crate::{CartesianState, Result};

/// What [`Dynamics::coast_through_true_longitudes`] calls at each longitude with the time and the
/// state there: `Continue` when the state is left as it is (a burn that changes nothing), so the
/// coast goes on from it; `Break` when the coast ends there.
pub type CoastVisit<'a> = dyn FnMut(f64, &CartesianState) -> Result<ControlFlow<()>> + 'a;

/// An execution model: coasts an inertial state to a true longitude.
///
/// Time `t` is in seconds since the start of the plan (t = 0); an implementation that needs an
/// absolute time (the Sun, the Moon, the Earth's rotation) holds the epoch of t = 0 itself.
pub trait Dynamics: Send + Sync {
    /// A short name for reports ("two-body", "perturbed").
    fn name(&self) -> &'static str;

    /// Coasts `state`, at time `t` (s since the plan's start), until its osculating true
    /// longitude (lambda = f + argp + raan) reaches `lambda_target` (rad, unwrapped), and returns
    /// the time (s since the plan's start) and the state there. `lambda_start` is the unwrapped
    /// longitude the flight assigns to `state` (equal to its osculating longitude modulo 2 pi,
    /// up to the change an out-of-plane burn makes); it fixes the branch for models that count
    /// the wraps along the way.
    ///
    /// Units: m, m/s, s, rad.
    ///
    /// # Errors
    /// A state that is not a bound orbit; [`crate::Error::Dynamics`] for a failure of the model
    /// (an integration failure, the longitude not reached within its coast limit).
    fn coast_to_true_longitude(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambda_target: f64,
    ) -> Result<(f64, CartesianState)>;

    /// Coasts as [`Dynamics::coast_to_true_longitude`] from `state` (at time `t` and unwrapped
    /// longitude `lambda_start`) to each of the increasing longitudes `lambdas` in turn, calling
    /// `visit` at each with the time and the state there, until a visit breaks or the last
    /// longitude is visited. A longitude equal to the one reached is visited there, without a
    /// coast. Each visit that continues leaves the state as it is, so the whole call is one coast
    /// on one trajectory: the flight calls it from one burn that changes the state to the next
    /// and visits the slots in between (burns of zero, or below the state's rounding) on the way.
    ///
    /// The default coasts from longitude to longitude with
    /// [`Dynamics::coast_to_true_longitude`]; [`TwoBody`] carries the orbit across them.
    ///
    /// # Errors
    /// As [`Dynamics::coast_to_true_longitude`], and the errors of `visit`.
    fn coast_through_true_longitudes(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambdas: &[f64],
        visit: &mut CoastVisit<'_>,
    ) -> Result<()> {
        coast_through(
            state,
            t,
            lambda_start,
            lambdas,
            visit,
            |state, t, from, to| self.coast_to_true_longitude(state, t, from, to),
        )
    }

    /// The velocity change the spacecraft receives for burn `index` (from 1) of correction orbit
    /// `revolution` commanded as `commanded` (local radial / in-track / cross-track frame, m/s).
    /// The default is the exact impulse; [`crate::plan::dispersion::Dispersed`] adds execution
    /// errors.
    fn execute_burn(
        &self,
        revolution: usize,
        index: usize,
        commanded: FrameVector<Hill>,
    ) -> FrameVector<Hill> {
        let _ = (revolution, index);
        commanded
    }

    /// The state the planner sees at the start of correction orbit `revolution` when the flown
    /// (true) state is `truth`. The default is the true state (perfect navigation).
    ///
    /// # Errors
    /// A state the navigation model cannot handle.
    fn estimate(&self, revolution: usize, truth: &CartesianState) -> Result<CartesianState> {
        let _ = revolution;
        Ok(*truth)
    }

    /// Whether a plan flown through this model is exactly the flight the planner predicts from
    /// its estimate with the burns as commanded (true unless navigation or execution errors are
    /// modelled). Shooting then takes its last prediction as the flight instead of flying again.
    fn executes_as_planned(&self) -> bool {
        true
    }
}

/// Exact two-body (Kepler) motion with gravitational parameter `mu` (m^3/s^2): the model the
/// planner linearises, and the default execution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBody {
    /// Gravitational parameter, m^3/s^2.
    pub mu: f64,
}

impl Dynamics for TwoBody {
    fn name(&self) -> &'static str {
        "two-body"
    }

    /// Exact: the state's elements with the longitude moved to `lambda_target` (Eq 95), after the
    /// time of flight of Kepler's equation. `lambda_start` is not needed.
    fn coast_to_true_longitude(
        &self,
        state: &CartesianState,
        t: f64,
        _lambda_start: f64,
        lambda_target: f64,
    ) -> Result<(f64, CartesianState)> {
        let current = state.to_nonsingular(self.mu)?;
        let (dt, at) = propagate_to_true_longitude(&current, lambda_target, self.mu)?;
        Ok((t + dt, CartesianState::from_nonsingular(&at, self.mu)?))
    }

    /// One conversion to elements for the whole coast: the state at each longitude is the same
    /// elements there, and the time steps from longitude to longitude by Kepler's equation. Only
    /// the round-off differs from coasting slot to slot (which converts the state back to
    /// elements at each).
    fn coast_through_true_longitudes(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambdas: &[f64],
        visit: &mut CoastVisit<'_>,
    ) -> Result<()> {
        let elements = state.to_nonsingular(self.mu)?;
        let mut kepler = LongitudeCoast::new(&elements, self.mu)?;
        coast_through(state, t, lambda_start, lambdas, visit, |_, t, _, lambda| {
            let at = elements.with_lambda(wrap_two_pi(lambda));
            Ok((
                t + kepler.advance_to(lambda)?,
                CartesianState::from_nonsingular(&at, self.mu)?,
            ))
        })
    }
}

/// The loop of [`Dynamics::coast_through_true_longitudes`], with `coast(state, t, from, to)` the
/// step from the state at longitude `from` (and time `t`) to longitude `to`.
fn coast_through(
    state: &CartesianState,
    t: f64,
    lambda_start: f64,
    lambdas: &[f64],
    visit: &mut CoastVisit<'_>,
    mut coast: impl FnMut(&CartesianState, f64, f64, f64) -> Result<(f64, CartesianState)>,
) -> Result<()> {
    let (mut t, mut state, mut longitude) = (t, *state, lambda_start);
    for &lambda in lambdas {
        if lambda != longitude {
            (t, state) = coast(&state, t, longitude, lambda)?;
            longitude = lambda;
        }
        if visit(t, &state)?.is_break() {
            break;
        }
    }
    Ok(())
}
