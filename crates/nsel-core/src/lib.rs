//! # nsel-core
//!
//! The physics and the planner of nsel, after Anderson & Schaub (2012), "Impulsive Feedback Control of
//! Nonsingular Elements in the Geostationary Regime" (AIAA 2012-4585). Equation numbers in the docs refer
//! to that paper.
//!
//! Units are SI everywhere: metres, metres per second, seconds, radians. A quantity in any other unit
//! carries the unit in its name (`i_deg`, `a_km`).
//!
//! * [`elements`]: classical, nonsingular (Eq 1) and inertial Cartesian states, with exact conversions.
//! * [`kepler`]: exact two-body propagation.
//! * [`frames`]: the Hill (LVLH) frame and the exact relative state of a deputy.
//! * [`hill`]: the linear map `X = A(e_c) de` of Eq (35) and its inverse; [`hcw`]: the HCW baseline.
//! * [`gve`]: the Gauss variational equations of the nonsingular set (Eqs 56-67).
//! * [`plan`]: the N-impulse control matrix (Eqs 70-90), the SOCP of Eq (92) and the feedback planner.
//!
//! Without the default features the crate is `no_std` + `alloc` (build with `--features libm`).
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("nsel-core needs either the `std` or the `libm` feature for its math functions");

extern crate alloc;

pub mod elements;
pub mod error;
pub mod frames;
pub mod gve;
pub mod hcw;
pub mod hill;
pub mod kepler;
pub(crate) mod math;
pub mod plan;
pub mod validation;

pub use elements::{CartesianState, ClassicalElements, NonsingularElements};
pub use error::{Error, LimitEvidence, Num, Result, ShootingStop, SolverStatus};
pub use frames::{FrameVector, Hill, HillFrame, HillState, Inertial};
/// The linear-algebra crate of the public API (matrices such as B are `nalgebra` types).
pub use nalgebra;

/// Earth's gravitational parameter, m^3/s^2 (the paper's 398600.4418 km^3/s^2).
pub const MU_EARTH: f64 = 3.986_004_418e14;
