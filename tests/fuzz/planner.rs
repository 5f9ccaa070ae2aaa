//! Target 4: `plan(initial, target, config)` on arbitrary elements and settings, with few burns
//! and revolutions so that one execution is fast.

use std::f64::consts::{PI, TAU};

use nsel::plan::{
    PlanConfig, ShootingOptions, SolverKind, Strategy, TargetElements, TargetTolerance, plan,
};
use nsel::{CartesianState, ClassicalElements, MU_EARTH};

use crate::budget::{CI_TIME, Counter};
use crate::bytes::Bytes;
use crate::common::invariants::{check_plan, is_plan_error};

/// Classical elements, mostly physical (a from 6000 to 100000 km, any e below 1, any angle).
fn classical(b: &mut Bytes) -> ClassicalElements {
    ClassicalElements {
        a: b.float_or(|b| 10f64.powf(b.range(6.78, 8.0))),
        e: b.float_or(|b| {
            if b.byte() < 128 {
                b.range(0.0, 0.05)
            } else {
                b.range(0.0, 1.0)
            }
        }),
        i: b.float_or(|b| b.range(0.0, PI)),
        raan: b.float_or(|b| b.range(-TAU, TAU)),
        argp: b.float_or(|b| b.range(-TAU, TAU)),
        f: b.float_or(|b| b.range(-TAU, TAU)),
    }
}

/// The settings: spacing 360/N deg with N 1..=12 (or arbitrary), 0 to 3 revolutions (or
/// arbitrary), either strategy and solver, tolerances and limits mostly near their defaults.
fn config(b: &mut Bytes) -> PlanConfig {
    let spacing = b.float_or(|b| TAU / (1 + b.below(12)) as f64);
    let revolutions = match b.below(16) {
        0 => b.u64() as usize,
        k => k % 4,
    };
    let mut config = PlanConfig::new(spacing, revolutions)
        .with_strategy(Strategy::ALL[b.below(2)])
        .with_solver([SolverKind::Structured, SolverKind::Clarabel][b.below(2)]);
    if b.byte() < 32 {
        config.mu = b.float_or(|_| MU_EARTH);
        config.history_step = b.any_float();
        config.min_radius = b.float_or(|b| b.range(0.0, 7e6));
    }
    if b.byte() < 64 {
        config.shooting = ShootingOptions {
            max_iterations: b.below(32),
            tol_a: b.float_or(|b| b.range(0.0, 1e-2)),
            tol_elements: b.float_or(|b| b.range(0.0, 1e-10)),
        };
        config.tolerance = TargetTolerance {
            a: b.float_or(|b| b.range(0.0, 10.0)),
            elements: b.float_or(|b| b.range(0.0, 1e-8)),
        };
    }
    config
}

/// Arbitrary initial state, target and settings: an Ok plan meets every invariant of
/// [`check_plan`]; an error is a planner error.
#[test]
fn plan_arbitrary() {
    static COUNT: Counter = Counter::new("plan_arbitrary");
    bolero::check!()
        .with_test_time(CI_TIME)
        .for_each(|input: &[u8]| {
            COUNT.run(|| {
                let mut b = Bytes::new(input);
                let start = classical(&mut b);
                let initial = match b.below(8) {
                    0 => CartesianState {
                        r: std::array::from_fn(|_| b.any_float()).into(),
                        v: std::array::from_fn(|_| b.any_float()).into(),
                    },
                    _ => match CartesianState::from_classical(&start, MU_EARTH) {
                        Ok(s) => s,
                        Err(e) => return assert!(is_plan_error(&e), "{e:?}"),
                    },
                };
                let target = match b.below(2) {
                    0 => {
                        let c = classical(&mut b);
                        TargetElements::from_classical(c.a, c.e, c.i, c.raan, c.argp)
                    }
                    _ => {
                        let scale = 10f64.powi(b.below(8) as i32 - 6);
                        let change = [
                            b.float_or(|b| b.range(-1e7, 1e7) * scale),
                            b.float_or(|b| b.range(-0.5, 0.5) * scale),
                            b.float_or(|b| b.range(-PI, PI) * scale),
                            b.float_or(|b| b.range(-PI, PI) * scale),
                            b.float_or(|b| b.range(-PI, PI) * scale),
                        ];
                        TargetElements::from_classical_change(&start, change)
                    }
                };
                let target = match target {
                    Ok(t) => t,
                    Err(e) => return assert!(is_plan_error(&e), "{e:?}"),
                };
                let config = config(&mut b);
                match plan(&initial, &target, &config) {
                    Ok(p) => {
                        if let Err(broken) = check_plan(&initial, &config, &p) {
                            panic!("{broken}\n{initial:?}\n{target:?}\n{config:?}");
                        }
                    }
                    Err(e) => assert!(is_plan_error(&e), "{e:?}"),
                }
            })
        });
    COUNT.report();
}
