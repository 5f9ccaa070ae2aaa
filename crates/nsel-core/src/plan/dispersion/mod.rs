//! Execution and navigation errors for Monte Carlo runs: a [`Dispersed`] model wraps any
//! [`Dynamics`] and, through the seam's burn and navigation methods, makes the planner see an
//! estimated state and the spacecraft receive an erroneous burn. The flight loop is unchanged: it
//! plans on the estimate and flies the true trajectory, and the next orbit's feedback corrects
//! what the errors did (Sec IV.B's closed loop with real error sources).
//!
//! Error model (all draws independent, zero-mean):
//! * magnitude: the executed |dv| is `(1 + dv_magnitude_sigma n) |dv_commanded|`, n ~ N(0, 1);
//! * pointing: the executed direction is the commanded one rotated by an angle theta about an axis
//!   perpendicular to it, uniformly distributed around it. The two components of the pointing
//!   error perpendicular to dv are independent N(0, dv_pointing_sigma^2), so theta is
//!   Rayleigh-distributed with scale `dv_pointing_sigma` (rms theta = sqrt 2 sigma);
//! * navigation: at the start of each correction orbit (each orbit determination) the planner sees
//!   the true state plus an error with independent N(0, position_sigma^2) components along the
//!   radial, in-track and cross-track axes of the true state, and N(0, velocity_sigma^2)
//!   components of the inertial velocity error along the same axes. For a one-orbit plan this is
//!   the initial-state error.
//!
//! Every draw is a pure function of (seed, run, revolution, burn): see [`rng`].

pub mod rng;

use crate::frames::{FrameVector, Hill, HillFrame};
use crate::math::{atan2, cos, hypot, require_finite, sin};
use crate::plan::flight::{CoastVisit, Dynamics};
use crate::{CartesianState, Error, Result};
use rng::Stream;

/// Stream tags, so burn and navigation draws never share a key.
const BURN: u64 = 1;
const NAVIGATION: u64 = 2;

/// The 1-sigma dispersions of a Monte Carlo (the scenario's `[errors]` table).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExecutionErrors {
    /// Relative error of each burn's magnitude (dimensionless, 1 sigma).
    pub dv_magnitude_sigma: f64,
    /// Pointing error of each burn, rad: the sigma of each of its two components perpendicular to
    /// dv (the angle itself is Rayleigh-distributed with this scale).
    pub dv_pointing_sigma: f64,
    /// Navigation error of each position component (radial, in-track, cross-track), m.
    pub position_sigma: f64,
    /// Navigation error of each inertial velocity component on the same axes, m/s.
    pub velocity_sigma: f64,
}

impl ExecutionErrors {
    /// Checks that every sigma is finite and >= 0.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfDomain`] naming the field.
    pub fn validate(&self) -> Result<()> {
        for (field, value) in [
            ("dv_magnitude_sigma", self.dv_magnitude_sigma),
            ("dv_pointing_sigma", self.dv_pointing_sigma),
            ("position_sigma", self.position_sigma),
            ("velocity_sigma", self.velocity_sigma),
        ] {
            require_finite(field, value)?;
            if value < 0.0 {
                return Err(Error::OutOfDomain {
                    field,
                    value,
                    expected: ">= 0",
                });
            }
        }
        Ok(())
    }

    /// Whether every sigma is zero (the dispersed run is then the undispersed plan, bit for bit).
    pub fn is_zero(&self) -> bool {
        self.burn_is_exact() && self.position_sigma == 0.0 && self.velocity_sigma == 0.0
    }

    fn burn_is_exact(&self) -> bool {
        self.dv_magnitude_sigma == 0.0 && self.dv_pointing_sigma == 0.0
    }
}

/// The errors of run `run` of a Monte Carlo with seed `seed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dispersion {
    /// The sigmas.
    pub errors: ExecutionErrors,
    /// The Monte Carlo's seed.
    pub seed: u64,
    /// The run index, from 0.
    pub run: u64,
}

impl Dispersion {
    /// The velocity change executed for burn `index` of correction orbit `revolution`, commanded
    /// as `commanded` (local radial / in-track / cross-track frame, m/s); see the module's error
    /// model. A zero burn stays zero.
    pub fn burn(
        &self,
        revolution: usize,
        index: usize,
        commanded: FrameVector<Hill>,
    ) -> FrameVector<Hill> {
        let norm = commanded.norm();
        if self.errors.burn_is_exact() || norm == 0.0 {
            return commanded;
        }
        let mut stream = Stream::new(&[self.seed, self.run, BURN, revolution as u64, index as u64]);
        let (magnitude, _) = stream.normal_pair();
        let (p, q) = stream.normal_pair();
        let scale = 1.0 + self.errors.dv_magnitude_sigma * magnitude;
        let theta = self.errors.dv_pointing_sigma * hypot(p, q);
        let phi = atan2(q, p);
        let d = commanded.into_vector() / norm;
        // An orthonormal pair perpendicular to d, from the axis least aligned with it.
        let k = (0..3)
            .min_by(|&i, &j| d[i].abs().total_cmp(&d[j].abs()))
            .unwrap_or(0);
        let mut axis = nalgebra::Vector3::zeros();
        axis[k] = 1.0;
        let u1 = d.cross(&axis).normalize();
        let u2 = d.cross(&u1);
        let side = (u1 * cos(phi) + u2 * sin(phi)) * (norm * sin(theta));
        FrameVector::from_vector((commanded.into_vector() * cos(theta) + side) * scale)
    }

    /// The state the planner sees at the start of correction orbit `revolution` when the true
    /// state is `truth`: the true state plus the navigation error of the module's model.
    ///
    /// # Errors
    /// A true state with no local frame (r = 0 or r parallel to v).
    pub fn navigation(&self, revolution: usize, truth: &CartesianState) -> Result<CartesianState> {
        if self.errors.position_sigma == 0.0 && self.errors.velocity_sigma == 0.0 {
            return Ok(*truth);
        }
        let mut stream = Stream::new(&[self.seed, self.run, NAVIGATION, revolution as u64]);
        let draws: [(f64, f64); 3] = core::array::from_fn(|_| stream.normal_pair());
        let [(r0, r1), (r2, v0), (v1, v2)] = draws;
        let frame = HillFrame::of(truth)?;
        let (sr, sv) = (self.errors.position_sigma, self.errors.velocity_sigma);
        let dr = frame.to_inertial(FrameVector::<Hill>::new(r0 * sr, r1 * sr, r2 * sr));
        let dv = frame.to_inertial(FrameVector::<Hill>::new(v0 * sv, v1 * sv, v2 * sv));
        Ok(CartesianState {
            r: truth.r + dr.into_vector(),
            v: truth.v + dv.into_vector(),
        })
    }
}

/// A model flown with the errors of one Monte Carlo run: coasts as `model` does, plans on the
/// estimated state and executes each burn with its errors.
pub struct Dispersed<'a> {
    /// The model of the true trajectory.
    pub model: &'a dyn Dynamics,
    /// The run's errors.
    pub dispersion: Dispersion,
}

impl Dynamics for Dispersed<'_> {
    fn name(&self) -> &'static str {
        self.model.name()
    }

    fn coast_to_true_longitude(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambda_target: f64,
    ) -> Result<(f64, CartesianState)> {
        self.model
            .coast_to_true_longitude(state, t, lambda_start, lambda_target)
    }

    fn coast_through_true_longitudes(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambdas: &[f64],
        visit: &mut CoastVisit<'_>,
    ) -> Result<()> {
        self.model
            .coast_through_true_longitudes(state, t, lambda_start, lambdas, visit)
    }

    fn execute_burn(
        &self,
        revolution: usize,
        index: usize,
        commanded: FrameVector<Hill>,
    ) -> FrameVector<Hill> {
        self.dispersion.burn(revolution, index, commanded)
    }

    fn estimate(&self, revolution: usize, truth: &CartesianState) -> Result<CartesianState> {
        self.dispersion.navigation(revolution, truth)
    }

    fn executes_as_planned(&self) -> bool {
        self.dispersion.errors.is_zero()
    }
}
