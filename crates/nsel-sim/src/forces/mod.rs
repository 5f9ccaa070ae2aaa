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
}
