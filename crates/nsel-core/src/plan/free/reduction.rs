//! Newton's method on the optimality conditions of the continuous problem with a fixed number of
//! burns: the "local reduction" of semi-infinite programming (Hettich & Kortanek 1993, "Semi-
//! infinite programming: theory, methods, and applications", SIAM Review 35(3), Sec 7.2).
//!
//! At an optimum with k burns at longitudes `l_i`, of sizes `s_i > 0` along the primer
//! `u_i = B(l_i)^T p` (Lawden's condition: `dv_i = s_i u_i`), the dual p and the burns satisfy
//!
//! ```text
//! sum_i s_i B(l_i) u_i = de      (the change is made, 5 equations)
//! (|u_i|^2 - 1) / 2    = 0       (each burn is where g = 1, k equations)
//! u_i . u_i'           = 0       (... at a maximum of g, k equations; u' = B'(l)^T p)
//! ```
//!
//! 5 + 2k equations in the 5 + 2k unknowns (p, l, s). From the grid solution, whose active burns
//! cluster around the optimum's, Newton's method converges quadratically where the exchange's
//! fixed-point rounds converge linearly. Its answer is only a guess of where the burns go: the
//! caller solves the SOCP on those longitudes and certifies it over the continuum as any other.

use alloc::vec::Vec;

use nalgebra::{DMatrix, DVector, Matrix5x3, Vector5};

use super::control_poly::ControlPoly;

/// Most Newton steps.
const STEPS: usize = 25;
/// Most burns the reduction handles (beyond, the exchange does the work).
const MAX_BURNS: usize = 8;
/// Converged when no unknown moves by more than this (rad, and relative for p and s).
const STEP_TOL: f64 = 1e-13;

/// The burns of a converged reduction (caller's units).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Reduced {
    /// Longitudes of the burns, rad, in the order of the start.
    pub longitudes: Vec<f64>,
    /// Their dv, m/s (local frame): `s_i B(l_i)^T p`.
    pub dv: Vec<[f64; 3]>,
    /// The dual p.
    pub dual: Vector5<f64>,
    /// Newton steps taken.
    pub steps: u32,
}

/// Newton's method from the burns `start` (longitude, size in m/s) and dual `dual` for the change
/// `de` on the orbit of `control`, in the rows equilibrated by `row_scale` (the D of
/// [`crate::plan::ImpulseProblem::row_scale`], no row dropped). `None` if it does not converge, a
/// burn's size turns non-positive, or a longitude moves by more than `max_move` (rad): the start
/// was not near an optimum of that many burns.
pub(super) fn reduce(
    control: &ControlPoly,
    de: &Vector5<f64>,
    row_scale: &Vector5<f64>,
    dual: &Vector5<f64>,
    start: &[(f64, f64)],
    max_move: f64,
) -> Option<Reduced> {
    let k = start.len();
    let d = *row_scale;
    if k == 0 || k > MAX_BURNS || d.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return None;
    }
    // B~ = D B, de~ = D de, p~ = p / D, so that p . B = p~ . B~.
    let e = de.component_mul(&d);
    let mut p = dual.component_div(&d);
    let mut l: Vec<f64> = start.iter().map(|b| b.0).collect();
    let mut s: Vec<f64> = start.iter().map(|b| b.1).collect();
    let n = 5 + 2 * k;
    for step_count in 1..=STEPS {
        let mut jac = DMatrix::<f64>::zeros(n, n);
        let mut res = DVector::<f64>::zeros(n);
        for r in 0..5 {
            res[r] = -e[r];
        }
        for i in 0..k {
            let [b, b1, b2] = control.derivatives(l[i]).map(|m| scale_rows(&m, &d));
            let (u, u1, u2) = (b.transpose() * p, b1.transpose() * p, b2.transpose() * p);
            let (bu, bu1, b1u) = (b * u, b * u1, b1 * u);
            let (col_l, col_s) = (5 + i, 5 + k + i);
            let (row_g, row_slope) = (5 + i, 5 + k + i);
            for r in 0..5 {
                res[r] += s[i] * bu[r];
                for c in 0..5 {
                    jac[(r, c)] += s[i] * b.row(r).dot(&b.row(c));
                }
                jac[(r, col_l)] = s[i] * (b1u[r] + bu1[r]);
                jac[(r, col_s)] = bu[r];
                jac[(row_g, r)] = bu[r];
                jac[(row_slope, r)] = bu1[r] + b1u[r];
            }
            res[row_g] = 0.5 * (u.norm_squared() - 1.0);
            res[row_slope] = u.dot(&u1);
            jac[(row_g, col_l)] = u.dot(&u1);
            jac[(row_slope, col_l)] = u1.norm_squared() + u.dot(&u2);
        }
        let step = jac.lu().solve(&(-res))?;
        if step.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let mut moved: f64 = 0.0;
        for r in 0..5 {
            p[r] += step[r];
            moved = moved.max(step[r].abs() / p.amax().max(f64::MIN_POSITIVE));
        }
        for i in 0..k {
            l[i] += step[5 + i];
            s[i] += step[5 + k + i];
            moved = moved
                .max(step[5 + i].abs())
                .max(step[5 + k + i].abs() / s[i].abs().max(f64::MIN_POSITIVE));
            if s[i] <= 0.0 || (l[i] - start[i].0).abs() > max_move {
                return None;
            }
        }
        if moved <= STEP_TOL {
            let dual = p.component_mul(&d);
            let dv = l
                .iter()
                .zip(&s)
                .map(|(&l, &s)| {
                    let u = control.derivatives(l)[0].transpose() * dual;
                    [s * u[0], s * u[1], s * u[2]]
                })
                .collect();
            return Some(Reduced {
                longitudes: l,
                dv,
                dual,
                steps: step_count as u32,
            });
        }
    }
    None
}

/// `D m`: the rows of `m` times `d`.
fn scale_rows(m: &Matrix5x3<f64>, d: &Vector5<f64>) -> Matrix5x3<f64> {
    let mut out = *m;
    for r in 0..5 {
        out.row_mut(r).scale_mut(d[r]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MU_EARTH;
    use crate::plan::control::control_matrix;
    use crate::plan::examples::paper_example;
    use crate::plan::problem::ImpulseProblem;
    use crate::plan::solve::{SolverOptions, solve};

    #[test]
    fn newton_from_the_grid_meets_the_optimality_conditions_of_the_continuum() {
        let ex = paper_example(3).unwrap();
        let start = ex.initial.to_nonsingular().unwrap();
        let de = ex.target_elements().unwrap().error_from(&start);
        let b = control_matrix(&start, ex.burn_spacing, MU_EARTH).unwrap();
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        let grid = solve(&problem, &SolverOptions::default(), None).unwrap();
        // Example 3's grid optimum has burns at 190 and 195 deg (one cluster) and 360 deg.
        let control = ControlPoly::new(&start, MU_EARTH);
        let dual = Vector5::from_column_slice(&grid.dual);
        let sizes = |range: core::ops::Range<usize>| -> f64 {
            grid.dv[range]
                .iter()
                .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
                .sum()
        };
        let burns = [
            (192.5f64.to_radians(), sizes(30..45)),
            (360f64.to_radians(), sizes(65..72)),
        ];
        let r = reduce(
            &control,
            &de,
            problem.row_scale(),
            &dual,
            &burns,
            ex.burn_spacing,
        )
        .unwrap();
        assert!(r.steps <= 10, "{}", r.steps);
        let mut made = Vector5::zeros();
        for (&l, dv) in r.longitudes.iter().zip(&r.dv) {
            let [b, b1, _] = control.derivatives(l);
            let (u, u1) = (b.transpose() * r.dual, b1.transpose() * r.dual);
            assert!((u.norm() - 1.0).abs() < 1e-12, "{l}");
            assert!(u.dot(&u1).abs() < 1e-10, "{l}");
            made += b * nalgebra::Vector3::from_column_slice(dv);
        }
        let cost: f64 =
            r.dv.iter()
                .map(|d| nalgebra::Vector3::from_column_slice(d).norm())
                .sum();
        assert!(cost < grid.cost);
        // The change is made to the rows' round-off (a in m, the others dimensionless).
        let miss = made - de;
        assert!(
            miss[0].abs() < 1e-6 && miss.rows(1, 4).amax() < 1e-14,
            "{miss}"
        );
    }
}
