//! Regression tests of the hostile-testing defects (issue 17): each names the defect it guards.
mod common;

use common::*;
use nalgebra::Vector5;
use nsel::plan::clarabel_backend::{ClarabelOptions, solve_clarabel};
use nsel::plan::examples::paper_example;
use nsel::plan::{
    ImpulseProblem, PlanConfig, RowSet, ShootingOptions, SolverKind, Strategy, TargetElements,
    control_matrix, plan, solve_impulses,
};
use nsel::{CartesianState, ClassicalElements, Error};

fn geo(a_km: f64, e: f64, i_deg: f64) -> CartesianState {
    let c = ClassicalElements::new(a_km * 1e3, e, i_deg * DEG, 0.0, 0.0, 0.0).unwrap();
    CartesianState::from_classical(&c, MU).unwrap()
}

fn geo_target() -> TargetElements {
    TargetElements::from_classical(42_164.17e3, 0.0, 0.0, 0.0, 0.0).unwrap()
}

/// Defect 1: burns at 180 and 360 deg with raan = 0 cannot move zeta (its row of B is sin(lambda)
/// round-off). It used to be scaled into a constraint and cost 40.3 m/s with a "certificate"; now
/// the row is dropped (zeta needs no change) and the plan costs what 90 deg spacing does.
#[test]
fn round_off_row_is_dropped_not_scaled_into_a_constraint() {
    let initial = geo(42_166.0, 4e-4, 0.05);
    let mut costs = Vec::new();
    for spacing in [180.0, 90.0] {
        for solver in [SolverKind::Structured, SolverKind::Clarabel] {
            let config = PlanConfig::new(spacing * DEG, 3).with_solver(solver);
            let p = plan(&initial, &geo_target(), &config).unwrap();
            assert!(p.converged(), "{spacing} deg {solver}");
            for r in &p.revolutions {
                let expected = if spacing == 180.0 {
                    RowSet::EMPTY.with(3)
                } else {
                    RowSet::EMPTY
                };
                assert_eq!(r.solution.dropped, expected, "{spacing} deg {solver}");
                assert!(r.solution.relative_gap() <= 1e-9);
            }
            costs.push(p.total_dv());
        }
    }
    // 2.754 m/s either way (the 90 deg figure), never tens of m/s.
    for c in &costs {
        assert!((c - 2.754).abs() < 2e-3, "{costs:?}");
    }
    assert!((costs[0] - costs[1]).abs() <= 1e-8 * costs[0]);
}

/// Defect 1, direct: a zeta change from burns that cannot make one is `Unreachable` (naming zeta)
/// for both back ends, never 1e14 m/s burns.
#[test]
fn change_in_an_immovable_row_is_unreachable() {
    let n = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0)
        .unwrap()
        .to_nonsingular()
        .unwrap();
    let b = control_matrix(&n, std::f64::consts::PI, MU).unwrap();
    let de = Vector5::new(0.0, 0.0, 0.0, 1e-6, 0.0);
    for solver in [SolverKind::Structured, SolverKind::Clarabel] {
        match solve_impulses(&b, de.as_slice(), solver) {
            Err(Error::Unreachable { elements }) => {
                assert_eq!(elements.to_string(), "zeta");
            }
            other => panic!("{solver}: {other:?}"),
        }
    }
    // Example 3 at 180 deg: a real zeta change, an infeasible answer (not an escaped orbit).
    let s = paper_example(3).unwrap();
    let initial = CartesianState::from_classical(&s.initial, MU).unwrap();
    let err = plan(
        &initial,
        &s.target_elements().unwrap(),
        &PlanConfig::new(180.0 * DEG, 3),
    )
    .unwrap_err();
    assert!(matches!(err, Error::Unreachable { .. }), "{err:?}: {err}");
    assert!(err.to_string().contains("cannot change zeta"), "{err}");
    // The same row with an exactly zero change is simply left out.
    let sol = solve_impulses(
        &b,
        Vector5::new(10.0, 0.0, 0.0, 0.0, 0.0).as_slice(),
        SolverKind::Structured,
    )
    .unwrap();
    assert!(sol.dropped.contains(3) && sol.cost > 0.0);
}

/// Defect 2: shooting with the structured solver on degenerate optima (equal tangential burns
/// round a circular orbit) hopped between optimal splits and stalled at 1e-11; it now centres on
/// the whole optimal face and converges as the reference does.
#[test]
fn shooting_converges_on_degenerate_optima() {
    let initial = geo(42_164.0, 0.0, 0.0);
    for (da_km, spacing) in [(1.0, 60.0), (29.0, 60.0), (10.0, 10.0)] {
        let target =
            TargetElements::from_classical(42_164e3 + da_km * 1e3, 0.0, 0.0, 0.0, 0.0).unwrap();
        let mut costs = Vec::new();
        for solver in [SolverKind::Structured, SolverKind::Clarabel] {
            let config = PlanConfig::new(spacing * DEG, 1)
                .with_strategy(Strategy::Shooting)
                .with_solver(solver);
            let p = plan(&initial, &target, &config)
                .unwrap_or_else(|e| panic!("{da_km} km, {spacing} deg, {solver}: {e}"));
            assert!(p.revolutions[0].shooting_iterations <= 6, "{solver}");
            costs.push(p.total_dv());
        }
        assert!((costs[0] - costs[1]).abs() <= 1e-8 * costs[1], "{costs:?}");
    }
}

/// Defect 2, message: a shooting run stopped near its tolerance says so, and does not blame the
/// size of the change.
#[test]
fn shooting_failure_message_tells_stall_from_large_change() {
    let initial = geo(42_164.0, 0.0, 0.0);
    let target = TargetElements::from_classical(42_165e3, 0.0, 0.0, 0.0, 0.0).unwrap();
    let mut config = PlanConfig::new(60.0 * DEG, 1).with_strategy(Strategy::Shooting);
    // A tolerance below the round-off of the flown orbit (its e is ~1e-15): the iteration stalls.
    config.shooting = ShootingOptions {
        max_iterations: 12,
        tol_a: 1e-13,
        tol_elements: 1e-17,
    };
    let err = plan(&initial, &target, &config).unwrap_err().to_string();
    assert!(err.contains("did not converge in 12 iterations"), "{err}");
    assert!(err.contains("stalled at the round-off"), "{err}");
    config.shooting = ShootingOptions {
        max_iterations: 1,
        ..ShootingOptions::default()
    };
    let err = plan(&initial, &target, &config).unwrap_err().to_string();
    assert!(err.contains("still converging"), "{err}");
}

/// Defect 4: a 90 deg plane change in one orbit of 10 deg burns makes the flown orbit hyperbolic:
/// a typed error naming the revolution, not "bad data".
#[test]
fn hyperbolic_execution_is_its_own_error() {
    let initial = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let target =
        TargetElements::from_classical_change(&initial, [0.0, 0.0, 90.0 * DEG, 0.0, 0.0]).unwrap();
    let state = CartesianState::from_classical(&initial, MU).unwrap();
    let err = plan(&state, &target, &PlanConfig::new(10.0 * DEG, 3)).unwrap_err();
    assert_eq!(err, Error::Escaped { revolution: 0 });
    assert!(err.to_string().contains("elliptic regime in revolution 0"));
}

/// Defect 4: a feedback plan that ends far from its target says so (`converged` is false).
#[test]
fn unconverged_feedback_is_reported() {
    let initial = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let target =
        TargetElements::from_classical_change(&initial, [-30_000e3, 0.0, 0.0, 0.0, 0.0]).unwrap();
    let state = CartesianState::from_classical(&initial, MU).unwrap();
    let p = plan(&state, &target, &PlanConfig::new(10.0 * DEG, 3)).unwrap();
    assert!(!p.converged());
    assert!(p.final_error_nonsingular()[0].abs() > 1e5);
    // Example 3 does converge.
    let p = run_paper_example(3, None, Strategy::Feedback);
    assert!(p.converged());
}

/// Defect 4: orbits whose perigee is below the Earth's radius are rejected, for the initial orbit,
/// the target and the flown trajectory; `min_radius` overrides the radius.
#[test]
fn sub_surface_orbits_are_rejected() {
    let config = PlanConfig::new(30.0 * DEG, 1);
    let low = ClassicalElements::new(7_000e3, 0.2, 0.1, 0.0, 0.0, 0.0).unwrap();
    let ok = ClassicalElements::new(8_000e3, 0.01, 0.1, 0.0, 0.0, 0.0).unwrap();
    let state = |c: &ClassicalElements| CartesianState::from_classical(c, MU).unwrap();
    let target = |c: &ClassicalElements| {
        TargetElements::from_classical(c.a, c.e, c.i, c.raan, c.argp).unwrap()
    };
    let what = |e: Error| match e {
        Error::SubSurface {
            what, revolution, ..
        } => (what, revolution),
        other => panic!("{other:?}"),
    };
    assert_eq!(
        what(plan(&state(&low), &target(&ok), &config).unwrap_err()),
        ("initial orbit", None)
    );
    assert_eq!(
        what(plan(&state(&ok), &target(&low), &config).unwrap_err()),
        ("target orbit", None)
    );
    // Lowering the limit lets the same plan through.
    let lower = PlanConfig {
        min_radius: 5_000e3,
        ..config
    };
    assert!(plan(&state(&ok), &target(&low), &lower).is_ok());
    // A flown orbit: the perigee of the orbits between burns dips below both ends' perigees
    // (burns every 120 deg move e and a in steps); a limit between the two is hit in flight.
    let start = ClassicalElements::new(8_000e3, 0.0, 0.1, 0.0, 0.0, 90.0 * DEG).unwrap();
    let goal = ClassicalElements::new(8_000e3, 0.05, 0.1, 0.0, 0.0, 0.0).unwrap();
    let free = PlanConfig {
        min_radius: 0.0,
        ..PlanConfig::new(120.0 * DEG, 1)
    };
    let p = plan(&state(&start), &target(&goal), &free).unwrap();
    let perigee = |s: &CartesianState| {
        let n = s.to_nonsingular(MU).unwrap();
        n.a * (1.0 - n.xi.hypot(n.eta))
    };
    let lowest = p
        .burns
        .iter()
        .map(|b| perigee(&b.state_after()))
        .fold(f64::INFINITY, f64::min);
    let ends = perigee(&state(&start)).min(goal.a * (1.0 - goal.e));
    assert!(lowest < ends - 1.0, "{lowest} vs {ends}");
    let limited = PlanConfig {
        min_radius: 0.5 * (lowest + ends),
        ..free
    };
    assert_eq!(
        what(plan(&state(&start), &target(&goal), &limited).unwrap_err()),
        ("flown orbit", Some(0))
    );
}

/// Defect 7: orbits of large a with many burns ended `AlmostSolved` in Clarabel without
/// refinement; the retry with refinement (or the certificate check) now gives a certified plan.
#[test]
fn clarabel_almost_solved_is_retried_and_certified() {
    let c = ClassicalElements::new(60_810e3, 8e-4, 0.0, 20.0 * DEG, 30.0 * DEG, 0.0).unwrap();
    let target = TargetElements::from_classical(60_522e3, 0.0, 0.0, 20.0 * DEG, 0.0).unwrap();
    let state = CartesianState::from_classical(&c, MU).unwrap();
    let config = PlanConfig::new(5.0 * DEG, 3).with_solver(SolverKind::Clarabel);
    let p = plan(&state, &target, &config).unwrap();
    let structured = plan(&state, &target, &PlanConfig::new(5.0 * DEG, 3)).unwrap();
    for (a, b) in p.revolutions.iter().zip(&structured.revolutions).take(1) {
        assert!((a.cost() - b.cost()).abs() <= 1e-8 * b.cost());
        assert!(a.solution.relative_gap() <= 1e-8);
    }
    assert!(p.converged() && structured.converged());
    // The same first orbit, solved directly: no "almost_solved" error escapes.
    let n = c.to_nonsingular().unwrap();
    let b = control_matrix(&n, 5.0 * DEG, MU).unwrap();
    let problem = ImpulseProblem::new(&b, &target.error_from(&n)).unwrap();
    let s = solve_clarabel(&problem, &ClarabelOptions::default()).unwrap();
    assert!(s.relative_gap() <= 1e-8);
}

/// Defect 8: a burn cap reached in one revolution is about the spacing; errors carry both figures.
#[test]
fn burn_cap_error_carries_the_burns_per_orbit() {
    let err = PlanConfig::new(0.001 * DEG, 1).validate().unwrap_err();
    assert!(matches!(
        err,
        Error::TooManyBurns {
            per_orbit: 360_000,
            ..
        }
    ));
    // Huge numbers print in exponent form, not with hundreds of digits.
    let err = PlanConfig {
        mu: 1e300,
        ..PlanConfig::new(DEG, 1)
    };
    assert!(err.validate().is_ok());
    let msg = Error::OutOfDomain {
        field: "x",
        value: 1e300,
        expected: "small",
    }
    .to_string();
    assert!(msg.contains("1e300") && msg.len() < 40, "{msg}");
}
