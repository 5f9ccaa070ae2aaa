//! The invariants every solution and every plan must meet, shared by the fuzz targets and the
//! randomized sweep. Each check returns the broken invariant as text, so a caller can either
//! panic on it (fuzzing) or collect it with its case id (the sweep).

use nalgebra::{DMatrix, Vector5};
use nsel::plan::{ImpulseSolution, Plan, PlanConfig, Strategy, control_matrix};
use nsel::{CartesianState, Error};

/// Relative tolerance of `B dv = de` in the equilibrated rows (the solvers accept de up to 1e-8
/// outside the range of B as reachable).
pub const CONSTRAINT_TOL: f64 = 1e-7;
/// Absolute slack of `B dv = de` and of the bound: numbers this small underflow or lose bits in
/// the equilibration (a de of 6e-322 m in a reads as no change at all; a cost of 2.6e-312 m/s
/// has 40 bits), which is harmless.
pub const UNDERFLOW: f64 = 1e-300;
/// Slack allowed in `lower_bound <= cost`, relative to the cost.
pub const BOUND_SLACK: f64 = 1e-12;

/// Checks an impulse solution of `B dv = de`: one finite burn per column triple, finite totals,
/// `lower_bound <= cost`, the constraint met in every row not in `sol.dropped`, and a dropped row
/// only where the change is within `negligible`.
pub fn check_solution(
    b: &DMatrix<f64>,
    de: &Vector5<f64>,
    negligible: &Vector5<f64>,
    sol: &ImpulseSolution,
) -> Result<(), String> {
    if sol.dv.len() * 3 != b.ncols() {
        return Err(format!("{} burns for {} columns", sol.dv.len(), b.ncols()));
    }
    let numbers = sol.dv.iter().flatten().chain(&sol.dual).chain([
        &sol.cost,
        &sol.lower_bound,
        &sol.constraint_residual,
    ]);
    if let Some(x) = numbers.into_iter().find(|x| !x.is_finite()) {
        return Err(format!("non-finite number {x} in {sol:?}"));
    }
    if sol.cost < 0.0 || sol.lower_bound > sol.cost * (1.0 + BOUND_SLACK) + UNDERFLOW {
        return Err(format!(
            "lower bound {:e} above cost {:e}",
            sol.lower_bound, sol.cost
        ));
    }
    // The solvers meet the constraint in B's equilibrated rows (each divided by its largest
    // entry), to a tolerance relative to the largest scaled change sigma (the velocity unit).
    let row_max: [f64; 5] = std::array::from_fn(|i| b.row(i).amax());
    let kept = || (0..5).filter(|&i| !sol.dropped.contains(i));
    let sigma = kept().map(|i| de[i].abs() / row_max[i]).fold(0.0, f64::max);
    for i in 0..5 {
        if sol.dropped.contains(i) && de[i].abs() > negligible[i] {
            return Err(format!("row {i} dropped with de = {:e}", de[i]));
        }
    }
    for i in kept() {
        // In the scaled units (B_ik / row_max, dv / sigma) the sum cannot overflow.
        let unit = if sigma > 0.0 { sigma } else { 1.0 };
        let sum: f64 = (0..b.ncols())
            .map(|k| b[(i, k)] / row_max[i] * (sol.dv[k / 3][k % 3] / unit))
            .sum();
        let want = de[i] / row_max[i] / unit;
        let allowed = if sigma > 0.0 { CONSTRAINT_TOL } else { 0.0 };
        if (sum - want).abs() > allowed + UNDERFLOW / (row_max[i] * unit) {
            return Err(format!(
                "row {i}: B dv = {:e}, de = {:e} (velocity unit {sigma:e}); status {}, \
                 residual {:e}, cost {:e}, lower bound {:e}, dropped {}",
                sum * row_max[i] * unit,
                de[i],
                sol.status,
                sol.constraint_residual,
                sol.cost,
                sol.lower_bound,
                sol.dropped
            ));
        }
    }
    Ok(())
}

/// Checks a plan against the configuration it was made with: one report per revolution, each
/// solve meeting [`check_solution`] for the B of the state its revolution started from, every
/// number finite, shooting orbits ending within the shooting tolerance.
pub fn check_plan(
    initial: &CartesianState,
    config: &PlanConfig,
    plan: &Plan,
) -> Result<(), String> {
    if plan.revolutions.len() != config.revolutions {
        return Err(format!(
            "{} revolutions reported, {} asked",
            plan.revolutions.len(),
            config.revolutions
        ));
    }
    let per_orbit = nsel::plan::burn_count(config.burn_spacing).map_err(|e| e.to_string())?;
    if plan.burns.len() != per_orbit * config.revolutions {
        return Err(format!("{} burns flown", plan.burns.len()));
    }
    let negligible = config.tolerance.rows();
    let mut start = *initial;
    for (k, r) in plan.revolutions.iter().enumerate() {
        let elements = start.to_nonsingular(config.mu).map_err(|e| e.to_string())?;
        let b = control_matrix(&elements, config.burn_spacing, config.mu)
            .map_err(|e| format!("revolution {k}: B: {e}"))?;
        let de = Vector5::from(r.commanded);
        check_solution(&b, &de, &negligible, &r.solution)
            .map_err(|e| format!("revolution {k}: {e}"))?;
        if let Some(x) = r
            .residual
            .iter()
            .chain(&r.commanded)
            .find(|x| !x.is_finite())
        {
            return Err(format!(
                "revolution {k}: non-finite residual or command {x}"
            ));
        }
        if config.strategy == Strategy::Shooting {
            let s = &config.shooting;
            let within = r.residual[0].abs() < s.tol_a
                && r.residual[1..].iter().all(|x| x.abs() < s.tol_elements);
            if !within {
                return Err(format!(
                    "revolution {k}: shooting ended at {:?}",
                    r.residual
                ));
            }
        }
        let last = &plan.burns[(k + 1) * per_orbit - 1];
        start = last.state_after();
    }
    let f = &plan.final_elements;
    let totals = [plan.total_dv(), plan.total_lower_bound(), plan.final_time];
    let finals = [f.a, f.xi, f.eta, f.zeta, f.psi, f.lambda];
    let errors = plan.final_error_nonsingular();
    if let Some(x) = totals
        .iter()
        .chain(&finals)
        .chain(&errors)
        .find(|x| !x.is_finite())
    {
        return Err(format!("non-finite total or final element {x}"));
    }
    if plan.final_error().is_err() {
        return Err("final classical errors not computable".into());
    }
    Ok(())
}

/// Whether an error is one [`nsel::plan::plan`] may return (not [`Error::Interrupted`], which
/// needs an observer, nor a parse error), and it displays.
pub fn is_plan_error(e: &Error) -> bool {
    let shown = e.to_string();
    !shown.is_empty()
        && matches!(
            e,
            Error::NonFinite { .. }
                | Error::OutOfDomain { .. }
                | Error::NonFiniteResult { .. }
                | Error::DegenerateState { .. }
                | Error::Singular { .. }
                | Error::Dimension { .. }
                | Error::BurnSpacing { .. }
                | Error::Revolutions { .. }
                | Error::TooManyBurns { .. }
                | Error::Infeasible { .. }
                | Error::Unreachable { .. }
                | Error::ShootingNotConverged { .. }
                | Error::Escaped { .. }
                | Error::SubSurface { .. }
                | Error::Solver { .. }
                | Error::SolverSetup { .. }
        )
}
