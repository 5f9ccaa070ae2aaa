//! The linear map of Eq (35), the GVE of Eqs (56)-(61), the Hill frame and HCW, all against finite
//! differences of exact functions.
#![allow(clippy::needless_range_loop)]
mod common;

use common::*;
use nalgebra::{Vector3, Vector6};
use nsel::frames::{state_hill_to_inertial, state_inertial_to_hill};
use nsel::gve::{gve_matrix, impulse_element_change};
use nsel::hcw::hcw_transition;
use nsel::hill::{element_difference, hill_map, hill_map_inverse};
use nsel::kepler::propagate_cartesian;
use nsel::{CartesianState, FrameVector, HillFrame, NonsingularElements};

fn perturbed(n: &NonsingularElements, k: usize, eps: f64) -> NonsingularElements {
    let mut x = n.to_array();
    x[k] += eps;
    NonsingularElements::from_array(x).unwrap()
}

/// Element steps for the finite differences: 1 m in a, 1e-7 in the others.
const STEPS: [f64; 6] = [1.0, 1e-7, 1e-7, 1e-7, 1e-7, 1e-7];

#[test]
fn hill_map_matches_finite_differences() {
    for (name, c) in test_orbits() {
        let chief_n = c.to_nonsingular().unwrap();
        let chief = CartesianState::from_nonsingular(&chief_n, MU).unwrap();
        let a = hill_map(&chief_n, MU).unwrap();
        for k in 0..6 {
            let hill = |eps: f64| {
                let dep =
                    CartesianState::from_nonsingular(&perturbed(&chief_n, k, eps), MU).unwrap();
                state_inertial_to_hill(&chief, &dep).unwrap().to_vector()
            };
            let fd = (hill(STEPS[k]) - hill(-STEPS[k])) / (2.0 * STEPS[k]);
            let col = a.column(k);
            // Rounding floor of the difference quotient: |state| eps / step, with margin.
            let floor =
                [chief.r.norm(), chief.v.norm()].map(|x| 64.0 * f64::EPSILON * x / STEPS[k]);
            for row in 0..6 {
                let block = col.rows(3 * (row / 3), 3).norm();
                let tol = 1e-7 * block + floor[row / 3];
                assert!(
                    (fd[row] - col[row]).abs() <= tol,
                    "{name}: A[{row},{k}] = {:e}, finite difference {:e}",
                    col[row],
                    fd[row]
                );
            }
        }
        let inv = hill_map_inverse(&chief_n, MU).unwrap();
        let de = Vector6::new(3.0, 2e-6, -1e-6, 5e-7, -4e-7, 1e-6);
        let back = inv * (a * de);
        for k in 0..6 {
            assert!(
                (back[k] - de[k]).abs() <= 1e-9 * de[k].abs(),
                "{name}: inverse, component {k}"
            );
        }
    }
}

#[test]
fn gve_matches_exact_impulse() {
    for (name, c) in test_orbits() {
        let n = c.to_nonsingular().unwrap();
        let s = CartesianState::from_nonsingular(&n, MU).unwrap();
        let frame = HillFrame::of(&s).unwrap();
        let g = gve_matrix(&n, MU).unwrap();
        let dvs = 1e-3;
        for axis in 0..3 {
            let elems = |sign: f64| {
                let mut dv = Vector3::zeros();
                dv[axis] = sign * dvs;
                let kicked = s.with_impulse(frame.to_inertial(FrameVector::from_vector(dv)));
                kicked.to_nonsingular(MU).unwrap()
            };
            let (plus, minus) = (elems(1.0), elems(-1.0));
            let fd: Vector6<f64> = element_difference(&plus, &minus) / (2.0 * dvs);
            for row in 0..6 {
                // Relative agreement per row, above the rounding floor |element| eps / dv.
                let magnitude = if row == 0 { n.a } else { 8.0 };
                let tol = 1e-6 * g.row(row).abs().max() + 64.0 * f64::EPSILON * magnitude / dvs;
                assert!(
                    (fd[row] - g[(row, axis)]).abs() <= tol,
                    "{name}: G[{row},{axis}] = {:e}, finite difference {:e}",
                    g[(row, axis)],
                    fd[row]
                );
            }
        }
        let de = impulse_element_change(&n, FrameVector::new(0.1, 0.2, 0.3), MU).unwrap();
        assert!((de - g * Vector3::new(0.1, 0.2, 0.3)).norm() == 0.0);
    }
}

#[test]
fn hill_frame_velocity_is_the_rotating_derivative() {
    for (name, c) in test_orbits() {
        let chief = CartesianState::from_classical(&c, MU).unwrap();
        let mut dc = c;
        dc.a += 300.0;
        dc.f += 1e-5;
        dc.i += 1e-5;
        let deputy = CartesianState::from_classical(&dc, MU).unwrap();
        let at = |t: f64| {
            let ch = propagate_cartesian(&chief, t, MU).unwrap();
            let de = propagate_cartesian(&deputy, t, MU).unwrap();
            state_inertial_to_hill(&ch, &de).unwrap().to_vector()
        };
        let h = 1.0;
        let fd = (at(h) - at(-h)) / (2.0 * h);
        let x0 = at(0.0);
        let err = (fd.rows(0, 3) - x0.rows(3, 3)).norm();
        assert!(
            err <= 1e-6 * x0.rows(3, 3).norm().max(1e-3),
            "{name}: {err:e}"
        );
        // And the inverse transformation.
        let back = state_hill_to_inertial(&chief, &nsel::HillState::from_vector(&x0)).unwrap();
        assert!(
            (back.r - deputy.r).norm() < 1e-6 && (back.v - deputy.v).norm() < 1e-9,
            "{name}"
        );
    }
}

#[test]
fn hcw_transition_solves_eq36() {
    let n = (MU / A_GEO.powi(3)).sqrt();
    let x0 = Vector6::new(100.0, -50.0, 30.0, 0.01, -0.02, 0.005);
    let state = |t: f64| hcw_transition(n, t).unwrap() * x0;
    for t in [0.0, 1000.0, 30_000.0, 86_000.0] {
        let h = 1.0;
        let (xp, xm, x) = (state(t + h), state(t - h), state(t));
        let vel = (xp - xm) / (2.0 * h);
        let acc = (xp - 2.0 * x + xm) / (h * h);
        assert!((vel.rows(0, 3) - x.rows(3, 3)).norm() < 1e-8);
        let resid = [
            acc[0] - 2.0 * n * x[4] - 3.0 * n * n * x[0],
            acc[1] + 2.0 * n * x[3],
            acc[2] + n * n * x[2],
        ];
        for r in resid {
            assert!(r.abs() < 1e-10, "t={t}: {r:e}");
        }
    }
    assert!((hcw_transition(n, 0.0).unwrap() - nalgebra::Matrix6::identity()).norm() == 0.0);
    let (t1, t2) = (1234.0, 5678.0);
    let comp = hcw_transition(n, t1).unwrap() * hcw_transition(n, t2).unwrap();
    assert!((comp - hcw_transition(n, t1 + t2).unwrap()).norm() < 1e-9);
}

/// ERRATA 1: Eq (31) as printed has the wrong sign. The finite difference of cos(theta) i with respect
/// to zeta and psi agrees with the corrected "+" form and not with the printed one.
#[test]
fn eq31_sign_typo() {
    let c =
        nsel::ClassicalElements::new(A_GEO, 0.1, 10.0 * DEG, 35.0 * DEG, 60.0 * DEG, 20.0 * DEG)
            .unwrap();
    let n = c.to_nonsingular().unwrap();
    let theta = c.argp + c.f;
    let incl = |m: &NonsingularElements| nsel::ClassicalElements::from_nonsingular(m).unwrap().i;
    let s2 = n.zeta * n.zeta + n.psi * n.psi;
    let lam = n.lambda;
    let bracket = (n.zeta * lam.sin() + n.psi * lam.cos()) / s2;
    let corrected = |coef: f64| 2.0 / n.cos_half_inclination() * bracket * coef;
    for (k, coef) in [(3, n.zeta), (4, n.psi)] {
        let eps = 1e-7;
        let di = (incl(&perturbed(&n, k, eps)) - incl(&perturbed(&n, k, -eps))) / (2.0 * eps);
        let fd = theta.cos() * di;
        assert!(
            (fd - corrected(coef)).abs() <= 1e-6 * fd.abs(),
            "{fd} vs {}",
            corrected(coef)
        );
        assert!(
            (fd + corrected(coef)).abs() > 0.5 * fd.abs(),
            "the printed sign would match"
        );
    }
}
