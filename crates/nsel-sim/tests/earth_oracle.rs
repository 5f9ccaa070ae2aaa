//! Earth orientation against pyerfa (IAU SOFA): fixtures from `oracle/generate_fixtures.py`.

use approx::assert_abs_diff_eq;
use nalgebra::{Matrix3, Vector3};
use nsel_sim::earth::{EarthOrientation, nutation, precession, sidereal};
use nsel_sim::time::centuries_tt;

struct Fixture {
    t_tt_j2000_s: f64,
    dpsi: f64,
    deps: f64,
    gamb: f64,
    phib: f64,
    psib: f64,
    epsa: f64,
    era: f64,
    gmst: f64,
    gst: f64,
    eme2000_to_ef_2000b: [[f64; 3]; 3],
    eme2000_to_ef_2000a: [[f64; 3]; 3],
}

include!("oracle/erfa_fixtures.rs");

fn matrix(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m[i][j])
}

fn orientation() -> EarthOrientation {
    EarthOrientation::new(UT1_MINUS_UTC_S, TAI_MINUS_UTC_S).unwrap()
}

/// 1 microarcsecond in rad.
const UAS: f64 = 4.848_136_811e-12;

#[test]
fn nutation_iau2000b_matches_erfa_nut00b() {
    for f in FIXTURES {
        let (dpsi, deps) = nutation::nutation_iau2000b(centuries_tt(f.t_tt_j2000_s));
        assert_abs_diff_eq!(dpsi, f.dpsi, epsilon = 0.1 * UAS);
        assert_abs_diff_eq!(deps, f.deps, epsilon = 0.1 * UAS);
    }
}

#[test]
fn fukushima_williams_angles_and_obliquity_match_erfa_pfw06() {
    for f in FIXTURES {
        let t = centuries_tt(f.t_tt_j2000_s);
        let (g, p, s) = precession::fukushima_williams(t);
        assert_abs_diff_eq!(g, f.gamb, epsilon = 0.01 * UAS);
        assert_abs_diff_eq!(p, f.phib, epsilon = 0.01 * UAS);
        assert_abs_diff_eq!(s, f.psib, epsilon = 0.01 * UAS);
        assert_abs_diff_eq!(precession::mean_obliquity(t), f.epsa, epsilon = 0.01 * UAS);
    }
}

#[test]
fn frame_bias_matches_erfa_bp06() {
    let b = precession::frame_bias();
    // IERS 2010 Eq 5.21 with rounded offsets vs the IAU 2006 angles at t = 0: within 1 uas.
    assert!((b - matrix(&FRAME_BIAS)).abs().max() < UAS);
}

#[test]
fn earth_rotation_angle_and_sidereal_times_match_erfa() {
    let eo = orientation();
    for f in FIXTURES {
        let tu = eo.ut1_days(f.t_tt_j2000_s);
        let t = centuries_tt(f.t_tt_j2000_s);
        let wrap = |x: f64| {
            (x + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        };
        assert_abs_diff_eq!(
            wrap(sidereal::earth_rotation_angle(tu) - f.era),
            0.0,
            epsilon = UAS
        );
        assert_abs_diff_eq!(wrap(sidereal::gmst06(tu, t) - f.gmst), 0.0, epsilon = UAS);
        let (_, gast) = eo.precession_nutation(f.t_tt_j2000_s);
        // The complementary terms beyond the two kept sum to under 30 uas.
        assert_abs_diff_eq!(wrap(gast - f.gst), 0.0, epsilon = 30.0 * UAS);
    }
}

#[test]
fn eme2000_to_earth_fixed_matches_erfa_within_tens_of_uas() {
    let eo = orientation();
    for f in FIXTURES {
        let m = eo.eme2000_to_earth_fixed(f.t_tt_j2000_s);
        let d_b = (m - matrix(&f.eme2000_to_ef_2000b)).abs().max();
        let d_a = (m - matrix(&f.eme2000_to_ef_2000a)).abs().max();
        // Same models as erfa (IAU 2006 + 2000B): the truncated equation of the equinoxes only.
        assert!(
            d_b < 30.0 * UAS,
            "t = {}: {d_b:e} vs IAU 2000B",
            f.t_tt_j2000_s
        );
        // Against full IAU 2006/2000A (erfa.c2t06a, no polar motion): the 1 mas of IAU 2000B,
        // 0.2 m at the GEO radius.
        assert!(
            d_a < 1500.0 * UAS,
            "t = {}: {d_a:e} vs IAU 2000A",
            f.t_tt_j2000_s
        );
    }
}

#[test]
fn sub_satellite_point_follows_the_earth_fixed_frame() {
    let eo = orientation();
    let f = &FIXTURES[2];
    let m = matrix(&f.eme2000_to_ef_2000b);
    // A point at 19.2 E, 0.5 N in the Earth-fixed frame, mapped back to EME2000.
    let (lon, lat) = (19.2_f64.to_radians(), 0.5_f64.to_radians());
    let ef = 42_164e3 * Vector3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin());
    let p = eo.sub_satellite_point(f.t_tt_j2000_s, &(m.transpose() * ef));
    assert_abs_diff_eq!(p.longitude, lon, epsilon = 1e-9);
    assert_abs_diff_eq!(p.latitude, lat, epsilon = 1e-9);
}
