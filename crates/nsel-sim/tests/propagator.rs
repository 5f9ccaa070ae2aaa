//! The Perturbed propagator: two-body exactness, exact stops at a time and at a true longitude
//! (with the 2 pi wrap), step handlers and sampling.

use nalgebra::Vector3;
use nsel_core::{CartesianState, kepler};
use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::EarthOrientation;
use nsel_sim::integrator::Settings;
use nsel_sim::propagator::{NoHandler, Perturbed, StepHandler, StepInterpolator};

const T0: f64 = 852_033_669.184; // 2027-01-01T00:00:00 UTC in TT seconds since J2000

fn geo_like() -> CartesianState {
    // a = 42 300 km, e = 0.01, i = 3 deg: a non-trivial orbit near GEO.
    let a = 42_300e3;
    let r_p = a * 0.99;
    let v_p = (MU_EARTH * (2.0 / r_p - 1.0 / a)).sqrt();
    let i = 3f64.to_radians();
    CartesianState {
        r: Vector3::new(r_p, 0.0, 0.0),
        v: Vector3::new(0.0, v_p * i.cos(), v_p * i.sin()),
    }
}

/// Two-body motion at tight tolerances, to test the integration against Kepler at the mm level.
fn two_body() -> Perturbed {
    let tight = Settings {
        rtol: 1e-12,
        atol: 1e-6,
        ..Settings::default()
    };
    Perturbed::new(MU_EARTH, tight, EarthOrientation::default()).unwrap()
}

#[test]
fn two_body_coast_matches_kepler() {
    let s0 = geo_like();
    let dt = 3.3 * 86_400.0;
    let s1 = two_body().coast(&s0, T0, dt, &mut NoHandler).unwrap();
    let k = kepler::propagate_cartesian(&s0, dt, MU_EARTH).unwrap();
    assert!((s1.r - k.r).norm() < 1e-3, "{} m", (s1.r - k.r).norm());
    assert!((s1.v - k.v).norm() < 1e-7);
}

struct Collect(Vec<(f64, f64)>);

impl StepHandler for Collect {
    fn handle_step(&mut self, step: &StepInterpolator<'_>) {
        self.0.push((step.t_start(), step.t_end()));
    }
}

#[test]
fn steps_tile_the_coast_exactly() {
    let mut c = Collect(Vec::new());
    let dt = 86_400.0 * 1.7;
    two_body().coast(&geo_like(), T0, dt, &mut c).unwrap();
    assert_eq!(c.0.first().unwrap().0, T0);
    assert!((c.0.last().unwrap().1 - (T0 + dt)).abs() < 1e-6);
    for w in c.0.windows(2) {
        assert_eq!(w[0].1, w[1].0);
    }
}

#[test]
fn an_hour_long_coast_starts_on_the_orbits_time_scale() {
    // The first step is rtol^(1/8) sqrt(r^3 / mu) (770 s at GEO), not Hairer's 0.1 s: the hour
    // between two of a plan's candidate burns takes two steps, with the default tolerances.
    let p = Perturbed::new(MU_EARTH, Settings::default(), EarthOrientation::default()).unwrap();
    let mut c = Collect(Vec::new());
    let s1 = p.coast(&geo_like(), T0, 3600.0, &mut c).unwrap();
    assert!(c.0.len() <= 2, "{} steps", c.0.len());
    assert!((c.0[0].1 - c.0[0].0 - 770.0).abs() < 10.0, "{:?}", c.0[0]);
    let k = kepler::propagate_cartesian(&geo_like(), 3600.0, MU_EARTH).unwrap();
    assert!((s1.r - k.r).norm() < 1e-3, "{} m", (s1.r - k.r).norm());
}

#[test]
fn sampling_reads_the_dense_output() {
    let s0 = geo_like();
    let p = two_body();
    let samples = p.sample(&s0, T0, 2.0 * 86_400.0, 600.0).unwrap();
    assert_eq!(samples.len(), 289);
    for s in samples.iter().step_by(37) {
        let k = kepler::propagate_cartesian(&s0, s.t_tt_j2000_s - T0, MU_EARTH).unwrap();
        assert!((s.state.r - k.r).norm() < 1e-3);
    }
    assert_eq!(samples[0].state, s0);
}

#[test]
fn coast_to_true_longitude_stops_exactly_across_the_wrap() {
    let s0 = geo_like();
    let p = two_body();
    let lam0 = s0.to_nonsingular(MU_EARTH).unwrap().lambda;
    // Start on an unwrapped branch two turns up; the target is 3.5 turns later.
    let start = lam0 + 4.0 * std::f64::consts::PI;
    let target = start + 7.0 * std::f64::consts::PI + 0.25;
    let (t, s) = p
        .coast_to_true_longitude(&s0, T0, start, target, &mut NoHandler)
        .unwrap();
    let lam = s.to_nonsingular(MU_EARTH).unwrap().lambda;
    let d = (lam - target).rem_euclid(std::f64::consts::TAU);
    assert!(d.min(std::f64::consts::TAU - d) < 1e-10, "miss {d:e} rad");
    // Kepler's time to the same longitude: three full turns, then the rest (which nsel-core
    // counts within one period).
    let n0 = s0.to_nonsingular(MU_EARTH).unwrap();
    let dt = 3.0 * kepler::period(&n0, MU_EARTH).unwrap()
        + kepler::time_to_true_longitude(&n0, target, MU_EARTH).unwrap();
    assert!((t - T0 - dt).abs() < 1e-4, "{} s vs {} s", t - T0, dt);
}

#[test]
fn coast_to_true_longitude_checks_its_branch_and_limit() {
    let s0 = geo_like();
    let p = two_body();
    let lam0 = s0.to_nonsingular(MU_EARTH).unwrap().lambda;
    assert!(
        p.coast_to_true_longitude(&s0, T0, lam0 + 1.0, lam0 + 2.0, &mut NoHandler)
            .is_err()
    );
    assert!(
        p.coast_to_true_longitude(&s0, T0, lam0, lam0 - 1.0, &mut NoHandler)
            .is_err()
    );
    let short = two_body().with_max_coast(3_600.0);
    let e = short.coast_to_true_longitude(&s0, T0, lam0, lam0 + 3.0, &mut NoHandler);
    assert!(matches!(e, Err(nsel_sim::Error::EventNotFound { .. })));
}

#[test]
fn the_propagator_and_its_forces_are_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Perturbed>();
    check::<nsel_sim::forces::Geopotential>();
    check::<nsel_sim::forces::ThirdBody>();
    check::<nsel_sim::forces::SolarRadiationPressure>();
}

#[test]
fn perturbed_longitude_stop_agrees_with_a_timed_coast() {
    use nsel_sim::propagator::{ForceSelection, Spacecraft};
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
    let s0 = geo_like();
    let lam0 = s0.to_nonsingular(MU_EARTH).unwrap().lambda;
    let target = lam0 + 2.0 * std::f64::consts::TAU + 1.0;
    let (t, s) = p
        .coast_to_true_longitude(&s0, T0, lam0, target, &mut NoHandler)
        .unwrap();
    let lam = s.to_nonsingular(MU_EARTH).unwrap().lambda;
    let miss = (lam - target).rem_euclid(std::f64::consts::TAU);
    assert!(
        miss.min(std::f64::consts::TAU - miss) < 1e-9,
        "miss {miss:e}"
    );
    // The same flight as a timed coast, and in two legs.
    let timed = p.coast(&s0, T0, t - T0, &mut NoHandler).unwrap();
    assert!(
        (timed.r - s.r).norm() < 1e-2,
        "{} m",
        (timed.r - s.r).norm()
    );
    let half = p.coast(&s0, T0, 0.5 * (t - T0), &mut NoHandler).unwrap();
    let legs = p
        .coast(&half, T0 + 0.5 * (t - T0), 0.5 * (t - T0), &mut NoHandler)
        .unwrap();
    assert!((legs.r - s.r).norm() < 1e-2, "{} m", (legs.r - s.r).norm());
}
