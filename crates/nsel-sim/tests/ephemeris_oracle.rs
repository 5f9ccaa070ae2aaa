//! The Montenbruck & Gill low-precision Sun and Moon against JPL DE421 (fixtures from
//! `oracle/generate_fixtures.py`), at the accuracy Montenbruck & Gill quote (Sec 3.3.2).

use nalgebra::Vector3;
use nsel_sim::ephemeris::{Ephemeris, MoonLowPrecision, MoonMeeus, SunLowPrecision};

include!("oracle/de421_fixtures.rs");

fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

#[test]
fn sun_low_precision_against_de421() {
    let mut worst: f64 = 0.0;
    let mut worst_dist: f64 = 0.0;
    for (t, sun, _) in DE421 {
        let s = Vector3::from(*sun);
        let p = SunLowPrecision.position(*t);
        worst = worst.max(angle(&p, &s));
        worst_dist = worst_dist.max(((p.norm() - s.norm()) / s.norm()).abs());
    }
    println!(
        "Sun: worst direction {:.1} arcsec, worst distance {:.2e}",
        worst.to_degrees() * 3600.0,
        worst_dist
    );
    // Within 30 arcsec (with the perihelion motion) and 1e-4 in distance (Montenbruck & Gill
    // Sec 3.3.2).
    assert!(worst.to_degrees() * 3600.0 < 30.0);
    assert!(worst_dist < 1e-4);
}

#[test]
fn moon_low_precision_against_de421() {
    let mut worst: f64 = 0.0;
    let mut worst_dist: f64 = 0.0;
    for (t, _, moon) in DE421 {
        let m = Vector3::from(*moon);
        let p = MoonLowPrecision.position(*t);
        worst = worst.max(angle(&p, &m));
        worst_dist = worst_dist.max((p.norm() - m.norm()).abs());
    }
    println!(
        "Moon: worst direction {:.1} arcmin, worst distance {:.0} km",
        worst.to_degrees() * 60.0,
        worst_dist / 1e3
    );
    // A few arcmin and about 500 km (Montenbruck & Gill Sec 3.3.2).
    assert!(worst.to_degrees() * 60.0 < 10.0);
    assert!(worst_dist < 1_000e3);
}

#[test]
fn moon_meeus_against_de421() {
    let mut worst: f64 = 0.0;
    let mut worst_dist: f64 = 0.0;
    for (t, _, moon) in DE421 {
        let m = Vector3::from(*moon);
        let p = MoonMeeus.position(*t);
        worst = worst.max(angle(&p, &m));
        worst_dist = worst_dist.max((p.norm() - m.norm()).abs());
    }
    println!(
        "Moon (Meeus): worst direction {:.1} arcsec, worst distance {:.1} km",
        worst.to_degrees() * 3600.0,
        worst_dist / 1e3
    );
    // Meeus Ch. 47: about 10 arcsec in longitude, 4 arcsec in latitude.
    assert!(worst.to_degrees() * 3600.0 < 10.0);
    assert!(worst_dist < 10e3);
}
