//! Issue 15 in scenarios: the `[limits]` table, its validation (each bad value names its key),
//! the propellant of a limited multi-burn plan against the rocket equation, and the JSON report.

use std::path::Path;

use nsel_scenario::report::plan_report;
use nsel_scenario::{Scenario, ScenarioError};

const EXAMPLE3: &str = include_str!("../../../examples/scenarios/example3-general.toml");
const SPACECRAFT: &str = "\n[spacecraft]\nmass_kg = 3000.0\nisp_s = 300.0\n";

fn scenario(limits: &str) -> Result<Scenario, ScenarioError> {
    let text = format!("{EXAMPLE3}{SPACECRAFT}\n[limits]\n{limits}\n");
    Scenario::parse(&text, false, Path::new("limits.toml"))
}

#[test]
fn propellant_of_a_limited_plan_follows_the_rocket_equation() {
    let s = scenario("max_dv_per_burn_m_s = 0.5").unwrap();
    let plan = s.plan().unwrap();
    let propellant = s.spacecraft.propellant_kg(&plan).unwrap();
    // The rocket equation burn by burn, independently: m_{k+1} = m_k exp(-|dv_k| / (Isp g0)).
    let g0 = 9.80665;
    let mut mass = 3000.0f64;
    let mut total = 0.0;
    for (burn, used) in plan.burns.iter().zip(&propellant) {
        // m_k - m_{k+1} = -m_k expm1(-x), without the cancellation of a tiny burn.
        let expected = -mass * (-burn.magnitude() / (300.0 * g0)).exp_m1();
        let after = mass - expected;
        assert!(
            (used - expected).abs() <= 1e-12 * expected,
            "{used} vs {expected}"
        );
        mass = after;
        total += expected;
    }
    // The whole plan at once: the total dv in one rocket equation.
    let once = -3000.0 * (-plan.total_dv() / (300.0 * g0)).exp_m1();
    let sum: f64 = propellant.iter().sum();
    assert!((sum - once).abs() <= 1e-12 * once && (sum - total).abs() <= 1e-12 * total);
    assert!(
        plan.burns.len() > 100 && plan.burns.iter().filter(|b| b.magnitude() > 1e-9).count() > 10
    );
    let report = plan_report(&s, &plan).unwrap();
    assert!((report.propellant_kg.unwrap() - sum).abs() <= 1e-12 * sum);
    let limits = report.limits.as_ref().unwrap();
    assert_eq!(
        (limits.max_dv_per_burn_m_s, limits.axes.as_str()),
        (Some(0.5), "rtn")
    );
    assert!(
        report
            .burns
            .iter()
            .any(|b| b.at_cap == ["max_dv_per_burn_m_s"])
    );
    assert!(
        report
            .burns
            .iter()
            .all(|b| b.magnitude_m_s <= 0.5 * (1.0 + 1e-9))
    );
}

#[test]
fn bad_limits_name_their_key() {
    for (text, key) in [
        ("max_dv_per_burn_m_s = -1.0", "limits.max_dv_per_burn_m_s"),
        ("axes = [\"t\", \"x\"]", "limits.axes"),
        ("axis_max_m_s = { q = 1.0 }", "limits.axis_max_m_s"),
        ("axis_max_m_s = { t = 0.0 }", "limits.axis_max_m_s"),
        (
            "windows_deg = [[0.0, 200.0], [100.0, 300.0]]",
            "limits.windows_deg",
        ),
        ("windows_deg = [[10.0, 10.0]]", "limits.windows_deg"),
        ("windows_deg = [[0.0, 400.0]]", "limits.windows_deg"),
    ] {
        match scenario(text) {
            Err(e @ ScenarioError::Value { .. }) => {
                assert!(e.to_string().contains(key), "{text}: {e}");
            }
            other => panic!("{text}: {other:?}"),
        }
    }
    assert!(scenario("unknown_key = 1").is_err());
}
