//! The Clarabel back end of the impulse SOCP (feature `clarabel`).

use alloc::vec::Vec;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus as ClarabelStatus, SupportedConeT,
};
use nalgebra::SVector;

use crate::plan::problem::{ConeSpec, ConicProgram, ImpulseProblem, ImpulseSolution};
use crate::{Error, Result, SolverStatus};

/// Tolerances of the Clarabel solve.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ClarabelOptions {
    /// Absolute and relative duality-gap tolerance (Clarabel's `tol_gap_abs`, `tol_gap_rel`).
    pub tol_gap: f64,
    /// Feasibility tolerance (`tol_feas`).
    pub tol_feas: f64,
    /// Iteration cap.
    pub max_iter: u32,
    /// Clarabel's iterative refinement of each KKT solve. Off by default: on this problem it costs
    /// about a third of the solve time and changes the cost by less than 1e-10 relative
    /// (measured on Example 3's first orbit at N = 72, 360 and 3600).
    pub iterative_refinement: bool,
}

impl Default for ClarabelOptions {
    fn default() -> Self {
        Self {
            tol_gap: 1e-10,
            tol_feas: 1e-10,
            max_iter: 200,
            iterative_refinement: false,
        }
    }
}

fn map_status(s: ClarabelStatus) -> SolverStatus {
    match s {
        ClarabelStatus::Solved => SolverStatus::Solved,
        ClarabelStatus::AlmostSolved => SolverStatus::AlmostSolved,
        ClarabelStatus::PrimalInfeasible => SolverStatus::PrimalInfeasible,
        ClarabelStatus::AlmostPrimalInfeasible => SolverStatus::AlmostPrimalInfeasible,
        ClarabelStatus::DualInfeasible => SolverStatus::DualInfeasible,
        ClarabelStatus::AlmostDualInfeasible => SolverStatus::AlmostDualInfeasible,
        ClarabelStatus::MaxIterations => SolverStatus::MaxIterations,
        ClarabelStatus::MaxTime => SolverStatus::MaxTime,
        ClarabelStatus::NumericalError => SolverStatus::NumericalError,
        ClarabelStatus::InsufficientProgress => SolverStatus::InsufficientProgress,
        _ => SolverStatus::Other,
    }
}

/// Largest certified relative gap, and constraint residual, with which an `AlmostSolved` answer is
/// accepted (see [`solve_clarabel`]).
pub const ALMOST_SOLVED_ACCEPT: f64 = 1e-8;

/// The relative gap a solve should certify; a `Solved` status above it is re-solved once tighter.
const CERTIFIED_GAP: f64 = 1e-9;

/// Solves the impulse problem with Clarabel.
///
/// Clarabel ends a few ill-conditioned solves (orbits of large a with many burns) as
/// `AlmostSolved` when its refinement is off. Such a solve is retried once with iterative
/// refinement on, which restores full accuracy in the cases measured. A status still
/// `AlmostSolved` after that is accepted only when nsel's own certificate, recomputed from the dual
/// vector by [`ImpulseProblem::finish`], shows a relative gap and a constraint residual of at most
/// [`ALMOST_SOLVED_ACCEPT`]; the solution then reports `AlmostSolved`. Anything else is an error.
///
/// # Errors
/// [`Error::Infeasible`] if de is outside the range of B; [`Error::Solver`] carrying the status for
/// any termination other than solved (or an `AlmostSolved` whose certificate does not check out);
/// [`Error::SolverSetup`] with Clarabel's message if it rejects the settings or the data.
pub fn solve_clarabel<const M: usize>(
    problem: &ImpulseProblem<M>,
    options: &ClarabelOptions,
) -> Result<ImpulseSolution> {
    problem.check_reachable()?;
    if problem.is_trivial() {
        return Ok(problem.zero_solution());
    }
    let program = problem.conic_program();
    let n = problem.burns();
    solve_program(problem, &program, options, |x| {
        (0..n)
            .flat_map(|j| x[4 * j + 1..4 * j + 4].iter().copied())
            .collect()
    })
    .map(|(solution, _, _)| solution)
}

/// Solves a conic program of `problem` (its own, or one with limits added) with Clarabel, as
/// [`solve_clarabel`] describes; `primal` picks the 3N scaled burn components out of Clarabel's
/// x. The first rows of the program must be the equality rows of
/// [`ConicProgram::equality_rows`]. Returns the solution and Clarabel's multiplier p of the
/// equality rows (equilibrated rows, before `finish` scales it into `||B_j^T p|| <= 1`), and
/// Clarabel's whole dual z (for certificates that need the cone multipliers).
///
/// # Errors
/// As [`solve_clarabel`].
pub(crate) fn solve_program<const M: usize>(
    problem: &ImpulseProblem<M>,
    program: &ConicProgram,
    options: &ClarabelOptions,
    primal: impl Fn(&[f64]) -> Vec<f64>,
) -> Result<(ImpulseSolution, SVector<f64, M>, Vec<f64>)> {
    let solved = solve_once(problem, program, options, &primal)?;
    // Clarabel stops on its own scaled gap; nsel's certificate, recomputed from its dual, can
    // come out a little looser (2.3e-9 relative on a phase horizon). One re-solve with refinement
    // and a hundredfold tighter gap brings it to CERTIFIED_GAP; the better certified one is kept.
    if solved.0.status == SolverStatus::Solved
        && solved.0.relative_gap() > CERTIFIED_GAP
        && !options.iterative_refinement
    {
        let tighter = ClarabelOptions {
            iterative_refinement: true,
            tol_gap: options.tol_gap * 1e-2,
            ..*options
        };
        if let Ok(again) = solve_once(problem, program, &tighter, &primal)
            && again.0.relative_gap() < solved.0.relative_gap()
        {
            return Ok(again);
        }
    }
    Ok(solved)
}

/// One Clarabel solve of [`solve_program`], with its retry of an `AlmostSolved` status.
fn solve_once<const M: usize>(
    problem: &ImpulseProblem<M>,
    program: &ConicProgram,
    options: &ClarabelOptions,
    primal: &dyn Fn(&[f64]) -> Vec<f64>,
) -> Result<(ImpulseSolution, SVector<f64, M>, Vec<f64>)> {
    let mut outcome = solve_conic(program, options)?;
    if outcome.2 == ClarabelStatus::AlmostSolved && !options.iterative_refinement {
        let refined = ClarabelOptions {
            iterative_refinement: true,
            ..*options
        };
        outcome = solve_conic(program, &refined)?;
    }
    let (x, z, status, iterations) = outcome;
    let status = map_status(status);
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(Error::Infeasible {
                residual: problem.reachability_residual(),
            });
        }
        _ => return Err(Error::Solver { status }),
    }
    let v = primal(&x);
    // Clarabel's dual objective is -b.z; with b = (de', 0) the multiplier is p = -z over the
    // equality rows (zero on dropped rows).
    let mut p = SVector::<f64, M>::zeros();
    for (r, &i) in program.equality_rows.iter().enumerate() {
        p[i] = -z[r];
    }
    let solution = problem.finish(&v, &p, status, iterations)?;
    if status == SolverStatus::AlmostSolved
        && !(solution.relative_gap() <= ALMOST_SOLVED_ACCEPT
            && solution.constraint_residual <= ALMOST_SOLVED_ACCEPT)
    {
        return Err(Error::Solver { status });
    }
    Ok((solution, p, z))
}

/// Runs Clarabel on a conic program; returns (x, z, status, iterations).
fn solve_conic(
    program: &ConicProgram,
    options: &ClarabelOptions,
) -> Result<(Vec<f64>, Vec<f64>, ClarabelStatus, u32)> {
    let a = CscMatrix::new(
        program.rows,
        program.cols,
        program.col_ptr.clone(),
        program.row_idx.clone(),
        program.values.clone(),
    );
    let p = CscMatrix::zeros((program.cols, program.cols));
    let cones: Vec<SupportedConeT<f64>> = program
        .cones
        .iter()
        .map(|c| match *c {
            ConeSpec::Zero(d) => SupportedConeT::ZeroConeT(d),
            ConeSpec::SecondOrder(d) => SupportedConeT::SecondOrderConeT(d),
            ConeSpec::NonNegative(d) => SupportedConeT::NonnegativeConeT(d),
        })
        .collect();
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(options.tol_gap)
        .tol_gap_rel(options.tol_gap)
        .tol_feas(options.tol_feas)
        .max_iter(options.max_iter)
        .iterative_refinement_enable(options.iterative_refinement)
        .build()
        .map_err(|e| Error::SolverSetup {
            message: e.to_string(),
        })?;
    let mut solver =
        DefaultSolver::new(&p, &program.q, &a, &program.b, &cones, settings).map_err(|e| {
            Error::SolverSetup {
                message: e.to_string(),
            }
        })?;
    solver.solve();
    let s = &solver.solution;
    Ok((s.x.clone(), s.z.clone(), s.status, s.iterations))
}
