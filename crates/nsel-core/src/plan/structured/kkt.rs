//! The packed symmetric 5 x 5 matrices of the Newton systems (Gram and normal matrices) and their
//! Cholesky factors.

use nalgebra::{Cholesky, Const, Matrix5};

use super::working_set::Member;
use crate::{Error, Result, SolverStatus};

/// The pairs (i, k), i <= k, of a packed symmetric 5 x 5 matrix.
pub(super) const UPPER: [(usize, usize); 15] = [
    (0, 0),
    (0, 1),
    (0, 2),
    (0, 3),
    (0, 4),
    (1, 1),
    (1, 2),
    (1, 3),
    (1, 4),
    (2, 2),
    (2, 3),
    (2, 4),
    (3, 3),
    (3, 4),
    (4, 4),
];

/// `sum_j block_j block_j^T` over the members, packed.
pub(super) fn gram(members: &[Member]) -> [f64; 15] {
    let mut sum = [0.0; 15];
    for m in members {
        for (g, mg) in sum.iter_mut().zip(&m.gram) {
            *g += mg;
        }
    }
    sum
}

/// The upper triangle of a symmetric matrix, packed as [`UPPER`].
pub(super) fn pack(m: &Matrix5<f64>) -> [f64; 15] {
    UPPER.map(|(i, k)| m[(i, k)])
}

/// The symmetric matrix of a packed upper triangle.
pub(super) fn unpack(packed: &[f64; 15]) -> Matrix5<f64> {
    let mut m = Matrix5::zeros();
    for (&(i, k), &v) in UPPER.iter().zip(packed) {
        m[(i, k)] = v;
        m[(k, i)] = v;
    }
    m
}

/// Cholesky factor of a symmetric positive definite matrix.
pub(super) fn cholesky(m: Matrix5<f64>) -> Result<Cholesky<f64, Const<5>>> {
    Cholesky::new(m).ok_or(Error::Solver {
        status: SolverStatus::NumericalError,
    })
}
