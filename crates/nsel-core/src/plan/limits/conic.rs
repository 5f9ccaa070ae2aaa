//! The conic program of a limited problem (the input of the Clarabel back end).
//!
//! Variables per burn: t_j, then one v_jk per allowed axis k (a forbidden axis has no variable,
//! so each burn's second-order cone has dimension 1 + axes: with one axis it is `|v| <= t`
//! exactly). Rows: the zero cone `B' v = de'`, one second-order cone `(t_j, v_j)` per burn, then
//! one nonnegative cone with, per burn, `u' - t_j >= 0` (the per-burn cap) and
//! `u_k' -+ v_jk >= 0` (the per-axis caps), caps in the equilibrated velocity unit.

use alloc::vec::Vec;

use super::Limits;
use crate::plan::problem::{ConeSpec, ConicProgram, ImpulseProblem};

/// The program, and for each burn the index of its t in x with its allowed axes.
pub(super) struct LimitedProgram {
    pub(super) program: ConicProgram,
    /// Per burn: (index of t_j, the allowed axes k in order).
    pub(super) layout: Vec<usize>,
    /// The allowed axes, in order.
    pub(super) axes: Vec<usize>,
}

impl LimitedProgram {
    /// The 3N scaled burn components from Clarabel's x (zero on forbidden axes).
    pub(super) fn primal(&self, x: &[f64]) -> Vec<f64> {
        let mut v = alloc::vec![0.0; 3 * self.layout.len()];
        for (j, &t) in self.layout.iter().enumerate() {
            for (i, &k) in self.axes.iter().enumerate() {
                v[3 * j + k] = x[t + 1 + i];
            }
        }
        v
    }
}

/// Builds the program of `problem` (already reduced to its open burns) under `limits`.
pub(super) fn limited_program<const M: usize>(
    problem: &ImpulseProblem<M>,
    limits: &Limits,
) -> LimitedProgram {
    let base = problem.conic_program();
    let m = base.equality_rows.len();
    let n = problem.burns();
    let sigma = problem.velocity_scale();
    let axes: Vec<usize> = (0..3).filter(|&k| limits.axes.contains(k)).collect();
    let na = axes.len();
    let cap = limits.max_dv_per_burn.map(|u| u / sigma);
    let axis_caps: Vec<(usize, f64)> = axes
        .iter()
        .enumerate()
        .filter_map(|(i, &k)| limits.axis_max[k].map(|u| (i, u / sigma)))
        .collect();
    let per_burn_nonneg = usize::from(cap.is_some()) + 2 * axis_caps.len();
    let soc_start = m;
    let nonneg_start = m + n * (1 + na);
    let rows = nonneg_start + n * per_burn_nonneg;
    let cols = n * (1 + na);
    let b = problem.scaled_matrix();
    let (mut col_ptr, mut row_idx, mut values) =
        (Vec::with_capacity(cols + 1), Vec::new(), Vec::new());
    let mut rhs = alloc::vec![0.0; rows];
    rhs[..m].copy_from_slice(&base.b[..m]);
    col_ptr.push(0);
    let mut layout = Vec::with_capacity(n);
    for j in 0..n {
        layout.push(col_ptr.len() - 1);
        let soc = soc_start + j * (1 + na);
        let nonneg = nonneg_start + j * per_burn_nonneg;
        // t_j: -t in its cone row, +t in the cap row (u' - t >= 0).
        row_idx.push(soc);
        values.push(-1.0);
        if let Some(u) = cap {
            row_idx.push(nonneg);
            values.push(1.0);
            rhs[nonneg] = u;
        }
        col_ptr.push(row_idx.len());
        let first_axis_row = nonneg + usize::from(cap.is_some());
        for (i, &k) in axes.iter().enumerate() {
            let column = b.column(3 * j + k);
            for (r, &row) in base.equality_rows.iter().enumerate() {
                if column[row] != 0.0 {
                    row_idx.push(r);
                    values.push(column[row]);
                }
            }
            row_idx.push(soc + 1 + i);
            values.push(-1.0);
            if let Some(c) = axis_caps.iter().position(|&(ai, _)| ai == i) {
                let (row, u) = (first_axis_row + 2 * c, axis_caps[c].1);
                row_idx.extend([row, row + 1]);
                values.extend([1.0, -1.0]);
                rhs[row] = u;
                rhs[row + 1] = u;
            }
            col_ptr.push(row_idx.len());
        }
    }
    let mut q = alloc::vec![0.0; cols];
    for &t in &layout {
        q[t] = 1.0;
    }
    let mut cones = Vec::with_capacity(n + 2);
    cones.push(ConeSpec::Zero(m));
    cones.extend(core::iter::repeat_n(ConeSpec::SecondOrder(1 + na), n));
    if per_burn_nonneg > 0 {
        cones.push(ConeSpec::NonNegative(n * per_burn_nonneg));
    }
    LimitedProgram {
        program: ConicProgram {
            rows,
            cols,
            q,
            col_ptr,
            row_idx,
            values,
            b: rhs,
            cones,
            equality_rows: base.equality_rows,
        },
        layout,
        axes,
    }
}
