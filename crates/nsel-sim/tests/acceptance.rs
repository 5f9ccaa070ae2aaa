//! Acceptance checks at GEO from 2027-01-01T00:00:00 UTC (TT = UTC + 69.184 s), kept short so
//! they run in debug builds. The year-long inclination check is `examples/inclination_drift.rs`.

use nsel_core::CartesianState;
use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::forces::GravityField;
use nsel_sim::propagator::{ForceSelection, Perturbed, Spacecraft};

const T0: f64 = 852_033_669.184;

/// The radius of a circular equatorial orbit whose mean motion, J2 included, is the Earth's rate:
/// n^2 = mu/r^3 (1 + 3/2 J2 (R/r)^2) (Vallado 2013, Eq 9-41 for the equatorial case).
fn geostationary_radius() -> f64 {
    let f = GravityField::eigen_6s().unwrap();
    let j2 = -5f64.sqrt() * f.c[2][0];
    let mut r = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    for _ in 0..5 {
        r = (MU_EARTH * (1.0 + 1.5 * j2 * (f.radius / r).powi(2)) / EARTH_ROTATION_RATE.powi(2))
            .cbrt();
    }
    r
}

fn geostationary(eo: &EarthOrientation, lon_deg: f64) -> CartesianState {
    eo.earth_fixed_equatorial_state(T0, lon_deg.to_radians(), geostationary_radius())
}

/// Least-squares parabola lon(t) = c0 + c1 t + c2 t^2; returns 2 c2 (the acceleration).
fn fit_acceleration(t: &[f64], y: &[f64]) -> f64 {
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let p = nalgebra::Vector3::new(1.0, ti, ti * ti);
        m += p * p.transpose();
        b += p * yi;
    }
    2.0 * m.lu().solve(&b).unwrap()[2]
}

/// Longitude acceleration, deg/day^2, from a parabola fit to the sub-satellite longitude over
/// `days` of free drift from a geostationary state at `lon_deg`, sampled hourly.
fn longitude_acceleration(p: &Perturbed, eo: &EarthOrientation, lon_deg: f64, days: f64) -> f64 {
    let s0 = geostationary(eo, lon_deg);
    let samples = p.sample(&s0, T0, days * 86_400.0, 3_600.0).unwrap();
    let mut t = Vec::new();
    let mut lon = Vec::new();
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
        t.push((s.t_tt_j2000_s - T0) / 86_400.0);
        lon.push(l);
    }
    fit_acceleration(&t, &lon)
}

fn geopotential_only() -> (Perturbed, EarthOrientation) {
    let eo = EarthOrientation::default();
    let sel = ForceSelection {
        gravity: Some((8, 8)),
        sun: false,
        moon: false,
        srp: None,
    };
    (Perturbed::from_selection(&sel, eo).unwrap(), eo)
}

#[test]
fn triaxiality_longitude_acceleration_at_30_east() {
    let (p, eo) = geopotential_only();
    let acc = longitude_acceleration(&p, &eo, 30.0, 14.0);
    println!("longitude acceleration at 30 E: {acc:.4e} deg/day^2");
    // The classical value 1.77e-3 deg/day^2 (e.g. Soop, "Handbook of Geostationary Orbits", 1994,
    // Fig 4.3), towards the stable point at 75 E, within 5 %.
    assert!((acc - 1.77e-3).abs() < 0.05 * 1.77e-3, "{acc:e}");
}

#[test]
fn triaxiality_equilibria_near_75_e_105_w_stable_and_165_e_15_w_unstable() {
    let (p, eo) = geopotential_only();
    for (lon, stable) in [(75.0, true), (-105.0, true), (165.0, false), (-15.0, false)] {
        let here = longitude_acceleration(&p, &eo, lon, 14.0);
        let east = longitude_acceleration(&p, &eo, lon + 10.0, 10.0);
        let west = longitude_acceleration(&p, &eo, lon - 10.0, 10.0);
        // The equilibrium, by linear interpolation between the two neighbours.
        let zero = lon - 10.0 + 20.0 * west / (west - east);
        println!(
            "{lon:6.1} deg: {here:+.3e} deg/day^2 (west {west:+.3e}, east {east:+.3e}); zero at {zero:.2} deg"
        );
        // Near zero: within 15 % of the peak 1.77e-3 (the unstable points lie at about 162 E and
        // 12 W, a few degrees from the nominal 165 E and 15 W).
        assert!(here.abs() < 0.15 * 1.77e-3, "{lon}: {here:e}");
        assert!((zero - lon).abs() < 4.0, "{lon}: zero at {zero}");
        // Stable: the acceleration pushes back towards the point.
        assert_eq!(east < 0.0 && west > 0.0, stable, "{lon}");
        assert_eq!(east > 0.0 && west < 0.0, !stable, "{lon}");
    }
}

#[test]
fn inclination_vector_drift_over_30_days_with_the_full_model() {
    let eo = EarthOrientation::default();
    let sel = ForceSelection {
        gravity: Some((8, 8)),
        sun: true,
        moon: true,
        srp: Some(Spacecraft {
            mass_kg: 3000.0,
            srp_area_m2: 30.0,
            cr: 1.3,
        }),
    };
    let p = Perturbed::from_selection(&sel, eo).unwrap();
    let s0 = geostationary(&eo, 19.2);
    let samples = p.sample(&s0, T0, 30.0 * 86_400.0, 6.0 * 3_600.0).unwrap();
    // Inclination vector (i cos raan, i sin raan), deg, in EME2000; straight-line fit.
    let (mut t, mut ix, mut iy) = (Vec::new(), Vec::new(), Vec::new());
    for s in &samples {
        let c = s.state.to_classical(MU_EARTH).unwrap();
        t.push((s.t_tt_j2000_s - T0) / (365.25 * 86_400.0));
        ix.push(c.i.to_degrees() * c.raan.cos());
        iy.push(c.i.to_degrees() * c.raan.sin());
    }
    let slope = |y: &[f64]| {
        let n = t.len() as f64;
        let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let num: f64 = t.iter().zip(y).map(|(a, b)| (a - mt) * (b - my)).sum();
        let den: f64 = t.iter().map(|a| (a - mt).powi(2)).sum();
        num / den
    };
    let rate = slope(&ix).hypot(slope(&iy));
    println!("inclination-vector drift over 30 days: {rate:.3} deg/yr");
    // The yearly figure is 0.75-0.95 deg/yr. A 30-day fit carries the Moon's fortnightly terms,
    // and the Sun's pull on the orbit plane peaks at the solstice (January): the band is wider here.
    assert!(rate > 0.6 && rate < 1.3, "{rate}");
}
