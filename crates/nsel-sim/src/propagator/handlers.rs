//! Step handlers: what a coast hands over at each accepted step, and a fixed-grid sampler.

use nsel_core::CartesianState;

use super::to_state;
use crate::integrator::DenseStep;
use crate::{Error, Result};

/// One accepted step as a step handler sees it: absolute times (s of TT since J2000) and
/// interpolated states. The last step of a coast is cut at the coast's end (the stop time or the
/// event), so the steps handed over tile the coast exactly.
#[derive(Debug, Clone, Copy)]
pub struct StepInterpolator<'a> {
    pub(super) t_ref: f64,
    pub(super) step: &'a DenseStep<6>,
    pub(super) t_end: f64,
}

impl StepInterpolator<'_> {
    /// Start of the step, s of TT since J2000.
    pub fn t_start(&self) -> f64 {
        self.t_ref + self.step.t0
    }

    /// End of the step, s of TT since J2000.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// The interpolated EME2000 state at `t_tt_j2000_s`, which should lie in the step.
    pub fn state_at(&self, t_tt_j2000_s: f64) -> CartesianState {
        to_state(&self.step.interpolate(t_tt_j2000_s - self.t_ref))
    }
}

/// Receives each accepted step of a coast (Orekit's `OrekitStepHandler` idea).
pub trait StepHandler {
    /// Called once per accepted step, in time order.
    fn handle_step(&mut self, step: &StepInterpolator<'_>);
}

/// A handler that ignores the steps.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoHandler;

impl StepHandler for NoHandler {
    fn handle_step(&mut self, _step: &StepInterpolator<'_>) {}
}

/// One sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s of TT since J2000.
    pub t_tt_j2000_s: f64,
    /// EME2000 state.
    pub state: CartesianState,
}

/// A step handler that samples the dense output on a fixed grid `t_first + k dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    next: f64,
    dt: f64,
    /// The samples so far.
    pub samples: Vec<Sample>,
}

impl Sampler {
    /// Samples every `dt_s` seconds from `t_first_tt_j2000_s` on.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `dt_s` is positive and finite.
    pub fn new(t_first_tt_j2000_s: f64, dt_s: f64) -> Result<Self> {
        if !(dt_s > 0.0 && dt_s.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "step_s",
                value: dt_s,
                reason: "must be positive and finite",
            });
        }
        Ok(Self {
            next: t_first_tt_j2000_s,
            dt: dt_s,
            samples: Vec::new(),
        })
    }
}

impl StepHandler for Sampler {
    fn handle_step(&mut self, step: &StepInterpolator<'_>) {
        // A sample within 1 us of the end belongs to this step, not to the next one.
        while self.next <= step.t_end() + 1e-6 {
            let t = self.next.min(step.t_end());
            self.samples.push(Sample {
                t_tt_j2000_s: t,
                state: step.state_at(t),
            });
            self.next += self.dt;
        }
    }
}

/// A step handler that samples the dense output at given times (s of TT since J2000,
/// increasing), each in the step that holds it; times past the last step handed over are left
/// unsampled (`samples` is then shorter than the list).
#[derive(Debug, Clone, PartialEq)]
pub struct AtTimes {
    times: Vec<f64>,
    /// The samples so far, one per time reached.
    pub samples: Vec<Sample>,
}

impl AtTimes {
    /// Samples at `times_tt_j2000_s`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a time that is not finite or not after the one before.
    pub fn new(times_tt_j2000_s: Vec<f64>) -> Result<Self> {
        let mut last = f64::NEG_INFINITY;
        for &t in &times_tt_j2000_s {
            if !(t.is_finite() && t > last) {
                return Err(Error::InvalidParameter {
                    name: "times",
                    value: t,
                    reason: "must be finite and increasing",
                });
            }
            last = t;
        }
        Ok(Self {
            samples: Vec::with_capacity(times_tt_j2000_s.len()),
            times: times_tt_j2000_s,
        })
    }
}

impl StepHandler for AtTimes {
    fn handle_step(&mut self, step: &StepInterpolator<'_>) {
        while let Some(&t) = self.times.get(self.samples.len()) {
            if t > step.t_end() {
                break;
            }
            self.samples.push(Sample {
                t_tt_j2000_s: t,
                state: step.state_at(t),
            });
        }
    }
}
