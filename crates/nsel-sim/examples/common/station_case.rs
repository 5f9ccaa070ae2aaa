//! The station-keeping case of issue 14, shared by `examples/station_year.rs` and
//! `tests/stationkeeping.rs`: a geostationary start at the slot at [`T0`], boxes of +-0.05 deg,
//! 14-day cycles, 3000 kg, Isp 290 s, and the full model (EIGEN-6S 8x8, Sun, Moon, cannonball SRP
//! with 3000 kg, 30 m^2, Cr 1.3).

use nsel_sim::propagator::{ForceSelection, Spacecraft};
use nsel_sim::stationkeeping::StationSettings;

/// The start, 2027-01-01T12:00:00 UTC as TT seconds since J2000 (852_076_800 s of UTC, plus
/// TAI - UTC = 37 s and TT - TAI = 32.184 s).
pub const T0: f64 = 852_076_800.0 + 37.0 + 32.184;
/// The geostationary radius, m.
pub const A_GEO: f64 = 42_164_170.0;

/// The full model of the case.
pub fn selection() -> ForceSelection {
    ForceSelection::full(
        (8, 8),
        Spacecraft {
            mass_kg: 3000.0,
            srp_area_m2: 30.0,
            cr: 1.3,
        },
    )
}

/// The settings at `longitude_deg` east (a year), with 3000 kg and an Isp of 290 s.
pub fn settings(longitude_deg: f64) -> StationSettings {
    StationSettings {
        mass_kg: Some(3000.0),
        isp_s: Some(290.0),
        ..StationSettings::new(longitude_deg)
    }
}
