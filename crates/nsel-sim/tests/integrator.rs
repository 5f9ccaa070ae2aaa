//! DOP853 and its dense output against closed-form solutions.

use nalgebra::{SVector, Vector2};
use nsel_sim::integrator::{Dop853, Ode, Settings};

struct Oscillator;

impl Ode<2> for Oscillator {
    fn derivative(&self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Vector2::new(y[1], -y[0])
    }
}

fn settings(tol: f64) -> Settings {
    Settings {
        rtol: tol,
        atol: tol,
        h_max: 10.0,
        max_steps: 100_000,
    }
}

#[test]
fn dop853_reaches_the_end_exactly_and_meets_its_tolerance() {
    let t_end = 20.0 * std::f64::consts::PI + 0.3;
    let mut s = Dop853::new(&Oscillator, 0.0, Vector2::new(1.0, 0.0), settings(1e-12)).unwrap();
    while s.t() < t_end {
        s.step(t_end).unwrap();
    }
    assert_eq!(s.t(), t_end);
    let err = (s.y() - Vector2::new(t_end.cos(), -t_end.sin())).norm();
    assert!(err < 1e-10, "global error {err:e}");
}

#[test]
fn dop853_error_falls_with_the_tolerance_at_high_order() {
    // An 8th-order method: the step count grows like tol^(-1/8), so 1e4 in tol is ~3.2x steps.
    let t_end = 10.0;
    let run = |tol| {
        let mut s = Dop853::new(&Oscillator, 0.0, Vector2::new(1.0, 0.0), settings(tol)).unwrap();
        while s.t() < t_end {
            s.step(t_end).unwrap();
        }
        (
            s.steps(),
            (s.y() - Vector2::new(t_end.cos(), -t_end.sin())).norm(),
        )
    };
    let (n1, e1) = run(1e-6);
    let (n2, e2) = run(1e-10);
    assert!(e2 < e1 * 1e-3, "{e1:e} -> {e2:e}");
    let ratio = n2 as f64 / n1 as f64;
    assert!(ratio > 2.0 && ratio < 5.0, "steps {n1} -> {n2}");
}

#[test]
fn dense_output_is_accurate_inside_every_step() {
    let t_end = 12.0;
    let mut s = Dop853::new(&Oscillator, 0.0, Vector2::new(1.0, 0.0), settings(1e-12)).unwrap();
    let mut worst: f64 = 0.0;
    let mut steps = 0;
    while s.t() < t_end {
        let step = s.step(t_end).unwrap();
        steps += 1;
        for k in 0..=10 {
            let t = step.t0 + step.h * f64::from(k) / 10.0;
            let y = step.interpolate(t);
            worst = worst.max((y - Vector2::new(t.cos(), -t.sin())).norm());
        }
        // The interpolant meets the step's ends.
        assert!((step.interpolate(step.t1()) - s.y()).norm() < 1e-14);
    }
    // Long steps (about 0.2 here), so the interpolation is really tested.
    assert!(steps > 3 && steps < 120, "{steps} steps");
    assert!(worst < 1e-10, "dense output error {worst:e}");
}

#[test]
fn invalid_settings_are_rejected() {
    let bad = Settings {
        rtol: 0.0,
        ..Settings::default()
    };
    assert!(Dop853::new(&Oscillator, 0.0, Vector2::new(1.0, 0.0), bad).is_err());
    let mut s = Dop853::new(&Oscillator, 0.0, Vector2::new(1.0, 0.0), settings(1e-9)).unwrap();
    assert!(s.step(0.0).is_err());
}

#[test]
fn a_given_first_step_is_taken_and_checked() {
    let t_end = 20.0 * std::f64::consts::PI + 0.3;
    let start = |h0| {
        Dop853::with_first_step(
            &Oscillator,
            0.0,
            Vector2::new(1.0, 0.0),
            settings(1e-12),
            h0,
        )
    };
    let mut s = start(0.01).unwrap();
    assert_eq!(s.step(t_end).unwrap().h, 0.01);
    while s.t() < t_end {
        s.step(t_end).unwrap();
    }
    let err = (s.y() - Vector2::new(t_end.cos(), -t_end.sin())).norm();
    assert!(err < 1e-10, "global error {err:e}");
    // A first step far too large is capped at h_max (10), then rejected and shrunk like any other.
    let mut big = start(1e3).unwrap();
    let h = big.step(t_end).unwrap().h;
    assert!(h < 2.0 && big.steps() > 1, "{h}");
    for h0 in [0.0, -1.0, f64::NAN] {
        assert!(start(h0).is_err());
    }
}
