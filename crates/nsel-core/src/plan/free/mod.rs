//! Free burn locations: the minimum-fuel plan with burns at any true longitude of the orbit, by an
//! exchange method, certified over the continuum (no_std).
//!
//! The grid of Eq (95) makes Eq (92) a finite SOCP whose optimum is only an upper bound on the
//! problem with burns placed anywhere. The dual of the continuous problem is the semi-infinite
//! program `maximise p . de  subject to  g(l) = ||B(l)^T p|| <= 1  for every l`, with B(l) the
//! column block of Eqs (70)-(74) at true longitude l ([`crate::plan::control::control_block`]).
//!
//! # The exchange method ([`solve_free`])
//! 1. Solve the grid problem of the configured spacing with the structured solver; its active
//!    burns and its dual p start the exchange. Then Newton's method on the optimality conditions
//!    with one burn per maximum of g near 1 (the local reduction of semi-infinite programming,
//!    in `reduction.rs`) moves them to the continuous optimum in a few steps, where the
//!    exchange's rounds converge only linearly. Its burns and dual are certified by
//!    [`ImpulseProblem::certify`]; they replace the grid's when they cost no more, and the steps
//!    below prove them over the continuum (usually at once) or go on from them.
//! 2. Find every local maximum of g for p: a scan of [`FreeOptions::scan_cells`] equal cells
//!    (their harmonics tabulated once per solve), then Newton's method on `d(g^2)/dl = 0`
//!    (analytic derivatives, below), kept in the peak's bracket by bisection, to machine
//!    precision.
//! 3. Add the maximisers that violate `g <= 1 + tol` to the burn set; solve the SOCP on the set
//!    with the structured solver, warm-started from p; drop the burns that carry no dv (below
//!    [`DROP`] of the cost) and solve again on the rest.
//! 4. Repeat until `max g <= 1 + tol` ([`FreeOptions::tol`], default 1e-10).
//!
//! # The certificate over the continuum
//! Every entry of B(l) has the form `A(l) + r(l) C(l)`, with A and C trigonometric polynomials of
//! degree at most 1 in l and `r = p_slr / w`, `w(l) = 1 + eta cos l + xi sin l` (Eq 7; Eqs 62-66:
//! the only other dependence on l is through `sin l`, `cos l`, and `p_slr / r = w` in the a row).
//! Hence `w B(l)^T p` has degree 2, and
//!
//! ```text
//! Q(l) = w(l)^2 g(l)^2   and   W(l) = w(l)^2
//! ```
//!
//! are trigonometric polynomials of degree 4 and 2. Their coefficients follow exactly from 9
//! equally spaced samples (the discrete Fourier transform), and `g^2 = Q / W` gives g and its
//! derivatives in closed form. Since `w > 0` (bound orbits), `g <= c` everywhere if and only if
//! the degree-4 polynomial `F_c = Q - c^2 W` is `<= 0` everywhere. On a cell `|l - m| <= h`,
//! Taylor's theorem gives
//!
//! ```text
//! F_c(m + t) <= F + F' t + F'' t^2 / 2 + F''' t^3 / 6 + S4 h^4 / 24,
//! S4 = sum_j j^4 (|a_j| + |b_j|) >= max |F_c''''|,
//! ```
//!
//! with the derivatives at m and the coefficients `a_j, b_j` of `F_c` (each harmonic
//! `a cos jl + b sin jl` has a k-th derivative of size at most `j^k (|a| + |b|)`). The cubic's
//! maximum over the cell is taken exactly (ends and stationary points). The orbit starts as the
//! cells of the scan; a cell whose bound is not `<= 0` is halved, so only the cells next to a
//! maximum are refined (to half-widths near 1e-4 rad for a margin of 1e-12). A relative allowance
//! of 1e-13 of `sum |coefficients|` covers round-off. The certified level is
//! `c = max g (1 + 1e-12)` from the refined maxima, raised if a cell cannot be resolved; a
//! longitude with `F_c > 0` is a maximum the scan missed, and it joins the burns. The lower bound
//! is the solution's `p . B v` (Cauchy-Schwarz, as [`crate::plan::ImpulseProblem::finish`]) over
//! `max(1, c)`: p / max(1, c) is feasible for every longitude of the orbit.
//!
//! The unit test `maxima_are_stationary_and_the_certificate_bounds_a_dense_scan` checks the
//! refined maximum and the certified level against a 10^6-point scan.
//!
//! # Where burns may go
//! The longitudes are those of one orbit from its start lambda_0: `(lambda_0, lambda_0 + 2 pi]`,
//! as Eq (95)'s grid (a maximiser at lambda_0 is placed one turn on, at the end of the orbit), or
//! `[lambda_0, lambda_0 + 2 pi)` when a burn at the start is allowed
//! ([`FreeOptions::burn_at_start`]). The two are the same for the linear problem (B is periodic);
//! the flown orbit differs.

mod control_poly;
mod dual_norm;
mod reduction;
mod trig;

use alloc::vec::Vec;
use core::f64::consts::TAU;

use nalgebra::Vector5;

use control_poly::ControlPoly;
use dual_norm::{Certificate, DualNorm, Scan};

use crate::NonsingularElements;
use crate::plan::control::{burn_count, burn_longitudes, control_matrix_at};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::plan::solve::{SolverOptions, solve};
use crate::{Error, Result, SolverStatus};

/// A burn below this fraction of the cost carries no dv and leaves the set.
pub const DROP: f64 = 1e-8;
/// Relative margin of the certified level above the largest refined maximum of g.
const LEVEL_MARGIN: f64 = 1e-12;
/// Attempts at a certificate, the level growing tenfold in margin each time it is unresolved.
const LEVEL_TRIES: usize = 8;
/// Scan cells per grid cell of the configured spacing.
pub const SCAN_PER_CELL: usize = 2;
/// Fewest scan cells per orbit.
pub const MIN_SCAN_CELLS: usize = 64;
/// Maxima of g above `1 - MOVE_LEVEL` are where the burns move in an exchange.
const MOVE_LEVEL: f64 = 1e-3;
/// Relative cost increase up to which the burns may move to the maxima (solver round-off).
const MOVE_COST: f64 = 1e-11;
/// Maxima of g above `1 - MERGE_LEVEL` at the end of the exchange are the merged burns.
const MERGE_LEVEL: f64 = 1e-6;
/// Relative gap within which merged burns replace the exchange's.
pub const MERGE_GAP: f64 = 5e-10;
/// Two maximisers closer than this (rad) are the same burn.
const SAME_LONGITUDE: f64 = 1e-12;

/// Settings of the exchange method.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FreeOptions {
    /// Burn spacing of the starting grid (Eq 95), rad; must divide 2 pi. It also sets the scan:
    /// [`SCAN_PER_CELL`] cells per grid cell, at least [`MIN_SCAN_CELLS`].
    pub spacing: f64,
    /// The exchange stops when `max g <= 1 + tol`. Default 1e-10.
    pub tol: f64,
    /// Most exchange rounds. Default 50.
    pub max_exchanges: u32,
    /// Whether a burn may sit at the start of the orbit, lambda_0 itself (else one turn on).
    pub burn_at_start: bool,
}

impl FreeOptions {
    /// The defaults for a starting grid of `spacing` rad.
    pub fn new(spacing: f64) -> Self {
        Self {
            spacing,
            tol: 1e-10,
            max_exchanges: 50,
            burn_at_start: false,
        }
    }

    /// Scan cells per orbit.
    ///
    /// # Errors
    /// As [`burn_count`].
    pub fn scan_cells(&self) -> Result<usize> {
        Ok((SCAN_PER_CELL * burn_count(self.spacing)?).max(MIN_SCAN_CELLS))
    }

    /// `l` moved by whole turns into the orbit's range of longitudes from `lambda0` (module docs).
    /// A longitude within 1e-12 rad past `lambda0` is the start itself (a maximiser found
    /// to round-off of it).
    pub fn place(&self, lambda0: f64, l: f64) -> f64 {
        let turn = crate::math::wrap_two_pi(l - lambda0);
        if self.burn_at_start || turn > SAME_LONGITUDE {
            lambda0 + turn
        } else {
            lambda0 + TAU
        }
    }
}

/// A plan of one orbit with burns at free longitudes.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FreeSolution {
    /// True longitudes of the burns (rad, increasing, not wrapped; see [`FreeOptions::place`]).
    pub longitudes: Vec<f64>,
    /// Their dv, cost and certificate over the continuum: `dual` is feasible for every longitude
    /// and `lower_bound` is `p . B v` over the certified level (module docs).
    pub solution: ImpulseSolution,
    /// The certified bound `c >= max_l ||B(l)^T p||` for the solver's dual before it was scaled
    /// by `1 / max(1, c)`.
    pub dual_norm_bound: f64,
    /// Exchange rounds.
    pub exchanges: u32,
}

/// Solves one orbit's minimum-fuel problem with burns anywhere on the orbit, by the exchange method
/// of the module docs, starting from the grid of `options.spacing`, or from `seed` (the
/// longitudes and dual of a nearby solution, e.g. the previous shooting iteration's).
///
/// # Arguments
/// * `elements`: the frozen elements at the start of the orbit (lambda_0 = `elements.lambda`);
/// * `de`: the commanded change (a \[m\], xi, eta, zeta, psi);
/// * `negligible`: per-row changes below which a row the burns cannot move is dropped (as
///   [`ImpulseProblem::with_tolerance`]);
/// * `mu`: m^3/s^2; `options`: the exchange; `solver`: the back end of each SOCP.
///
/// # Errors
/// As [`crate::plan::solve()`] and [`ImpulseProblem::with_tolerance`]; [`Error::Solver`] with
/// [`SolverStatus::MaxIterations`] if the exchange does not settle within its rounds;
/// [`Error::OutOfDomain`] for a non-positive or non-finite `tol`.
pub fn solve_free(
    elements: &NonsingularElements,
    de: &Vector5<f64>,
    negligible: &Vector5<f64>,
    mu: f64,
    options: &FreeOptions,
    solver: &SolverOptions,
    seed: Option<(&[f64], &[f64])>,
) -> Result<FreeSolution> {
    if !(options.tol.is_finite() && options.tol > 0.0) {
        return Err(Error::OutOfDomain {
            field: "free tol",
            value: options.tol,
            expected: "finite and > 0",
        });
    }
    elements.validate()?;
    let lambda0 = elements.lambda;
    let cells = options.scan_cells()?;
    let set_problem = |set: &[f64]| {
        ImpulseProblem::with_tolerance(&control_matrix_at(elements, set, mu)?, de, negligible)
    };
    let (mut set, warm) = match seed {
        Some((longitudes, dual)) if !longitudes.is_empty() => (longitudes.to_vec(), Some(dual)),
        _ => (burn_longitudes(lambda0, options.spacing)?, None),
    };
    let first = set_problem(&set)?;
    let mut solution = solve(&first, solver, warm)?;
    let control = ControlPoly::new(elements, mu);
    let scan = Scan::new(&control, lambda0, cells);
    if solution.cost == 0.0 {
        // de = 0 (after dropped rows): no burn at all, certified by p = 0 everywhere.
        return Ok(FreeSolution {
            longitudes: Vec::new(),
            solution: ImpulseSolution {
                dv: Vec::new(),
                ..solution
            },
            dual_norm_bound: 0.0,
            exchanges: 0,
        });
    }
    let mut iterations = solution.iterations;
    // The local reduction from the grid's (or the seed's) burns; the exchange below certifies it
    // over the continuum, or goes on from it where it falls short.
    if let Some((longitudes, reduced)) = reduced(
        &control,
        &scan,
        de,
        first.row_scale(),
        options,
        &set,
        &solution,
    )
    .and_then(|r| {
        let s = set_problem(&r.longitudes)
            .and_then(|p| p.certify(&r.dv, r.dual.as_slice(), SolverStatus::Solved, r.steps))
            .ok()?;
        (s.cost <= solution.cost * (1.0 + MOVE_COST)).then_some((r.longitudes, s))
    }) {
        iterations += reduced.iterations;
        (set, solution) = (longitudes, reduced);
    }
    // A certified level c ends the exchange: the solution over max(1, c), its burns merged.
    let conclude = |set, solution, c, exchange, iterations, maxima: &[(f64, f64)]| {
        let free = finish(set, solution, c, exchange, iterations);
        consolidate(free, maxima, &set_problem, elements, mu, options, solver)
    };
    for exchange in 0..options.max_exchanges {
        (set, solution) = prune(&set, solution, &set_problem, solver, &mut iterations)?;
        let norm = DualNorm::new(&control, &Vector5::from_column_slice(&solution.dual));
        let mut maxima = norm.maxima(&scan);
        let feasible = |m: &[(f64, f64)]| m.iter().all(|&(_, g)| g <= 1.0 + options.tol);
        let mut level = None;
        if feasible(&maxima) {
            level = continuum_level(&norm, &mut maxima, &scan);
            if let Some(c) = level.filter(|_| feasible(&maxima)) {
                return Ok(conclude(set, solution, c, exchange, iterations, &maxima));
            }
        }
        // Exchange: the burns move to the maxima of g near 1 (where the optimum's burns are) when
        // that costs no more than the current burns; otherwise the violators join the burns. The
        // cost never rises (beyond MOVE_COST), so the exchange cannot cycle.
        let moved = above(options, lambda0, &maxima, 1.0 - MOVE_LEVEL);
        let same = |a: &[f64], b: &[f64]| {
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|(x, y)| (x - y).abs() <= SAME_LONGITUDE)
        };
        let mut union = set.clone();
        for l in above(options, lambda0, &maxima, 1.0 + options.tol) {
            if set.iter().all(|s| (s - l).abs() > SAME_LONGITUDE) {
                union.push(l);
            }
        }
        union.sort_by(f64::total_cmp);
        if same(&union, &set) {
            // The violators are burns already: what is left is below what the solver resolves.
            let c = level
                .or_else(|| continuum_level(&norm, &mut maxima, &scan))
                .ok_or(Error::Solver {
                    status: SolverStatus::NumericalError,
                })?;
            return Ok(conclude(set, solution, c, exchange, iterations, &maxima));
        }
        let attempt = if same(&moved, &set) || moved.is_empty() {
            None
        } else {
            set_problem(&moved)
                .and_then(|p| solve(&p, solver, Some(&solution.dual)))
                .ok()
                .filter(|s| s.cost <= solution.cost * (1.0 + MOVE_COST))
        };
        (set, solution) = match attempt {
            Some(s) => (moved, s),
            None => {
                let s = solve(&set_problem(&union)?, solver, Some(&solution.dual))?;
                (union, s)
            }
        };
        iterations += solution.iterations;
    }
    Err(Error::Solver {
        status: SolverStatus::MaxIterations,
    })
}

/// The burns of the local reduction ([`reduction`]) from `solution` (burns at `set`): each
/// maximum of g near 1 for its dual starts a burn, sized by the solution's burns nearest to it.
/// The reduced burns are placed in the orbit, in increasing longitude. `None` where the
/// reduction does not apply (dropped rows) or does not converge.
fn reduced(
    control: &ControlPoly,
    scan: &Scan,
    de: &Vector5<f64>,
    row_scale: &Vector5<f64>,
    options: &FreeOptions,
    set: &[f64],
    solution: &ImpulseSolution,
) -> Option<reduction::Reduced> {
    if !solution.dropped.is_empty() {
        return None;
    }
    let p = Vector5::from_column_slice(&solution.dual);
    let maxima: Vec<(f64, f64)> = DualNorm::new(control, &p)
        .maxima(scan)
        .into_iter()
        .filter(|&(_, g)| g > 1.0 - MOVE_LEVEL)
        .collect();
    let mut start: Vec<(f64, f64)> = maxima.iter().map(|&(l, _)| (l, 0.0)).collect();
    for (&l, dv) in set.iter().zip(&solution.dv) {
        let size = norm3(dv);
        if size <= DROP * solution.cost {
            continue;
        }
        let distance = |m: &(f64, f64)| crate::math::wrap_pi(l - m.0).abs();
        let nearest = (0..maxima.len())
            .min_by(|&i, &j| distance(&maxima[i]).total_cmp(&distance(&maxima[j])))?;
        start[nearest].1 += size / maxima[nearest].1;
    }
    start.retain(|b| b.1 > 0.0);
    let mut reduced = reduction::reduce(control, de, row_scale, &p, &start, options.spacing)?;
    let mut burns: Vec<(f64, [f64; 3])> = reduced
        .longitudes
        .iter()
        .map(|&l| options.place(scan.start(), l))
        .zip(reduced.dv.iter().copied())
        .collect();
    burns.sort_by(|a, b| a.0.total_cmp(&b.0));
    if burns.windows(2).any(|w| w[1].0 - w[0].0 <= SAME_LONGITUDE) {
        return None;
    }
    (reduced.longitudes, reduced.dv) = burns.into_iter().unzip();
    Some(reduced)
}

/// The longitudes of the maxima above `level`, placed in the orbit, increasing, without repeats.
fn above(options: &FreeOptions, lambda0: f64, maxima: &[(f64, f64)], level: f64) -> Vec<f64> {
    let mut out: Vec<f64> = maxima
        .iter()
        .filter(|&&(_, g)| g > level)
        .map(|&(l, _)| options.place(lambda0, l))
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= SAME_LONGITUDE);
    out
}

/// A certified solution with its burns merged into the maxima of g near 1 (`maxima`, for its
/// dual): the exchange leaves a cluster of nearly parallel burns around a maximum where the
/// optimum has one burn. The merged burns are kept when they cost within [`MERGE_GAP`] of the
/// better of the two certified lower bounds (each bounds the same continuous problem).
fn consolidate(
    free: FreeSolution,
    maxima: &[(f64, f64)],
    set_problem: &dyn Fn(&[f64]) -> Result<ImpulseProblem>,
    elements: &NonsingularElements,
    mu: f64,
    options: &FreeOptions,
    solver: &SolverOptions,
) -> FreeSolution {
    let merged = above(options, elements.lambda, maxima, 1.0 - MERGE_LEVEL);
    if merged.is_empty() || merged.len() >= free.longitudes.len() {
        return free;
    }
    let certified = set_problem(&merged)
        .and_then(|p| solve(&p, solver, Some(&free.solution.dual)))
        .and_then(|s| certify_continuum(elements, merged, s, mu, options));
    let Ok(mut candidate) = certified else {
        return free;
    };
    let s = &mut candidate.solution;
    if free.solution.lower_bound > s.lower_bound {
        s.lower_bound = free.solution.lower_bound;
        s.dual.clone_from(&free.solution.dual);
        candidate.dual_norm_bound = free.dual_norm_bound;
    }
    if s.cost - s.lower_bound <= MERGE_GAP * s.cost {
        s.iterations += free.solution.iterations;
        candidate.exchanges = free.exchanges;
        candidate
    } else {
        free
    }
}

/// Drops the burns below [`DROP`] of the cost and solves again on the rest (keeping the full set
/// if that solve fails).
fn prune(
    set: &[f64],
    solution: ImpulseSolution,
    set_problem: &dyn Fn(&[f64]) -> Result<ImpulseProblem>,
    solver: &SolverOptions,
    iterations: &mut u32,
) -> Result<(Vec<f64>, ImpulseSolution)> {
    let keep: Vec<f64> = set
        .iter()
        .zip(&solution.dv)
        .filter(|(_, dv)| norm3(dv) > DROP * solution.cost)
        .map(|(&l, _)| l)
        .collect();
    if keep.len() == set.len() || keep.is_empty() {
        return Ok((set.to_vec(), solution));
    }
    let pruned = set_problem(&keep).and_then(|p| solve(&p, solver, Some(&solution.dual)));
    Ok(match pruned {
        Ok(s) => {
            *iterations += s.iterations;
            (keep, s)
        }
        Err(_) => (set.to_vec(), solution),
    })
}

fn norm3(x: &[f64; 3]) -> f64 {
    crate::math::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
}

/// The smallest level of the form `top (1 + LEVEL_MARGIN 10^k)` that the certificate proves, or
/// the longitude of a maximum the scan missed.
fn certified_level(norm: &DualNorm, top: f64, scan: &Scan) -> core::result::Result<f64, f64> {
    let mut margin = LEVEL_MARGIN;
    let mut last = f64::NAN;
    for _ in 0..LEVEL_TRIES {
        let c = top * (1.0 + margin);
        match norm.certify(c, scan) {
            Certificate::Holds => return Ok(c),
            Certificate::Violated(l) => return Err(l),
            Certificate::Unresolved(l) => last = l,
        }
        margin *= 10.0;
    }
    Err(last)
}

/// The certified level above the largest of `maxima`; a maximum the scan missed joins `maxima`
/// (with its g) and raises the level. `None` if no level is proved.
fn continuum_level(norm: &DualNorm, maxima: &mut Vec<(f64, f64)>, scan: &Scan) -> Option<f64> {
    let mut top = maxima.iter().map(|m| m.1).fold(0.0, f64::max);
    for _ in 0..LEVEL_TRIES {
        match certified_level(norm, top, scan) {
            Ok(c) => return Some(c),
            Err(l) => {
                let g = crate::math::sqrt(norm.value(l));
                maxima.push((l, g));
                top = top.max(g);
            }
        }
    }
    None
}

/// The solution with the continuum certificate: dual and lower bound over `max(1, c)`.
fn finish(
    longitudes: Vec<f64>,
    mut solution: ImpulseSolution,
    c: f64,
    exchanges: u32,
    iterations: u32,
) -> FreeSolution {
    let scale = c.max(1.0);
    for p in &mut solution.dual {
        *p /= scale;
    }
    solution.lower_bound /= scale;
    solution.iterations = iterations;
    FreeSolution {
        longitudes,
        solution,
        dual_norm_bound: c,
        exchanges,
    }
}

/// Certifies `solution` (burns at `longitudes` of the orbit from `elements`, e.g. moved along its
/// active burns by shooting) over the continuum: its dual and lower bound over `max(1, c)` with
/// `c` the certified maximum of `||B(l)^T p||` over the orbit.
///
/// # Errors
/// [`Error::Solver`] with [`SolverStatus::NumericalError`] if no level is certified.
pub fn certify_continuum(
    elements: &NonsingularElements,
    longitudes: Vec<f64>,
    solution: ImpulseSolution,
    mu: f64,
    options: &FreeOptions,
) -> Result<FreeSolution> {
    elements.validate()?;
    let cells = options.scan_cells()?;
    let control = ControlPoly::new(elements, mu);
    let scan = Scan::new(&control, elements.lambda, cells);
    let norm = DualNorm::new(&control, &Vector5::from_column_slice(&solution.dual));
    let mut maxima = norm.maxima(&scan);
    let c = continuum_level(&norm, &mut maxima, &scan).ok_or(Error::Solver {
        status: SolverStatus::NumericalError,
    })?;
    let iterations = solution.iterations;
    Ok(finish(longitudes, solution, c, 0, iterations))
}
