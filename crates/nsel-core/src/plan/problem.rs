//! The minimum-fuel impulse problem of Eq (92), independent of any solver:
//!
//! ```text
//! minimise  sum_j ||dv_j||    subject to   B dv = de
//! ```
//!
//! with B of size m x 3N (Eq 90 has m = 5 rows, the five controlled elements; the phase row of
//! the mean longitude makes m = 6). Its dual has m unknowns p (Eq 92's multipliers):
//! `maximise p . de  subject to  ||B_j^T p|| <= 1` for every burn j; any dual-feasible p is a
//! certified lower bound on the fuel cost.
//!
//! # The row count
//! [`ImpulseProblem`] takes the row count as a const generic `M` (1 to [`MAX_ROWS`], default 5), so
//! every small vector and matrix of the problem and of the structured solver lives on the stack
//! with a size the compiler knows: the five-row code is the code it was before, bit for bit.
//! [`ImpulseSolution`] does not carry `M` (its `dual` has m entries), so plans and reports stay
//! one type; [`crate::plan::solve_impulses`] picks `M` from the rows of a caller's B at run time.
//!
//! The rows of B mix metres (a) with dimensionless elements, so the problem is equilibrated before
//! any solver sees it: each row is divided by its largest entry and the velocity unit is chosen so
//! the scaled right-hand side has unit size.
//!
//! # Rows the burns cannot move
//! Equilibration must not turn round-off into a constraint. With burns at 180 and 360 deg of true
//! longitude and raan = 0, for example, the zeta row of B is sin(lambda) round-off (~1e-20): scaled
//! to unit size it would demand a zeta change that the burns cannot physically make, and the
//! "optimal" plan would spend tens of m/s against it. So an entry of B counts as zero when it is
//! below [`ROUND_OFF`] times the 2-norm of its column (the column is computed from terms of that
//! size, so a smaller entry cannot be told from their round-off), and a row whose entries all count
//! as zero is one the burns cannot move. Such a row is dropped (its scale is 0, so solvers see a
//! zero row and a zero target) when the requested change there is within the caller's tolerance
//! ([`ImpulseProblem::with_tolerance`]; exactly zero for [`ImpulseProblem::new`]), and the solution
//! says so in [`ImpulseSolution::dropped`]; otherwise the problem is [`Error::Unreachable`], naming
//! the elements. The test is relative to each column's own scale, so it holds in any units whose
//! rows differ by less than about 1e10 (SI differ by about 1e8 at GEO). The optimum does not depend on the units the caller
//! uses; the scaling is undone in [`ImpulseProblem::finish`], which also projects the solver's dv
//! onto `B dv = de` and recomputes the certificate from the dual vector alone.

use alloc::vec::Vec;

use nalgebra::{DMatrix, SMatrix, SVector, SymmetricEigen};

use crate::math::{require_finite_result, sqrt};
use crate::plan::rows::{MAX_ROWS, RowSet};
use crate::{Error, Result, SolverStatus};

/// An entry of B below this fraction of its column's 2-norm is round-off (1000 machine epsilons).
pub const ROUND_OFF: f64 = 1e3 * f64::EPSILON;
/// Largest residual `||de' - B'v||_inf`, relative to `||de'||_inf`, that a solver's primal
/// projected along its own support may keep in [`ImpulseProblem::finish_on_support`]: round-off.
const SUPPORT_RESIDUAL: f64 = 1e-14;

/// Relative size below which an eigenvalue of `B B^T` counts as zero (the direction is unreachable).
const NULL_EIGENVALUE: f64 = 1e-13;
/// Relative distance of de from the range of B above which the problem is infeasible.
const INFEASIBLE_RESIDUAL: f64 = 1e-8;

/// A cone of the conic formulation, in the order the rows appear.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConeSpec {
    /// `dim` equality rows (`A x + s = b` with `s = 0`).
    Zero(usize),
    /// A second-order cone of dimension `dim`, ordered (t, x): `||x|| <= t`.
    SecondOrder(usize),
    /// `dim` rows of the nonnegative orthant (`s >= 0`): the caps of [`crate::plan::limits`].
    NonNegative(usize),
}

/// An alloc-only conic program `min q.x  s.t.  A x + s = b, s in K`, with A in compressed sparse
/// column form: the input any conic solver back end consumes.
#[derive(Debug, Clone, PartialEq)]
pub struct ConicProgram {
    /// Number of rows of A.
    pub rows: usize,
    /// Number of variables.
    pub cols: usize,
    /// Linear cost.
    pub q: Vec<f64>,
    /// Column pointers of A (length cols + 1).
    pub col_ptr: Vec<usize>,
    /// Row index of each stored entry.
    pub row_idx: Vec<usize>,
    /// Value of each stored entry.
    pub values: Vec<f64>,
    /// Right-hand side.
    pub b: Vec<f64>,
    /// Cones, in row order.
    pub cones: Vec<ConeSpec>,
    /// The element row (of B, 0 to m - 1) of each equality row, in order: the rows not dropped.
    pub equality_rows: Vec<usize>,
}

/// The solved impulse problem, in the caller's units (m/s for dv).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImpulseSolution {
    /// Velocity change of each burn in the local (radial, in-track, cross-track) frame, m/s.
    pub dv: Vec<[f64; 3]>,
    /// Total cost sum_j ||dv_j||, m/s.
    pub cost: f64,
    /// Certified lower bound on the optimal cost (dual objective of a feasible dual point), m/s.
    pub lower_bound: f64,
    /// The dual vector p (one entry per row of B, m in all); `||B_j^T p|| <= 1` for every burn.
    pub dual: Vec<f64>,
    /// `||B dv - de|| / ||de||` in the equilibrated rows, after projection.
    pub constraint_residual: f64,
    /// The solver's termination status.
    pub status: SolverStatus,
    /// Solver iterations.
    pub iterations: u32,
    /// Rows of B that the burns cannot move and whose requested change was within tolerance: they
    /// were left out of the problem, and their change is not made.
    pub dropped: RowSet,
}

impl ImpulseSolution {
    /// No burns at all over `burns` burns and `rows` rows (those in `dropped` left out): cost 0,
    /// certified by the dual p = 0.
    pub fn zero(burns: usize, rows: usize, dropped: RowSet) -> Self {
        Self {
            dv: alloc::vec![[0.0; 3]; burns],
            cost: 0.0,
            lower_bound: 0.0,
            dual: alloc::vec![0.0; rows],
            constraint_residual: 0.0,
            status: SolverStatus::Solved,
            iterations: 0,
            dropped,
        }
    }

    /// Duality gap cost - lower bound, m/s.
    pub fn gap(&self) -> f64 {
        self.cost - self.lower_bound
    }

    /// Duality gap relative to the cost (zero for a zero-cost plan).
    pub fn relative_gap(&self) -> f64 {
        if self.cost > 0.0 {
            self.gap() / self.cost
        } else {
            0.0
        }
    }
}

/// The equilibrated problem `min sum ||v_j||  s.t.  B' v = de'` with `B' = D B`,
/// `de' = D de / sigma` and `dv = sigma v`, for B with `M` rows (see the module docs).
#[derive(Debug, Clone)]
pub struct ImpulseProblem<const M: usize = 5> {
    b: DMatrix<f64>,
    de: SVector<f64, M>,
    row_scale: SVector<f64, M>,
    velocity_scale: f64,
    /// Rows the burns cannot move, left out (their row scale is 0).
    dropped: RowSet,
    /// Eigenvalues of B' B'^T, for the range test and the projection.
    eigenvalues: SVector<f64, M>,
    /// Their eigenvectors, one per column.
    eigenvectors: SMatrix<f64, M, M>,
}

impl<const M: usize> ImpulseProblem<M> {
    /// Validates and equilibrates `B` (M x 3N, Eq 90: M = 5) and `de` (a \[m\], xi, eta, zeta,
    /// psi for M = 5; the rows of B in general). A row the burns cannot move (see the module docs)
    /// is dropped only where de is exactly zero. `M` is 1 to [`MAX_ROWS`] (checked at compile time).
    ///
    /// # Errors
    /// [`Error::Dimension`] if B is not M x 3N with N >= 1; [`Error::NonFinite`] for NaN or inf;
    /// [`Error::Unreachable`] for a non-zero change in a row the burns cannot move.
    pub fn new(b: &DMatrix<f64>, de: &SVector<f64, M>) -> Result<Self> {
        Self::with_tolerance(b, de, &SVector::zeros())
    }

    /// As [`ImpulseProblem::new`], but a row the burns cannot move is dropped when
    /// `|de_i| <= negligible_i` (in the row's units: m for a, dimensionless otherwise), as a planner
    /// does for a change below its target tolerance.
    ///
    /// # Errors
    /// As [`ImpulseProblem::new`]; [`Error::NonFinite`] or [`Error::OutOfDomain`] for a negative or
    /// non-finite tolerance.
    pub fn with_tolerance(
        b: &DMatrix<f64>,
        de: &SVector<f64, M>,
        negligible: &SVector<f64, M>,
    ) -> Result<Self> {
        const { assert!(M >= 1 && M <= MAX_ROWS, "1 to MAX_ROWS rows") };
        if b.nrows() != M {
            return Err(Error::Dimension {
                what: "rows of B",
                expected: M,
                got: b.nrows(),
            });
        }
        if b.ncols() == 0 || b.ncols() % 3 != 0 {
            return Err(Error::Dimension {
                what: "columns of B (3 per burn)",
                expected: 3 * (b.ncols() / 3).max(1),
                got: b.ncols(),
            });
        }
        // One pass for finiteness, the row maxima and which rows rise above round-off (B is
        // column-major, M rows). The finiteness test is a flag per column, not a branch per entry;
        // a bad column is searched again for its first non-finite entry.
        let mut row_max = [0.0f64; M];
        let mut moved = [false; M];
        for col in b.as_slice().chunks_exact(M) {
            let (mut norm2, mut finite) = (0.0, true);
            for &x in col {
                finite &= x.is_finite();
                norm2 += x * x;
            }
            if !finite {
                let value = col
                    .iter()
                    .copied()
                    .find(|x| !x.is_finite())
                    .unwrap_or(f64::NAN);
                return Err(Error::NonFinite { field: "B", value });
            }
            let floor = ROUND_OFF * sqrt(norm2);
            for ((m, moves), &x) in row_max.iter_mut().zip(&mut moved).zip(col) {
                // `m.max(a)` for a finite a >= 0, without the NaN handling.
                let a = x.abs();
                if a > *m {
                    *m = a;
                }
                *moves |= a > floor;
            }
        }
        let dropped = (0..M)
            .filter(|&i| !moved[i])
            .fold(RowSet::EMPTY, RowSet::with);
        let scale: [f64; M] =
            core::array::from_fn(|i| if moved[i] { 1.0 / row_max[i] } else { 0.0 });
        let row_scale = SVector::from(scale);
        // The scaled copy and its Gram matrix B' B'^T in one pass, the upper triangle in local
        // accumulators (row by row, each summed over the burns in order).
        let mut values = Vec::with_capacity(b.len());
        let mut upper = [0.0f64; MAX_ROWS * (MAX_ROWS + 1) / 2];
        for col in b.as_slice().chunks_exact(M) {
            let c: [f64; M] = core::array::from_fn(|i| col[i] * scale[i]);
            let mut k = 0;
            for i in 0..M {
                for j in i..M {
                    upper[k] += c[i] * c[j];
                    k += 1;
                }
            }
            values.extend_from_slice(&c);
        }
        let mut gram = SMatrix::<f64, M, M>::zeros();
        let mut k = 0;
        for i in 0..M {
            for j in i..M {
                gram[(i, j)] = upper[k];
                k += 1;
            }
        }
        let scaled = DMatrix::from_vec(M, b.ncols(), values);
        let (eigenvalues, eigenvectors) = symmetric_eigen(&gram);
        let mut problem = Self {
            b: scaled,
            de: SVector::zeros(),
            row_scale,
            velocity_scale: 0.0,
            dropped,
            eigenvalues,
            eigenvectors,
        };
        problem.update_de(de, negligible)?;
        Ok(problem)
    }

    /// Replaces de in place, keeping B, its scaling and its Gram matrix (as Clarabel's `update_b`):
    /// the shooting iteration changes only de.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or inf; [`Error::OutOfDomain`] for a negative or non-finite
    /// tolerance; [`Error::Unreachable`] for a change above `negligible` in a row the burns cannot
    /// move. The problem is unchanged on error.
    pub fn update_de(&mut self, de: &SVector<f64, M>, negligible: &SVector<f64, M>) -> Result<()> {
        if let Some(&value) = de.iter().find(|x| !x.is_finite()) {
            return Err(Error::NonFinite { field: "de", value });
        }
        if let Some(&value) = negligible.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            return Err(Error::OutOfDomain {
                field: "negligible change",
                value,
                expected: "finite and >= 0",
            });
        }
        let unreachable = self
            .dropped
            .iter()
            .filter(|&i| de[i].abs() > negligible[i])
            .fold(RowSet::EMPTY, RowSet::with);
        if !unreachable.is_empty() {
            return Err(Error::Unreachable {
                elements: unreachable,
            });
        }
        let de_rows = de.component_mul(&self.row_scale);
        self.velocity_scale = de_rows.amax();
        self.de = if self.velocity_scale > 0.0 {
            de_rows / self.velocity_scale
        } else {
            de_rows
        };
        // A de within INFEASIBLE_RESIDUAL of the range of B is accepted as reachable; the problem
        // solved and certified is then the one with de projected onto the range. Left outside,
        // the dual would be unbounded along the unreachable direction, and a "lower bound" could
        // exceed the cost.
        let null = self.null_part(&self.de);
        if null.norm() <= INFEASIBLE_RESIDUAL * self.de.norm() {
            self.de -= null;
        }
        Ok(())
    }

    /// The part of a scaled vector outside the range of B' (on the Gram's null eigenvectors).
    fn null_part(&self, x: &SVector<f64, M>) -> SVector<f64, M> {
        let lmax = self.eigenvalues.amax();
        let mut out = SVector::<f64, M>::zeros();
        for k in 0..M {
            if self.eigenvalues[k] <= NULL_EIGENVALUE * lmax {
                let u = self.eigenvectors.column(k);
                out += u * u.dot(x);
            }
        }
        out
    }

    /// Number of burns N.
    pub fn burns(&self) -> usize {
        self.b.ncols() / 3
    }

    /// The equilibrated matrix B' = D B.
    pub fn scaled_matrix(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// The equilibrated right-hand side de' = D de / sigma (unit max-norm unless de = 0).
    pub fn scaled_target(&self) -> &SVector<f64, M> {
        &self.de
    }

    /// The row scale D (0 for a dropped row).
    pub fn row_scale(&self) -> &SVector<f64, M> {
        &self.row_scale
    }

    /// The rows the burns cannot move, left out of the problem.
    pub fn dropped(&self) -> RowSet {
        self.dropped
    }

    /// The velocity unit sigma, m/s: dv = sigma v.
    pub fn velocity_scale(&self) -> f64 {
        self.velocity_scale
    }

    /// Whether de = 0 (the optimum is no burn at all).
    pub fn is_trivial(&self) -> bool {
        self.velocity_scale == 0.0
    }

    /// Relative distance of de from the range of B, in the equilibrated rows.
    pub fn reachability_residual(&self) -> f64 {
        let norm = self.de.norm();
        if norm > 0.0 {
            self.null_part(&self.de).norm() / norm
        } else {
            0.0
        }
    }

    /// Checks that de lies in the range of B.
    ///
    /// # Errors
    /// [`Error::Infeasible`] with the relative residual when it does not.
    pub fn check_reachable(&self) -> Result<()> {
        let residual = self.reachability_residual();
        if residual > INFEASIBLE_RESIDUAL {
            Err(Error::Infeasible { residual })
        } else {
            Ok(())
        }
    }

    /// The solution of a trivial problem (de = 0): no burns, zero cost, certified by p = 0.
    pub fn zero_solution(&self) -> ImpulseSolution {
        ImpulseSolution::zero(self.burns(), M, self.dropped)
    }

    /// The SOCP in conic form. Variables are (t_1, v_1, ..., t_N, v_N), 4 per burn; the first
    /// rows are the zero cone `B' v = de'` over the rows that are not dropped (listed in
    /// [`ConicProgram::equality_rows`]), then one 4-dimensional second-order cone `(t_j, v_j)` per
    /// burn; the cost is `sum t_j`.
    pub fn conic_program(&self) -> ConicProgram {
        let n = self.burns();
        let equality_rows: Vec<usize> = (0..M).filter(|&i| !self.dropped.contains(i)).collect();
        let m = equality_rows.len();
        let (rows, cols) = (m + 4 * n, 4 * n);
        let mut col_ptr = Vec::with_capacity(cols + 1);
        let mut row_idx = Vec::with_capacity(n * (4 + 3 * m));
        let mut values = Vec::with_capacity(n * (4 + 3 * m));
        col_ptr.push(0);
        for j in 0..n {
            row_idx.push(m + 4 * j);
            values.push(-1.0);
            col_ptr.push(row_idx.len());
            for k in 0..3 {
                let column = self.b.column(3 * j + k);
                for (r, &i) in equality_rows.iter().enumerate() {
                    if column[i] != 0.0 {
                        row_idx.push(r);
                        values.push(column[i]);
                    }
                }
                row_idx.push(m + 4 * j + 1 + k);
                values.push(-1.0);
                col_ptr.push(row_idx.len());
            }
        }
        let mut q = alloc::vec![0.0; cols];
        let mut b = alloc::vec![0.0; rows];
        for j in 0..n {
            q[4 * j] = 1.0;
        }
        for (r, &i) in equality_rows.iter().enumerate() {
            b[r] = self.de[i];
        }
        let mut cones = Vec::with_capacity(n + 1);
        cones.push(ConeSpec::Zero(m));
        cones.extend(core::iter::repeat_n(ConeSpec::SecondOrder(4), n));
        ConicProgram {
            rows,
            cols,
            q,
            col_ptr,
            row_idx,
            values,
            b,
            cones,
            equality_rows,
        }
    }

    /// Turns a solver's equilibrated primal `v` (3N values) and dual `p` (M values, with the sign
    /// convention `p . de'` = dual objective) into an [`ImpulseSolution`] in the caller's units.
    ///
    /// # Errors
    /// [`Error::NonFiniteResult`] if the unscaled solution overflows (de near f64::MAX).
    ///
    /// The primal is projected onto `B' v = de'` (least-norm correction), the cost is recomputed
    /// from it, and the lower bound is recomputed from p alone after scaling p into the dual
    /// feasible set, so the certificate does not rely on the solver's own accounting.
    pub fn finish(
        &self,
        v: &[f64],
        p: &SVector<f64, M>,
        status: SolverStatus,
        iterations: u32,
    ) -> Result<ImpulseSolution> {
        self.finish_owned(v.to_vec(), p, status, iterations)
    }

    /// As [`ImpulseProblem::finish`], taking the primal by value.
    pub(crate) fn finish_owned(
        &self,
        mut v: Vec<f64>,
        p: &SVector<f64, M>,
        status: SolverStatus,
        iterations: u32,
    ) -> Result<ImpulseSolution> {
        let correction = self.gram_pseudo_inverse(&(self.de - self.times(&v)));
        // One pass: apply the least-norm correction B'^T w, and gather B'v, the cost and the
        // largest ||B'_j^T p|| (the dual feasibility of p).
        let mut bv = SVector::<f64, M>::zeros();
        let mut cost_scaled = 0.0;
        let mut worst: f64 = 0.0;
        for (burn, vj) in self
            .b
            .as_slice()
            .chunks_exact(3 * M)
            .zip(v.chunks_exact_mut(3))
        {
            let mut dual_norm2 = 0.0;
            // Plain loops over the column: the sums in row order, as nalgebra's dot product,
            // without a vector built per column.
            for (col, x) in burn.chunks_exact(M).zip(vj.iter_mut()) {
                *x += (0..M).fold(0.0, |u, i| u + col[i] * correction[i]);
                for (i, &c) in col.iter().enumerate() {
                    bv[i] += c * *x;
                }
                let g = (0..M).fold(0.0, |u, i| u + col[i] * p[i]);
                dual_norm2 += g * g;
            }
            cost_scaled += burn_norm(vj);
            worst = worst.max(dual_norm2);
        }
        self.conclude(&v, p, bv, cost_scaled, worst, status, iterations)
    }

    /// As [`ImpulseProblem::finish`] for a primal the solver has already projected onto
    /// `B'v = de'` along its own support (the structured solver's active burns, to round-off),
    /// with `dual_norm2_max` the largest `||B'_j^T p||^2` over all burns from the solver's last
    /// scan of this p. The primal is taken as it is, so the burns outside its support stay
    /// exactly zero, and the pass is over the support only: B'v, the cost and the residual are
    /// evaluated as in `finish_owned`, the bound from p scaled into the dual feasible set.
    pub(crate) fn finish_on_support(
        &self,
        v: Vec<f64>,
        p: &SVector<f64, M>,
        dual_norm2_max: f64,
        status: SolverStatus,
        iterations: u32,
    ) -> Result<ImpulseSolution> {
        let bv = self.times(&v);
        // A support that does not carry the residual away (it leaves more than round-off) gets
        // the least-norm projection over every burn after all.
        if (self.de - bv).amax() > SUPPORT_RESIDUAL * self.de.amax() {
            return self.finish_owned(v, p, status, iterations);
        }
        let cost_scaled = v
            .chunks_exact(3)
            .filter(|vj| vj.iter().any(|&x| x != 0.0))
            .fold(0.0, |sum, vj| sum + burn_norm(vj));
        self.conclude(&v, p, bv, cost_scaled, dual_norm2_max, status, iterations)
    }

    /// The solution in the caller's units from the scaled primal `v`, its `B'v`, its scaled cost
    /// and the largest `||B'_j^T p||^2` over all burns.
    #[allow(clippy::too_many_arguments)]
    fn conclude(
        &self,
        v: &[f64],
        p: &SVector<f64, M>,
        bv: SVector<f64, M>,
        cost_scaled: f64,
        dual_norm2_max: f64,
        status: SolverStatus,
        iterations: u32,
    ) -> Result<ImpulseSolution> {
        let worst = sqrt(dual_norm2_max);
        let constraint_residual = {
            let (r, norm) = ((self.de - bv).norm(), self.de.norm());
            if norm > 0.0 { r / norm } else { r }
        };
        let p_feasible = if worst > 1.0 { p / worst } else { *p };
        let sigma = self.velocity_scale;
        let dv: Vec<[f64; 3]> = v
            .chunks_exact(3)
            .map(|x| [x[0] * sigma, x[1] * sigma, x[2] * sigma])
            .collect();
        // The cost from the scaled burns: sigma * sum ||v_j|| cannot overflow where dv does not.
        let cost = sigma * cost_scaled;
        let dual = p_feasible.component_mul(&self.row_scale);
        // The bound of the change the burns make, B'v: by Cauchy-Schwarz it is at most their cost
        // for any dual-feasible p, whatever round-off is left in B'v - de' (reported as
        // `constraint_residual`); p . de' would be the bound of a change the plan misses by that
        // residual, and on ill-conditioned B can exceed the cost. In exact arithmetic the bound
        // is at most the cost; at an optimum the two sums are equal, and a bound an ulp or two
        // above the cost is their round-off: it is reported as the cost. (A comparison, not
        // `min`: a NaN bound must stay NaN and be rejected below, not become the cost.)
        let bound = sigma * p_feasible.dot(&bv);
        let lower_bound = if bound > cost { cost } else { bound };
        let totals = [cost, lower_bound];
        require_finite_result("the impulse solution", dv.iter().flatten().chain(&totals))?;
        Ok(ImpulseSolution {
            dv,
            cost,
            lower_bound,
            dual: dual.as_slice().to_vec(),
            constraint_residual,
            status,
            iterations,
            dropped: self.dropped,
        })
    }

    /// Certifies burns `dv` (m/s, the caller's units) with a dual vector `dual` (as reported in
    /// [`ImpulseSolution::dual`], M entries) for the current de, through
    /// [`ImpulseProblem::finish`]: the projection onto `B dv = de`, the cost, and the lower bound
    /// from `dual` alone.
    ///
    /// # Errors
    /// [`Error::Dimension`] unless there is one dv per burn and M dual entries; as
    /// [`ImpulseProblem::finish`].
    pub fn certify(
        &self,
        dv: &[[f64; 3]],
        dual: &[f64],
        status: SolverStatus,
        iterations: u32,
    ) -> Result<ImpulseSolution> {
        if dv.len() != self.burns() || dual.len() != M {
            return Err(Error::Dimension {
                what: "burns and dual entries",
                expected: self.burns(),
                got: dv.len(),
            });
        }
        let sigma = if self.velocity_scale > 0.0 {
            self.velocity_scale
        } else {
            1.0
        };
        let v: Vec<f64> = dv.iter().flatten().map(|x| x / sigma).collect();
        let p = SVector::<f64, M>::from_fn(|i, _| {
            let d = self.row_scale[i];
            if d > 0.0 { dual[i] / d } else { 0.0 }
        });
        self.finish_owned(v, &p, status, iterations)
    }

    /// `dv` (m/s per burn) moved along the burns marked in `active` by the least-norm change that
    /// adds `delta` (caller's units: a \[m\], xi, eta, zeta, psi, ...) to `B dv`, measured in the
    /// equilibrated rows. Where the active burns carry an optimal split, their directions are
    /// `B_j^T p`, so the cost changes by `p . delta` to first order, as the optimum's does: the
    /// shooting iteration continues this way where re-solving would hop between near-optimal
    /// splits.
    ///
    /// # Errors
    /// [`Error::Dimension`] unless `dv` and `active` have one entry per burn.
    pub fn shift_along(
        &self,
        dv: &[[f64; 3]],
        delta: &SVector<f64, M>,
        active: &[bool],
    ) -> Result<Vec<[f64; 3]>> {
        let n = self.burns();
        if dv.len() != n || active.len() != n {
            return Err(Error::Dimension {
                what: "burns",
                expected: n,
                got: dv.len().min(active.len()),
            });
        }
        let block = 3 * M;
        let mut gram = SMatrix::<f64, M, M>::zeros();
        for (burn, _) in self
            .b
            .as_slice()
            .chunks_exact(block)
            .zip(active)
            .filter(|(_, a)| **a)
        {
            for col in burn.chunks_exact(M) {
                let c = SVector::<f64, M>::from_column_slice(col);
                gram += c * c.transpose();
            }
        }
        let (eigenvalues, eigenvectors) = symmetric_eigen(&gram);
        let top = eigenvalues.amax();
        let target = delta.component_mul(&self.row_scale);
        let mut w = SVector::<f64, M>::zeros();
        for k in 0..M {
            let l = eigenvalues[k];
            if l > NULL_EIGENVALUE * top {
                let u = eigenvectors.column(k);
                w += u * (u.dot(&target) / l);
            }
        }
        let mut out = dv.to_vec();
        for ((burn, &is_active), out) in self
            .b
            .as_slice()
            .chunks_exact(block)
            .zip(active)
            .zip(&mut out)
        {
            if is_active {
                for (col, x) in burn.chunks_exact(M).zip(out.iter_mut()) {
                    *x += SVector::<f64, M>::from_column_slice(col).dot(&w);
                }
            }
        }
        Ok(out)
    }

    /// `B' v` for a scaled primal `v` (3N values).
    fn times(&self, v: &[f64]) -> SVector<f64, M> {
        let mut out = SVector::zeros();
        // A solver's primal is zero outside its active burns; a zero term would add a signed zero,
        // which leaves the sum as it is (B is finite), so it is skipped.
        for (col, x) in self.b.as_slice().chunks_exact(M).zip(v) {
            if *x == 0.0 {
                continue;
            }
            out += SVector::<f64, M>::from_column_slice(col) * *x;
        }
        out
    }

    /// `(B' B'^T)^+ r` on the reachable subspace.
    fn gram_pseudo_inverse(&self, r: &SVector<f64, M>) -> SVector<f64, M> {
        let lmax = self.eigenvalues.amax();
        let mut out = SVector::zeros();
        for k in 0..M {
            let l = self.eigenvalues[k];
            if l > NULL_EIGENVALUE * lmax {
                let u = self.eigenvectors.column(k);
                out += u * (u.dot(r) / l);
            }
        }
        out
    }
}

/// `||v_j||` of one burn's three scaled components.
fn burn_norm(vj: &[f64]) -> f64 {
    sqrt(vj[0] * vj[0] + vj[1] * vj[1] + vj[2] * vj[2])
}

/// Eigenvalues and eigenvectors of a symmetric M x M matrix given by its upper triangle.
///
/// nalgebra's `SymmetricEigen` asks `Const<M>: DimSub<U1>` of a static size, a bound every generic
/// caller would have to repeat; on the dynamic matrix it runs the same algorithm (the same
/// arithmetic, so the same bits as on a `Matrix5`) without it. It runs once per problem (and in
/// the structured solver only when a working set fails to span), so the allocation is no cost.
pub(crate) fn symmetric_eigen<const M: usize>(
    upper: &SMatrix<f64, M, M>,
) -> (SVector<f64, M>, SMatrix<f64, M, M>) {
    let full = DMatrix::from_fn(M, M, |i, j| upper[(i.min(j), i.max(j))]);
    let eigen = SymmetricEigen::new(full);
    (
        SVector::from_column_slice(eigen.eigenvalues.as_slice()),
        SMatrix::from_column_slice(eigen.eigenvectors.as_slice()),
    )
}
