//! Point-mass third-body attraction (Sun, Moon) in the indirect form.

use nalgebra::Vector3;

use super::ForceModel;
use crate::constants::{MU_MOON, MU_SUN};
use crate::ephemeris::{Ephemeris, Interpolated, MoonMeeus, SunLowPrecision};
use crate::interpolation::Evaluation;

/// The tidal acceleration of a body of parameter `mu` (m^3/s^2) at geocentric position `s` (m) on a
/// satellite at `r` (m): `mu ((s - r)/|s - r|^3 - s/|s|^3)` (Montenbruck & Gill 2000, Eq 3.37),
/// computed as `-mu/|r - s|^3 (r + f(q) s)` with `q = r.(r - 2s)/(s.s)` and
/// `f(q) = q (3 + 3q + q^2)/(1 + (1 + q)^(3/2))` (Battin 1999, "An Introduction to the Mathematics
/// and Methods of Astrodynamics", Eqs 8.60-8.61), which avoids the cancellation of the two nearly
/// equal terms when |r| << |s|.
pub fn third_body_acceleration(mu: f64, s: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
    let d = r - s;
    let q = r.dot(&(r - 2.0 * s)) / s.norm_squared();
    let one_q = 1.0 + q;
    let f = q * (3.0 + q * (3.0 + q)) / (1.0 + one_q * one_q.sqrt());
    let d3 = d.norm_squared() * d.norm();
    -mu / d3 * (r + f * s)
}

/// A third body: its GM and its ephemeris.
pub struct ThirdBody {
    mu: f64,
    ephemeris: Box<dyn Ephemeris>,
}

impl core::fmt::Debug for ThirdBody {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ThirdBody")
            .field("mu", &self.mu)
            .finish_non_exhaustive()
    }
}

impl ThirdBody {
    /// A body of parameter `mu` (m^3/s^2) whose position `ephemeris` gives.
    pub fn new(mu: f64, ephemeris: Box<dyn Ephemeris>) -> Self {
        Self { mu, ephemeris }
    }

    /// The Sun: DE440 GM with the Montenbruck & Gill low-precision series, interpolated.
    pub fn sun() -> Self {
        Self::sun_with(Evaluation::Interpolated)
    }

    /// The Moon: DE440 GM with the series of Meeus, Chapter 47, interpolated.
    pub fn moon() -> Self {
        Self::moon_with(Evaluation::Interpolated)
    }

    /// [`ThirdBody::sun`] with its series evaluated as `evaluation` says.
    pub fn sun_with(evaluation: Evaluation) -> Self {
        Self::new(
            MU_SUN,
            Box::new(Interpolated::new(SunLowPrecision, evaluation)),
        )
    }

    /// [`ThirdBody::moon`] with its series evaluated as `evaluation` says.
    pub fn moon_with(evaluation: Evaluation) -> Self {
        Self::new(MU_MOON, Box::new(Interpolated::new(MoonMeeus, evaluation)))
    }
}

impl ForceModel for ThirdBody {
    fn acceleration(&self, t_tt_j2000_s: f64, r: &Vector3<f64>, _v: &Vector3<f64>) -> Vector3<f64> {
        third_body_acceleration(self.mu, &self.ephemeris.position(t_tt_j2000_s), r)
    }
}
