//! One-orbit shooting on the exact trajectory (Examples 1-3 with one revolution).
mod common;

use common::*;
use nsel::plan::examples::paper_example;
use nsel::plan::{Plan, PlanConfig, ShootingOptions, Strategy, plan};
use nsel::{CartesianState, Error};

fn shoot(k: u32) -> Plan {
    run_paper_example(k, Some(1), Strategy::Shooting)
}

fn feedback_total(k: u32) -> f64 {
    run_paper_example(k, None, Strategy::Feedback).total_dv()
}

/// nsel's one-orbit figures, m/s.
const SHOOTING_TOTALS: [f64; 3] = [0.053_657_684_162, 15.354_441_381_690, 16.765_055_164_237];

#[test]
fn one_orbit_reaches_the_target() {
    for k in 1..=3 {
        let p = shoot(k);
        assert_eq!(p.revolutions.len(), 1);
        let r = &p.revolutions[0];
        assert!(
            (2..=8).contains(&r.shooting_iterations),
            "example {k}: {} iterations",
            r.shooting_iterations
        );
        let ns = p.final_error_nonsingular();
        assert!(ns[0].abs() < 1e-3, "example {k}: da = {}", ns[0]);
        assert!(
            ns[1..].iter().all(|x| x.abs() < 1e-12),
            "example {k}: {ns:?}"
        );
        let e = p.final_error().unwrap();
        assert!(e.e.abs() < 1e-12 && e.i.abs() < 1e-12, "example {k}: {e:?}");
        assert_eq!(r.residual, p.final_error_nonsingular().map(|x| -x));
        // The certificate of the final iteration.
        assert!(r.solution.relative_gap() <= 1e-6 && r.lower_bound() > 0.0);
        let total = p.total_dv();
        assert!(
            (total - SHOOTING_TOTALS[(k - 1) as usize]).abs() <= 1e-8 * total,
            "example {k}: {total:.12}"
        );
    }
}

#[test]
fn shooting_beats_three_orbits_of_feedback() {
    // Example 2 against the exact two-impulse coplanar transfer (the physical minimum).
    let ex2 = shoot(2).total_dv();
    assert!((ex2 - 15.3544).abs() <= 5e-4 * 15.3544, "{ex2}");
    assert!(shoot(3).total_dv() < feedback_total(3));
    assert!(ex2 < feedback_total(2));
}

#[test]
fn non_convergence_is_a_typed_error() {
    let s = paper_example(3).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU).unwrap();
    let mut cfg = PlanConfig::new(s.burn_spacing, 1).with_strategy(Strategy::Shooting);
    cfg.shooting = ShootingOptions {
        max_iterations: 1,
        ..ShootingOptions::default()
    };
    match plan(&init, &s.target_elements().unwrap(), &cfg) {
        Err(Error::ShootingNotConverged {
            iterations: 1,
            residual_a_m,
            ..
        }) => assert!(residual_a_m > 1.0),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_warm_start_from_a_converged_plan_reaches_the_target_in_one_flight() {
    // Example 2, the coplanar transfer: five flights from a cold start.
    use core::ops::ControlFlow;
    use nsel::plan::{RevolutionReport, TwoBody, plan_with, plan_with_warm_start};
    fn go(_: &RevolutionReport) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    let s = paper_example(2).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU).unwrap();
    let target = s.target_elements().unwrap();
    let cfg = PlanConfig::new(s.burn_spacing, 1).with_strategy(Strategy::Shooting);
    let dynamics = TwoBody { mu: cfg.mu };
    let cold = plan_with(&init, &target, &cfg, &dynamics, &mut go).unwrap();
    // Zero is the cold start, bit for bit.
    let zero = plan_with_warm_start(&init, &target, &cfg, &dynamics, [0.0; 6], &mut go).unwrap();
    assert_eq!(zero.burns, cold.burns);
    // The converged command minus the first error: what the orbit adds to the linear map.
    let first_error = target.error_from(&init.to_nonsingular(MU).unwrap());
    let learned = nalgebra::Vector5::from(cold.revolutions[0].commanded) - first_error;
    let learned = [
        learned[0], learned[1], learned[2], learned[3], learned[4], 0.0,
    ];
    let warm = plan_with_warm_start(&init, &target, &cfg, &dynamics, learned, &mut go).unwrap();
    assert_eq!(cold.revolutions[0].shooting_iterations, 5);
    assert_eq!(warm.revolutions[0].shooting_iterations, 1);
    assert!((warm.total_dv() - cold.total_dv()).abs() <= 1e-9 * cold.total_dv());
}
