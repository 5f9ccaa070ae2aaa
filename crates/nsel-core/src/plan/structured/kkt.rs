//! The packed symmetric M x M matrices of the Newton systems (Gram and normal matrices) and their
//! Cholesky factors.

use nalgebra::{Cholesky, Const, SMatrix};

use super::working_set::Member;
use crate::{Error, Result, SolverStatus};

/// Room for the packed upper triangle of the largest matrix, M = [`crate::plan::rows::MAX_ROWS`]
/// (6 x 7 / 2 entries); an M x M matrix uses the first [`Packed::LEN`].
pub(super) const PACKED_MAX: usize = 21;

/// A packed upper triangle: the first [`Packed::LEN`] entries, in the order of [`Packed::UPPER`].
pub(super) type PackedMatrix = [f64; PACKED_MAX];

/// The packing of a symmetric M x M matrix.
pub(super) struct Packed<const M: usize>;

impl<const M: usize> Packed<M> {
    /// Number of packed entries, M (M + 1) / 2.
    pub(super) const LEN: usize = M * (M + 1) / 2;

    /// The pairs (i, k), i <= k, row by row: (0, 0), (0, 1), ..., (M - 1, M - 1).
    pub(super) const UPPER: [(usize, usize); PACKED_MAX] = {
        let mut pairs = [(0, 0); PACKED_MAX];
        let (mut i, mut n) = (0, 0);
        while i < M {
            let mut k = i;
            while k < M {
                pairs[n] = (i, k);
                n += 1;
                k += 1;
            }
            i += 1;
        }
        pairs
    };

    /// The pairs in use.
    pub(super) fn pairs() -> &'static [(usize, usize)] {
        &Self::UPPER[..Self::LEN]
    }
}

/// `sum_j block_j block_j^T` over the members, packed.
pub(super) fn gram<const M: usize>(members: &[Member<M>]) -> PackedMatrix {
    let mut sum = [0.0; PACKED_MAX];
    for m in members {
        for (g, mg) in sum[..Packed::<M>::LEN].iter_mut().zip(&m.gram) {
            *g += mg;
        }
    }
    sum
}

/// The symmetric matrix of a packed upper triangle.
pub(super) fn unpack<const M: usize>(packed: &PackedMatrix) -> SMatrix<f64, M, M> {
    let mut m = SMatrix::zeros();
    for (&(i, k), &v) in Packed::<M>::pairs().iter().zip(packed) {
        m[(i, k)] = v;
        m[(k, i)] = v;
    }
    m
}

/// Diagonal shifts, relative to the largest diagonal entry, tried in turn when a normal matrix is
/// not numerically positive definite.
const STATIC_REGULARIZATION: [f64; 4] = [1e-14, 1e-12, 1e-10, 1e-8];

/// Cholesky factor of a normal matrix of the interior-point method. Near the optimum the scaling
/// makes it ill-conditioned (condition numbers past 1e16 on near-degenerate optima), and round-off
/// can leave it just short of positive definite; then the smallest diagonal shift of
/// [`STATIC_REGULARIZATION`] that factors is added, as Clarabel's static regularisation does. The
/// iterative refinement of the corrector removes the shift's error from the Newton direction.
pub(super) fn normal_factor<const M: usize>(
    m: SMatrix<f64, M, M>,
) -> Result<Cholesky<f64, Const<M>>> {
    if let Some(c) = Cholesky::new(m) {
        return Ok(c);
    }
    let top = m.diagonal().amax();
    STATIC_REGULARIZATION
        .iter()
        .find_map(|&k| Cholesky::new(m + SMatrix::<f64, M, M>::identity() * (k * top)))
        .ok_or(Error::Solver {
            status: SolverStatus::NumericalError,
        })
}

/// Cholesky factor of a symmetric positive definite matrix.
pub(super) fn cholesky<const M: usize>(m: SMatrix<f64, M, M>) -> Result<Cholesky<f64, Const<M>>> {
    Cholesky::new(m).ok_or(Error::Solver {
        status: SolverStatus::NumericalError,
    })
}
