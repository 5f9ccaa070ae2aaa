//! Property tests of the core: conversion round trips, the linear map against inertial differencing,
//! and no panic or non-finite value for any input.
#![allow(clippy::needless_range_loop)]
mod common;

use common::*;
use nalgebra::Vector6;
use nsel::frames::state_inertial_to_hill;
use nsel::gve::gve_matrix;
use nsel::hill::hill_map;
use nsel::kepler::{eccentric_anomaly, propagate};
use nsel::{CartesianState, ClassicalElements, NonsingularElements};
use proptest::prelude::*;

/// Random orbits, with e = 0 and i = 0 exactly among them.
fn orbit(max_e: f64, max_i_deg: f64) -> impl Strategy<Value = ClassicalElements> {
    let e = prop_oneof![1 => Just(0.0), 4 => 0.0..max_e];
    let i = prop_oneof![1 => Just(0.0), 4 => 0.0..max_i_deg * DEG];
    let angle = || 0.0..std::f64::consts::TAU;
    (6.6e6..5.0e7f64, e, i, angle(), angle(), angle()).prop_map(|(a, e, i, raan, argp, f)| {
        ClassicalElements::new(a, e, i, raan, argp, f).unwrap()
    })
}

fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn conversion_round_trips(c in orbit(0.9, 170.0)) {
        let s = CartesianState::from_classical(&c, MU).unwrap();
        let n = s.to_nonsingular(MU).unwrap();
        let s2 = CartesianState::from_nonsingular(&n, MU).unwrap();
        prop_assert!((s.r - s2.r).norm() <= 1e-12 * s.r.norm());
        prop_assert!((s.v - s2.v).norm() <= 1e-12 * s.v.norm());
        let c2 = ClassicalElements::from_nonsingular(&n).unwrap();
        let s3 = CartesianState::from_classical(&c2, MU).unwrap();
        prop_assert!((s.r - s3.r).norm() <= 1e-12 * s.r.norm());
        let n2 = c2.to_nonsingular().unwrap();
        let d = nsel::hill::element_difference(&n2, &n);
        prop_assert!((d[0] / n.a).abs() < 1e-14 && d.rows(1, 5).amax() < 1e-12);
    }

    /// The map is first order: halving de cuts its error by about 4.
    #[test]
    fn linear_map_is_second_order_accurate(
        c in orbit(0.5, 150.0),
        dir in proptest::array::uniform6(-1.0..1.0f64),
        t_frac in 0.0..1.0f64,
    ) {
        prop_assume!(dir.iter().map(|x| x * x).sum::<f64>() > 0.1);
        let chief0 = c.to_nonsingular().unwrap();
        let scale = Vector6::new(2e3, 3e-5, 3e-5, 3e-5, 3e-5, 3e-5);
        let de = Vector6::from_iterator(dir.iter().zip(scale.iter()).map(|(d, s)| d * s));
        let err = |k: f64| {
            let mut x = chief0.to_array();
            for j in 0..6 { x[j] += k * de[j]; }
            let dep0 = NonsingularElements::from_array(x).unwrap();
            let t = t_frac * nsel::kepler::period(&chief0, MU).unwrap();
            let (ch, dep) = (propagate(&chief0, t, MU).unwrap(), propagate(&dep0, t, MU).unwrap());
            let exact = state_inertial_to_hill(
                &CartesianState::from_nonsingular(&ch, MU).unwrap(),
                &CartesianState::from_nonsingular(&dep, MU).unwrap(),
            ).unwrap().to_vector();
            let lin = hill_map(&ch, MU).unwrap() * nsel::hill::element_difference(&dep, &ch);
            (lin.rows(0, 3) - exact.rows(0, 3)).norm()
        };
        let (e1, e2) = (err(1.0), err(0.5));
        prop_assert!(e1 > 1e-6, "error {e1:e} is at the rounding floor");
        let ratio = e1 / e2;
        prop_assert!((3.0..5.0).contains(&ratio), "ratio {ratio} ({e1:e} / {e2:e})");
    }

    #[test]
    fn no_panic_and_no_nan_for_any_input(x in proptest::array::uniform6(proptest::num::f64::ANY), mu in proptest::num::f64::ANY) {
        if let Ok(c) = ClassicalElements::new(x[0], x[1], x[2], x[3], x[4], x[5]) {
            if let Ok(n) = c.to_nonsingular() { prop_assert!(all_finite(&n.to_array())); }
        }
        let n = NonsingularElements { a: x[0], xi: x[1], eta: x[2], zeta: x[3], psi: x[4], lambda: x[5] };
        if let Ok(s) = CartesianState::from_nonsingular(&n, mu) {
            prop_assert!(all_finite(s.r.as_slice()) && all_finite(s.v.as_slice()));
        }
        if let Ok(m) = hill_map(&n, mu) { prop_assert!(all_finite(m.as_slice())); }
        if let Ok(m) = nsel::hill::hill_map_inverse(&n, mu) { prop_assert!(all_finite(m.as_slice())); }
        if let Ok(g) = gve_matrix(&n, mu) { prop_assert!(all_finite(g.as_slice())); }
        if let Ok(p) = propagate(&n, x[3], mu) { prop_assert!(all_finite(&p.to_array())); }
        if let Ok(t) = nsel::kepler::time_to_true_longitude(&n, x[4], mu) { prop_assert!(t.is_finite()); }
        if let Ok(e) = eccentric_anomaly(x[0], x[1]) { prop_assert!(e.is_finite()); }
        let s = CartesianState { r: [x[0], x[1], x[2]].into(), v: [x[3], x[4], x[5]].into() };
        if let Ok(n) = s.to_nonsingular(mu) { prop_assert!(all_finite(&n.to_array())); }
        if let Ok(c) = s.to_classical(mu) { prop_assert!(all_finite(&[c.a, c.e, c.i, c.raan, c.argp, c.f])); }
        if let Ok(h) = nsel::HillFrame::of(&s) { let _ = h; }
        if let Ok(h) = state_inertial_to_hill(&s, &s) { prop_assert!(all_finite(h.to_vector().as_slice())); }
        if let Ok(m) = nsel::hcw::hcw_transition(x[0], x[1]) { prop_assert!(all_finite(m.as_slice())); }
    }

    /// Physical-scale states, valid or not (hyperbolic, retrograde, ...), never panic.
    #[test]
    fn no_panic_for_physical_scale_states(r in proptest::array::uniform3(-5e7..5e7f64), v in proptest::array::uniform3(-2e4..2e4f64)) {
        let s = CartesianState { r: r.into(), v: v.into() };
        if let Ok(n) = s.to_nonsingular(MU) {
            let s2 = CartesianState::from_nonsingular(&n, MU).unwrap();
            prop_assert!((s2.r - s.r).norm() <= 1e-9 * s.r.norm());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The returned burns satisfy B dv = de to 1e-9 relative, with a certified small gap.
    #[test]
    fn planner_meets_the_constraint(
        c in orbit(0.7, 170.0),
        de in proptest::array::uniform5(-1.0..1.0f64),
        n_idx in 0usize..4,
    ) {
        let spacing = [30.0, 10.0, 5.0, 1.0][n_idx] * DEG;
        let n0 = c.to_nonsingular().unwrap();
        let b = nsel::plan::control_matrix(&n0, spacing, MU).unwrap();
        let de = nalgebra::Vector5::new(1e3 * de[0], 1e-3 * de[1], 1e-3 * de[2], 1e-3 * de[3], 1e-3 * de[4]);
        let problem = nsel::plan::ImpulseProblem::new(&b, &de).unwrap();
        let sol = nsel::plan::clarabel_backend::solve_clarabel(&problem, &Default::default()).unwrap();
        let dv = nalgebra::DVector::from_iterator(3 * sol.dv.len(), sol.dv.iter().flatten().copied());
        let got = &b * dv;
        // Relative in each row's own units: the residual divided by the row's largest entry,
        // against the size of de in the same units.
        let scaled = |v: &nalgebra::Vector5<f64>| nalgebra::Vector5::from_fn(|i, _| v[i] / b.row(i).amax());
        let (res, size) = (scaled(&(got - de)).amax(), scaled(&de).amax());
        prop_assert!(res <= 1e-9 * size, "residual {res:e} vs {size:e}");
        prop_assert!(sol.relative_gap() <= 1e-6, "gap {}", sol.relative_gap());
    }
}
