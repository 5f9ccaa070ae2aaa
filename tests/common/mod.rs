//! Shared helpers of the integration tests: test orbits and independent textbook formulas.
#![allow(dead_code)]

pub mod invariants;

use nalgebra::Vector3;
use nsel::{CartesianState, ClassicalElements, MU_EARTH};

pub const MU: f64 = MU_EARTH;
pub const DEG: f64 = std::f64::consts::PI / 180.0;
pub const A_GEO: f64 = 42_164.0e3;

/// Orbits the physics is checked on: circular equatorial, circular inclined, eccentric equatorial,
/// eccentric inclined with non-zero raan and argp, near-GEO (Table 1's chief), and a LEO.
pub fn test_orbits() -> Vec<(&'static str, ClassicalElements)> {
    let c = |a, e, i: f64, raan: f64, argp: f64, f: f64| {
        ClassicalElements::new(a, e, i * DEG, raan * DEG, argp * DEG, f * DEG).unwrap()
    };
    vec![
        ("circular equatorial", c(A_GEO, 0.0, 0.0, 0.0, 0.0, 30.0)),
        ("circular inclined", c(A_GEO, 0.0, 10.0, 40.0, 0.0, 75.0)),
        ("eccentric equatorial", c(A_GEO, 0.1, 0.0, 0.0, 20.0, 130.0)),
        ("eccentric inclined", c(A_GEO, 0.2, 10.0, 35.0, 60.0, 200.0)),
        ("table 1 chief", c(A_GEO, 0.0001, 0.001, 0.0, 0.0, 0.0)),
        ("leo", c(7000.0e3, 0.01, 98.0, 250.0, 90.0, 300.0)),
    ]
}

/// Textbook classical -> Cartesian through the perifocal frame and the 3-1-3 rotation
/// (Vallado, Algorithm 10), written independently of nsel.
pub fn textbook_cartesian(c: &ClassicalElements, mu: f64) -> (Vector3<f64>, Vector3<f64>) {
    let p = c.a * (1.0 - c.e * c.e);
    let r = p / (1.0 + c.e * c.f.cos());
    let r_pqw = Vector3::new(r * c.f.cos(), r * c.f.sin(), 0.0);
    let v_pqw = Vector3::new(
        -(mu / p).sqrt() * c.f.sin(),
        (mu / p).sqrt() * (c.e + c.f.cos()),
        0.0,
    );
    let (so, co) = c.raan.sin_cos();
    let (sw, cw) = c.argp.sin_cos();
    let (si, ci) = c.i.sin_cos();
    let rot = nalgebra::Matrix3::new(
        co * cw - so * sw * ci,
        -co * sw - so * cw * ci,
        so * si,
        so * cw + co * sw * ci,
        -so * sw + co * cw * ci,
        -co * si,
        sw * si,
        cw * si,
        ci,
    );
    (rot * r_pqw, rot * v_pqw)
}

/// Two-body acceleration.
fn accel(r: &Vector3<f64>, mu: f64) -> Vector3<f64> {
    -mu * r / r.norm().powi(3)
}

/// Fixed-step RK4 integration of two-body motion: an independent check of Kepler propagation.
pub fn rk4(state: &CartesianState, dt: f64, steps: usize, mu: f64) -> CartesianState {
    let h = dt / steps as f64;
    let (mut r, mut v) = (state.r, state.v);
    for _ in 0..steps {
        let (k1r, k1v) = (v, accel(&r, mu));
        let (k2r, k2v) = (v + k1v * (h / 2.0), accel(&(r + k1r * (h / 2.0)), mu));
        let (k3r, k3v) = (v + k2v * (h / 2.0), accel(&(r + k2r * (h / 2.0)), mu));
        let (k4r, k4v) = (v + k3v * h, accel(&(r + k3r * h), mu));
        r += (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    }
    CartesianState { r, v }
}

/// Largest absolute difference between two equally long slices.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Plans the paper's Example `k` with its own spacing, over `revolutions` orbits (the paper's
/// count when `None`), with the given strategy.
pub fn run_paper_example(
    k: u32,
    revolutions: Option<usize>,
    strategy: nsel::plan::Strategy,
) -> nsel::plan::Plan {
    let s = nsel::plan::examples::paper_example(k).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU).unwrap();
    let cfg = nsel::plan::PlanConfig::new(s.burn_spacing, revolutions.unwrap_or(s.revolutions))
        .with_strategy(strategy);
    nsel::plan::plan(&init, &s.target_elements().unwrap(), &cfg).unwrap()
}
