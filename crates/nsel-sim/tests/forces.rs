//! Each force model against finite differences of its potential or an independent formula.

use approx::assert_relative_eq;
use nalgebra::Vector3;
use nsel_sim::constants::{AU, MU_MOON, MU_SUN, SOLAR_PRESSURE_1AU};
use nsel_sim::earth::EarthOrientation;
use nsel_sim::ephemeris::{Ephemeris, SunLowPrecision};
use nsel_sim::forces::{
    ForceModel, Geopotential, GravityField, SolarRadiationPressure, shadow_fraction,
    third_body_acceleration,
};

fn field() -> GravityField {
    GravityField::eigen_6s().unwrap()
}

fn points() -> Vec<Vector3<f64>> {
    vec![
        Vector3::new(42_164e3, 0.0, 0.0),
        Vector3::new(-21_000e3, 36_000e3, 800e3),
        Vector3::new(4_000e3, -3_000e3, 5_500e3),
        Vector3::new(1_000e3, 2_000e3, -6_600e3),
    ]
}

#[test]
fn embedded_eigen_6s_header_and_j2() {
    let f = field();
    assert_eq!(f.gm, 3.986_004_415e14);
    assert_eq!(f.radius, 6_378_136.46);
    // J2 = -sqrt(5) Cbar20 = 1.0826e-3 (e.g. Vallado 2013, Table D-1: 0.0010826267).
    assert_relative_eq!(
        -5f64.sqrt() * f.c[2][0],
        1.082_626_7e-3,
        max_relative = 1e-6
    );
    assert!(f.c[12][12] != 0.0);
}

#[test]
fn geopotential_acceleration_is_the_gradient_of_its_potential() {
    let g = Geopotential::new(&field(), 12, 12, EarthOrientation::default()).unwrap();
    for r in points() {
        let h = 1.0;
        let grad = Vector3::from_fn(|k, _| {
            let mut e = Vector3::zeros();
            e[k] = h;
            (g.potential_earth_fixed(&(r + e)) - g.potential_earth_fixed(&(r - e))) / (2.0 * h)
        });
        let a = g.acceleration_earth_fixed(&r);
        assert!(
            (a - grad).norm() < 1e-8 * a.norm(),
            "r = {r:?}: {a:?} vs {grad:?}"
        );
    }
}

#[test]
fn degree_two_zonal_matches_the_closed_form_j2_acceleration() {
    let f = field();
    let g = Geopotential::new(&f, 2, 0, EarthOrientation::default()).unwrap();
    let j2 = -5f64.sqrt() * f.c[2][0];
    for r in points() {
        // Vallado 2013, Eq 8-30: a = -3/2 J2 mu R^2 / r^5 [x (1 - 5z^2/r^2), y (...), z (3 - 5z^2/r^2)].
        let rn = r.norm();
        let k = -1.5 * j2 * f.gm * f.radius * f.radius / rn.powi(5);
        let q = 5.0 * r.z * r.z / (rn * rn);
        let expected = k * Vector3::new(r.x * (1.0 - q), r.y * (1.0 - q), r.z * (3.0 - q));
        assert_relative_eq!(
            g.acceleration_earth_fixed(&r),
            expected,
            max_relative = 1e-12
        );
    }
}

#[test]
fn sectorial_c22_matches_the_closed_form_potential() {
    let f = field();
    let g = Geopotential::new(&f, 2, 2, EarthOrientation::default()).unwrap();
    let g21 = Geopotential::new(&f, 2, 1, EarthOrientation::default()).unwrap();
    for r in points() {
        // Montenbruck & Gill Eq 3.12 with P22(sin phi) = 3 cos^2 phi and Eq 3.14's N22 = sqrt(5/12):
        // U22 = mu/r (R/r)^2 3 cos^2(phi) N22 (C22 cos 2 lambda + S22 sin 2 lambda).
        let rn = r.norm();
        let cos2 = (r.x * r.x + r.y * r.y) / (rn * rn);
        let lam = r.y.atan2(r.x);
        let n22 = (5.0f64 / 12.0).sqrt();
        let u22 = f.gm / rn
            * (f.radius / rn).powi(2)
            * 3.0
            * cos2
            * n22
            * (f.c[2][2] * (2.0 * lam).cos() + f.s[2][2] * (2.0 * lam).sin());
        let u = g.potential_earth_fixed(&r) - g21.potential_earth_fixed(&r);
        assert_relative_eq!(u, u22, max_relative = 1e-10);
    }
}

#[test]
fn geopotential_rotates_through_the_earth_fixed_frame() {
    let eo = EarthOrientation::default();
    let g = Geopotential::new(&field(), 8, 8, eo).unwrap();
    let t = 852_033_669.184;
    let m = eo.eme2000_to_earth_fixed(t);
    let r = Vector3::new(30_000e3, 29_000e3, 100e3);
    let a = g.acceleration(t, &r, &Vector3::zeros());
    assert_relative_eq!(
        m * a,
        g.acceleration_earth_fixed(&(m * r)),
        max_relative = 1e-14
    );
}

#[test]
fn geopotential_rejects_degrees_beyond_the_embedded_field() {
    assert!(Geopotential::new(&field(), 13, 13, EarthOrientation::default()).is_err());
    assert!(Geopotential::new(&field(), 4, 5, EarthOrientation::default()).is_err());
}

#[test]
fn third_body_indirect_form_matches_the_direct_formula() {
    let moon = Vector3::new(3.0e8, -2.2e8, 0.9e8);
    let sun = Vector3::new(-2.6e10, 1.33e11, 5.8e10);
    for r in points() {
        for (mu, s) in [(MU_MOON, moon), (MU_SUN, sun)] {
            let d = s - r;
            let direct = mu * (d / d.norm().powi(3) - s / s.norm().powi(3));
            let battin = third_body_acceleration(mu, &s, &r);
            assert_relative_eq!(battin, direct, max_relative = 1e-7);
        }
    }
    // Tidal limit |r| << |s| along s: 2 mu r / |s|^3 (Montenbruck & Gill Eq 3.40).
    let s = Vector3::new(3.844e8, 0.0, 0.0);
    let r = Vector3::new(42_164e3, 0.0, 0.0);
    let a = third_body_acceleration(MU_MOON, &s, &r);
    let x = r.x / s.x;
    // Exact: mu/|s|^2 (1/(1-x)^2 - 1).
    let exact = MU_MOON / (s.x * s.x) * (1.0 / ((1.0 - x) * (1.0 - x)) - 1.0);
    assert_relative_eq!(a.x, exact, max_relative = 1e-13);
    assert_relative_eq!(a.x, 2.0 * MU_MOON * r.x / s.x.powi(3), max_relative = 0.2);
}

#[test]
fn shadow_fraction_limits_and_penumbra_against_a_numerical_overlap() {
    let s = Vector3::new(AU, 0.0, 0.0);
    let r_geo = 42_164e3;
    assert_eq!(shadow_fraction(&Vector3::new(r_geo, 0.0, 0.0), &s), 1.0);
    assert_eq!(shadow_fraction(&Vector3::new(-r_geo, 0.0, 0.0), &s), 0.0);
    assert_eq!(shadow_fraction(&Vector3::new(0.0, r_geo, 0.0), &s), 1.0);
    // Penumbra: scan across the shadow edge and compare with a brute-force overlap of the discs.
    let b = (nsel_sim::constants::R_EARTH_SHADOW / r_geo).asin();
    let mut last = 0.0;
    for k in 0..=40 {
        // Points behind the Earth, apparent separation from umbra to full light.
        let y = r_geo * (b - 0.006 + 0.012 * f64::from(k) / 40.0).sin();
        let x = -(r_geo * r_geo - y * y).sqrt();
        let r = Vector3::new(x, y, 0.0);
        let nu = shadow_fraction(&r, &s);
        assert!(nu >= last - 1e-12, "not monotone at k = {k}");
        last = nu;
        let to_sun = s - r;
        let a = (nsel_sim::constants::R_SUN / to_sun.norm()).asin();
        let bb = (nsel_sim::constants::R_EARTH_SHADOW / r.norm()).asin();
        let c = (-r.dot(&to_sun) / (r.norm() * to_sun.norm())).acos();
        // Grid over the Sun's disc in the tangent plane (small angles).
        let n = 400;
        let (mut lit, mut total) = (0u32, 0u32);
        for i in 0..n {
            for j in 0..n {
                let u = a * (2.0 * (f64::from(i) + 0.5) / f64::from(n) - 1.0);
                let v = a * (2.0 * (f64::from(j) + 0.5) / f64::from(n) - 1.0);
                if u * u + v * v <= a * a {
                    total += 1;
                    if (u - c).powi(2) + v * v > bb * bb {
                        lit += 1;
                    }
                }
            }
        }
        let expected = f64::from(lit) / f64::from(total);
        assert!((nu - expected).abs() < 5e-3, "k = {k}: {nu} vs {expected}");
    }
    assert_eq!(last, 1.0);
}

#[test]
fn srp_cannonball_magnitude_and_direction() {
    let srp = SolarRadiationPressure::new(3000.0, 30.0, 1.3).unwrap();
    let t = 852_033_669.184;
    let sun = SunLowPrecision.position(t);
    // A lit GEO position: perpendicular to the Sun direction.
    let r = 42_164e3 * sun.cross(&Vector3::z()).normalize();
    let a = srp.acceleration(t, &r, &Vector3::zeros());
    let d = r - sun;
    let expected =
        SOLAR_PRESSURE_1AU * (AU / d.norm()).powi(2) * 1.3 * 30.0 / 3000.0 * d.normalize();
    assert_relative_eq!(a, expected, max_relative = 1e-14);
    // About 6e-8 m/s^2, away from the Sun.
    assert!((a.norm() - 6.1e-8).abs() < 0.3e-8);
    // In the umbra: nothing.
    let behind = -42_164e3 * sun.normalize();
    assert_eq!(
        srp.acceleration(t, &behind, &Vector3::zeros()),
        Vector3::zeros()
    );
    assert!(SolarRadiationPressure::new(0.0, 30.0, 1.3).is_err());
    assert!(SolarRadiationPressure::new(3000.0, -1.0, 1.3).is_err());
    assert!(SolarRadiationPressure::new(3000.0, 30.0, 3.0).is_err());
}
