//! What neglecting polar motion costs at GEO: the 8x8 field evaluated in a frame tilted by a
//! typical pole offset (x_p = 0.2", y_p = 0.4", IERS 2010 Eq 5.3 W = R3(-s') R2(x_p) R1(y_p)
//! without s') against the untilted field, over 14 days at 19.2 E.

use nalgebra::Vector3;
use nsel_sim::constants::{ARCSEC, MU_EARTH};
use nsel_sim::earth::rotations::{r1, r2};
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::forces::{ForceModel, Geopotential, GravityField};
use nsel_sim::integrator::Settings;
use nsel_sim::propagator::{NoHandler, Perturbed};

const T0: f64 = 852_033_669.184;

/// The field in the frame with polar motion: r_itrf = W^T r_tirs.
struct Tilted(Geopotential);

impl ForceModel for Tilted {
    fn acceleration(&self, t: f64, r: &Vector3<f64>, _v: &Vector3<f64>) -> Vector3<f64> {
        let w = r2(0.2 * ARCSEC) * r1(0.4 * ARCSEC);
        let rot = w.transpose() * self.0.rotation(t);
        rot.transpose() * self.0.acceleration_earth_fixed(&(rot * r))
    }
}

#[test]
fn neglecting_polar_motion_costs_under_a_centimetre_at_geo_in_14_days() {
    let eo = EarthOrientation::default();
    let field = GravityField::eigen_6s().unwrap();
    let g = || Geopotential::new(&field, 8, 8, eo).unwrap();
    let tight = Settings {
        rtol: 1e-12,
        atol: 1e-6,
        ..Settings::default()
    };
    let plain = Perturbed::new(MU_EARTH, tight, eo).unwrap().with_force(g());
    let tilted = Perturbed::new(MU_EARTH, tight, eo)
        .unwrap()
        .with_force(Tilted(g()));
    let radius = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    let s0 = eo.earth_fixed_equatorial_state(T0, 19.2_f64.to_radians(), radius);
    let a = plain
        .coast(&s0, T0, 14.0 * 86_400.0, &mut NoHandler)
        .unwrap();
    let b = tilted
        .coast(&s0, T0, 14.0 * 86_400.0, &mut NoHandler)
        .unwrap();
    let d = (a.r - b.r).norm();
    println!("polar motion (0.2\", 0.4\") over 14 days at GEO: {d:.3} m");
    assert!(d < 0.01, "{d} m");
}
