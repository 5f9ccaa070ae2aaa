//! The burn-placement seam: where a leg's burns go and what they carry, for a commanded change.
//! The shooting loop of [`super::shooting`] asks a [`Placement`] and never which one it is:
//! [`GridPlacement`] is the paper's grid of Eq (95), under the plan's operational limits, for one
//! orbit (five rows) or a phase horizon (six); [`FreePlacement`] is the exchange method of
//! [`crate::plan::free`], which moves one orbit's burns as well as their dv at every solve.

use alloc::boxed::Box;
use alloc::vec::Vec;

use nalgebra::{DMatrix, SVector, Vector5};

use crate::plan::control::{burn_longitudes, burn_times, control_matrix, control_matrix_at};
use crate::plan::flight::config::{BurnLocations, PlanConfig};
use crate::plan::free::{FreeOptions, certify_continuum, solve_free};
use crate::plan::limits::{LimitedProblem, OpenSlots};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::{Error, NonsingularElements, Result};

/// Burns above this fraction of a leg's cost are its active burns for the continued shooting.
const ACTIVE_BURN: f64 = 1e-6;

/// One leg's burn placement over the `M` rows of its B.
pub(crate) trait Placement<const M: usize> {
    /// The true longitudes (rad, increasing, not wrapped) of the burns of the last solve.
    fn longitudes(&self) -> &[f64];

    /// The optimal burns for `commanded` (row 0 a \[m\], then the other rows), warm-started from
    /// `previous` (an earlier solve of this leg).
    fn solve(
        &mut self,
        commanded: &SVector<f64, M>,
        previous: Option<&ImpulseSolution>,
    ) -> Result<ImpulseSolution>;

    /// Closes the slots whose flown times `times` (s since the plan's start, of the leg's first
    /// `times.len()` slots) are outside the time windows, and rebuilds the problem if any is;
    /// returns whether `dv` burns in a slot so closed (the leg must then be solved again).
    ///
    /// # Errors
    /// As building the placement ([`Error::Limited`] when the slots left cannot make the change).
    fn retime(
        &mut self,
        times: &[f64],
        dv: &[[f64; 3]],
        commanded: &SVector<f64, M>,
    ) -> Result<bool>;

    /// `previous` moved along its active burns (at their longitudes) by the least-norm change that
    /// adds `residual` to the element change, for the new `commanded`, and certified: the
    /// continued shooting step (see [`ImpulseProblem::shift_along`]). A move that would break a
    /// limit is not taken: the leg is re-solved instead.
    fn shift(
        &mut self,
        commanded: &SVector<f64, M>,
        residual: &SVector<f64, M>,
        previous: &ImpulseSolution,
    ) -> Result<ImpulseSolution>;
}

/// The placement that `config` asks for, for the correction orbit from `start`
/// (lambda_0 = `start.lambda`, at `t_start` s after the plan's start) with the first command
/// `commanded`.
///
/// # Errors
/// As [`control_matrix`] and [`LimitedProblem::new`]; [`Error::Unsupported`] for free locations
/// with operational limits.
pub(crate) fn orbit_placement<'a>(
    config: &'a PlanConfig,
    start: &NonsingularElements,
    t_start: f64,
    commanded: &Vector5<f64>,
) -> Result<Box<dyn Placement<5> + 'a>> {
    Ok(match config.burn_locations {
        BurnLocations::Grid => {
            let b = control_matrix(start, config.burn_spacing, config.mu)?;
            let longitudes = burn_longitudes(start.lambda, config.burn_spacing)?;
            // The burns' times only matter to time windows (48k instructions of a 600k plan).
            let times = if config.limits.time_windows.is_always() {
                Vec::new()
            } else {
                burn_times(start, &longitudes, config.mu)?
            };
            Box::new(GridPlacement::new(
                config,
                &b,
                longitudes,
                &times,
                t_start,
                commanded,
                config.tolerance.rows(),
            )?)
        }
        BurnLocations::Free => {
            if !config.limits.is_none() {
                return Err(Error::Unsupported {
                    what: "free burn locations with [limits] (use the grid)",
                });
            }
            Box::new(FreePlacement {
                config,
                start: *start,
                longitudes: Vec::new(),
                options: FreeOptions {
                    burn_at_start: config.burn_at_start,
                    ..FreeOptions::new(config.burn_spacing)
                },
            })
        }
    })
}

/// The active burns of `previous`, for a continued shooting step.
fn active_burns(previous: &ImpulseSolution) -> Vec<bool> {
    previous
        .dv
        .iter()
        .map(|d| {
            crate::math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) > ACTIVE_BURN * previous.cost
        })
        .collect()
}

/// Burns at fixed longitudes (the grid of Eq 95, over one orbit or a horizon), under the plan's
/// limits: one B per leg, and each solve only updates its right-hand side.
pub(crate) struct GridPlacement<'a, const M: usize> {
    config: &'a PlanConfig,
    b: DMatrix<f64>,
    longitudes: Vec<f64>,
    open: OpenSlots,
    negligible: SVector<f64, M>,
    problem: LimitedProblem<M>,
}

impl<'a, const M: usize> GridPlacement<'a, M> {
    /// Burns at `longitudes` and `times` (s after the leg's start, which is `t_start` s after the
    /// plan's; only read with time windows, see [`crate::plan::Limits::open_slots`]) with B = `b`
    /// (M x 3N), the windows of `config.limits` closing the slots outside them, rows within
    /// `negligible` dropped when the burns cannot move them.
    ///
    /// # Errors
    /// As [`LimitedProblem::new`].
    pub(crate) fn new(
        config: &'a PlanConfig,
        b: &DMatrix<f64>,
        longitudes: Vec<f64>,
        times: &[f64],
        t_start: f64,
        commanded: &SVector<f64, M>,
        negligible: SVector<f64, M>,
    ) -> Result<Self> {
        let since_start: Vec<f64> = times.iter().map(|t| t_start + t).collect();
        let open = config.limits.open_slots(&longitudes, &since_start);
        let problem = LimitedProblem::new(b, commanded, &negligible, &config.limits, Some(&open))?;
        Ok(Self {
            config,
            b: b.clone(),
            longitudes,
            open,
            negligible,
            problem,
        })
    }
}

impl<const M: usize> Placement<M> for GridPlacement<'_, M> {
    fn longitudes(&self) -> &[f64] {
        &self.longitudes
    }

    fn solve(
        &mut self,
        commanded: &SVector<f64, M>,
        previous: Option<&ImpulseSolution>,
    ) -> Result<ImpulseSolution> {
        if previous.is_some() {
            self.problem.update_de(commanded, &self.negligible)?;
        }
        // Each iteration re-solves the same B with a nearby de: warm-start from its dual.
        self.problem
            .solve(&self.config.solver, previous.map(|s| s.dual.as_slice()))
    }

    fn retime(
        &mut self,
        times: &[f64],
        dv: &[[f64; 3]],
        commanded: &SVector<f64, M>,
    ) -> Result<bool> {
        let closed = self.open.retime(&self.config.limits.time_windows, times);
        if closed.is_empty() {
            return Ok(false);
        }
        self.problem = LimitedProblem::new(
            &self.b,
            commanded,
            &self.negligible,
            &self.config.limits,
            Some(&self.open),
        )?;
        Ok(closed
            .iter()
            .any(|&j| dv.get(j).is_some_and(|d| d.iter().any(|&x| x != 0.0))))
    }

    fn shift(
        &mut self,
        commanded: &SVector<f64, M>,
        residual: &SVector<f64, M>,
        previous: &ImpulseSolution,
    ) -> Result<ImpulseSolution> {
        self.problem.update_de(commanded, &self.negligible)?;
        let dv = self
            .problem
            .shift_along(&previous.dv, residual, &active_burns(previous))?;
        if self.problem.admits(&dv) {
            self.problem
                .certify(&dv, &previous.dual, previous.status, previous.iterations)
        } else {
            self.problem
                .solve(&self.config.solver, Some(previous.dual.as_slice()))
        }
    }
}

/// Burns anywhere on the orbit ([`solve_free`]); each solve after the first starts from the
/// previous burns and dual.
pub(crate) struct FreePlacement<'a> {
    config: &'a PlanConfig,
    start: NonsingularElements,
    longitudes: Vec<f64>,
    options: FreeOptions,
}

impl Placement<5> for FreePlacement<'_> {
    fn longitudes(&self) -> &[f64] {
        &self.longitudes
    }

    fn solve(
        &mut self,
        commanded: &Vector5<f64>,
        previous: Option<&ImpulseSolution>,
    ) -> Result<ImpulseSolution> {
        let seed = previous.map(|s| (self.longitudes.as_slice(), s.dual.as_slice()));
        let free = solve_free(
            &self.start,
            commanded,
            &self.config.tolerance.rows(),
            self.config.mu,
            &self.options,
            &self.config.solver,
            seed,
        )?;
        self.longitudes = free.longitudes;
        Ok(free.solution)
    }

    /// Free locations take no limits ([`orbit_placement`] refuses them): nothing to close.
    fn retime(&mut self, _: &[f64], _: &[[f64; 3]], _: &Vector5<f64>) -> Result<bool> {
        Ok(false)
    }

    fn shift(
        &mut self,
        commanded: &Vector5<f64>,
        residual: &Vector5<f64>,
        previous: &ImpulseSolution,
    ) -> Result<ImpulseSolution> {
        let negligible = self.config.tolerance.rows();
        let b = control_matrix_at(&self.start, &self.longitudes, self.config.mu)?;
        let problem = ImpulseProblem::with_tolerance(&b, commanded, &negligible)?;
        let dv = problem.shift_along(&previous.dv, residual, &active_burns(previous))?;
        let moved = problem.certify(&dv, &previous.dual, previous.status, previous.iterations)?;
        let free = certify_continuum(
            &self.start,
            self.longitudes.clone(),
            moved,
            self.config.mu,
            &self.options,
        )?;
        Ok(free.solution)
    }
}
