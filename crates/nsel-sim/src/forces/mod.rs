//! Force models: small types behind one trait, each precomputing in its constructor and evaluating
//! read-only (so `Send + Sync`).
//!
//! Every model returns a perturbing acceleration; the central attraction `-mu r / |r|^3` is not a
//! force model here: the propagator adds it last, with the one GM of nsel
//! ([`crate::constants::MU_EARTH`]).

pub mod geopotential;
pub mod gravity_field;
pub mod srp;
pub mod third_body;

use nalgebra::Vector3;

pub use geopotential::Geopotential;
pub use gravity_field::GravityField;
pub use srp::{SolarRadiationPressure, shadow_fraction};
pub use third_body::{ThirdBody, third_body_acceleration};

/// A perturbing acceleration.
pub trait ForceModel: Send + Sync {
    /// Acceleration, m/s^2, in EME2000, at `t_tt_j2000_s` (s of TT since J2000), for the EME2000
    /// position `r` (m) and velocity `v` (m/s).
    fn acceleration(&self, t_tt_j2000_s: f64, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64>;

    /// How many switching functions the model declares (default none). Their zeros are where
    /// its acceleration is not smooth, such as the shadow edges of solar pressure; the propagator
    /// ends a step exactly on each zero and restarts the integration there.
    fn switching_functions(&self) -> usize {
        0
    }

    /// The value of switching function `index` (< [`ForceModel::switching_functions`]) at
    /// `t_tt_j2000_s` and the EME2000 position `r` (m). Only its sign changes matter. The default
    /// is never called, as the default model declares none; it returns 1.
    fn switching_function(&self, index: usize, t_tt_j2000_s: f64, r: &Vector3<f64>) -> f64 {
        let _ = (index, t_tt_j2000_s, r);
        1.0
    }
}
