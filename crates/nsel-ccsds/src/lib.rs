//! CCSDS Orbit Data Messages (CCSDS 502.0-B-3) for nsel: epochs with their time scale, the
//! EME2000 / GCRF / ICRF frames, the OPM (read in KVN or XML, written in KVN) and the OEM (written
//! and read in KVN).
//!
//! nsel's inertial frame is EME2000 (J2000 mean equator and equinox). All quantities in this
//! crate's structs are SI (m, m/s, kg, m^2, s); the messages carry km, km/s as the standard asks.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod error;
pub mod frames;
mod leap_seconds;
pub mod time;

pub use error::{Error, Problem, Result};
pub use frames::{Frame, frame_bias, rtn_basis, rtn_to_inertial};
pub use time::{Epoch, TimeSystem};
