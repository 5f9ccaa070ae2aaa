//! A structured back end for the impulse SOCP of Eq (92), alloc only (no Clarabel, no `std`).
//!
//! The dual of Eq (92) has m unknowns (one per row of B: five for Eq 90, six with the phase row),
//! `maximise p . de  subject to  ||B_j^T p|| <= 1`, and at
//! the optimum only a handful of burns are active (`||B_j^T p|| = 1`; only they have
//! `dv_j != 0`).
//! [`solve_structured`] exploits this with an active-set scheme on the dual:
//!
//! * the SOCP restricted to a small working set S of burns is solved by a primal-dual
//!   interior-point method (Nesterov-Todd scaling, Mehrotra predictor-corrector) whose Newton
//!   systems reduce to m x m: member j adds `eta_j (B_j B_j^T + 2 g_j g_j^T)`, `g_j = B_j w_j`, a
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
//! solved to 1e-4 only (the coarsest to 1e-1); they just seed. A warm start (a previous
//! solution's dual) seeds the full set of burns directly, from the peaks of `||B_j^T p||` over
//! all burns.
//!
//! The final solves end with Newton's method on the optimality conditions of the active burns
//! (`polish`), once the interior-point gap is below 1e-4: it converges quadratically where the
//! interior-point method gains one or two digits an iteration, and it falls back on the
//! interior-point method whenever its point is not optimal to the tolerances.
//!
//! Then p is dual feasible for every burn and the restricted primal satisfies `B v = de` (its
//! residual removed along the active burns), so the problem's certificate holds for the pair: as
//! [`ImpulseProblem::finish`] would, but evaluated on the burns that fire, which keeps the others
//! exactly zero.
//!
//! When the burns of S do not span the element space, two cases: if de lies in their span (B
//! itself may have rank below m, e.g. N = 1), the dual is confined to that span, the directions
//! the burns do not see being irrelevant; otherwise the restricted problem carries a trust region
//! `||p|| <= R` (virtual members with columns `E_k / R`, three rows each, two for m = 5 or 6), so it stays feasible and bounded. If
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

//!
//! # Layout
//! One file per part: `grids` (the nested burn grids), `scan` (scores, local maxima,
//! neighbourhoods and ladders), `working_set` (the members of S, the trust region and the span
//! logic), `ipm` (the interior-point iteration), `polish` (its Newton end game), `kkt` (the packed
//! normal matrix and its Cholesky factor) and `soc` (Nesterov-Todd scaling, Jordan algebra and
//! cone steps). This file holds the options, the entry point and the outer loop over grids and
//! rounds.

pub mod capped;
mod grids;
mod ipm;
mod kkt;
mod polish;
mod scan;
mod soc;
mod working_set;

use alloc::vec::Vec;

use nalgebra::{DMatrix, SVector};

use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::{Error, Result, SolverStatus};

use grids::{Grid, grid_strides};
use ipm::{Ipm, Tolerance};
use scan::{ladders, local_maxima, neighbourhood, score_burns, score_near};
use working_set::{Restricted, WorkingSet};

/// Tolerance (gap, residual and violation) on the coarse grids, which only seed the finer ones.
const COARSE_TOL: f64 = 1e-4;
/// Tolerance on the coarsest grid.
const COARSEST_TOL: f64 = 1e-1;
/// Local maxima of `||B_j^T p||` seeding a working set from a dual p (coarse or warm start).
const SEED_PEAKS: usize = 5;
/// Seeding peaks must reach this fraction of the largest `||B_j^T p||`.
const SEED_LEVEL: f64 = 0.9;
/// Neighbours on each side of a seeding peak that join it (they cover its drift to the finer grid).
const SEED_WIDTH: usize = 2;
/// Local maxima among the violators added per round.
const ADDED_PEAKS: usize = 4;
/// Burns within this many dual tolerances of `||B_j^T p|| = 1` are on the optimal face.
const FACE: f64 = 100.0;

/// Tolerances and iteration caps of [`solve_structured`] (the defaults certify a relative gap of
/// a few 1e-12).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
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
    /// Whether the final solves end with Newton's method on the active burns' optimality
    /// conditions once the interior-point gap is below 1e-4 (see `polish.rs`); off, the
    /// interior-point method runs to `tol_gap`. The two agree to the tolerances. Default true.
    pub polish: bool,
}

impl Default for StructuredOptions {
    fn default() -> Self {
        Self {
            tol_gap: 1e-11,
            tol_feas: 1e-12,
            max_iter: 100,
            max_rounds: 100,
            polish: true,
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
pub fn solve_structured<const M: usize>(
    problem: &ImpulseProblem<M>,
    options: &StructuredOptions,
    warm_start: Option<&[f64]>,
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
    // The polish would pick one optimal split (a vertex of the face): the centre is the
    // interior-point method's.
    if set.insert(search.b, grid, &face) > 0 {
        let centred = Tolerance {
            polish: false,
            ..fine
        };
        restricted = search.converge(&mut set, grid, centred)?;
    }
    // The last scan scored every burn against this dual, and the primal is projected along the
    // active burns: the certificate needs a pass over the burns that fire only.
    let dual_norm2_max = search.scores.iter().copied().fold(0.0, f64::max);
    problem.finish_on_support(
        set.polished_primal(&restricted, search.de),
        &restricted.dual,
        dual_norm2_max,
        SolverStatus::Solved,
        search.iterations,
    )
}

/// A warm-start dual in the caller's units, converted to the equilibrated rows
/// (`finish` reports `dual = D p'`, so `p' = dual / D`).
fn scaled_dual<const M: usize>(
    problem: &ImpulseProblem<M>,
    dual: &[f64],
) -> Result<SVector<f64, M>> {
    if dual.len() != M {
        return Err(Error::Dimension {
            what: "entries of the warm-start dual",
            expected: M,
            got: dual.len(),
        });
    }
    if let Some(&value) = dual.iter().find(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            field: "warm_start",
            value,
        });
    }
    // `finish` reports 0 on a dropped row (scale 0), where p' is 0 too.
    let scale = problem.row_scale();
    Ok(SVector::from_fn(|i, _| {
        if scale[i] > 0.0 {
            dual[i] / scale[i]
        } else {
            0.0
        }
    }))
}

/// The state of one solve: the problem, the score buffer and the counters.
struct Search<'a, const M: usize> {
    b: &'a DMatrix<f64>,
    de: &'a SVector<f64, M>,
    max_iter: u32,
    max_rounds: u32,
    polish: bool,
    scores: Vec<f64>,
    iterations: u32,
    rounds: u32,
}

impl<'a, const M: usize> Search<'a, M> {
    /// A search on the problem's equilibrated data.
    fn new(problem: &'a ImpulseProblem<M>, options: &StructuredOptions) -> Self {
        Self {
            b: problem.scaled_matrix(),
            de: problem.scaled_target(),
            max_iter: options.max_iter,
            max_rounds: options.max_rounds,
            polish: options.polish,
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
            polish: self.polish,
        }
    }

    /// Solves the coarse grids of `strides` (all but the last, coarsest first, the coarsest to
    /// [`COARSEST_TOL`] and the others to [`COARSE_TOL`]), each seeding the next, and returns the
    /// seed of the last grid. A coarse grid only seeds: if it fails, the previous seed carries on.
    fn descend(&mut self, strides: &[usize]) -> Seed<M> {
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
    fn seed(&mut self, grid: Grid, seed: &Seed<M>) -> WorkingSet<M> {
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
    fn converge(
        &mut self,
        set: &mut WorkingSet<M>,
        grid: Grid,
        tol: Tolerance,
    ) -> Result<Restricted<M>> {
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

/// What seeds the working set of a grid.
enum Seed<const M: usize> {
    /// Every burn of the grid (the coarsest one).
    All,
    /// A dual guess (a warm start), scored over the whole grid.
    Dual(SVector<f64, M>),
    /// A coarser grid's solution, scored near its active burns.
    Coarse {
        /// Its dual.
        dual: SVector<f64, M>,
        /// Its active burns (burn indices).
        active: Vec<usize>,
    },
}
