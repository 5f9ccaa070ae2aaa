//! Exact two-body propagation against Kepler's equation residuals and an independent RK4 integration.
mod common;

use common::*;
use nsel::kepler::{
    eccentric_anomaly, period, propagate, propagate_cartesian, time_to_true_longitude,
};
use nsel::{CartesianState, NonsingularElements};

#[test]
fn kepler_equation_to_machine_precision() {
    for ie in 0..100 {
        let e = ie as f64 / 100.0 * 0.999_999;
        for im in -200..=200 {
            let m = im as f64 * 0.05;
            let ecc = eccentric_anomaly(m, e).unwrap();
            let resid = ecc - e * ecc.sin() - m;
            assert!(
                resid.abs() <= 8.0 * f64::EPSILON * m.abs().max(1.0),
                "e={e} M={m} r={resid:e}"
            );
        }
    }
    assert!(eccentric_anomaly(f64::NAN, 0.1).is_err());
    assert!(eccentric_anomaly(1.0, 1.0).is_err());
}

#[test]
fn propagation_matches_rk4() {
    for (name, c) in test_orbits() {
        let s = CartesianState::from_classical(&c, MU).unwrap();
        let n = s.to_nonsingular(MU).unwrap();
        let t = 0.37 * period(&n, MU).unwrap();
        let exact = propagate_cartesian(&s, t, MU).unwrap();
        let num = rk4(&s, t, 20_000, MU);
        assert!(
            (exact.r - num.r).norm() <= 1e-6 * s.r.norm(),
            "{name}: {:e}",
            (exact.r - num.r).norm()
        );
    }
}

#[test]
fn full_period_returns_and_longitude_targets() {
    for (name, c) in test_orbits() {
        let n = c.to_nonsingular().unwrap();
        let t = period(&n, MU).unwrap();
        let back = propagate(&n, t, MU).unwrap();
        let d = nsel::hill::element_difference(&back, &n)[5];
        assert!(d.abs() < 1e-12, "{name}: {d:e}");
        for target in [0.1, 1.0, 3.0, 6.0] {
            let dt = time_to_true_longitude(&n, n.lambda + target, MU).unwrap();
            assert!(dt > 0.0 && dt <= t);
            let at = propagate(&n, dt, MU).unwrap();
            let miss = nsel::hill::element_difference(&at, &n.with_lambda(n.lambda + target))[5];
            assert!(miss.abs() < 1e-11, "{name}: {miss:e}");
        }
        assert!((time_to_true_longitude(&n, n.lambda, MU).unwrap() - t).abs() < 1e-9 * t);
    }
    let bad = NonsingularElements {
        a: 1e7,
        xi: 0.0,
        eta: 0.0,
        zeta: 0.0,
        psi: 0.0,
        lambda: f64::INFINITY,
    };
    assert!(propagate(&bad, 1.0, MU).is_err());
}
