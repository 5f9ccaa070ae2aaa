//! The end game of a restricted solve: Newton's method on the optimality conditions of the
//! active burns, which converges quadratically where the interior-point method gains a digit or
//! two per iteration.
//!
//! Once the interior-point gap is small, the active burns A are those whose weight `t_j` exceeds
//! their dual slack `1 - ||B_j^T p||` (complementarity drives one of the two to zero). At the
//! optimum of the restricted SOCP each active burn points along its primer, `v_j = s_j B_j^T p`
//! with `s_j > 0` and `||B_j^T p|| = 1`, and the burns meet the target. That is `M + k` equations
//! in `(p, s)`,
//!
//! ```text
//! sum_j s_j G_j p = de,    (p^T G_j p - 1) / 2 = 0   (j in A),    G_j = B_j B_j^T,
//! ```
//!
//! with the symmetric Jacobian `[[sum_j s_j G_j, G_j p], [(G_j p)^T, 0]]`: the Karush-Kuhn-Tucker
//! system of the SOCP with its cones fixed (the local reduction of semi-infinite programming,
//! Hettich & Kortanek 1993, SIAM Review 35(3), Sec 7.2, on a finite set). It is nonsingular at a
//! nondegenerate optimum (at most M active burns whose `G_j p` are independent) whose active
//! burns span the element space; where they do not (one burn, or burns in one plane), the
//! directions they leave out are held fixed, as the interior-point method's `null` does.
//!
//! The polish is only accepted when its point is optimal for the restricted problem to the
//! solve's tolerances: every `s_j > 0`, the residual within `tol.feas`, and every member's
//! `||B_j^T p||` within `1 + tol.gap`. A wrong guess of A, a degenerate optimum (a face of
//! optimal splits, where the Jacobian is singular) or a stalled Newton iteration leaves the
//! interior-point iterate as it was, and the interior-point method goes on.

use alloc::vec::Vec;

use nalgebra::{SMatrix, SVector, Vector4};

use super::ipm::Tolerance;
use super::kkt::unpack;
use super::soc::lift;
use super::working_set::{Member, Restriction, regularize, unspanned};
use crate::math::sqrt;
use crate::plan::rows::MAX_ROWS;

/// The interior-point method tries the polish once its relative gap is below this, at most
/// [`POLISH_TRIES`] times (once per iteration), and only in a solve to a gap below
/// [`POLISH_TARGET`].
const POLISH_GAP: f64 = 1e-4;
/// The coarse grids' solves (to 1e-4, the coarsest to 1e-1) only seed: they are not polished.
const POLISH_TARGET: f64 = 1e-8;
/// Polish attempts per interior-point solve.
const POLISH_TRIES: u32 = 3;
/// Newton steps per interior-point solve, over all its attempts and active sets: a
/// successful polish takes three or four, and the failures (on fine grids, where neighbouring
/// burns are nearly parallel and the active set is hard to guess) must stay cheap next to the
/// interior-point iterations they would save.
pub(super) const NEWTON_BUDGET: u32 = 12;
/// Newton iterations per active set at most (from a gap of 1e-4 it needs three or four).
const MAX_NEWTON: usize = 6;
/// The Newton iteration has converged when its step is below this, relative to the iterate: the
/// error after that step is of the order of its square, below round-off.
const STEP_TOL: f64 = 1e-9;
/// Smallest pivot of the Jacobian's elimination, relative to its largest entry: below it the
/// optimum is treated as degenerate and left to the interior-point method.
const PIVOT_RATIO: f64 = 1e-10;
/// Changes of the active set per polish at most.
const MAX_CHANGES: usize = 2;

/// Whether an interior-point solve to `tol`, at the relative gap `relative_gap` after `tries`
/// attempts, should try the polish.
pub(super) fn worth_polishing(relative_gap: f64, tol: &Tolerance, tries: u32) -> bool {
    tol.polish && relative_gap <= POLISH_GAP && tol.gap <= POLISH_TARGET && tries < POLISH_TRIES
}

/// The polished point of a restricted problem: the cone variables of every member (zero for the
/// inactive ones) and the dual.
pub(super) struct Polished<const M: usize> {
    pub(super) x: Vec<Vector4<f64>>,
    pub(super) p: SVector<f64, M>,
}

/// Newton's method on the optimality conditions of the active burns, from the interior-point
/// iterate (`x`, `p`) of the restriction `r`; `None` unless its point meets `tol` (see the module
/// doc). Only restrictions of burns whose dual is not confined to a subspace are polished.
///
/// From the first guess of A ([`first_guess`]), a burn whose size comes out negative leaves A
/// and the worst violated member joins it, up to [`MAX_CHANGES`] times.
pub(super) fn polish<const M: usize>(
    r: &Restriction<M>,
    x: &[Vector4<f64>],
    p: &SVector<f64, M>,
    tol: Tolerance,
    budget: &mut u32,
) -> Option<Polished<M>> {
    if r.null.iter().any(|&v| v != 0.0) || r.members.iter().any(|m| m.burn.is_none()) {
        return None;
    }
    let limit = (1.0 + tol.gap) * (1.0 + tol.gap);
    let guess = first_guess(r.members, x, p);
    if guess.is_empty() || guess.len() > M {
        return None;
    }
    let mut active: Vec<(usize, f64)> = guess.into_iter().map(|j| (j, x[j][0])).collect();
    let mut p = *p;
    for _ in 0..=MAX_CHANGES {
        newton(r.members, &r.de, &mut active, &mut p, budget)?;
        if let Some(worst) = active
            .iter()
            .enumerate()
            .filter(|(_, a)| a.1 <= 0.0)
            .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
            .map(|(i, _)| i)
        {
            active.remove(worst);
            if active.is_empty() {
                return None;
            }
            continue;
        }
        let violated = (0..r.members.len())
            .map(|j| (j, r.members[j].block.tr_mul(&p).norm_squared()))
            .filter(|&(j, u2)| u2 > limit && active.iter().all(|a| a.0 != j))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
        match violated {
            Some(_) if active.len() == M => return None,
            Some((j, _)) => active.push((j, 0.0)),
            None => return accept(r, &active, p, tol),
        }
    }
    None
}

/// The first guess of the active members: those whose weight `t_j` exceeds their dual slack
/// `(1 - ||B_j^T p||)` times the cost (complementarity drives one of the two to zero), in member
/// order. On a fine grid the interior-point method spreads an active burn's weight over its
/// neighbours, whose `||B_j^T p||` are nearly equal: then this takes more than M of them and the
/// polish waits for a later iterate. (A second guess, the local maxima of the weight, was tried
/// and dropped: on the fine grids it rarely led to the optimum and its failures cost more than
/// they saved.)
fn first_guess<const M: usize>(
    members: &[Member<M>],
    x: &[Vector4<f64>],
    p: &SVector<f64, M>,
) -> Vec<usize> {
    let cost: f64 = x.iter().map(|xj| xj[0]).sum();
    (0..members.len())
        .filter(|&j| x[j][0] > cost * (1.0 - members[j].block.tr_mul(p).norm()))
        .collect()
}

/// Newton's method on the optimality conditions of the burns `active` (member index, size
/// `s_j`), updating the sizes and `p` in place; `None` if the Jacobian is singular to
/// [`PIVOT_RATIO`], a step fails to halve the one before, or the iteration does not converge
/// within [`MAX_NEWTON`] steps or the `budget` of steps left.
fn newton<const M: usize>(
    members: &[Member<M>],
    de: &SVector<f64, M>,
    active: &mut [(usize, f64)],
    p: &mut SVector<f64, M>,
    budget: &mut u32,
) -> Option<()> {
    let k = active.len();
    let n = M + k;
    // Directions of p that no active burn sees (one burn, or burns in one plane) leave the
    // Jacobian singular: the optimal dual is not unique there. They are held where the
    // interior-point method left them (the inactive burns' feasibility is checked after).
    let grams: Vec<SMatrix<f64, M, M>> = active
        .iter()
        .map(|&(j, _)| unpack(&members[j].gram))
        .collect();
    let null = unspanned(&grams.iter().sum());
    let mut last = f64::INFINITY;
    for _ in 0..MAX_NEWTON {
        *budget = budget.checked_sub(1)?;
        let mut jacobian = [[0.0; SYSTEM]; SYSTEM];
        let mut f = [0.0; SYSTEM];
        let mut moved = -de;
        let mut h = SMatrix::<f64, M, M>::zeros();
        for (i, (gram, &(_, si))) in grams.iter().zip(active.iter()).enumerate() {
            let gp = gram * *p;
            moved += gp * si;
            h += gram * si;
            for (r, &g) in gp.iter().enumerate() {
                jacobian[r][M + i] = g;
                jacobian[M + i][r] = g;
            }
            f[M + i] = 0.5 * (p.dot(&gp) - 1.0);
        }
        if let Some(null) = &null {
            h = regularize(h, null);
        }
        for (r, row) in jacobian[..M].iter_mut().enumerate() {
            for (c, x) in row[..M].iter_mut().enumerate() {
                *x = h[(r, c)];
            }
        }
        f[..M].copy_from_slice(moved.as_slice());
        solve_dense(&mut jacobian, &mut f, n)?;
        let step = &f[..n];
        if !step.iter().all(|d| d.is_finite()) {
            return None;
        }
        for (pi, d) in p.iter_mut().zip(&step[..M]) {
            *pi -= d;
        }
        for (a, d) in active.iter_mut().zip(&step[M..]) {
            a.1 -= d;
        }
        let size = active.iter().fold(p.amax(), |m, a| m.max(a.1.abs()));
        let length = step.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        if length <= STEP_TOL * size {
            return Some(());
        }
        // Converging quadratically, each step is far shorter than the one before; one that is
        // not means a wrong active set or a start outside the basin.
        if length > 0.5 * last {
            return None;
        }
        last = length;
    }
    None
}

/// Room for the Newton system: M rows of p and at most M sizes.
const SYSTEM: usize = 2 * MAX_ROWS;

/// Solves `a z = b` for the leading n x n block in place (z in `b`) by Gaussian elimination with
/// partial pivoting; `None` when a pivot falls below [`PIVOT_RATIO`] of the largest entry.
fn solve_dense(a: &mut [[f64; SYSTEM]; SYSTEM], b: &mut [f64; SYSTEM], n: usize) -> Option<()> {
    // Plain comparisons (the system is small and solved at every Newton step): a NaN entry is
    // never the largest, and its row's solution comes out NaN, which the caller rejects.
    let mut top = 0.0f64;
    for row in &a[..n] {
        for v in &row[..n] {
            if v.abs() > top {
                top = v.abs();
            }
        }
    }
    for c in 0..n {
        // The largest entry of column c on or below the diagonal, the first of equals.
        let mut pivot = c;
        for i in c + 1..n {
            if a[i][c].abs() > a[pivot][c].abs() {
                pivot = i;
            }
        }
        if a[pivot][c].abs() <= PIVOT_RATIO * top {
            return None;
        }
        if pivot != c {
            a.swap(c, pivot);
            b.swap(c, pivot);
        }
        let (upper, lower) = a.split_at_mut(c + 1);
        let row = &upper[c];
        for (r, below) in lower[..n - c - 1].iter_mut().enumerate() {
            let factor = below[c] / row[c];
            if factor != 0.0 {
                for (x, &y) in below[c..n].iter_mut().zip(&row[c..n]) {
                    *x -= factor * y;
                }
                b[c + 1 + r] -= factor * b[c];
            }
        }
    }
    for c in (0..n).rev() {
        let sum: f64 = (c + 1..n).map(|k| a[c][k] * b[k]).sum();
        b[c] = (b[c] - sum) / a[c][c];
    }
    Some(())
}

/// The polished point of the burns `active` and the dual `p`, if it meets the restricted
/// problem's tolerances: residual, gap and (checked by the caller) dual feasibility.
fn accept<const M: usize>(
    r: &Restriction<M>,
    active: &[(usize, f64)],
    p: SVector<f64, M>,
    tol: Tolerance,
) -> Option<Polished<M>> {
    let mut x = alloc::vec![Vector4::zeros(); r.members.len()];
    let mut residual = r.de;
    for &(j, sj) in active {
        let block = &r.members[j].block;
        let v = block.tr_mul(&p) * sj;
        residual -= block * v;
        x[j] = lift(sqrt(v.norm_squared()), &v);
    }
    let cost: f64 = x.iter().map(|xj| xj[0]).sum();
    let gap = (cost - p.dot(&r.de)).abs() / cost;
    let finite = x.iter().all(|xj| xj.iter().all(|v| v.is_finite()));
    (finite && residual.amax() <= tol.feas && gap <= tol.gap).then_some(Polished { x, p })
}
