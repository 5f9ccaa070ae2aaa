//! CCSDS Orbit Data Messages (CCSDS 502.0-B-3) for nsel: epochs with their time scale, the
//! EME2000 / GCRF / ICRF frames, the OPM (read in KVN or XML, written in KVN) and the OEM (written
//! and read in KVN).
//!
//! nsel's inertial frame is EME2000 (J2000 mean equator and equinox); GCRF and ICRF states are
//! rotated to it by the IERS 2010 frame bias. Quantities in this crate's structs are SI (m, m/s,
//! kg, m^2, s); the messages carry km and km/s as the standard asks. Epochs are held in TAI.
//!
//! # Examples
//! ```
//! use nsel_ccsds::{Epoch, OpmOut, BurnOut, parse_opm, write_opm};
//! let t0 = Epoch::parse("2027-01-01T00:00:00 UTC")?;
//! let out = OpmOut {
//!     object_name: "GEOSAT".into(),
//!     object_id: "2027-001A".into(),
//!     creation_date: t0,
//!     comments: vec![],
//!     epoch: t0,
//!     r_m: [42_164_137.0, 0.0, 0.0],
//!     v_m_s: [0.0, 3074.66, 0.0],
//!     mass_kg: Some(2000.0),
//!     srp_area_m2: None,
//!     srp_coeff: None,
//!     maneuvers: vec![BurnOut { epoch: t0.add_seconds(3600.0)?, delta_mass_kg: -0.1, dv_rtn_m_s: [0.0, 0.5, 0.0] }],
//! };
//! let text = write_opm(&out)?;
//! let back = parse_opm(&text, None)?;
//! assert_eq!(back.maneuvers[0].dv_m_s[1], 0.5);
//! # Ok::<(), nsel_ccsds::Error>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod error;
pub mod frames;
mod items;
mod kvn;
mod leap_seconds;
mod mass;
mod oem;
mod opm;
mod opm_read;
mod read;
pub mod time;
mod xml;

pub use error::{Error, Problem, Result};
pub use frames::{Frame, frame_bias, rtn_basis, rtn_to_inertial};
pub use kvn::oem_write::write_oem;
pub use kvn::opm_write::{BurnOut, OpmOut, write_opm};
pub use mass::{STANDARD_GRAVITY_M_S2, burn_delta_mass_kg};
pub use oem::{
    Interpolation, InterpolationMethod, Oem, OemMetadata, OemOut, OemSegment, OemSegmentOut,
    OemState,
};
pub use opm::{Header, Maneuver, ManeuverFrame, Metadata, Opm, Spacecraft};
pub use read::{
    MAX_FILE_BYTES, parse_oem, parse_opm, read_limited, read_oem_file, read_opm_file, utf8_text,
};
pub use time::{Epoch, TimeSystem};
