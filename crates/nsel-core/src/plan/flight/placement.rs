//! The burn-placement seam: where one correction orbit's burns go and what they carry, for a
//! commanded change. The loop of [`super`] asks a [`Placement`] and never which one it is:
//! [`GridPlacement`] is the paper's grid of Eq (95); [`FreePlacement`] the exchange method of
//! [`crate::plan::free`], which moves the burns as well as their dv at every solve.

use alloc::boxed::Box;
use alloc::vec::Vec;

use nalgebra::Vector5;

use crate::NonsingularElements;
use crate::Result;
use crate::plan::control::{burn_longitudes, control_matrix, control_matrix_at};
use crate::plan::flight::config::{BurnLocations, PlanConfig};
use crate::plan::free::{FreeOptions, certify_continuum, solve_free};
use crate::plan::problem::{ImpulseProblem, ImpulseSolution};
use crate::plan::solve::solve;

/// Burns above this fraction of an orbit's cost are its active burns for the continued shooting.
const ACTIVE_BURN: f64 = 1e-6;

/// One orbit's burn placement.
pub(crate) trait Placement {
    /// The true longitudes (rad, increasing, not wrapped) of the burns of the last solve.
    fn longitudes(&self) -> &[f64];

    /// The optimal burns for `commanded` (a \[m\], xi, eta, zeta, psi), warm-started from
    /// `previous` (an earlier solve of this orbit).
    fn solve(
        &mut self,
        commanded: &Vector5<f64>,
        previous: Option<&ImpulseSolution>,
    ) -> Result<ImpulseSolution>;

    /// `previous` moved along its active burns (at their longitudes) by the least-norm change that
    /// adds `residual` to the element change, for the new `commanded`, and certified: the
    /// continued shooting step (see [`ImpulseProblem::shift_along`]).
    fn shift(
        &mut self,
        commanded: &Vector5<f64>,
        residual: &Vector5<f64>,
        previous: &ImpulseSolution,
    ) -> Result<ImpulseSolution>;
}

/// The placement that `config` asks for, for the orbit from `start` (lambda_0 = `start.lambda`)
/// with the first command `commanded`.
///
/// # Errors
/// As [`control_matrix`] and [`ImpulseProblem::with_tolerance`].
pub(crate) fn placement<'a>(
    config: &'a PlanConfig,
    start: &NonsingularElements,
    commanded: &Vector5<f64>,
) -> Result<Box<dyn Placement + 'a>> {
    Ok(match config.burn_locations {
        BurnLocations::Grid => Box::new(GridPlacement::new(config, start, commanded)?),
        BurnLocations::Free => Box::new(FreePlacement {
            config,
            start: *start,
            longitudes: Vec::new(),
            options: FreeOptions {
                burn_at_start: config.burn_at_start,
                ..FreeOptions::new(config.burn_spacing)
            },
        }),
    })
}

/// The steps of a continued shooting iteration on a fixed problem: `dv` moved along its active
/// burns and certified by its dual.
fn shift_on(
    problem: &mut ImpulseProblem,
    commanded: &Vector5<f64>,
    negligible: &Vector5<f64>,
    residual: &Vector5<f64>,
    previous: &ImpulseSolution,
) -> Result<ImpulseSolution> {
    problem.update_de(commanded, negligible)?;
    let active: Vec<bool> = previous
        .dv
        .iter()
        .map(|d| {
            crate::math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) > ACTIVE_BURN * previous.cost
        })
        .collect();
    let dv = problem.shift_along(&previous.dv, residual, &active)?;
    problem.certify(&dv, &previous.dual, previous.status, previous.iterations)
}

/// The burns of Eq (95): one B per orbit, and each solve only updates its right-hand side.
pub(crate) struct GridPlacement<'a> {
    config: &'a PlanConfig,
    longitudes: Vec<f64>,
    problem: ImpulseProblem,
}

impl<'a> GridPlacement<'a> {
    fn new(
        config: &'a PlanConfig,
        start: &NonsingularElements,
        commanded: &Vector5<f64>,
    ) -> Result<Self> {
        let b = control_matrix(start, config.burn_spacing, config.mu)?;
        let longitudes = burn_longitudes(start.lambda, config.burn_spacing)?;
        let problem = ImpulseProblem::with_tolerance(&b, commanded, &config.tolerance.rows())?;
        Ok(Self {
            config,
            longitudes,
            problem,
        })
    }
}

impl Placement for GridPlacement<'_> {
    fn longitudes(&self) -> &[f64] {
        &self.longitudes
    }

    fn solve(
        &mut self,
        commanded: &Vector5<f64>,
        previous: Option<&ImpulseSolution>,
    ) -> Result<ImpulseSolution> {
        if previous.is_some() {
            self.problem
                .update_de(commanded, &self.config.tolerance.rows())?;
        }
        // Each iteration re-solves the same B with a nearby de: warm-start from its dual.
        solve(
            &self.problem,
            &self.config.solver,
            previous.map(|s| s.dual.as_slice()),
        )
    }

    fn shift(
        &mut self,
        commanded: &Vector5<f64>,
        residual: &Vector5<f64>,
        previous: &ImpulseSolution,
    ) -> Result<ImpulseSolution> {
        let negligible = self.config.tolerance.rows();
        shift_on(
            &mut self.problem,
            commanded,
            &negligible,
            residual,
            previous,
        )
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

impl Placement for FreePlacement<'_> {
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

    fn shift(
        &mut self,
        commanded: &Vector5<f64>,
        residual: &Vector5<f64>,
        previous: &ImpulseSolution,
    ) -> Result<ImpulseSolution> {
        let negligible = self.config.tolerance.rows();
        let b = control_matrix_at(&self.start, &self.longitudes, self.config.mu)?;
        let mut problem = ImpulseProblem::with_tolerance(&b, commanded, &negligible)?;
        let moved = shift_on(&mut problem, commanded, &negligible, residual, previous)?;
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
