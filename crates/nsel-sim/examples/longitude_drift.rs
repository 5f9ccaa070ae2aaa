//! Longitude acceleration from free drift at GEO (2027-01-01T00:00:00 UTC), geopotential 8x8
//! alone and with the Sun and Moon added: a parabola fit to the sub-satellite longitude over
//! 14, 21 and 28 days. Luni-solar terms add long-period longitude motion, so the fits move.
//!
//! `cargo run -p nsel-sim --release --example longitude_drift`

use nsel_core::CartesianState;
use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::forces::GravityField;
use nsel_sim::propagator::{ForceSelection, Perturbed};

const T0: f64 = 852_033_669.184;

fn geostationary(eo: &EarthOrientation, lon_deg: f64) -> Result<CartesianState, nsel_sim::Error> {
    // n^2 = mu/r^3 (1 + 3/2 J2 (R/r)^2) for a circular equatorial orbit (Vallado 2013, Eq 9-41).
    let f = GravityField::eigen_6s()?;
    let j2 = -5f64.sqrt() * f.c[2][0];
    let mut r = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    for _ in 0..5 {
        r = (MU_EARTH * (1.0 + 1.5 * j2 * (f.radius / r).powi(2)) / EARTH_ROTATION_RATE.powi(2))
            .cbrt();
    }
    Ok(eo.earth_fixed_equatorial_state(T0, lon_deg.to_radians(), r))
}

fn acceleration(p: &Perturbed, s0: &CartesianState, days: f64) -> Result<f64, nsel_sim::Error> {
    let samples = p.sample(s0, T0, days * 86_400.0, 3_600.0)?;
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    let mut last = f64::NAN;
    for s in &samples {
        let mut l = p
            .sub_satellite_point(s.t_tt_j2000_s, &s.state.r)
            .longitude
            .to_degrees();
        if last.is_finite() {
            l = last + (l - last + 180.0).rem_euclid(360.0) - 180.0;
        }
        last = l;
        let t = (s.t_tt_j2000_s - T0) / 86_400.0;
        let row = nalgebra::Vector3::new(1.0, t, t * t);
        m += row * row.transpose();
        b += row * l;
    }
    Ok(2.0 * m.lu().solve(&b).map_or(f64::NAN, |c| c[2]))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let eo = EarthOrientation::default();
    let gravity = ForceSelection {
        gravity: Some((8, 8)),
        sun: false,
        moon: false,
        srp: None,
    };
    let luni_solar = ForceSelection {
        sun: true,
        moon: true,
        ..gravity
    };
    let pg = Perturbed::from_selection(&gravity, eo)?;
    let pl = Perturbed::from_selection(&luni_solar, eo)?;
    println!("lon (deg)  fit (d)  8x8 (deg/day^2)  8x8+Sun+Moon (deg/day^2)  change");
    for lon in [30.0, 75.0, -105.0, 165.0, -15.0] {
        let s0 = geostationary(&eo, lon)?;
        for days in [14.0, 21.0, 28.0] {
            let a = acceleration(&pg, &s0, days)?;
            let b = acceleration(&pl, &s0, days)?;
            println!(
                "{lon:8.1}  {days:6.0}   {a:+.4e}       {b:+.4e}               {:+.1} %",
                100.0 * (b - a) / 1.77e-3
            );
        }
    }
    println!("(change relative to the peak triaxiality value 1.77e-3 deg/day^2)");
    Ok(())
}
