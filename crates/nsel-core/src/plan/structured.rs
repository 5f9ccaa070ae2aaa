//! A structured back end for the impulse SOCP of Eq (92), alloc only (no Clarabel, no `std`).
//!
//! The dual of Eq (92) has five unknowns, `maximise p . de  subject to  ||B_j^T p|| <= 1`, and at
//! the optimum only a handful of burns are active (`||B_j^T p|| = 1`; only they have
//! `dv_j != 0`).
//! [`solve_structured`] exploits this with an active-set scheme on the dual:
//!
//! * the SOCP restricted to a small working set S of burns is solved by a primal-dual
//!   interior-point method (Nesterov-Todd scaling, Mehrotra predictor-corrector) whose Newton
//!   systems reduce to 5 x 5: member j adds `eta_j (B_j B_j^T + 2 g_j g_j^T)`, `g_j = B_j w_j`, a
//!   rank-3 term;
//! * then all burns are scanned for dual violations `||B_j^T p|| > 1 + tol`. The worst local
//!   maxima of the violation (in burn order, cyclically) join S with their neighbours and a ladder
//!   of burns halving the way back to the nearest active burns on either side (the optimum's
//!   active burn usually lies between), and the round repeats until no burn is violated.
//!
//! The working set is seeded coarse to fine: the burns form nested grids (every 4th, 16th, ...
//! burn; the coarsest has at most 24 burns, and all of them form its working set). The solution of
//! each grid seeds the next finer one with the near-active local maxima of `||B_j^T p||` (scored
//! only within two coarse cells of the coarse active burns) and two neighbours on each side, which
//! usually contain that grid's active burns, so each grid takes one round. The coarse grids are
//! solved to 1e-5 only (the coarsest to 1e-3); they just seed. A warm start (a previous
//! solution's dual) seeds the full set of burns directly, from the peaks of `||B_j^T p||` over
//! all burns.
//!
//! Then p is dual feasible for every burn and the restricted primal satisfies `B v = de`, so
//! [`ImpulseProblem::finish`] certifies the pair.
//!
//! When the burns of S do not span the element space, two cases: if de lies in their span (B
//! itself may have rank below 5, e.g. N = 1), the dual is confined to that span, the directions
//! the burns do not see being irrelevant; otherwise the restricted problem carries a trust region
//! `||p|| <= R` (two virtual members with columns `E_k / R`), so it stays feasible and bounded. If
//! the trust region still binds when no burn is violated, R grows; a dual that stays unbounded
//! means de is unreachable ([`Error::Infeasible`]).
//!
//! # Degenerate optima
//! Neighbouring burns can be nearly (or, by symmetry, exactly) parallel, and then the optimal split
//! of the cost between them is not unique: two solvers can agree on the cost to 1e-10 while
//! individual burns differ. The interior-point method converges to the centre of the optimal face
//! of the restricted problem, and the working set is built in a fixed order with ties broken by
//! the lower burn index, so the result is a deterministic function of the input (no randomness,
//! no threads).

use alloc::vec;
use alloc::vec::Vec;

use nalgebra::{
    Cholesky, Const, DMatrix, Matrix5, Matrix5x3, SymmetricEigen, Vector3, Vector4, Vector5,
};

use crate::math::sqrt;
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::{Error, Result, SolverStatus};

/// Initial trust-region radius R on the scaled dual (the scaled problem has unit-size data).
const TRUST_RADIUS: f64 = 1e6;
/// Factor by which R grows when it binds.
const TRUST_GROWTH: f64 = 1e3;
/// Largest R tried before the dual is declared unbounded.
const TRUST_RADIUS_MAX: f64 = 1e15;
/// Eigenvalues of the Gram matrix of S below this fraction of the largest are directions S does
/// not span.
const SPAN_RATIO: f64 = 1e-10;
/// The burns of S surely span the element space when the Cholesky pivots of their Gram matrix
/// stay above this ratio (squared) of the largest.
const SPAN_PIVOT: f64 = 1e-8;
/// de counts as in the span of S when its part outside is below this fraction of it.
const SPAN_RESIDUAL: f64 = 1e-12;
/// A trust-region constraint counts as binding above this fraction of R.
const TRUST_BINDING: f64 = 0.5;
/// The coarsest grid has at most this many burns; all of them form its working set.
const COARSEST: usize = 24;
/// Refinement factor between consecutive grids.
const REFINEMENT: usize = 4;
/// Tolerance (gap, residual and violation) on the coarse grids, which only seed the finer ones.
const COARSE_TOL: f64 = 1e-5;
/// Tolerance on the coarsest grid.
const COARSEST_TOL: f64 = 1e-3;
/// Grid points on each side of a coarser grid's active burn that are scored for seeding (two
/// coarse cells).
const WINDOW: usize = 2 * REFINEMENT;
/// Local maxima of `||B_j^T p||` seeding a working set from a dual p (coarse or warm start).
const SEED_PEAKS: usize = 5;
/// Seeding peaks must reach this fraction of the largest `||B_j^T p||`.
const SEED_LEVEL: f64 = 0.9;
/// Neighbours on each side of a seeding peak that join it (they cover its drift to the finer grid).
const SEED_WIDTH: usize = 2;
/// Local maxima among the violators added per round.
const ADDED_PEAKS: usize = 4;
/// Fraction of the step to the cone boundary taken by the interior-point method.
const STEP_FRACTION: f64 = 0.99;
/// A numerical failure of the interior-point method within this factor of its tolerances ends
/// it at the current iterate instead of failing the solve.
const NEAR_CONVERGED: f64 = 10.0;
/// Iterative-refinement passes of each interior-point Newton solve.
const REFINEMENTS: usize = 4;
/// Largest primal residual (equilibrated rows, de' of unit max-norm) with which a stalled
/// interior-point end game is accepted for [`polish`] to finish.
const POLISHABLE: f64 = 1e-6;
/// Burns within this many dual tolerances of `||B_j^T p|| = 1` are on the optimal face.
const FACE: f64 = 100.0;
/// Members whose weight `t_j` exceeds this fraction of the cost count as active (for the ladders
/// and the seeding windows).
const ACTIVE_WEIGHT: f64 = 1e-6;

/// Tolerances and iteration caps of [`solve_structured`] (the defaults certify a relative gap of
/// a few 1e-12).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StructuredOptions {
    /// Relative duality gap to which the restricted SOCP over all burns' grid is solved; also the
    /// tolerance on the dual violations `||B_j^T p|| - 1` of the final scan. The certified relative
    /// gap is at most about twice this. Default 1e-11.
    pub tol_gap: f64,
    /// Primal residual `||B_S v - de'||_inf` of that solve, in the equilibrated rows (de' has unit
    /// max-norm). Default 1e-12.
    pub tol_feas: f64,
    /// Interior-point iterations per restricted solve. Default 100.
    pub max_iter: u32,
    /// Rounds (restricted solve + scan) over all grids. Default 100.
    pub max_rounds: u32,
}

impl Default for StructuredOptions {
    fn default() -> Self {
        Self {
            tol_gap: 1e-11,
            tol_feas: 1e-12,
            max_iter: 100,
            max_rounds: 100,
        }
    }
}

/// Solves the impulse problem of Eq (92) with the active-set scheme of this module.
///
/// # Arguments
/// * `problem`: the equilibrated problem;
/// * `options`: tolerances and caps;
/// * `warm_start`: the `dual` of a previous [`ImpulseSolution`] (caller's units, e.g. the previous
///   correction orbit's); it seeds the working set instead of the coarse grids.
///
/// # Returns
/// The solution through [`ImpulseProblem::finish`]; `iterations` counts the interior-point
/// iterations of all rounds and grids.
///
/// # Errors
/// [`Error::Infeasible`] if de is outside the range of B (or the dual is unbounded);
/// [`Error::NonFinite`] for a non-finite warm start; [`Error::Solver`] with
/// [`SolverStatus::MaxIterations`] when a cap is reached, or [`SolverStatus::NumericalError`].
///
/// # Examples
/// ```
/// use nalgebra::{DMatrix, Vector5};
/// use nsel_core::plan::{ImpulseProblem, StructuredOptions, solve_structured};
///
/// // Burn 0 moves the first three elements, burn 1 the last two, burn 2 nothing.
/// let mut b = DMatrix::zeros(5, 9);
/// for (row, col) in [(0, 0), (1, 1), (2, 2), (3, 4), (4, 5)] {
///     b[(row, col)] = 1.0;
/// }
/// let de = Vector5::new(3.0, 4.0, 0.0, 0.0, 1.0);
/// let problem = ImpulseProblem::new(&b, &de).unwrap();
/// let s = solve_structured(&problem, &StructuredOptions::default(), None).unwrap();
/// assert!((s.cost - 6.0).abs() < 1e-9 && s.relative_gap() < 1e-10);
/// ```
pub fn solve_structured(
    problem: &ImpulseProblem,
    options: &StructuredOptions,
    warm_start: Option<&[f64; 5]>,
) -> Result<ImpulseSolution> {
    problem.check_reachable()?;
    if problem.is_trivial() {
        return Ok(problem.zero_solution());
    }
    let mut search = Search::new(problem, options);
    let seed = match warm_start {
        Some(d) => Seed::Dual(scaled_dual(problem, d)?),
        None => search.descend(&grid_strides(problem.burns())),
    };
    let grid = Grid::new(problem.burns(), 1);
    let fine = search.tolerance(options.tol_gap, options.tol_feas);
    let mut set = search.seed(grid, &seed);
    let mut restricted = search.converge(&mut set, grid, fine)?;
    while set.trust_binds(&restricted) {
        if !set.grow_trust() {
            return Err(Error::Infeasible {
                residual: problem.reachability_residual(),
            });
        }
        restricted = search.converge(&mut set, grid, fine)?;
    }
    // A degenerate optimum (a face of optimal splits, e.g. equal tangential burns all round a
    // circular orbit) is centred by the interior-point method over S only: which optimal burns S
    // happens to hold would decide the split, and shooting, which re-solves with a nearby de, would
    // hop between splits. So every burn on the optimal face joins S and S is solved again: the
    // split is then the centre of the whole face, as the reference solver's is.
    let level = (1.0 - FACE * options.tol_gap) * (1.0 - FACE * options.tol_gap);
    let face: Vec<usize> = (0..grid.len)
        .filter(|&k| search.scores[k] >= level)
        .collect();
    if set.insert(search.b, grid, &face) > 0 {
        restricted = search.converge(&mut set, grid, fine)?;
    }
    let v = polish(&set, &restricted, search.de);
    problem.finish(
        &v,
        &restricted.dual,
        SolverStatus::Solved,
        search.iterations,
    )
}

/// The scaled primal of a restricted solution with its residual `de - B_S v` removed along the
/// active burns only: `v_A += B_A^T (B_A B_A^T)^+ r`. At a stationary point the active burns'
/// directions are `B_j^T p`, so the cost changes by `p . r`, to first order exactly the amount that
/// the residual kept the primal cost below the dual bound `p . de`: the certificate stays tight.
/// (The projection in [`ImpulseProblem::finish`] spreads a correction over every burn, inactive ones
/// included, and would cost a first-order gap.) The interior-point tolerances leave a residual
/// near 1e-12; only a stalled end game leaves more.
fn polish(set: &WorkingSet, restricted: &Restricted, de: &Vector5<f64>) -> Vec<f64> {
    let mut v = set.primal(restricted);
    let members = set.solved(restricted);
    let cost: f64 = restricted.x.iter().map(|x| x[0]).sum();
    let mut r = *de;
    let mut gram_active = [0.0; 15];
    let mut active = Vec::new();
    for (m, x) in members.iter().zip(&restricted.x) {
        let Some(j) = m.burn else { continue };
        r -= m.block * tail(x);
        if x[0] > ACTIVE_WEIGHT * cost {
            for (g, mg) in gram_active.iter_mut().zip(&m.gram) {
                *g += mg;
            }
            active.push((j, m));
        }
    }
    let eigen = SymmetricEigen::new(unpack(&gram_active));
    let top = eigen.eigenvalues.amax();
    let mut w = Vector5::zeros();
    for (k, &l) in eigen.eigenvalues.iter().enumerate() {
        if l > SPAN_RATIO * top {
            let u = eigen.eigenvectors.column(k);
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

/// A warm-start dual in the caller's units, converted to the equilibrated rows
/// (`finish` reports `dual = D p'`, so `p' = dual / D`).
fn scaled_dual(problem: &ImpulseProblem, dual: &[f64; 5]) -> Result<Vector5<f64>> {
    if let Some(&value) = dual.iter().find(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            field: "warm_start",
            value,
        });
    }
    // `finish` reports 0 on a dropped row (scale 0), where p' is 0 too.
    let scale = problem.row_scale();
    Ok(Vector5::from_fn(|i, _| {
        if scale[i] > 0.0 {
            dual[i] / scale[i]
        } else {
            0.0
        }
    }))
}

/// Strides of the nested burn grids, coarsest first, ending with 1 (every burn). Each grid
/// refines the next coarser one by [`REFINEMENT`]; the coarsest has at most [`COARSEST`] burns.
fn grid_strides(n: usize) -> Vec<usize> {
    let mut strides = vec![1];
    while n.div_ceil(strides[strides.len() - 1]) > COARSEST {
        strides.push(strides[strides.len() - 1] * REFINEMENT);
    }
    strides.reverse();
    strides
}

/// The burns `0, stride, 2 stride, ...` of N, in cyclic order.
#[derive(Debug, Clone, Copy)]
struct Grid {
    stride: usize,
    len: usize,
}

impl Grid {
    /// Every `stride`-th burn of N.
    fn new(n: usize, stride: usize) -> Self {
        Self {
            stride,
            len: n.div_ceil(stride),
        }
    }

    /// Burn index of grid point k.
    fn burn(&self, k: usize) -> usize {
        k * self.stride
    }
}

/// The state of one solve: the problem, the score buffer and the counters.
struct Search<'a> {
    b: &'a DMatrix<f64>,
    de: &'a Vector5<f64>,
    max_iter: u32,
    max_rounds: u32,
    scores: Vec<f64>,
    iterations: u32,
    rounds: u32,
}

impl<'a> Search<'a> {
    /// A search on the problem's equilibrated data.
    fn new(problem: &'a ImpulseProblem, options: &StructuredOptions) -> Self {
        Self {
            b: problem.scaled_matrix(),
            de: problem.scaled_target(),
            max_iter: options.max_iter,
            max_rounds: options.max_rounds,
            scores: Vec::with_capacity(problem.burns()),
            iterations: 0,
            rounds: 0,
        }
    }

    /// A stopping rule with the given gap and residual tolerances.
    fn tolerance(&self, gap: f64, feas: f64) -> Tolerance {
        Tolerance {
            gap,
            feas,
            max_iter: self.max_iter,
        }
    }

    /// Solves the coarse grids of `strides` (all but the last, coarsest first, the coarsest to
    /// [`COARSEST_TOL`] and the others to [`COARSE_TOL`]), each seeding the next, and returns the
    /// seed of the last grid. A coarse grid only seeds: if it fails, the previous seed carries on.
    fn descend(&mut self, strides: &[usize]) -> Seed {
        let n = self.b.ncols() / 3;
        let mut seed = Seed::All;
        for (level, &stride) in strides[..strides.len() - 1].iter().enumerate() {
            let grid = Grid::new(n, stride);
            let mut set = self.seed(grid, &seed);
            let tol = if level == 0 { COARSEST_TOL } else { COARSE_TOL };
            if let Ok(restricted) = self.converge(&mut set, grid, self.tolerance(tol, tol)) {
                let active = set.active_burns(&restricted);
                seed = if active.is_empty() {
                    Seed::Dual(restricted.dual)
                } else {
                    Seed::Coarse {
                        dual: restricted.dual,
                        active,
                    }
                };
            }
        }
        seed
    }

    /// The initial working set on a grid: all of it, or the [`SEED_PEAKS`] largest local maxima
    /// of `||B_j^T p||` above [`SEED_LEVEL`] times the largest, each with [`SEED_WIDTH`]
    /// neighbours on each side; for a coarser grid's solution, only burns within [`WINDOW`] of
    /// its active burns are scored.
    fn seed(&mut self, grid: Grid, seed: &Seed) -> WorkingSet {
        let points: Vec<usize> = match seed {
            Seed::All => (0..grid.len).collect(),
            Seed::Dual(p) => {
                score_burns(self.b, grid, p, &mut self.scores);
                self.seed_points(grid)
            }
            Seed::Coarse { dual, active } => {
                let centres: Vec<usize> = active.iter().map(|&j| j / grid.stride).collect();
                score_near(self.b, grid, dual, &centres, &mut self.scores);
                self.seed_points(grid)
            }
        };
        let mut set = WorkingSet::new(self.b.ncols() / 3);
        set.insert(self.b, grid, &points);
        set
    }

    /// The seeding peaks of the current scores with their neighbourhoods.
    fn seed_points(&self, grid: Grid) -> Vec<usize> {
        let top = self.scores.iter().copied().fold(0.0, f64::max);
        local_maxima(&self.scores, SEED_LEVEL * SEED_LEVEL * top, SEED_PEAKS)
            .into_iter()
            .flat_map(|k| neighbourhood(k, SEED_WIDTH, grid.len))
            .collect()
    }

    /// Rounds of restricted solve and scan on a grid until no burn of it violates
    /// `||B_j^T p|| <= 1 + tol.gap`.
    fn converge(&mut self, set: &mut WorkingSet, grid: Grid, tol: Tolerance) -> Result<Restricted> {
        let threshold = (1.0 + tol.gap) * (1.0 + tol.gap);
        loop {
            if self.rounds == self.max_rounds {
                return Err(Error::Solver {
                    status: SolverStatus::MaxIterations,
                });
            }
            self.rounds += 1;
            let restriction = set.restriction(self.de);
            let solved =
                Ipm::new(&restriction).and_then(|mut ipm| ipm.run(&restriction, tol).map(|()| ipm));
            let ipm = match solved {
                Ok(ipm) => ipm,
                // A small working set can be numerically awkward (nearly parallel members, a
                // barely spanning set): fall back on every burn of the grid, which the method
                // handles at O(N) per iteration. Only a failure on the whole grid is final.
                Err(_) if set.insert(self.b, grid, &(0..grid.len).collect::<Vec<_>>()) > 0 => {
                    continue;
                }
                Err(e) => return Err(e),
            };
            self.iterations += ipm.iterations;
            let restricted = ipm.restricted();
            score_burns(self.b, grid, &restricted.dual, &mut self.scores);
            let active: Vec<usize> = set
                .active_burns(&restricted)
                .iter()
                .map(|&j| j / grid.stride)
                .collect();
            let mut points = Vec::new();
            for k in local_maxima(&self.scores, threshold, ADDED_PEAKS) {
                points.extend(neighbourhood(k, 1, grid.len));
                points.extend(ladders(k, &active, grid.len));
            }
            if set.insert(self.b, grid, &points) == 0 {
                return Ok(restricted);
            }
        }
    }
}

/// The 15 entries (three columns) of burn j's block of B'.
fn block_entries(b: &DMatrix<f64>, j: usize) -> &[f64] {
    &b.as_slice()[15 * j..15 * j + 15]
}

/// What seeds the working set of a grid.
enum Seed {
    /// Every burn of the grid (the coarsest one).
    All,
    /// A dual guess (a warm start), scored over the whole grid.
    Dual(Vector5<f64>),
    /// A coarser grid's solution, scored near its active burns.
    Coarse {
        /// Its dual.
        dual: Vector5<f64>,
        /// Its active burns (burn indices).
        active: Vec<usize>,
    },
}

/// Like [`score_burns`], but only for the grid points within [`WINDOW`] of the centres (zero
/// elsewhere).
fn score_near(
    b: &DMatrix<f64>,
    grid: Grid,
    p: &Vector5<f64>,
    centres: &[usize],
    scores: &mut Vec<f64>,
) {
    scores.clear();
    scores.resize(grid.len, 0.0);
    for &c in centres {
        for k in neighbourhood(c, WINDOW, grid.len) {
            scores[k] = score(b, grid.burn(k), p);
        }
    }
}

/// `||B'_j^T p||^2`.
fn score(b: &DMatrix<f64>, j: usize, p: &Vector5<f64>) -> f64 {
    block_entries(b, j)
        .chunks_exact(5)
        .map(|col| {
            let u = col[0] * p[0] + col[1] * p[1] + col[2] * p[2] + col[3] * p[3] + col[4] * p[4];
            u * u
        })
        .sum()
}

/// Fills `scores[k] = ||B'_j^T p||^2` for every burn j of the grid.
fn score_burns(b: &DMatrix<f64>, grid: Grid, p: &Vector5<f64>, scores: &mut Vec<f64>) {
    scores.clear();
    scores.extend((0..grid.len).map(|k| score(b, grid.burn(k), p)));
}

/// The `count` largest local maxima of `scores` (cyclic order, ties to the lower index) above
/// `threshold`, largest first.
fn local_maxima(scores: &[f64], threshold: f64, count: usize) -> Vec<usize> {
    let n = scores.len();
    let mut best: Vec<usize> = Vec::with_capacity(count + 1);
    for (j, &r) in scores.iter().enumerate() {
        if r <= threshold || r < scores[(j + n - 1) % n] || r < scores[(j + 1) % n] {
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
fn neighbourhood(k: usize, width: usize, n: usize) -> impl Iterator<Item = usize> {
    let width = width.min(n / 2);
    (0..=2 * width).map(move |i| (k + n + i - width) % n)
}

/// Ladders from point k back to the nearest active points before and after it (cyclic, of n):
/// the points `a + d / 2^i`, i = 1, 2, ..., for `d = k - a`, down to the neighbour of a.
fn ladders(k: usize, active: &[usize], n: usize) -> Vec<usize> {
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

/// One second-order cone of the restricted problem: a burn or half of the trust region.
#[derive(Debug, Clone)]
struct Member {
    /// Its 5 x 3 column block (`B'_j`, or `E_k / R` for the trust region).
    block: Matrix5x3<f64>,
    /// `block block^T`, upper triangle packed as [`UPPER`].
    gram: [f64; 15],
    /// The burn index, `None` for the trust region.
    burn: Option<usize>,
}

impl Member {
    /// A member with the given block.
    fn new(block: Matrix5x3<f64>, burn: Option<usize>) -> Self {
        Self {
            block,
            gram: pack(&(block * block.transpose())),
            burn,
        }
    }

    /// Trust-region half k (rows 0-2 or 2-4): `||p_rows|| <= radius`.
    fn trust(k: usize, radius: f64) -> Self {
        let block = Matrix5x3::from_fn(|i, c| if i == 2 * k + c { 1.0 / radius } else { 0.0 });
        Self::new(block, None)
    }
}

/// The working set S, preceded by the two trust-region members.
struct WorkingSet {
    members: Vec<Member>,
    in_set: Vec<bool>,
    radius: f64,
}

impl WorkingSet {
    /// An empty working set for N burns (only the trust region, radius [`TRUST_RADIUS`]).
    fn new(burns: usize) -> Self {
        Self {
            members: vec![
                Member::trust(0, TRUST_RADIUS),
                Member::trust(1, TRUST_RADIUS),
            ],
            in_set: vec![false; burns],
            radius: TRUST_RADIUS,
        }
    }

    /// Adds the grid points not yet in S, in the given order; returns how many were added.
    fn insert(&mut self, b: &DMatrix<f64>, grid: Grid, points: &[usize]) -> usize {
        let before = self.members.len();
        for j in points.iter().map(|&k| grid.burn(k)) {
            if !self.in_set[j] {
                self.in_set[j] = true;
                let block = Matrix5x3::from_column_slice(block_entries(b, j));
                self.members.push(Member::new(block, Some(j)));
            }
        }
        self.members.len() - before
    }

    /// The restricted problem of S. When the burns of S do not span the element space (Gram
    /// eigenvalues below [`SPAN_RATIO`] of the largest) but de lies in their span to
    /// [`SPAN_RESIDUAL`], the dual is confined to the span (its other directions are irrelevant);
    /// otherwise the trust region joins the burns.
    fn restriction(&self, de: &Vector5<f64>) -> Restriction<'_> {
        let burns = &self.members[2..];
        let gram = unpack(&gram(burns));
        // The common case, cheaply: Cholesky pivots well away from zero.
        let spans = cholesky(gram).is_ok_and(|c| {
            let d = c.l_dirty().diagonal();
            d.min() * d.min() > SPAN_PIVOT * d.max() * d.max()
        });
        if spans {
            return Restriction {
                members: burns,
                de: *de,
                null: Matrix5::zeros(),
            };
        }
        let eigen = SymmetricEigen::new(gram);
        let top = eigen.eigenvalues.amax();
        let mut null = Matrix5::zeros();
        for (k, &l) in eigen.eigenvalues.iter().enumerate() {
            if l <= SPAN_RATIO * top {
                let u = eigen.eigenvectors.column(k);
                null += u * u.transpose();
            }
        }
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
                null: Matrix5::zeros(),
            }
        }
    }

    /// The members a restricted solution belongs to (its cones are the last members).
    fn solved(&self, restricted: &Restricted) -> &[Member] {
        &self.members[self.members.len() - restricted.x.len()..]
    }

    /// The burns whose weight exceeds [`ACTIVE_WEIGHT`] times the cost.
    fn active_burns(&self, restricted: &Restricted) -> Vec<usize> {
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
    fn trust_binds(&self, restricted: &Restricted) -> bool {
        restricted.x.len() == self.members.len()
            && self.members[..2]
                .iter()
                .any(|m| m.block.tr_mul(&restricted.dual).norm() > TRUST_BINDING)
    }

    /// Enlarges the trust region; false once it is as large as allowed.
    fn grow_trust(&mut self) -> bool {
        self.radius *= TRUST_GROWTH;
        self.members[0] = Member::trust(0, self.radius);
        self.members[1] = Member::trust(1, self.radius);
        self.radius <= TRUST_RADIUS_MAX
    }

    /// The scaled primal v (3N values) of a restricted solution.
    fn primal(&self, restricted: &Restricted) -> Vec<f64> {
        let mut v = vec![0.0; 3 * self.in_set.len()];
        for (m, xm) in self.solved(restricted).iter().zip(&restricted.x) {
            if let Some(j) = m.burn {
                v[3 * j..3 * j + 3].copy_from_slice(&xm.as_slice()[1..]);
            }
        }
        v
    }
}

/// The solution of a restricted SOCP.
struct Restricted {
    /// Cone variables (t_j, v_j), one per member.
    x: Vec<Vector4<f64>>,
    /// The dual p (equilibrated rows), strictly feasible for every member.
    dual: Vector5<f64>,
}

/// A restricted SOCP: the members, the target, and the projector onto the dual directions the
/// members do not see (zero, or the complement of their span, where p stays zero).
struct Restriction<'a> {
    members: &'a [Member],
    de: Vector5<f64>,
    null: Matrix5<f64>,
}

/// `m + rho null` with rho the largest diagonal entry of m: the directions of `null` get a
/// well-scaled curvature (the right-hand sides have no component there).
fn regularize(m: Matrix5<f64>, null: &Matrix5<f64>) -> Matrix5<f64> {
    let rho = m.diagonal().amax().max(f64::MIN_POSITIVE);
    m + null * rho
}

/// Stopping rule of the interior-point method.
#[derive(Debug, Clone, Copy)]
struct Tolerance {
    /// Duality gap relative to the cost.
    gap: f64,
    /// `||B_S v - de'||_inf`.
    feas: f64,
    /// Iteration cap.
    max_iter: u32,
}

/// Iterate and scratch of one member in the interior-point method.
#[derive(Debug, Clone, Copy)]
struct Cone {
    /// Primal (t, v).
    x: Vector4<f64>,
    /// Dual slack `(1, -block^T p)`.
    s: Vector4<f64>,
    /// `det x`, `det s` of the current iterate.
    det_x: f64,
    det_s: f64,
    /// Nesterov-Todd scaling of (x, s).
    w: Scaling,
    /// `lambda = W s = W^-1 x`.
    lambda: Vector4<f64>,
    /// Newton direction of x.
    dx: Vector4<f64>,
    /// Newton direction of s.
    ds: Vector4<f64>,
}

/// Primal-dual interior-point method (Nesterov-Todd scaling, Mehrotra predictor-corrector) for
/// `min sum t_j  s.t.  sum_j block_j v_j = de, ||v_j|| <= t_j` over the members, infeasible start
/// in the primal. The dual slack `s_j = (1, -block_j^T p)` moves with p (`ds = (0, -block^T dp)`),
/// so the dual iterates stay feasible.
struct Ipm {
    cones: Vec<Cone>,
    p: Vector5<f64>,
    /// `de - A x`, updated with each step.
    residual: Vector5<f64>,
    iterations: u32,
}

impl Ipm {
    /// Starts from the least-norm `v` of `sum_j block_j v_j = de`, lifted into the cone interior as
    /// `x_j = (||v_j|| + delta, v_j)` with `delta` the largest `||v_j||`, and p = 0 (`s_j = e`).
    fn new(r: &Restriction) -> Result<Self> {
        let (members, de) = (r.members, &r.de);
        let q = normal_factor(regularize(unpack(&gram(members)), &r.null))?.solve(de);
        let v: Vec<Vector3<f64>> = members.iter().map(|m| m.block.tr_mul(&q)).collect();
        let delta = v
            .iter()
            .map(|vj| vj.norm())
            .fold(f64::MIN_POSITIVE, f64::max);
        let e = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let cones: Vec<Cone> = v
            .iter()
            .map(|vj| Cone {
                x: lift(vj.norm() + delta, vj),
                s: e,
                det_x: 0.0,
                det_s: 1.0,
                w: Scaling::identity(),
                lambda: e,
                dx: Vector4::zeros(),
                ds: Vector4::zeros(),
            })
            .collect();
        Ok(Self {
            residual: residual(members, &cones, de),
            cones,
            p: Vector5::zeros(),
            iterations: 0,
        })
    }

    /// Iterates until the residual and the relative gap meet `tol`. A numerical failure within
    /// [`NEAR_CONVERGED`] times the tolerances ends the solve at the current iterate.
    fn run(&mut self, r: &Restriction, tol: Tolerance) -> Result<()> {
        loop {
            let gap: f64 = self.cones.iter().map(|c| c.x.dot(&c.s)).sum();
            let cost: f64 = self.cones.iter().map(|c| c.x[0]).sum();
            if self.converged(r, gap / cost, tol.gap, tol.feas) {
                return Ok(());
            }
            if self.iterations >= tol.max_iter {
                return Err(Error::Solver {
                    status: SolverStatus::MaxIterations,
                });
            }
            self.iterations += 1;
            if let Err(e) = self.step(r, tol.feas, gap) {
                // The end game of a near-degenerate optimum can stall on an ill-conditioned
                // normal matrix with the gap closed but a small primal residual left: the
                // polish of the active burns (see `polish`) removes such a residual.
                let limit = POLISHABLE.max(NEAR_CONVERGED * tol.feas);
                return if self.converged(r, gap / cost, NEAR_CONVERGED * tol.gap, limit) {
                    Ok(())
                } else {
                    Err(e)
                };
            }
        }
    }

    /// Whether the relative gap is within `gap_limit` and the residual within `residual_limit`;
    /// the residual, updated with each step, is recomputed before it is trusted.
    fn converged(
        &mut self,
        r: &Restriction,
        relative_gap: f64,
        gap_limit: f64,
        residual_limit: f64,
    ) -> bool {
        let within = |r: &Vector5<f64>| r.amax() <= residual_limit;
        if !(relative_gap <= gap_limit && within(&self.residual)) {
            return false;
        }
        self.residual = residual(r.members, &self.cones, &r.de);
        within(&self.residual)
    }

    /// One predictor-corrector step; the iterate is unchanged if it fails.
    fn step(&mut self, r: &Restriction, tol_feas: f64, gap: f64) -> Result<()> {
        let (members, de) = (r.members, &r.de);
        let normal = scale(members, &mut self.cones, &r.null)?;
        let sigma = predict(members, &mut self.cones, &normal, de, gap);
        let (dp, error) = correct(
            members,
            &mut self.cones,
            &normal,
            &self.residual,
            sigma * gap,
            tol_feas,
        );
        let alpha = (STEP_FRACTION * max_step(&self.cones)).min(1.0);
        // Deep in an ill-conditioned end game a direction can overflow; keep the iterate then.
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let usable = alpha > 0.0
            && finite(dp.as_slice())
            && self
                .cones
                .iter()
                .all(|c| finite(c.dx.as_slice()) && finite(c.ds.as_slice()));
        if !usable {
            return Err(Error::Solver {
                status: SolverStatus::NumericalError,
            });
        }
        for c in &mut self.cones {
            c.x += c.dx * alpha;
            c.s += c.ds * alpha;
        }
        self.p += dp * alpha;
        self.residual = self.residual * (1.0 - alpha) + error * alpha;
        Ok(())
    }

    /// The current iterate as a restricted solution.
    fn restricted(&self) -> Restricted {
        Restricted {
            x: self.cones.iter().map(|c| c.x).collect(),
            dual: self.p,
        }
    }
}

/// `de - A x`.
fn residual(members: &[Member], cones: &[Cone], de: &Vector5<f64>) -> Vector5<f64> {
    members
        .iter()
        .zip(cones)
        .fold(*de, |r, (m, c)| r - m.block * tail(&c.x))
}

/// `ds = -A^T dp = (0, -block^T dp)`.
fn dual_direction(m: &Member, dp: &Vector5<f64>) -> Vector4<f64> {
    lift(0.0, &-m.block.tr_mul(dp))
}

/// Computes the scalings and factors the normal matrix `sum block W^2 block^T`.
fn scale(
    members: &[Member],
    cones: &mut [Cone],
    null: &Matrix5<f64>,
) -> Result<Cholesky<f64, Const<5>>> {
    let mut normal = [0.0; 15];
    for (m, c) in members.iter().zip(cones.iter_mut()) {
        c.det_x = det(&c.x);
        c.det_s = det(&c.s);
        c.w = Scaling::new(&c.x, c.det_x, &c.s, c.det_s)?;
        c.lambda = c.w.apply(&c.s);
        c.w.add_normal_term(m, &mut normal);
    }
    normal_factor(regularize(unpack(&normal), null))
}

/// The affine-scaling (predictor) direction, `lambda o (W ds + W^-1 dx) = -lambda o lambda`: then
/// `W u = -x`, so `M dp = r_p + A x = de`. Leaves it in `dx`, `ds`; returns Mehrotra's centring
/// weight sigma.
fn predict(
    members: &[Member],
    cones: &mut [Cone],
    normal: &Cholesky<f64, Const<5>>,
    de: &Vector5<f64>,
    gap: f64,
) -> f64 {
    let dp = normal.solve(de);
    let (mut step, mut quadratic) = (f64::INFINITY, 0.0);
    for (m, c) in members.iter().zip(cones.iter_mut()) {
        c.ds = dual_direction(m, &dp);
        c.dx = -c.x - c.w.apply_square(&c.ds);
        step = step.min(c.step());
        quadratic += c.dx.dot(&c.ds);
    }
    // The gap after a step a along it, (x + a dx) . (s + a ds): the linear term
    // x . ds + dx . s is -x . s for this direction.
    let a = step.min(1.0);
    let ratio = ((1.0 - a) + a * a * quadratic / gap).clamp(0.0, 1.0);
    ratio * ratio * ratio
}

/// The combined (corrector) direction,
/// `lambda o (W ds + W^-1 dx) = sigma mu e - lambda o lambda - (W^-1 dx_a) o (W ds_a)`, with the
/// affine direction in `dx`, `ds` on entry and `centring = sigma x . s`. Solves
/// `M dp = r_p - sum block (W u)_v`, `ds = (0, -block^T dp)`, `dx = W u - W^2 ds`, refining dp
/// until `||r_p - A dx||_inf` is a tenth of `max(tol_feas, ||r_p||_inf)`. Returns dp and
/// `r_p - A dx`.
fn correct(
    members: &[Member],
    cones: &mut [Cone],
    normal: &Cholesky<f64, Const<5>>,
    residual: &Vector5<f64>,
    centring: f64,
    tol_feas: f64,
) -> (Vector5<f64>, Vector5<f64>) {
    let mu = centring / cones.len() as f64;
    let mut error = *residual;
    for (m, c) in members.iter().zip(cones.iter_mut()) {
        let w_ds = c.w.apply(&c.ds);
        let winv_dx = -c.lambda - w_ds;
        let mut r = -jordan(&c.lambda, &c.lambda) - jordan(&winv_dx, &w_ds);
        r[0] += mu;
        c.dx = c.w.apply(&jordan_solve(&c.lambda, c.w.det_lambda, &r));
        c.ds = Vector4::zeros();
        error -= m.block * tail(&c.dx);
    }
    let mut dp = Vector5::zeros();
    for _ in 0..=REFINEMENTS {
        let delta = normal.solve(&error);
        dp += delta;
        for (m, c) in members.iter().zip(cones.iter_mut()) {
            let dds = dual_direction(m, &delta);
            let ddx = -c.w.apply_square(&dds);
            c.ds += dds;
            c.dx += ddx;
            error -= m.block * tail(&ddx);
        }
        if error.amax() <= 0.1 * tol_feas.max(residual.amax()) {
            break;
        }
    }
    (dp, error)
}

/// Largest step keeping every x_j + a dx_j and s_j + a ds_j in the cone.
fn max_step(cones: &[Cone]) -> f64 {
    cones.iter().map(Cone::step).fold(f64::INFINITY, f64::min)
}

impl Cone {
    /// Largest step to the cone boundary along (dx, ds).
    fn step(&self) -> f64 {
        cone_step(&self.x, &self.dx, self.det_x).min(cone_step(&self.s, &self.ds, self.det_s))
    }
}

/// The pairs (i, k), i <= k, of a packed symmetric 5 x 5 matrix.
const UPPER: [(usize, usize); 15] = [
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
fn gram(members: &[Member]) -> [f64; 15] {
    let mut sum = [0.0; 15];
    for m in members {
        for (g, mg) in sum.iter_mut().zip(&m.gram) {
            *g += mg;
        }
    }
    sum
}

/// The upper triangle of a symmetric matrix, packed as [`UPPER`].
fn pack(m: &Matrix5<f64>) -> [f64; 15] {
    UPPER.map(|(i, k)| m[(i, k)])
}

/// The symmetric matrix of a packed upper triangle.
fn unpack(packed: &[f64; 15]) -> Matrix5<f64> {
    let mut m = Matrix5::zeros();
    for (&(i, k), &v) in UPPER.iter().zip(packed) {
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
/// iterative refinement of [`correct`] removes the shift's error from the Newton direction.
fn normal_factor(m: Matrix5<f64>) -> Result<Cholesky<f64, Const<5>>> {
    if let Some(c) = Cholesky::new(m) {
        return Ok(c);
    }
    let top = m.diagonal().amax();
    STATIC_REGULARIZATION
        .iter()
        .find_map(|&k| Cholesky::new(m + Matrix5::identity() * (k * top)))
        .ok_or(Error::Solver {
            status: SolverStatus::NumericalError,
        })
}

/// Cholesky factor of a symmetric positive definite matrix.
fn cholesky(m: Matrix5<f64>) -> Result<Cholesky<f64, Const<5>>> {
    Cholesky::new(m).ok_or(Error::Solver {
        status: SolverStatus::NumericalError,
    })
}

/// Nesterov-Todd scaling of a cone pair (x, s): `W = eta^(1/2) H(w)` with `W s = W^-1 x`, where
/// `H(w)` is the hyperbolic rotation taking e = (1, 0) to w (`det w = 1`, `H(w)^2 = 2 w w^T - J`).
#[derive(Debug, Clone, Copy)]
struct Scaling {
    /// `eta^(1/2)`.
    root_eta: f64,
    /// `eta = (det x / det s)^(1/2)`.
    eta: f64,
    /// The scaling point w, `det w = 1`.
    w: Vector4<f64>,
    /// `1 / (1 + w_t)`.
    rotation: f64,
    /// `det lambda = (det x det s)^(1/2)`.
    det_lambda: f64,
}

impl Scaling {
    /// The scaling of (x, s) given `det x`, `det s`; a numerical error unless both are interior.
    fn new(x: &Vector4<f64>, det_x: f64, s: &Vector4<f64>, det_s: f64) -> Result<Self> {
        if !(det_x > 0.0 && det_s > 0.0 && x[0] > 0.0 && s[0] > 0.0) {
            return Err(Error::Solver {
                status: SolverStatus::NumericalError,
            });
        }
        let (root_x, root_s) = (sqrt(det_x), sqrt(det_s));
        let xb = x * (1.0 / root_x);
        let sb = s * (1.0 / root_s);
        let gamma = sqrt(0.5 * (1.0 + xb.dot(&sb)));
        let w = (xb + reflect(&sb)) * (0.5 / gamma);
        let eta = root_x / root_s;
        Ok(Self {
            root_eta: sqrt(eta),
            eta,
            w,
            rotation: 1.0 / (1.0 + w[0]),
            det_lambda: root_x * root_s,
        })
    }

    /// The identity scaling (a placeholder before the first iteration).
    fn identity() -> Self {
        Self {
            root_eta: 1.0,
            eta: 1.0,
            w: Vector4::new(1.0, 0.0, 0.0, 0.0),
            rotation: 0.5,
            det_lambda: 1.0,
        }
    }

    /// `W z = eta^(1/2) H(w) z`, where
    /// `H(w) z = (w_t z_t + w_v . z_v, z_v + (z_t + w_v . z_v / (1 + w_t)) w_v)`.
    fn apply(&self, z: &Vector4<f64>) -> Vector4<f64> {
        let (wv, zv) = (tail(&self.w), tail(z));
        let d = wv.dot(&zv);
        let v = (zv + wv * (z[0] + d * self.rotation)) * self.root_eta;
        Vector4::new((self.w[0] * z[0] + d) * self.root_eta, v.x, v.y, v.z)
    }

    /// `W^2 z = eta (2 w (w . z) - J z)`.
    fn apply_square(&self, z: &Vector4<f64>) -> Vector4<f64> {
        (self.w * (2.0 * self.w.dot(z)) - reflect(z)) * self.eta
    }

    /// Adds the member's term of the normal matrix, `block (W^2)_vv block^T` with
    /// `(W^2)_vv = eta (I + 2 w_v w_v^T)`.
    fn add_normal_term(&self, m: &Member, normal: &mut [f64; 15]) {
        let eta = self.eta;
        let g = m.block * tail(&self.w);
        for ((n, &gram), &(i, k)) in normal.iter_mut().zip(&m.gram).zip(&UPPER) {
            *n += eta * (gram + 2.0 * g[i] * g[k]);
        }
    }
}

/// The cone point (t, v).
fn lift(t: f64, v: &Vector3<f64>) -> Vector4<f64> {
    Vector4::new(t, v.x, v.y, v.z)
}

/// The vector part v of a cone point (t, v).
fn tail(z: &Vector4<f64>) -> Vector3<f64> {
    Vector3::new(z[1], z[2], z[3])
}

/// `J z = (t, -v)`.
fn reflect(z: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(z[0], -z[1], -z[2], -z[3])
}

/// `det z = t^2 - ||v||^2`, factored against cancellation.
fn det(z: &Vector4<f64>) -> f64 {
    let n = tail(z).norm();
    (z[0] - n) * (z[0] + n)
}

/// Jordan product `a o b = (a . b, a_t b_v + b_t a_v)`.
fn jordan(a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
    let v = tail(b) * a[0] + tail(a) * b[0];
    Vector4::new(a.dot(b), v.x, v.y, v.z)
}

/// The u with `l o u = r` (l in the cone interior, `det_l = det l`).
fn jordan_solve(l: &Vector4<f64>, det_l: f64, r: &Vector4<f64>) -> Vector4<f64> {
    let (lv, rv) = (tail(l), tail(r));
    let u0 = (l[0] * r[0] - lv.dot(&rv)) / det_l;
    let uv = (rv - lv * u0) * (1.0 / l[0]);
    Vector4::new(u0, uv.x, uv.y, uv.z)
}

/// Largest a >= 0 with z + a dz in the cone (z in its interior, `det_z = det z`); infinite if
/// every a is. The smallest positive root of `det(z + a dz) = det z + 2 b a + det(dz) a^2`,
/// `b = z^T J dz`, written without cancellation.
fn cone_step(z: &Vector4<f64>, dz: &Vector4<f64>, det_z: f64) -> f64 {
    let b = z[0] * dz[0] - tail(z).dot(&tail(dz));
    let q = dz[0] * dz[0] - tail(dz).norm_squared();
    let disc = b * b - q * det_z;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    let root = sqrt(disc);
    if b < 0.0 {
        det_z / (root - b)
    } else if q < 0.0 {
        (b + root) / -q
    } else {
        f64::INFINITY
    }
}
