//! The core's execution seam ([`nsel_core::plan::Dynamics`]) for the perturbed propagator, so the
//! planner's feedback and shooting loops fly through the real environment unchanged.

use nsel_core::CartesianState;
use nsel_core::plan::Dynamics;

use super::{NoHandler, Perturbed, StepHandler};
use crate::{Error, wrap_pi};

/// A [`Perturbed`] propagator with the epoch of the plan's start, flying a plan through the
/// perturbed environment: plan time t (s since the start) is `t0_tt_j2000_s + t` in TT seconds
/// since J2000.
#[derive(Debug)]
pub struct PerturbedFlight {
    /// The propagator.
    pub propagator: Perturbed,
    /// The plan's start (t = 0), TT seconds since J2000.0.
    pub t0_tt_j2000_s: f64,
}

impl PerturbedFlight {
    /// The flight of plans that start at `t0_tt_j2000_s` (TT s since J2000) through `propagator`.
    pub fn new(propagator: Perturbed, t0_tt_j2000_s: f64) -> Self {
        Self {
            propagator,
            t0_tt_j2000_s,
        }
    }

    /// The GM of the propagator's central term, m^3/s^2 (the planner should use the same one).
    pub fn mu(&self) -> f64 {
        self.propagator.mu
    }

    /// The coast of [`Dynamics::coast_to_true_longitude`] (plan time `t`, s since the start), with
    /// every step handed to `handler` (absolute times, TT s since J2000). Deterministic: the same
    /// inputs fly the same steps to the same end, so re-flying a plan's coast from its burns
    /// reproduces the flown trajectory exactly, and a step handler samples it from the dense
    /// output.
    ///
    /// # Errors
    /// As [`Dynamics::coast_to_true_longitude`].
    pub fn coast_to_true_longitude_observed(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambda_target: f64,
        handler: &mut dyn StepHandler,
    ) -> nsel_core::Result<(f64, CartesianState)> {
        let osculating = state.to_nonsingular(self.propagator.mu)?.lambda;
        let start = lambda_start + wrap_pi(osculating - lambda_start);
        let (t_end, s) = self
            .propagator
            .coast_to_true_longitude(
                state,
                self.t0_tt_j2000_s + t,
                start,
                lambda_target.max(start),
                handler,
            )
            .map_err(to_core)?;
        Ok((t_end - self.t0_tt_j2000_s, s))
    }

    /// Coasts `state` from plan time `t` (s since the start) for `dt_s` seconds
    /// ([`Perturbed::coast`]), handing every step to `handler`.
    ///
    /// # Errors
    /// As [`Perturbed::coast`], as core errors.
    pub fn coast_observed(
        &self,
        state: &CartesianState,
        t: f64,
        dt_s: f64,
        handler: &mut dyn StepHandler,
    ) -> nsel_core::Result<CartesianState> {
        self.propagator
            .coast(state, self.t0_tt_j2000_s + t, dt_s, handler)
            .map_err(to_core)
    }
}

/// A sim error as a core error: element conversions stay what they were, the rest become
/// [`nsel_core::Error::Dynamics`] with their message (and its sources).
fn to_core(error: Error) -> nsel_core::Error {
    if let Error::Core { source } = error {
        return source;
    }
    let mut message = error.to_string();
    let mut cause = std::error::Error::source(&error);
    while let Some(c) = cause {
        message.push_str(": ");
        message.push_str(&c.to_string());
        cause = c.source();
    }
    nsel_core::Error::Dynamics {
        model: "perturbed",
        message,
    }
}

impl Dynamics for PerturbedFlight {
    fn name(&self) -> &'static str {
        "perturbed"
    }

    /// The perturbed coast ([`Perturbed::coast_to_true_longitude`]), from `t0_tt_j2000_s + t`.
    /// The start longitude is taken as the state's osculating longitude on the branch of
    /// `lambda_start` (an out-of-plane burn moves it slightly off the planned longitude); a target
    /// behind that start by round-off is a coast of zero length.
    fn coast_to_true_longitude(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambda_target: f64,
    ) -> nsel_core::Result<(f64, CartesianState)> {
        self.coast_to_true_longitude_observed(state, t, lambda_start, lambda_target, &mut NoHandler)
    }
}
