//! The nested burn grids of the coarse-to-fine descent: every burn, every 4th, every 16th, ...,
//! down to a coarsest grid of at most [`COARSEST`] burns.

use alloc::vec;
use alloc::vec::Vec;

/// The coarsest grid has at most this many burns; all of them form its working set.
pub(super) const COARSEST: usize = 24;
/// Refinement factor between consecutive grids.
pub(super) const REFINEMENT: usize = 4;

/// Strides of the nested burn grids, coarsest first, ending with 1 (every burn). Each grid
/// refines the next coarser one by [`REFINEMENT`]; the coarsest has at most [`COARSEST`] burns.
pub(super) fn grid_strides(n: usize) -> Vec<usize> {
    let mut strides = vec![1];
    while n.div_ceil(strides[strides.len() - 1]) > COARSEST {
        strides.push(strides[strides.len() - 1] * REFINEMENT);
    }
    strides.reverse();
    strides
}

/// The burns `0, stride, 2 stride, ...` of N, in cyclic order.
#[derive(Debug, Clone, Copy)]
pub(super) struct Grid {
    pub(super) stride: usize,
    pub(super) len: usize,
}

impl Grid {
    /// Every `stride`-th burn of N.
    pub(super) fn new(n: usize, stride: usize) -> Self {
        Self {
            stride,
            len: n.div_ceil(stride),
        }
    }

    /// Burn index of grid point k.
    pub(super) fn burn(&self, k: usize) -> usize {
        k * self.stride
    }
}
