//! The smallest per-burn cap under which a change is feasible at all.
//!
//! ```text
//! u_min = min_v max_j ||v_j||  s.t.  B v = de.
//! ```
//!
//! Its dual: for any p and any plan, `p.de = sum_j (B_j^T p).v_j <= max_j ||v_j|| sum_j
//! ||B_j^T p||` (Cauchy-Schwarz), so
//!
//! ```text
//! u_min = max_p p.de  s.t.  sum_j ||B_j^T p|| <= 1,
//! ```
//!
//! the dual norm of de for the norm `h(p) = sum_j ||B_j^T p||` (a norm on the range of B); the
//! max is attained (strong duality of the SOCP). Every p gives the certified bound
//! `u_min >= p.de / h(p)`: a cap below it is infeasible, and p / h(p) is the dual ray that shows
//! it. The other limits enter through B: forbidden axes are zero columns, closed slots removed
//! burns (the problem handed in is the limited one, [`crate::plan::limits::LimitedProblem`]).
//!
//! # The method
//! Minimise h on the hyperplane `p.de = 1` (then `u_min = 1 / min h`), smoothed as
//! `sum_j sqrt(||B_j^T p||^2 + eps^2)` (at most N eps above h), by Newton's method projected onto
//! the hyperplane, with eps shrinking tenfold per stage to 1e-12 of the mean term. The
//! smoothed optimum's stationarity `sum_j B_j w_j = lambda de` with
//! `w_j = B_j^T p / sqrt(||B_j^T p||^2 + eps^2)`, `||w_j|| < 1`, gives the plan `v_j = w_j /
//! lambda`, projected onto `B v = de`: its largest burn is an upper bound on u_min (a cap that
//! surely works). The two bounds meet to about N eps.

use alloc::vec::Vec;

use nalgebra::{DMatrix, SMatrix, SVector};

use super::Axes;
use crate::plan::problem::ImpulseProblem;
use crate::plan::structured::capped::{burn_block, pseudo_solve};
use crate::{Error, Result, SolverStatus};

/// The smallest feasible cap, with its certificate.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MinCap {
    /// Certified lower bound on the smallest feasible cap, m/s: every cap below is infeasible.
    pub lower: f64,
    /// A cap that is feasible, m/s: the largest burn of [`MinCap::dv`].
    pub upper: f64,
    /// The dual ray p (caller's units, one entry per row of B): `sum_j ||B_j^T p|| = 1`,
    /// `p.de = lower`.
    pub ray: Vec<f64>,
    /// A plan `B dv = de` (m/s per burn) whose largest burn is `upper`.
    pub dv: Vec<[f64; 3]>,
}

impl MinCap {
    /// The smallest feasible cap to report, m/s: the feasible `upper` (within about 1e-10
    /// relative of the certified `lower`).
    pub fn value(&self) -> f64 {
        self.upper
    }
}

/// Smoothing stages.
const STAGES: usize = 12;
/// Newton steps per stage at most.
const NEWTON: usize = 50;

/// The smallest feasible cap of an (already limited) equilibrated problem; see the module docs.
///
/// # Errors
/// [`Error::Infeasible`] if de is outside the range of B (no cap helps); [`Error::Solver`] with
/// [`SolverStatus::NumericalError`] if the Newton iteration produces a non-finite step;
/// [`Error::NonFiniteResult`] if the result overflows.
pub fn min_feasible_cap_of<const M: usize>(problem: &ImpulseProblem<M>) -> Result<MinCap> {
    problem.check_reachable()?;
    let n = problem.burns();
    if problem.is_trivial() {
        return Ok(MinCap {
            lower: 0.0,
            upper: 0.0,
            ray: alloc::vec![0.0; M],
            dv: alloc::vec![[0.0; 3]; n],
        });
    }
    let b = problem.scaled_matrix();
    let de = *problem.scaled_target();
    let d2 = de.norm_squared();
    let projector = SMatrix::<f64, M, M>::identity() - de * de.transpose() / d2;
    let h = |p: &SVector<f64, M>| -> f64 {
        (0..n).map(|j| burn_block::<M>(b, j).tr_mul(p).norm()).sum()
    };
    let smooth = |p: &SVector<f64, M>, eps: f64| -> f64 {
        (0..n)
            .map(|j| {
                let g = burn_block::<M>(b, j).tr_mul(p);
                crate::math::sqrt(g.norm_squared() + eps * eps)
            })
            .sum()
    };
    let mut p = de / d2;
    let mut eps = h(&p) / n as f64;
    let floor = 1e-12 * eps;
    for _ in 0..STAGES {
        for _ in 0..NEWTON {
            let mut grad = SVector::<f64, M>::zeros();
            let mut hess = SMatrix::<f64, M, M>::zeros();
            for j in 0..n {
                let block = burn_block::<M>(b, j);
                let g = block.tr_mul(&p);
                let s = crate::math::sqrt(g.norm_squared() + eps * eps);
                grad += block * g / s;
                let inner = SMatrix::<f64, 3, 3>::identity() / s - g * g.transpose() / (s * s * s);
                hess += block * inner * block.transpose();
            }
            let pg = projector * grad;
            let step = -(projector * pseudo_solve(&(projector * hess * projector), &pg));
            let slope = grad.dot(&step);
            if !slope.is_finite() {
                return Err(Error::Solver {
                    status: SolverStatus::NumericalError,
                });
            }
            if -slope <= 1e-15 * smooth(&p, eps) {
                break;
            }
            let f0 = smooth(&p, eps);
            let mut alpha = 1.0;
            let mut moved = false;
            for _ in 0..50 {
                let trial = p + step * alpha;
                if smooth(&trial, eps) <= f0 + 0.25 * alpha * slope {
                    p = trial;
                    moved = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !moved {
                break;
            }
        }
        if eps <= floor {
            break;
        }
        eps = (eps * 0.1).max(floor);
    }
    // The certified bound and the ray.
    let hp = h(&p);
    let sigma = problem.velocity_scale();
    let lower = sigma * p.dot(&de) / hp;
    let ray = (p / hp).component_mul(problem.row_scale());
    // The plan from the smoothed stationarity.
    let mut made = SVector::<f64, M>::zeros();
    let mut v = Vec::with_capacity(3 * n);
    for j in 0..n {
        let block = burn_block::<M>(b, j);
        let g = block.tr_mul(&p);
        let w = g / crate::math::sqrt(g.norm_squared() + eps * eps);
        made += block * w;
        v.extend_from_slice(w.as_slice());
    }
    let lambda = made.dot(&de) / d2;
    for x in &mut v {
        *x /= lambda;
    }
    let projected = problem.finish_owned(v, &SVector::zeros(), SolverStatus::Solved, 0)?;
    let upper = projected
        .dv
        .iter()
        .map(|d| crate::math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))
        .fold(0.0, f64::max);
    crate::math::require_finite_result("the smallest feasible cap", [lower, upper].iter())?;
    Ok(MinCap {
        lower,
        upper: upper.max(lower),
        ray: ray.as_slice().to_vec(),
        dv: projected.dv,
    })
}

/// The smallest per-burn cap (m/s) under which `B dv = de` is feasible with burns on `axes`
/// only, for your own B (m x 3N, RTN columns per burn, m/s) and de (m values).
///
/// # Errors
/// [`Error::Dimension`] or [`Error::NonFinite`] for bad input; [`Error::Unreachable`] or
/// [`Error::Infeasible`] if no cap helps (the allowed burns cannot make the change); as
/// [`min_feasible_cap_of`].
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// use nsel_core::plan::limits::{Axes, min_feasible_cap};
/// // Two burns that both move the one element by their in-track dv: 2 m/s is reached with two
/// // burns of 1 m/s.
/// let b = DMatrix::from_row_slice(1, 6, &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0]);
/// let cap = min_feasible_cap(&b, &[2.0], Axes::RTN)?;
/// assert!((cap.value() - 1.0).abs() < 1e-9 && cap.lower <= cap.upper);
/// # Ok::<(), nsel_core::Error>(())
/// ```
pub fn min_feasible_cap(b: &DMatrix<f64>, de: &[f64], axes: Axes) -> Result<MinCap> {
    fn rows<const M: usize>(b: &DMatrix<f64>, de: &[f64], axes: Axes) -> Result<MinCap> {
        let de = SVector::<f64, M>::from_column_slice(de);
        let limits = super::Limits {
            axes,
            ..super::Limits::NONE
        };
        let limited = super::LimitedProblem::new(b, &de, &SVector::zeros(), &limits, None)?;
        min_feasible_cap_of(limited.problem())
    }
    crate::plan::solve::by_rows(b, de, |m| match m {
        1 => rows::<1>(b, de, axes),
        2 => rows::<2>(b, de, axes),
        3 => rows::<3>(b, de, axes),
        4 => rows::<4>(b, de, axes),
        5 => rows::<5>(b, de, axes),
        _ => rows::<6>(b, de, axes),
    })
}
