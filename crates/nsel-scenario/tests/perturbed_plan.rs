//! Example 3 flown through the perturbed model (8x8 gravity, Sun, Moon; SRP off) from
//! 2027-01-01 UTC: shooting iterates on the flown, perturbed trajectory and reaches the target
//! in one orbit; feedback removes each orbit's error in the next, and the last orbit's
//! perturbation remains. Prints the figures (`cargo test -- --nocapture`).

use std::path::Path;

use nsel_core::plan::Plan;
use nsel_scenario::{Model, Scenario};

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
    // The flight differs from two-body: the perturbed burns are not the Kepler ones.
    assert_ne!(plan.burns[0].dv_local, two_body.burns[0].dv_local);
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

#[test]
fn perturbed_plan_refuses_a_kepler_oem() {
    let scenario = example3("shooting", 1, "perturbed");
    let plan = scenario.plan().unwrap();
    let created = nsel_scenario::Epoch::parse("2027-01-01T00:00:00 UTC").unwrap();
    let err = nsel_scenario::messages::plan_oem(&scenario, &plan, 60.0, created).unwrap_err();
    assert!(err.to_string().contains("dynamics.model"), "{err}");
    let json = nsel_scenario::report::plan_json(&scenario, &plan).unwrap();
    assert!(json.contains("\"dynamics\": \"perturbed\""));
}
