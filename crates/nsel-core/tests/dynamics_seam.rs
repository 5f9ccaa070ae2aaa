//! The execution seam: `plan` is `plan_with(TwoBody)`, bit for bit, a failing model's error
//! comes back as a typed error, not a panic, and two-body motion carried across the slots of a
//! coast is coasting from slot to slot, to round-off.

use core::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};

use nsel_core::plan::examples::paper_example;
use nsel_core::plan::{
    Dynamics, PlanConfig, Strategy, TargetElements, TwoBody, burn_longitudes, plan, plan_with,
};
use nsel_core::{CartesianState, Error, Result};

/// Two-body motion through the default coast (from slot to slot) that fails after its first
/// `.1` coasts.
struct Failing(AtomicUsize, usize);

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
        if self.0.fetch_add(1, Ordering::Relaxed) >= self.1 {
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
    let failing = Failing(AtomicUsize::new(0), 1);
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

#[test]
fn two_body_carries_the_orbit_across_the_slots_to_round_off() {
    let (initial, target, config) = example1();
    let two_body = TwoBody { mu: config.mu };
    let slot_to_slot = Failing(AtomicUsize::new(0), usize::MAX);
    let lambda0 = initial.to_nonsingular(config.mu).unwrap().lambda;
    let lambdas = burn_longitudes(lambda0, 5f64.to_radians()).unwrap();
    let visits = |model: &dyn Dynamics, stop: usize| {
        let mut out = Vec::new();
        model
            .coast_through_true_longitudes(&initial, 0.0, lambda0, &lambdas, &mut |t, s| {
                out.push((t, *s));
                Ok(if out.len() == stop {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                })
            })
            .unwrap();
        out
    };
    let carried = visits(&two_body, 0);
    let chained = visits(&slot_to_slot, 0);
    assert_eq!(carried.len(), lambdas.len());
    assert_eq!(chained.len(), lambdas.len());
    // The first step is the same coast; the later ones differ by the round-off of converting the
    // state back to elements at each slot.
    assert_eq!(carried[0], chained[0]);
    for ((t, a), (u, b)) in carried.iter().zip(&chained) {
        assert!((t - u).abs() < 1e-9 * t, "{t} s against {u} s");
        assert!((a.r - b.r).norm() < 1e-6, "{} m", (a.r - b.r).norm());
    }
    // A visit that breaks ends the coast.
    assert_eq!(visits(&two_body, 3).len(), 3);
    // The plan reports the same slots either way, at the same times and states to round-off.
    let a = plan(&initial, &target, &config).unwrap();
    let b = plan_with(&initial, &target, &config, &slot_to_slot, &mut |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(a.burns.len(), b.burns.len());
    for (x, y) in a.burns.iter().zip(&b.burns) {
        assert_eq!(
            (x.revolution, x.index, x.longitude),
            (y.revolution, y.index, y.longitude)
        );
        assert!((x.t - y.t).abs() < 1e-6, "{} s", x.t - y.t);
        let apart = (x.state_before.r - y.state_before.r).norm();
        assert!(apart < 1e-3, "{apart} m");
    }
    assert!((a.total_dv() - b.total_dv()).abs() < 1e-9 * a.total_dv());
}
