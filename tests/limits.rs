//! Operational limits (issue #15): the per-burn cap, allowed axes, per-axis caps and burn windows,
//! on both back ends, with their certificates; infeasibility under the limits with a dual ray and
//! the smallest feasible cap; the limits in the feedback and shooting loops.
mod common;

use common::*;
use nalgebra::{DMatrix, Vector5};
use nsel::plan::examples::paper_example;
use nsel::plan::limits::{Axes, LimitedProblem, Limits, Windows, min_feasible_cap};
use nsel::plan::{
    ImpulseProblem, ImpulseSolution, PlanConfig, SolverKind, SolverOptions, Strategy, burn_longitudes,
    control_matrix, plan, solve,
};
use nsel::{Error, LimitEvidence};

/// Example `k`'s first orbit: B, de and the burn longitudes.
fn first_orbit(k: u32) -> (DMatrix<f64>, Vector5<f64>, Vec<f64>) {
    let s = paper_example(k).unwrap();
    let n0 = s.initial.to_nonsingular().unwrap();
    let b = control_matrix(&n0, s.burn_spacing, MU).unwrap();
    let de = s.target_elements().unwrap().error_from(&n0);
    let longitudes = burn_longitudes(n0.lambda, s.burn_spacing).unwrap();
    (b, de, longitudes)
}

fn limited(limits: &Limits, k: u32) -> (LimitedProblem, DMatrix<f64>, Vector5<f64>, Vec<bool>) {
    let (b, de, longitudes) = first_orbit(k);
    let open = limits.open_slots(&longitudes);
    let p = LimitedProblem::new(&b, &de, &Vector5::zeros(), limits, Some(&open)).unwrap();
    (p, b, de, open)
}

fn solve_with(p: &LimitedProblem, kind: SolverKind) -> nsel::Result<ImpulseSolution> {
    p.solve(&SolverOptions::new(kind), None)
}

fn cap(u: f64) -> Limits {
    Limits {
        max_dv_per_burn: Some(u),
        ..Limits::NONE
    }
}

fn axes_tn() -> Limits {
    Limits {
        axes: Axes::parse("tn").unwrap(),
        ..Limits::NONE
    }
}

fn window_0_180() -> Limits {
    Limits {
        windows: Windows::from_deg(&[[0.0, 180.0]]).unwrap(),
        ..Limits::NONE
    }
}

/// `||B dv - de||` relative, in the row-equilibrated sense of the solution's own residual.
fn misses(b: &DMatrix<f64>, de: &Vector5<f64>, s: &ImpulseSolution) -> f64 {
    let dv: Vec<f64> = s.dv.iter().flatten().copied().collect();
    let made = b * nalgebra::DVector::from_vec(dv);
    (0..5)
        .map(|i| {
            let scale = b.row(i).amax();
            ((made[i] - de[i]) / scale).abs() / (de[i] / scale).abs().max(1e-300)
        })
        .fold(0.0, f64::max)
}

#[test]
fn example3_first_orbit_under_each_limit_agrees_and_is_certified() {
    for (name, limits) in [("cap 0.5", cap(0.5)), ("axes tn", axes_tn()), ("window 0-180", window_0_180())] {
        let (p, b, de, open) = limited(&limits, 3);
        let s = solve_with(&p, SolverKind::Structured).unwrap();
        let c = solve_with(&p, SolverKind::Clarabel).unwrap();
        let unlimited = solve(&ImpulseProblem::new(&b, &de).unwrap(), &SolverOptions::default(), None).unwrap();
        println!(
            "{name}: structured {:.12} (gap {:.2e}) clarabel {:.12} (gap {:.2e}) unlimited {:.6} viol {:.2e} {:.2e} resid {:.2e}",
            s.cost,
            s.relative_gap(),
            c.cost,
            c.relative_gap(),
            unlimited.cost,
            limits.violation(&s.dv, &open),
            limits.violation(&c.dv, &open),
            s.constraint_residual
        );
        assert!((s.cost - c.cost).abs() <= 1e-8 * c.cost, "{name}: back ends disagree");
        assert!(s.relative_gap() <= 1e-9 && s.relative_gap() >= -1e-12, "{name}: gap");
        assert!(c.relative_gap() <= 1e-9, "{name}: clarabel gap");
        assert!(limits.violation(&s.dv, &open) <= 1e-9, "{name}: structured violates");
        assert!(limits.violation(&c.dv, &open) <= 1e-9, "{name}: clarabel violates");
        assert!(s.constraint_residual <= 1e-9);
        let _ = misses(&b, &de, &s);
        // A limit binds: the cost rises above the unlimited optimum.
        assert!(s.cost > unlimited.cost * (1.0 + 1e-6), "{name}: does not bind");
    }
}
