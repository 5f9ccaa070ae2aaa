//! The reference case of issue 12, shared by `examples/speed.rs` and `tests/interpolation.rs`:
//! GEO at 19.2 E from 2027-01-01T00:00:00 UTC, full model (EIGEN-6S 8x8, Sun, Moon, cannonball
//! SRP with 3000 kg, 30 m^2, Cr 1.3).

use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::nsel_core::CartesianState;
use nsel_sim::propagator::{ForceSelection, Spacecraft};

/// 2027-01-01T00:00:00 UTC in s of TT since J2000 (TT = UTC + 69.184 s).
pub const T0: f64 = 852_033_669.184;

/// The full model of the case.
pub fn selection() -> ForceSelection {
    let spacecraft = Spacecraft {
        mass_kg: 3000.0,
        srp_area_m2: 30.0,
        cr: 1.3,
    };
    ForceSelection::full((8, 8), spacecraft)
}

/// The Keplerian geostationary state above 19.2 E at [`T0`].
pub fn initial_state(eo: &EarthOrientation) -> CartesianState {
    let radius = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    eo.earth_fixed_equatorial_state(T0, 19.2_f64.to_radians(), radius)
}
