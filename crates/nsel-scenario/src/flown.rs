//! A plan's executed trajectory, sampled on request through the model it was flown in.
//!
//! A plan keeps its burns, not its trajectory. Its coasts are re-flown from the burns: two-body
//! coasts by exact Kepler propagation ([`nsel_core::kepler::propagate`]), perturbed ones through
//! nsel-sim, the same coast to the same burn longitude from the same state, so the re-flight is
//! the flight itself (the integration is deterministic) and a step handler samples its dense
//! output ([`nsel_sim::propagator::AtTimes`]). A Kepler resampling of a perturbed coast would be
//! another trajectory: it leaves the flown one by kilometres within an orbit at GEO.

use nsel_core::kepler::propagate;
use nsel_core::plan::{HistorySample, Plan, TwoBody};
use nsel_core::{CartesianState, Result};
use nsel_sim::propagator::{AtTimes, PerturbedFlight};

use crate::{Model, Scenario};

/// One coast of a flight: from `state` at plan time `t` (s since the start), whose unwrapped true
/// longitude is `longitude` (rad), to its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coast {
    /// Start, s since the plan's start.
    pub t: f64,
    /// The state there (after the burn that starts the coast).
    pub state: CartesianState,
    /// Its unwrapped true longitude, rad, as the flight counted it.
    pub longitude: f64,
    /// Where the coast ends.
    pub end: CoastEnd,
}

/// The end of a [`Coast`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoastEnd {
    /// At a burn: its time (s since the start) and planned true longitude (rad, unwrapped).
    Burn {
        /// Time of the burn, s since the start.
        t: f64,
        /// Its planned true longitude, rad.
        longitude: f64,
    },
    /// Past the last burn, at this time (s since the start).
    Time(f64),
}

impl Coast {
    /// The time the coast ends, s since the start.
    pub fn end_time(&self) -> f64 {
        match self.end {
            CoastEnd::Burn { t, .. } | CoastEnd::Time(t) => t,
        }
    }
}

/// The coasts of `plan`: one to each burn, from the start or the burn before, and then one of
/// `after_s` >= 0 seconds past the last burn (none for 0).
///
/// # Errors
/// An initial state that is not a bound orbit (impossible for a flown plan).
pub fn coasts(plan: &Plan, after_s: f64) -> Result<Vec<Coast>> {
    let mut out = Vec::with_capacity(plan.burns.len() + 1);
    let mut here = Coast {
        t: 0.0,
        state: plan.initial_state,
        longitude: plan.initial_state.to_nonsingular(plan.mu)?.lambda,
        end: CoastEnd::Time(0.0),
    };
    for burn in &plan.burns {
        out.push(Coast {
            end: CoastEnd::Burn {
                t: burn.t,
                longitude: burn.longitude,
            },
            ..here
        });
        here = Coast {
            t: burn.t,
            state: burn.state_after(),
            longitude: burn.longitude,
            end: CoastEnd::Time(0.0),
        };
    }
    if after_s > 0.0 {
        out.push(Coast {
            end: CoastEnd::Time(here.t + after_s),
            ..here
        });
    }
    Ok(out)
}

/// The model a scenario's plans are flown in, for re-flying their coasts.
#[derive(Debug)]
pub enum Replay {
    /// Exact two-body motion.
    TwoBody(TwoBody),
    /// nsel-sim's perturbed environment from the scenario's epoch.
    Perturbed(PerturbedFlight),
}

impl Replay {
    /// The model of `scenario`'s `[dynamics]`, as [`Scenario::plan`] flies it.
    ///
    /// # Errors
    /// As [`crate::propagate::perturbed_flight`].
    pub fn of(scenario: &Scenario) -> Result<Self> {
        Ok(match scenario.dynamics.model {
            Model::TwoBody => Self::TwoBody(TwoBody {
                mu: scenario.config.mu,
            }),
            Model::Perturbed => Self::Perturbed(crate::propagate::perturbed_flight(scenario)?),
        })
    }

    /// The states on `coast` at the offsets `at` (s from its start, increasing, within
    /// [0, duration]). Offset 0 is the coast's own state; for the perturbed model the coast's
    /// duration is its flown end (at a burn, exactly the burn's `state_before`), and the offsets
    /// inside come from the dense output.
    ///
    /// # Errors
    /// Element conversions, an integration failure, or offsets that are not increasing.
    pub fn states(&self, coast: &Coast, at: &[f64]) -> Result<Vec<CartesianState>> {
        match self {
            Self::TwoBody(model) => {
                let start = coast.state.to_nonsingular(model.mu)?;
                at.iter()
                    .map(|&tau| {
                        if tau == 0.0 {
                            Ok(coast.state)
                        } else {
                            CartesianState::from_nonsingular(
                                &propagate(&start, tau, model.mu)?,
                                model.mu,
                            )
                        }
                    })
                    .collect()
            }
            Self::Perturbed(flight) => perturbed_states(flight, coast, at),
        }
    }
}

fn perturbed_states(
    flight: &PerturbedFlight,
    coast: &Coast,
    at: &[f64],
) -> Result<Vec<CartesianState>> {
    let duration = coast.end_time() - coast.t;
    let inside: Vec<f64> = at
        .iter()
        .filter(|&&tau| tau > 0.0 && tau < duration)
        .map(|&tau| flight.t0_tt_j2000_s + coast.t + tau)
        .collect();
    let mut sampler = AtTimes::new(inside).map_err(|e| nsel_core::Error::Dynamics {
        model: "perturbed",
        message: e.to_string(),
    })?;
    let end = match coast.end {
        CoastEnd::Burn { longitude, .. } => {
            flight
                .coast_to_true_longitude_observed(
                    &coast.state,
                    coast.t,
                    coast.longitude,
                    longitude,
                    &mut sampler,
                )?
                .1
        }
        CoastEnd::Time(_) => {
            flight.coast_observed(&coast.state, coast.t, duration, &mut sampler)?
        }
    };
    let mut inner = sampler.samples.into_iter().map(|s| s.state);
    at.iter()
        .map(|&tau| {
            if tau <= 0.0 {
                Ok(coast.state)
            } else if tau >= duration {
                Ok(end)
            } else {
                inner.next().ok_or(nsel_core::Error::Dynamics {
                    model: "perturbed",
                    message: format!("no flown state at {tau} s into a coast of {duration} s"),
                })
            }
        })
        .collect()
}

/// The osculating element history of `plan` (flown from `scenario`) at the scenario's history
/// step: the start, after every burn, and the times of [`Plan::history_times`] in between, all
/// on the flown trajectory. For a two-body flight it is [`Plan::history`]; for a perturbed one the
/// coasts are re-flown through the model.
///
/// # Errors
/// As [`Plan::history_times`] and [`Replay::states`].
pub fn history(scenario: &Scenario, plan: &Plan) -> Result<Vec<HistorySample>> {
    let step = scenario.config.history_step;
    let replay = Replay::of(scenario)?;
    if let Replay::TwoBody(_) = replay {
        return plan.history(step);
    }
    let times = plan.history_times(step)?;
    let mu = plan.mu;
    let mut out = Vec::with_capacity(1 + times.iter().map(|c| c.len() + 1).sum::<usize>());
    out.push(HistorySample::new(
        &plan.initial_state.to_nonsingular(mu)?,
        0.0,
    )?);
    for ((coast, offsets), burn) in coasts(plan, 0.0)?.iter().zip(&times).zip(&plan.burns) {
        for (tau, s) in offsets.iter().zip(replay.states(coast, offsets)?) {
            out.push(HistorySample::new(&s.to_nonsingular(mu)?, coast.t + tau)?);
        }
        out.push(HistorySample::new(
            &burn.state_after().to_nonsingular(mu)?,
            burn.t,
        )?);
    }
    Ok(out)
}
