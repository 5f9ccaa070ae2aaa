//! The interpolated slow terms (Sun, Moon, precession-nutation on one-day Chebyshev pieces,
//! `nsel_sim::interpolation`) against their series, and a 30-day GEO propagation of the full
//! model with and without them (issue 12, speed). Both must stay far below the 0.5 m/day at which
//! the model agrees with Orekit; the bar here is 1 mm over 30 days.

use nalgebra::Vector3;
use nsel_sim::earth::{EarthOrientation, InterpolatedOrientation, TrueOfDate};
use nsel_sim::ephemeris::{Ephemeris, Interpolated, MoonMeeus, SunLowPrecision};
use nsel_sim::interpolation::{Evaluation, PIECE_S};
use nsel_sim::propagator::Perturbed;

#[path = "../examples/common/reference_case.rs"]
mod reference_case;
use reference_case::T0;

const DAYS: f64 = 30.0;

/// 30 days of times: an irregular sweep plus both sides of every piece boundary.
fn times() -> Vec<f64> {
    let mut t: Vec<f64> = (0..3000)
        .map(|i| T0 + f64::from(i) * DAYS * 86_400.0 / 3000.0 * 1.000_37 % (DAYS * 86_400.0))
        .collect();
    let first = (T0 / PIECE_S).ceil() * PIECE_S;
    for k in 0..30 {
        let edge = first + f64::from(k) * PIECE_S;
        t.extend([edge - 1e-3, edge, edge + 1e-3]);
    }
    t
}

fn max_position_error(exact: impl Ephemeris + Clone) -> (f64, f64) {
    let fast = Interpolated::new(exact.clone(), Evaluation::Interpolated);
    let mut worst: f64 = 0.0;
    let mut dist = 0.0;
    for t in times() {
        let r = exact.position(t);
        worst = worst.max((fast.position(t) - r).norm());
        dist = r.norm();
    }
    (worst, dist)
}

#[test]
fn moon_and_sun_interpolants_match_their_series() {
    let (moon, moon_r) = max_position_error(MoonMeeus);
    let (sun, sun_r) = max_position_error(SunLowPrecision);
    println!("max interpolation error over 30 days: Moon {moon:.3e} m, Sun {sun:.3e} m");
    // Both are at the round-off of the time argument: ulp(8.5e8 s) = 1.2e-7 s times the speed
    // (Moon 1 km/s, Sun 30 km/s) is 0.1 mm and 4 mm, and the series' angles (rates up to 4.8e5 deg
    // per century times t in centuries) add as much; `interpolation_error_is_at_the_round_off_of_
    // the_series` shows the series jitter by that much. 1e-13 of the distance, 1e-13 of the force.
    assert!(moon < 1e-3 && moon / moon_r < 1e-11, "Moon {moon} m");
    assert!(sun < 0.1 && sun / sun_r < 1e-12, "Sun {sun} m");
    // Exact evaluation is the series itself.
    let exact = Interpolated::new(MoonMeeus, Evaluation::Exact);
    assert_eq!(exact.position(T0 + 1234.5), MoonMeeus.position(T0 + 1234.5));
}

/// The series' own round-off: the largest second difference over 1 ms steps, where the true
/// motion contributes under 1e-8 m.
fn series_round_off(e: &dyn Ephemeris) -> f64 {
    times()
        .iter()
        .map(|&t| (e.position(t + 1e-3) - 2.0 * e.position(t) + e.position(t - 1e-3)).norm())
        .fold(0.0, f64::max)
}

#[test]
fn interpolation_error_is_at_the_round_off_of_the_series() {
    for (name, exact, fast) in [
        (
            "Moon",
            Box::new(MoonMeeus) as Box<dyn Ephemeris>,
            Box::new(Interpolated::new(MoonMeeus, Evaluation::Interpolated)) as Box<dyn Ephemeris>,
        ),
        (
            "Sun",
            Box::new(SunLowPrecision),
            Box::new(Interpolated::new(SunLowPrecision, Evaluation::Interpolated)),
        ),
    ] {
        let noise = series_round_off(exact.as_ref());
        let smooth = series_round_off(fast.as_ref());
        println!(
            "{name}: round-off jitter of the series {noise:.3e} m, of the interpolant {smooth:.3e} m"
        );
        assert!(smooth < noise, "{name}: {smooth} >= {noise}");
    }
}

#[test]
fn interpolated_earth_orientation_matches_the_series() {
    let eo = EarthOrientation::new(0.2, 37.0).unwrap();
    let fast = InterpolatedOrientation::new(eo, Evaluation::Interpolated);
    let geo = 42_164e3;
    let mut worst: f64 = 0.0;
    for t in times() {
        let d = fast.eme2000_to_earth_fixed(t) - eo.eme2000_to_earth_fixed(t);
        worst = worst.max(d.abs().max() * geo);
    }
    println!("max EME2000 -> Earth-fixed interpolation error at GEO radius: {worst:.3e} m");
    assert!(worst < 1e-6, "{worst} m");
    let exact = InterpolatedOrientation::new(eo, Evaluation::Exact);
    assert_eq!(
        exact.eme2000_to_earth_fixed(T0),
        eo.eme2000_to_earth_fixed(T0)
    );
}

#[test]
fn interpolated_true_of_date_matches_the_series() {
    let eo = EarthOrientation::new(0.2, 37.0).unwrap();
    let fast = InterpolatedOrientation::new(eo, Evaluation::Interpolated);
    let (mut matrix, mut sidereal): (f64, f64) = (0.0, 0.0);
    for t in times() {
        let ((m, gast), (m_ref, gast_ref)) = (
            TrueOfDate::precession_nutation(&fast, t),
            eo.precession_nutation(t),
        );
        matrix = matrix.max((m - m_ref).abs().max());
        let d = (gast - gast_ref).rem_euclid(std::f64::consts::TAU);
        sidereal = sidereal.max(d.min(std::f64::consts::TAU - d));
    }
    println!("max true-of-date interpolation error: matrix {matrix:.3e}, GAST {sidereal:.3e} rad");
    assert!(matrix < 1e-14 && sidereal < 1e-12, "{matrix} {sidereal}");
    let exact = InterpolatedOrientation::new(eo, Evaluation::Exact);
    assert_eq!(
        TrueOfDate::precession_nutation(&exact, T0),
        eo.precession_nutation(T0)
    );
}

#[test]
fn thirty_day_geo_propagation_is_unchanged_to_a_millimetre() {
    let eo = EarthOrientation::default();
    let sel = reference_case::selection();
    let s0 = reference_case::initial_state(&eo);
    let run = |evaluation| {
        Perturbed::from_selection_with(&sel, eo, evaluation)
            .unwrap()
            .sample(&s0, T0, DAYS * 86_400.0, 6.0 * 3_600.0)
            .unwrap()
    };
    let (fast, exact) = (run(Evaluation::Interpolated), run(Evaluation::Exact));
    assert_eq!(fast.len(), exact.len());
    let worst = fast
        .iter()
        .zip(&exact)
        .map(|(a, b)| (a.state.r - b.state.r).norm())
        .fold(0.0, f64::max);
    let drift: Vector3<f64> = exact[exact.len() - 1].state.r - s0.r;
    println!(
        "30-day GEO, interpolated vs series: max position difference {worst:.3e} m \
         (the orbit itself moves {:.0} km from its start)",
        drift.norm() / 1e3
    );
    assert!(worst < 1e-3, "{worst} m");
    // The default model is the interpolated one.
    let default = Perturbed::from_selection(&sel, eo)
        .unwrap()
        .sample(&s0, T0, DAYS * 86_400.0, 6.0 * 3_600.0)
        .unwrap();
    assert_eq!(default, fast);
}
