//! The capped impulse problem: Eq (92) with a cap u on every burn,
//!
//! ```text
//! minimise  sum_j t_j   s.t.  B v = de,  ||v_j|| <= t_j <= u,
//! ```
//!
//! solved through its dual, which keeps the m unknowns p of the uncapped one.
//!
//! # The capped dual
//! With multipliers p for `B v = de` and z_j >= 0 for `t_j <= u`, the Lagrangian is
//! `sum_j (1 + z_j) ||v_j|| - u z_j + p.(de - B v)`; minimising over v_j gives
//! `-inf` unless `||B_j^T p|| <= 1 + z_j`, and 0 otherwise. So the dual is
//!
//! ```text
//! maximise  p.de - u sum_j z_j   s.t.  ||B_j^T p|| <= 1 + z_j,  z_j >= 0,
//! ```
//!
//! and for a given p the best z_j is `max(0, ||B_j^T p|| - 1)`:
//!
//! ```text
//! g(p) = p.de - u sum_j max(0, ||B_j^T p|| - 1),
//! ```
//!
//! concave and piecewise smooth in m unknowns. Weak duality holds for every p, feasible or not:
//! for any plan within the cap, `p.de = sum_j (B_j^T p).v_j <= sum_j ||B_j^T p|| ||v_j||`, and
//! `||B_j^T p|| ||v_j|| <= ||v_j|| + max(0, ||B_j^T p|| - 1) u`; so g(p) is a true lower bound on
//! the capped optimum, and `capped_bound` is the certificate. Without a cap (u -> inf) only p
//! with `||B_j^T p|| <= 1` keep g finite: the dual of Eq (92).
//!
//! Axes change only B: a forbidden component is a zero column, so `||B_j^T p||` runs over the
//! allowed components (the norm of the allowed part), and the primal component is 0. A closed
//! slot is a burn removed. Per-axis caps `|v_jk| <= u_k` would add a box to each burn and turn
//! the burn's term into a maximum over the box, no longer a function of `||B_j^T p||`: they go to
//! Clarabel (see [`crate::plan::limits::LimitedProblem`]).
//!
//! # The method
//! A barrier method on this dual, over all burns: minimise
//! `-p.de + u sum z_j - mu sum_j [ln((1 + z_j)^2 - ||B_j^T p||^2) + ln z_j]`
//! by Newton's method for a decreasing mu. The z_j enter one burn each, so the Newton system is
//! eliminated onto p: an m x m system per step, O(N m^2) to build. On the central path the primal
//! is `v_j = 2 mu B_j^T p / D_j`, `t_j = 2 mu (1 + z_j) / D_j` with
//! `D_j = (1 + z_j)^2 - ||B_j^T p||^2`, and stationarity in z_j reads `t_j + mu / z_j = u`: the
//! primal keeps strictly within the cap, and its cost exceeds g(p) by about 3 N mu. The active
//! burns are then polished (magnitudes along their barrier directions, the capped ones at u, so
//! that `B v = de` holds), and [`crate::plan::problem::ImpulseProblem::finish`] projects and
//! certifies with g(p).

use alloc::vec::Vec;

use nalgebra::{DMatrix, SMatrix, SVector, Vector3};

use crate::math::{ln, sqrt};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution, symmetric_eigen};
use crate::{Error, Result, SolverStatus};

/// Largest number of barrier (mu) stages.
const MAX_STAGES: usize = 40;
/// Newton steps per stage at most.
const MAX_NEWTON: usize = 100;
/// Factor by which mu shrinks per stage.
const MU_SHRINK: f64 = 0.1;
/// The last stage: 3 N mu (the gap of the central path) below this fraction of |g(p)|.
const FINAL_GAP: f64 = 1e-10;
/// Smallest mu relative to |g(p)|: below about 1e-12 the barrier no longer resolves `D_j`
/// (`(1 + z_j)^2 - ||B_j^T p||^2`, of size mu, from terms of size 1).
const MU_MIN: f64 = 1e-12;

/// `(B' B'^T)^+`-style solve of a positive semidefinite M x M system on its range: eigenvalues
/// below 1e-13 of the largest are left out.
pub(crate) fn pseudo_solve<const M: usize>(
    h: &SMatrix<f64, M, M>,
    r: &SVector<f64, M>,
) -> SVector<f64, M> {
    let (values, vectors) = symmetric_eigen(h);
    let top = values.amax();
    let mut out = SVector::zeros();
    for k in 0..M {
        if values[k] > 1e-13 * top {
            let u = vectors.column(k);
            out += u * (u.dot(r) / values[k]);
        }
    }
    out
}

/// The three columns of burn j of B' as an M x 3 block.
pub(crate) fn burn_block<const M: usize>(b: &DMatrix<f64>, j: usize) -> SMatrix<f64, M, 3> {
    SMatrix::from_column_slice(&b.as_slice()[3 * M * j..3 * M * (j + 1)])
}

/// The capped dual objective g(p) of the module docs for the equilibrated problem, with the cap
/// `cap` (scaled units) and the right-hand side `de` (the scaled target, or the change a plan
/// makes): a lower bound on the cost of every plan within the cap that makes that change.
pub(crate) fn capped_bound<const M: usize>(
    b: &DMatrix<f64>,
    de: &SVector<f64, M>,
    p: &SVector<f64, M>,
    cap: f64,
) -> f64 {
    let excess: f64 = (0..b.ncols() / 3)
        .map(|j| (burn_block::<M>(b, j).tr_mul(p).norm() - 1.0).max(0.0))
        .sum();
    p.dot(de) - cap * excess
}

/// The barrier iterate: p and one z per burn.
struct Barrier<'a, const M: usize> {
    b: &'a DMatrix<f64>,
    de: SVector<f64, M>,
    cap: f64,
    p: SVector<f64, M>,
    z: Vec<f64>,
}

impl<const M: usize> Barrier<'_, M> {
    /// The barrier objective at (p, z), or None outside the domain.
    fn value(&self, p: &SVector<f64, M>, z: &[f64], mu: f64) -> Option<f64> {
        let mut f = -p.dot(&self.de);
        for (j, &zj) in z.iter().enumerate() {
            let n = burn_block::<M>(self.b, j).tr_mul(p).norm();
            let a = 1.0 + zj;
            let d = (a - n) * (a + n);
            if !(zj > 0.0 && a > n && d > 0.0) {
                return None;
            }
            f += self.cap * zj - mu * (ln(d) + ln(zj));
        }
        Some(f)
    }

    /// One damped Newton step at mu; returns the squared Newton decrement.
    fn newton(&mut self, mu: f64) -> Result<f64> {
        let n = self.z.len();
        let mut schur = SMatrix::<f64, M, M>::zeros();
        let mut rhs = self.de;
        // Per burn: the z-gradient, the z-z curvature and the p-z coupling, for the back
        // substitution.
        let mut per_burn: Vec<(f64, f64, SVector<f64, M>)> = Vec::with_capacity(n);
        for j in 0..n {
            let block = burn_block::<M>(self.b, j);
            let g: Vector3<f64> = block.tr_mul(&self.p);
            let (zj, n2) = (self.z[j], g.norm_squared());
            let a = 1.0 + zj;
            let nn = sqrt(n2);
            let d = (a - nn) * (a + nn);
            // grad_p = -de + mu sum B_j 2 g / D; grad_z = u - mu (2 a / D + 1 / z).
            let bg = block * g;
            rhs -= bg * (2.0 * mu / d);
            let grad_z = self.cap - mu * (2.0 * a / d + 1.0 / zj);
            let hgg = g * g.transpose() * (4.0 * mu / (d * d))
                + SMatrix::<f64, 3, 3>::identity() * (2.0 * mu / d);
            let hzz = mu * ((2.0 * a * a + 2.0 * n2) / (d * d) + 1.0 / (zj * zj));
            let hpz = bg * (-4.0 * mu * a / (d * d));
            schur += block * hgg * block.transpose() - hpz * hpz.transpose() / hzz;
            rhs += hpz * (grad_z / hzz);
            per_burn.push((grad_z, hzz, hpz));
        }
        // rhs = -grad_p + sum hpz grad_z / hzz.
        let dp = pseudo_solve(&schur, &rhs);
        let dz: Vec<f64> = per_burn
            .iter()
            .map(|(grad_z, hzz, hpz)| (-grad_z - hpz.dot(&dp)) / hzz)
            .collect();
        let grad_p = {
            let mut gp = -self.de;
            for j in 0..n {
                let block = burn_block::<M>(self.b, j);
                let g = block.tr_mul(&self.p);
                let nn = g.norm();
                let a = 1.0 + self.z[j];
                gp += block * g * (2.0 * mu / ((a - nn) * (a + nn)));
            }
            gp
        };
        let slope = grad_p.dot(&dp)
            + per_burn
                .iter()
                .zip(&dz)
                .map(|((grad_z, _, _), d)| grad_z * d)
                .sum::<f64>();
        if !slope.is_finite() {
            return Err(Error::Solver {
                status: SolverStatus::NumericalError,
            });
        }
        let decrement = -slope;
        if decrement <= 0.0 {
            return Ok(0.0);
        }
        let f0 = self.value(&self.p, &self.z, mu).ok_or(Error::Solver {
            status: SolverStatus::NumericalError,
        })?;
        let mut alpha = 1.0;
        for _ in 0..60 {
            let p = self.p + dp * alpha;
            let z: Vec<f64> = self.z.iter().zip(&dz).map(|(z, d)| z + alpha * d).collect();
            if let Some(f) = self.value(&p, &z, mu)
                && f <= f0 + 0.25 * alpha * slope
            {
                self.p = p;
                self.z = z;
                return Ok(decrement);
            }
            alpha *= 0.5;
        }
        // No decrease within round-off: the stage is as converged as the arithmetic allows.
        Ok(0.0)
    }
}

/// Solves the capped problem for the cap `cap_m_s` (m/s) on the equilibrated problem (see the
/// module docs). The caller has checked that the cap is feasible
/// ([`crate::plan::limits::min_feasible_cap_of`]).
///
/// # Returns
/// The solution through [`ImpulseProblem::finish`], its lower bound replaced by the capped
/// dual g(p) when that is the larger (both are valid bounds).
///
/// # Errors
/// [`Error::Infeasible`] if de is outside the range of B; [`Error::Solver`] with
/// [`SolverStatus::MaxIterations`] or [`SolverStatus::NumericalError`] if the barrier fails.
pub fn solve_capped<const M: usize>(
    problem: &ImpulseProblem<M>,
    cap_m_s: f64,
) -> Result<ImpulseSolution> {
    problem.check_reachable()?;
    if problem.is_trivial() {
        return Ok(problem.zero_solution());
    }
    let sigma = problem.velocity_scale();
    let cap = cap_m_s / sigma;
    let b = problem.scaled_matrix();
    let n = problem.burns();
    let mut barrier = Barrier {
        b,
        de: *problem.scaled_target(),
        cap,
        p: SVector::zeros(),
        z: alloc::vec![1.0; n],
    };
    let mut mu = 1.0f64.max(cap);
    let mut iterations = 0u32;
    let mut last = false;
    for _ in 0..MAX_STAGES {
        let mut converged = false;
        for _ in 0..MAX_NEWTON {
            iterations += 1;
            let decrement = barrier.newton(mu)?;
            // Newton's decrement of the self-concordant f / mu.
            let limit = if last { 1e-12 } else { 1e-6 };
            if decrement / mu <= limit {
                converged = true;
                break;
            }
        }
        // The last stage only sharpens the centring; its iterate is certified either way.
        if last {
            break;
        }
        if !converged {
            return Err(Error::Solver {
                status: SolverStatus::MaxIterations,
            });
        }
        let bound = capped_bound(b, &barrier.de, &barrier.p, cap).abs();
        mu *= MU_SHRINK;
        if 3.0 * n as f64 * mu <= FINAL_GAP * bound.max(1.0) || mu <= MU_MIN * bound.max(1.0) {
            last = true;
        }
    }
    let v = polish(problem, &barrier, mu);
    let mut solution = problem.finish_owned(v, &barrier.p, SolverStatus::Solved, iterations)?;
    certify_capped(problem, &barrier.p, cap, &mut solution);
    Ok(solution)
}

/// Raises `solution.lower_bound` to the capped dual g(p) of the change the plan makes, when that
/// is larger: both are valid lower bounds on the capped optimum (the module docs), and `finish`
/// only knows the uncapped one (p scaled into `||B_j^T p|| <= 1`). The reported dual stays p.
pub(crate) fn certify_capped<const M: usize>(
    problem: &ImpulseProblem<M>,
    p: &SVector<f64, M>,
    cap: f64,
    solution: &mut ImpulseSolution,
) {
    let sigma = problem.velocity_scale();
    let b = problem.scaled_matrix();
    let mut made = SVector::<f64, M>::zeros();
    for (j, dv) in solution.dv.iter().enumerate() {
        let v = Vector3::new(dv[0], dv[1], dv[2]) / sigma;
        made += burn_block::<M>(b, j) * v;
    }
    let bound = sigma * capped_bound(b, &made, p, cap);
    if bound.is_finite() && bound > solution.lower_bound {
        solution.lower_bound = bound;
        solution.dual = p.component_mul(problem.row_scale()).as_slice().to_vec();
    }
}

/// The polished primal. On the central path `v_j = 2 mu B_j^T p / D_j` points exactly along
/// `B_j^T p`, but its magnitude carries the round-off of `D_j` (of size mu, from terms of size
/// 1). The stationarity in z_j gives it without D: `t_j = u - mu / z_j` and
/// `||v_j|| = t_j ||B_j^T p|| / (1 + z_j)`. These magnitudes tau_j are then corrected by the
/// least change, weighted by `w_j = tau_j (u - tau_j) / u` (zero at both bounds, so burns at the
/// cap and idle ones stay put), that makes `sum_j tau_j B_j g_j / ||g_j|| = de`, and clipped
/// into [0, u] (a step of round-off size).
fn polish<const M: usize>(
    problem: &ImpulseProblem<M>,
    barrier: &Barrier<'_, M>,
    mu: f64,
) -> Vec<f64> {
    let (b, p, cap) = (barrier.b, &barrier.p, barrier.cap);
    let mut rest = *problem.scaled_target();
    let mut gram = SMatrix::<f64, M, M>::zeros();
    let mut burns = Vec::with_capacity(barrier.z.len());
    for (j, &z) in barrier.z.iter().enumerate() {
        let block = burn_block::<M>(b, j);
        let g = block.tr_mul(p);
        let norm = g.norm();
        if norm == 0.0 {
            continue;
        }
        let dir = g / norm;
        let column = block * dir;
        let tau = ((cap - mu / z).max(0.0) * norm / (1.0 + z)).min(cap);
        let weight = tau * (cap - tau) / cap;
        rest -= column * tau;
        gram += column * column.transpose() * weight;
        burns.push((j, dir, column, tau, weight));
    }
    let w = pseudo_solve(&gram, &rest);
    let mut v = alloc::vec![0.0; 3 * barrier.z.len()];
    for (j, dir, column, tau, weight) in burns {
        let tau = (tau + weight * column.dot(&w)).clamp(0.0, cap);
        v[3 * j..3 * j + 3].copy_from_slice((dir * tau).as_slice());
    }
    v
}
