//! Example 3 flown through the perturbed model (8x8 gravity, Sun, Moon; SRP off) from
//! 2027-01-01 UTC: shooting iterates on the flown, perturbed trajectory and reaches the target
//! in one orbit; feedback removes each orbit's error in the next, and the last orbit's
//! perturbation remains. Prints the figures (`cargo test -- --nocapture`).

use std::path::Path;

use nsel_core::plan::{Plan, TwoBody};
use nsel_scenario::flown::{self, Replay, coasts};
use nsel_scenario::{Model, Scenario};
use nsel_sim::propagator::NoHandler;

/// Example 3's two-body shooting cost, m/s (1 orbit).
const TWO_BODY_SHOOTING_COST: f64 = 16.765;

fn example3(strategy: &str, revolutions: usize, model: &str) -> Scenario {
    let dynamics = if model == "perturbed" {
        "[dynamics]\nmodel = \"perturbed\"\nsrp = false"
    } else {
        ""
    };
    let text = format!(
        r#"
name = "example-3-{model}"
epoch = "2027-01-01T00:00:00 UTC"
mu_km3_s2 = 398600.4418
[initial]
a_km = 42164.0
e = 0.2
i_deg = 10.0
raan_deg = 0.0
argp_deg = 0.0
f_deg = 0.0
[target]
a_km = 42164.1
e = 0.21
i_deg = 10.1
raan_deg = 0.1
argp_deg = 0.1
[plan]
burn_spacing_deg = 5.0
revolutions = {revolutions}
strategy = "{strategy}"
{dynamics}
"#
    );
    Scenario::parse(&text, false, Path::new("example3.toml")).unwrap()
}

fn print(label: &str, plan: &Plan) {
    let err = plan.final_error().unwrap();
    println!(
        "{label}: cost {:.6} m/s, final da {:.3e} m, de {:.3e}, di {:.3e} deg, draan {:.3e} deg, dargp {:.3e} deg; per-orbit |residual a| {:?} m",
        plan.total_dv(),
        err.a,
        err.e,
        err.i.to_degrees(),
        err.raan.to_degrees(),
        err.argp.to_degrees(),
        plan.revolutions
            .iter()
            .map(|r| r.residual[0].abs())
            .collect::<Vec<_>>()
    );
}

#[test]
fn perturbed_example3_shooting_reaches_target_in_one_orbit() {
    let scenario = example3("shooting", 1, "perturbed");
    assert_eq!(scenario.dynamics.model, Model::Perturbed);
    let plan = scenario.plan().unwrap();
    print("perturbed shooting", &plan);
    let two_body = example3("shooting", 1, "two-body").plan().unwrap();
    print("two-body shooting", &two_body);
    let err = plan.final_error().unwrap();
    assert!(err.a.abs() < 1.0, "da = {} m", err.a);
    for (name, angle) in [("i", err.i), ("raan", err.raan), ("argp", err.argp)] {
        assert!(
            angle.to_degrees().abs() < 1e-6,
            "d{name} = {} deg",
            angle.to_degrees()
        );
    }
    assert!(err.e.abs() < 1e-8, "de = {}", err.e);
    assert!((two_body.total_dv() - TWO_BODY_SHOOTING_COST).abs() < 1e-3);
    let difference = plan.total_dv() - two_body.total_dv();
    println!("perturbed - two-body shooting cost: {difference:.6} m/s");
    assert!(difference.abs() < 0.05 * two_body.total_dv());
    // The flight differs from two-body: the perturbed burns are not the Kepler ones (the slots
    // that do not fire are exactly zero in both).
    let largest = |p: &Plan| {
        p.burns
            .iter()
            .map(|b| b.dv_local)
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap()
    };
    assert!(largest(&plan).norm() > 1.0);
    assert_ne!(largest(&plan), largest(&two_body));
}

#[test]
fn perturbed_example3_feedback_reports_its_final_errors() {
    let plan = example3("feedback", 3, "perturbed").plan().unwrap();
    print("perturbed feedback", &plan);
    print(
        "two-body feedback",
        &example3("feedback", 3, "two-body").plan().unwrap(),
    );
    let err = plan.final_error().unwrap();
    for x in [err.a, err.e, err.i, err.raan, err.argp] {
        assert!(x.is_finite());
    }
    // Orbit 0 leaves the frozen-element model's residual (km in a); orbits 1 and 2 leave about
    // one orbit's perturbation (J2 turns Example 3's e = 0.2 eccentricity vector by ~1e-4 a
    // day), which feedback cannot anticipate: it stays, orbit after orbit.
    let first = plan.revolutions[0].residual;
    let second = plan.revolutions[1].residual;
    let last = plan.revolutions[2].residual;
    assert!(
        last[0].abs() < 0.1 * first[0].abs(),
        "{first:?} -> {last:?}"
    );
    let amax = |r: &[f64; 5]| r[1..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(amax(&last) < amax(&first), "{first:?} -> {last:?}");
    assert!(amax(&last) < 2.0 * amax(&second), "{second:?} -> {last:?}");
}

/// The drift scenario's plan (one orbit of shooting, 12 burns 2 h apart, full model with SRP).
fn geo_drift() -> Scenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenarios/geo-drift-30e.toml");
    Scenario::from_path(&path).unwrap()
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn perturbed_history_and_oem_are_the_flown_trajectory() {
    let scenario = geo_drift();
    assert_eq!(scenario.dynamics.model, Model::Perturbed);
    let plan = scenario.plan().unwrap();
    let replay = Replay::of(&scenario).unwrap();
    let Replay::Perturbed(flight) = &replay else {
        panic!("a perturbed scenario re-flies through the perturbed model")
    };
    let arcs = coasts(&plan, 0.0).unwrap();
    assert_eq!(arcs.len(), plan.burns.len());
    let (mut worst_kepler, mut worst_independent) = (0.0f64, 0.0f64);
    for (coast, burn) in arcs.iter().zip(&plan.burns) {
        let duration = coast.end_time() - coast.t;
        let half = 0.5 * duration;
        let states = replay
            .states(coast, &[0.0, half, duration - 1e-3, duration])
            .unwrap();
        // The re-flight ends exactly on the flown state before the burn, and its dense output
        // joins it continuously.
        assert_eq!(states[3], burn.state_before);
        assert_eq!(states[0], coast.state);
        let near = distance(&states[2].r.into(), &burn.state_before.r.into());
        assert!(
            near < 1e-3 * 3.1e3 + 1e-3,
            "{near} m from the burn 1 ms before it"
        );
        // An independent integration by time (other steps) agrees to integration tolerance.
        let independent = flight
            .coast_observed(&coast.state, coast.t, half, &mut NoHandler)
            .unwrap();
        worst_independent =
            worst_independent.max(distance(&independent.r.into(), &states[1].r.into()));
        // A Kepler resampling from the coast's start does not: it misses the burn by far more.
        let kepler = Replay::TwoBody(TwoBody { mu: plan.mu })
            .states(coast, &[duration])
            .unwrap()[0];
        worst_kepler = worst_kepler.max(distance(&kepler.r.into(), &burn.state_before.r.into()));
    }
    println!(
        "re-flown vs independent integration, mid-coast: {worst_independent:.3e} m; Kepler resampling misses the burns by up to {worst_kepler:.3} m"
    );
    assert!(worst_independent < 0.01, "{worst_independent} m");
    assert!(worst_kepler > 1.0, "{worst_kepler} m");

    // The history: the start, the flown states after the burns, dense output in between.
    let history = flown::history(&scenario, &plan).unwrap();
    let kepler_history = plan.history(scenario.config.history_step).unwrap();
    assert_eq!(history.len(), kepler_history.len());
    assert_eq!(history[0], kepler_history[0]);
    for burn in &plan.burns {
        let h = history.iter().find(|h| h.t == burn.t).unwrap();
        assert_eq!(
            h.nonsingular,
            burn.state_after().to_nonsingular(plan.mu).unwrap()
        );
    }
    let differs = history
        .iter()
        .zip(&kepler_history)
        .map(|(a, b)| (a.nonsingular.a - b.nonsingular.a).abs())
        .fold(0.0f64, f64::max);
    assert!(
        differs > 1.0,
        "the perturbed history is not Kepler's: {differs} m in a"
    );

    // The OEM: each segment ends on the flown state before its burn and the next starts after it.
    let created = nsel_scenario::Epoch::parse("2027-01-01T00:00:00 UTC").unwrap();
    let text = nsel_scenario::messages::plan_oem(&scenario, &plan, 600.0, created).unwrap();
    assert!(text.contains("executed perturbed trajectory"));
    let oem = nsel_ccsds::parse_oem(&text, None).unwrap();
    let kept: Vec<_> = plan
        .burns
        .iter()
        .filter(|b| b.magnitude() >= scenario.min_burn_m_s)
        .collect();
    assert_eq!(oem.segments.len(), kept.len() + 1);
    for (k, burn) in kept.iter().enumerate() {
        let before = oem.segments[k].states.last().unwrap();
        let after = oem.segments[k + 1].states[0];
        // The OEM writes km to the millimetre and km/s to the micrometre per second.
        assert!(distance(&before.r_m, &burn.state_before.r.into()) < 1e-3);
        assert!(distance(&after.v_m_s, &burn.state_after().v.into()) < 1e-6);
    }
    let json = nsel_scenario::report::plan_json(&scenario, &plan).unwrap();
    assert!(json.contains("\"dynamics\": \"perturbed\""));
}
