//! The scan of all burns of a grid for dual violations: the scores `||B'_j^T p||^2`, their local
//! maxima, and the neighbourhoods and ladders of grid points that join the working set.

use alloc::vec::Vec;

use nalgebra::{DMatrix, SVector};

use super::grids::{Grid, REFINEMENT};
use super::working_set::block_entries;

/// Grid points on each side of a coarser grid's active burn that are scored for seeding (two
/// coarse cells).
pub(super) const WINDOW: usize = 2 * REFINEMENT;

/// Like [`score_burns`], but only for the grid points within [`WINDOW`] of the centres (zero
/// elsewhere).
pub(super) fn score_near<const M: usize>(
    b: &DMatrix<f64>,
    grid: Grid,
    p: &SVector<f64, M>,
    centres: &[usize],
    scores: &mut Vec<f64>,
) {
    scores.clear();
    scores.resize(grid.len, 0.0);
    // Neighbouring centres share most of their windows: each point is scored once.
    let mut scored = alloc::vec![false; grid.len];
    for &c in centres {
        for k in neighbourhood(c, WINDOW, grid.len) {
            if !scored[k] {
                scored[k] = true;
                scores[k] = score(b, grid.burn(k), p);
            }
        }
    }
}

/// `||B'_j^T p||^2`.
pub(super) fn score<const M: usize>(b: &DMatrix<f64>, j: usize, p: &SVector<f64, M>) -> f64 {
    block_entries::<M>(b, j)
        .chunks_exact(M)
        .map(|col| {
            // In row order, as `col[0] p[0] + col[1] p[1] + ...`.
            let u = (1..M).fold(col[0] * p[0], |u, i| u + col[i] * p[i]);
            u * u
        })
        .sum()
}

/// Fills `scores[k] = ||B'_j^T p||^2` for every burn j of the grid.
pub(super) fn score_burns<const M: usize>(
    b: &DMatrix<f64>,
    grid: Grid,
    p: &SVector<f64, M>,
    scores: &mut Vec<f64>,
) {
    scores.clear();
    scores.extend((0..grid.len).map(|k| score(b, grid.burn(k), p)));
}

/// The `count` largest local maxima of `scores` (cyclic order, ties to the lower index) above
/// `threshold`, largest first.
pub(super) fn local_maxima(scores: &[f64], threshold: f64, count: usize) -> Vec<usize> {
    let n = scores.len();
    let mut best: Vec<usize> = Vec::with_capacity(count + 1);
    for (j, &r) in scores.iter().enumerate() {
        if r <= threshold {
            continue;
        }
        // The cyclic neighbours, without a division per burn.
        let before = scores[if j == 0 { n - 1 } else { j - 1 }];
        let after = scores[if j + 1 == n { 0 } else { j + 1 }];
        if r < before || r < after {
            continue;
        }
        let at = best
            .iter()
            .position(|&k| scores[k] < r)
            .unwrap_or(best.len());
        if at < count {
            best.insert(at, j);
            best.truncate(count);
        }
    }
    best
}

/// Point k and its `width` nearest neighbours on each side, of n in cyclic order.
pub(super) fn neighbourhood(k: usize, width: usize, n: usize) -> impl Iterator<Item = usize> {
    let width = width.min(n / 2);
    (0..=2 * width).map(move |i| (k + n + i - width) % n)
}

/// Ladders from point k back to the nearest active points before and after it (cyclic, of n):
/// the points `a + d / 2^i`, i = 1, 2, ..., for `d = k - a`, down to the neighbour of a.
pub(super) fn ladders(k: usize, active: &[usize], n: usize) -> Vec<usize> {
    let mut out = Vec::new();
    for forward in [true, false] {
        // Distance from a to k, and the point s from a, in the direction from a towards k.
        let distance = |a: usize| {
            if forward {
                (k + n - a) % n
            } else {
                (a + n - k) % n
            }
        };
        let towards = |a: usize, s: usize| {
            if forward {
                (a + s) % n
            } else {
                (a + n - s) % n
            }
        };
        let nearest = active
            .iter()
            .copied()
            .filter(|&a| a != k)
            .min_by_key(|&a| distance(a));
        if let Some(a) = nearest {
            let d = distance(a);
            let rungs = (1..usize::BITS).map(|i| d >> i).take_while(|&s| s > 0);
            out.extend(rungs.map(|s| towards(a, s)));
        }
    }
    out
}
