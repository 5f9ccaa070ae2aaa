//! nsel: fuel-optimal impulsive maneuver planning with the nonsingular element set of
//! Anderson & Schaub (2012). This facade re-exports [`nsel_core`]; see its documentation.
#![forbid(unsafe_code)]
pub use nsel_core::*;
