//! The execution seam: `plan` is `plan_with(TwoBody)`, bit for bit, and a failing model's error
//! comes back as a typed error, not a panic.

use core::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};

use nsel_core::plan::examples::paper_example;
use nsel_core::plan::{Dynamics, PlanConfig, Strategy, TargetElements, TwoBody, plan, plan_with};
use nsel_core::{CartesianState, Error, Result};

/// A two-body model that fails on its second coast.
struct Failing(AtomicUsize);

impl Dynamics for Failing {
    fn name(&self) -> &'static str {
        "failing"
    }
    fn coast_to_true_longitude(
        &self,
        state: &CartesianState,
        t: f64,
        lambda_start: f64,
        lambda_target: f64,
    ) -> Result<(f64, CartesianState)> {
        if self.0.fetch_add(1, Ordering::Relaxed) >= 1 {
            return Err(Error::Dynamics {
                model: "failing",
                message: "event not found".into(),
            });
        }
        TwoBody {
            mu: nsel_core::MU_EARTH,
        }
        .coast_to_true_longitude(state, t, lambda_start, lambda_target)
    }
}

fn example1() -> (CartesianState, TargetElements, PlanConfig) {
    let ex = paper_example(1).unwrap();
    let config = PlanConfig::new(ex.burn_spacing, ex.revolutions);
    let initial = CartesianState::from_classical(&ex.initial, config.mu).unwrap();
    (initial, ex.target_elements().unwrap(), config)
}

#[test]
fn plan_is_plan_with_two_body_bit_for_bit() {
    let (initial, target, config) = example1();
    for strategy in Strategy::ALL {
        let config = config.with_strategy(strategy);
        let a = plan(&initial, &target, &config).unwrap();
        let b = plan_with(
            &initial,
            &target,
            &config,
            &TwoBody { mu: config.mu },
            &mut |_| ControlFlow::Continue(()),
        )
        .unwrap();
        assert_eq!(a, b);
    }
}

#[test]
fn a_failing_model_returns_its_error() {
    let (initial, target, config) = example1();
    let failing = Failing(AtomicUsize::new(0));
    let err = plan_with(&initial, &target, &config, &failing, &mut |_| {
        ControlFlow::Continue(())
    })
    .unwrap_err();
    assert!(
        matches!(
            err,
            Error::Dynamics {
                model: "failing",
                ..
            }
        ),
        "{err}"
    );
}
