//! The working set S of burns, its trust region, and the restricted problem it defines (with the
//! span logic: the dual confined to the span of S, or the trust region joining S).

use alloc::vec;
use alloc::vec::Vec;

use nalgebra::{DMatrix, SMatrix, SVector, Vector3, Vector4};

use super::grids::Grid;
use super::kkt::{PACKED_MAX, Packed, PackedMatrix, cholesky, gram, unpack};
use crate::plan::problem::symmetric_eigen;

/// Initial trust-region radius R on the scaled dual (the scaled problem has unit-size data).
pub(super) const TRUST_RADIUS: f64 = 1e6;
/// Factor by which R grows when it binds.
pub(super) const TRUST_GROWTH: f64 = 1e3;
/// Largest R tried before the dual is declared unbounded.
pub(super) const TRUST_RADIUS_MAX: f64 = 1e15;
/// Eigenvalues of the Gram matrix of S below this fraction of the largest are directions S does
/// not span.
pub(super) const SPAN_RATIO: f64 = 1e-10;
/// The burns of S surely span the element space when the Cholesky pivots of their Gram matrix
/// stay above this ratio (squared) of the largest.
pub(super) const SPAN_PIVOT: f64 = 1e-8;
/// de counts as in the span of S when its part outside is below this fraction of it.
pub(super) const SPAN_RESIDUAL: f64 = 1e-12;
/// A trust-region constraint counts as binding above this fraction of R.
pub(super) const TRUST_BINDING: f64 = 0.5;
/// Members whose weight `t_j` exceeds this fraction of the cost count as active (for the ladders
/// and the seeding windows).
pub(super) const ACTIVE_WEIGHT: f64 = 1e-6;

/// The 3 M entries (three columns of M rows) of burn j's block of B'.
pub(super) fn block_entries<const M: usize>(b: &DMatrix<f64>, j: usize) -> &[f64] {
    &b.as_slice()[3 * M * j..3 * M * (j + 1)]
}

/// One second-order cone of the restricted problem: a burn or half of the trust region.
#[derive(Debug, Clone)]
pub(super) struct Member<const M: usize> {
    /// Its M x 3 column block (`B'_j`, or `E_k / R` for the trust region).
    pub(super) block: SMatrix<f64, M, 3>,
    /// `block block^T`, upper triangle packed as [`super::kkt::Packed::UPPER`].
    pub(super) gram: PackedMatrix,
    /// The burn index, `None` for the trust region.
    pub(super) burn: Option<usize>,
}

impl<const M: usize> Member<M> {
    /// A member with the given block.
    pub(super) fn new(block: SMatrix<f64, M, 3>, burn: Option<usize>) -> Self {
        // Only the packed upper triangle of `block block^T`, each entry summed over the three
        // columns in order.
        let mut gram = [0.0; PACKED_MAX];
        for (g, &(i, k)) in gram.iter_mut().zip(Packed::<M>::pairs()) {
            *g = (0..3).fold(0.0, |u, c| u + block[(i, c)] * block[(k, c)]);
        }
        Self { block, gram, burn }
    }

    /// Trust-region part k of [`trust_parts`]: `||p_rows|| <= radius` over the (up to) three rows
    /// from `min(3 k, M - 3)` (for M = 5: rows 0-2 and 2-4; for M = 6: 0-2 and 3-5).
    pub(super) fn trust(k: usize, radius: f64) -> Self {
        let first = (3 * k).min(M.saturating_sub(3));
        let block = SMatrix::from_fn(|i, c| if i == first + c { 1.0 / radius } else { 0.0 });
        Self::new(block, None)
    }
}

/// The number of trust-region members, which cover the M rows three at a time.
pub(super) const fn trust_parts(m: usize) -> usize {
    m.div_ceil(3)
}

/// The working set S, preceded by the two trust-region members.
pub(super) struct WorkingSet<const M: usize> {
    pub(super) members: Vec<Member<M>>,
    pub(super) in_set: Vec<bool>,
    pub(super) radius: f64,
}

impl<const M: usize> WorkingSet<M> {
    /// The trust-region members, first in `members`.
    const TRUST: usize = trust_parts(M);

    /// An empty working set for N burns (only the trust region, radius [`TRUST_RADIUS`]).
    pub(super) fn new(burns: usize) -> Self {
        Self {
            members: (0..Self::TRUST)
                .map(|k| Member::trust(k, TRUST_RADIUS))
                .collect(),
            in_set: vec![false; burns],
            radius: TRUST_RADIUS,
        }
    }

    /// Adds the grid points not yet in S, in the given order; returns how many were added.
    pub(super) fn insert(&mut self, b: &DMatrix<f64>, grid: Grid, points: &[usize]) -> usize {
        let before = self.members.len();
        // One allocation for the round's points (a member is 30-odd f64s to move on regrowth).
        self.members.reserve(points.len());
        for j in points.iter().map(|&k| grid.burn(k)) {
            if !self.in_set[j] {
                self.in_set[j] = true;
                let block = SMatrix::from_column_slice(block_entries::<M>(b, j));
                self.members.push(Member::new(block, Some(j)));
            }
        }
        self.members.len() - before
    }

    /// The restricted problem of S. When the burns of S do not span the element space (Gram
    /// eigenvalues below [`SPAN_RATIO`] of the largest) but de lies in their span to
    /// [`SPAN_RESIDUAL`], the dual is confined to the span (its other directions are irrelevant);
    /// otherwise the trust region joins the burns.
    pub(super) fn restriction(&self, de: &SVector<f64, M>) -> Restriction<'_, M> {
        let burns = &self.members[Self::TRUST..];
        let Some(null) = unspanned(&unpack(&gram(burns))) else {
            return Restriction {
                members: burns,
                de: *de,
                null: SMatrix::zeros(),
            };
        };
        let off = null * de;
        if off.amax() <= SPAN_RESIDUAL * de.amax() {
            Restriction {
                members: burns,
                de: de - off,
                null,
            }
        } else {
            Restriction {
                members: &self.members,
                de: *de,
                null: SMatrix::zeros(),
            }
        }
    }

    /// The members a restricted solution belongs to (its cones are the last members).
    pub(super) fn solved(&self, restricted: &Restricted<M>) -> &[Member<M>] {
        &self.members[self.members.len() - restricted.x.len()..]
    }

    /// The burns whose weight exceeds [`ACTIVE_WEIGHT`] times the cost.
    pub(super) fn active_burns(&self, restricted: &Restricted<M>) -> Vec<usize> {
        let x = &restricted.x;
        let cost: f64 = x.iter().map(|xj| xj[0]).sum();
        self.solved(restricted)
            .iter()
            .zip(x)
            .filter(|(_, xj)| xj[0] > ACTIVE_WEIGHT * cost)
            .filter_map(|(m, _)| m.burn)
            .collect()
    }

    /// Whether the restricted solution used the trust region and its dual presses against it.
    pub(super) fn trust_binds(&self, restricted: &Restricted<M>) -> bool {
        restricted.x.len() == self.members.len()
            && self.members[..Self::TRUST]
                .iter()
                .any(|m| m.block.tr_mul(&restricted.dual).norm() > TRUST_BINDING)
    }

    /// Enlarges the trust region; false once it is as large as allowed.
    pub(super) fn grow_trust(&mut self) -> bool {
        self.radius *= TRUST_GROWTH;
        for k in 0..Self::TRUST {
            self.members[k] = Member::trust(k, self.radius);
        }
        self.radius <= TRUST_RADIUS_MAX
    }

    /// The scaled primal of a restricted solution with its residual `de - B_S v` removed along the
    /// active burns only: `v_A += B_A^T (B_A B_A^T)^+ r`. At a stationary point the active
    /// burns' directions are `B_j^T p`, so the cost changes by `p . r`, to first order exactly the
    /// amount by which the residual kept the primal cost below the dual bound `p . de`: the
    /// certificate stays tight. (The projection in `ImpulseProblem::finish` spreads a correction
    /// over every burn, inactive ones included, and would cost a first-order gap.) The
    /// interior-point tolerances leave a residual near 1e-12; only a stalled end game leaves more.
    pub(super) fn polished_primal(
        &self,
        restricted: &Restricted<M>,
        de: &SVector<f64, M>,
    ) -> Vec<f64> {
        let mut v = self.primal(restricted);
        let cost: f64 = restricted.x.iter().map(|x| x[0]).sum();
        let mut r = *de;
        let mut gram_active = SMatrix::<f64, M, M>::zeros();
        let mut active = Vec::new();
        for (m, x) in self.solved(restricted).iter().zip(&restricted.x) {
            let Some(j) = m.burn else { continue };
            r -= m.block * Vector3::new(x[1], x[2], x[3]);
            if x[0] > ACTIVE_WEIGHT * cost {
                gram_active += unpack(&m.gram);
                active.push((j, m));
            }
        }
        let (eigenvalues, eigenvectors) = symmetric_eigen(&gram_active);
        let top = eigenvalues.amax();
        let mut w = SVector::<f64, M>::zeros();
        for (k, &l) in eigenvalues.iter().enumerate() {
            if l > SPAN_RATIO * top {
                let u = eigenvectors.column(k);
                w += u * (u.dot(&r) / l);
            }
        }
        for (j, m) in active {
            let dv = m.block.tr_mul(&w);
            for (x, d) in v[3 * j..3 * j + 3].iter_mut().zip(dv.iter()) {
                *x += d;
            }
        }
        v
    }

    /// The scaled primal v (3N values) of a restricted solution.
    pub(super) fn primal(&self, restricted: &Restricted<M>) -> Vec<f64> {
        let mut v = vec![0.0; 3 * self.in_set.len()];
        for (m, xm) in self.solved(restricted).iter().zip(&restricted.x) {
            if let Some(j) = m.burn {
                v[3 * j..3 * j + 3].copy_from_slice(&xm.as_slice()[1..]);
            }
        }
        v
    }
}

/// The projector onto the directions a Gram matrix `sum_j B_j B_j^T` does not span (its
/// eigenvalues below [`SPAN_RATIO`] of the largest), or `None` when it spans them all; the common
/// case is decided cheaply, by Cholesky pivots above [`SPAN_PIVOT`] of the largest.
pub(super) fn unspanned<const M: usize>(gram: &SMatrix<f64, M, M>) -> Option<SMatrix<f64, M, M>> {
    let spans = cholesky(*gram).is_ok_and(|c| {
        let d = c.l_dirty().diagonal();
        d.min() * d.min() > SPAN_PIVOT * d.max() * d.max()
    });
    if spans {
        return None;
    }
    let (eigenvalues, eigenvectors) = symmetric_eigen(gram);
    let top = eigenvalues.amax();
    let mut null = SMatrix::<f64, M, M>::zeros();
    for (k, &l) in eigenvalues.iter().enumerate() {
        if l <= SPAN_RATIO * top {
            let u = eigenvectors.column(k);
            null += u * u.transpose();
        }
    }
    Some(null)
}

/// The solution of a restricted SOCP.
pub(super) struct Restricted<const M: usize> {
    /// Cone variables (t_j, v_j), one per member.
    pub(super) x: Vec<Vector4<f64>>,
    /// The dual p (equilibrated rows), strictly feasible for every member.
    pub(super) dual: SVector<f64, M>,
}

/// A restricted SOCP: the members, the target, and the projector onto the dual directions the
/// members do not see (zero, or the complement of their span, where p stays zero).
pub(super) struct Restriction<'a, const M: usize> {
    pub(super) members: &'a [Member<M>],
    pub(super) de: SVector<f64, M>,
    pub(super) null: SMatrix<f64, M, M>,
}

/// `m + rho null` with rho the largest diagonal entry of m: the directions of `null` get a
/// well-scaled curvature (the right-hand sides have no component there).
pub(super) fn regularize<const M: usize>(
    m: SMatrix<f64, M, M>,
    null: &SMatrix<f64, M, M>,
) -> SMatrix<f64, M, M> {
    let rho = m.diagonal().amax().max(f64::MIN_POSITIVE);
    m + null * rho
}
