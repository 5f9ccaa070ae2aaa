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
