//! Issue 15 in scenarios: the `[limits]` table, its validation (each bad value names its key),
//! the propellant of a limited multi-burn plan against the rocket equation, the JSON report, and
//! time windows (`windows_utc`) against the scenario's epoch.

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

/// Example 3 by shooting from 2027-01-01T00:00:00 UTC, under `limits`.
fn timed(limits: &str) -> Result<Scenario, ScenarioError> {
    let text = EXAMPLE3
        .replace(
            "mu_km3_s2",
            "epoch = \"2027-01-01T00:00:00 UTC\"\nmu_km3_s2",
        )
        .replace(
            "revolutions = 3",
            "revolutions = 3\nstrategy = \"shooting\"",
        );
    Scenario::parse(
        &format!("{text}\n[limits]\n{limits}\n"),
        false,
        Path::new("timed.toml"),
    )
}

/// A window over the first half of the second revolution: every burn with any dv is flown (and
/// reported, by epoch) inside it, the first and last revolutions coast, and the plan costs more
/// than without the window; the report gives the window back in UTC.
#[test]
fn windows_utc_keep_the_burns_in_time_and_cost_more() {
    let (start, end) = ("2027-01-02T00:00:00.000", "2027-01-02T12:00:00.000");
    let s = timed(&format!("windows_utc = [[\"{start} UTC\", \"{end} UTC\"]]")).unwrap();
    let w = s.config.limits.time_windows.spans();
    assert_eq!(w, &[[86_400.0, 129_600.0]]);
    let plan = s.plan().unwrap();
    let report = plan_report(&s, &plan).unwrap();
    let burning: Vec<_> = report
        .burns
        .iter()
        .filter(|b| b.magnitude_m_s > 0.0)
        .collect();
    // The plan's burns (three); every other slot is exactly zero, so none escapes the check.
    assert!(burning.len() >= 2);
    for b in &burning {
        let at = b.epoch_utc.as_deref().unwrap();
        // ISO 8601 to the millisecond in one scale compares as text.
        assert!(at >= start && at <= end && b.revolution == 1, "{at}");
        assert!(b.t_s >= w[0][0] && b.t_s <= w[0][1]);
    }
    let costs: Vec<f64> = plan.revolutions.iter().map(|r| r.cost()).collect();
    assert!(costs[0] == 0.0 && costs[2] == 0.0 && plan.converged());
    let unlimited = timed("").unwrap().plan().unwrap().total_dv();
    println!(
        "windows_utc: {} m/s, unlimited {unlimited} m/s",
        plan.total_dv()
    );
    assert!(plan.total_dv() > 1.01 * unlimited);
    let limits = report.limits.unwrap();
    assert_eq!(limits.windows_utc, [[start.to_string(), end.to_string()]]);
    assert!(limits.windows_deg.is_empty());
}

#[test]
fn windows_utc_that_open_nothing_reachable_are_limited() {
    let s = timed("windows_utc = [[\"2026-12-31T00:00:00 UTC\", \"2026-12-31T12:00:00 UTC\"]]")
        .unwrap();
    // Wholly before the start: accepted, and it closes every slot of the plan.
    assert!(s.config.limits.time_windows.spans()[0][1] < 0.0);
    let e = s.plan().unwrap_err();
    assert!(
        matches!(
            e,
            nsel_core::Error::Limited {
                limit: "windows_utc",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("windows_utc"), "{e}");
}

#[test]
fn bad_windows_utc_name_their_key() {
    let pair = |a: &str, b: &str| format!("windows_utc = [[\"{a}\", \"{b}\"]]");
    for text in [
        pair("2027-01-02T00:00:00 UTC", "2027-01-02T00:00:00 UTC"),
        pair("2027-01-02T05:00:00 UTC", "2027-01-02T01:00:00 UTC"),
        pair("2027-01-02T00:00:00", "2027-01-02T01:00:00 UTC"),
        pair("2027-01-02T00:00:00 UTC", "tomorrow UTC"),
        pair("2027-02-30T00:00:00 UTC", "2027-03-01T00:00:00 UTC"),
        "windows_utc = [[\"2027-01-02T00:00:00 UTC\", \"2027-01-02T05:00:00 UTC\"], [\"2027-01-02T04:00:00 UTC\", \"2027-01-02T06:00:00 UTC\"]]".to_string(),
        "windows_utc = [[\"2027-01-02T00:00:00 UTC\"]]".to_string(),
    ] {
        match timed(&text) {
            Err(e @ (ScenarioError::Value { .. } | ScenarioError::Syntax { .. })) => {
                assert!(e.to_string().contains("windows_utc"), "{text}: {e}");
            }
            other => panic!("{text}: {other:?}"),
        }
    }
    // Without an epoch the windows have no time origin.
    let e = scenario(&pair("2027-01-02T00:00:00 UTC", "2027-01-02T05:00:00 UTC")).unwrap_err();
    assert!(
        matches!(e, ScenarioError::Value { ref key, .. } if key == "limits.windows_utc")
            && e.to_string().contains("epoch"),
        "{e}"
    );
    // Another time scale is converted: 37 s of TAI - UTC in 2027.
    let s = timed(&pair("2027-01-02T00:00:37 TAI", "2027-01-02T01:00:00 UTC")).unwrap();
    assert!((s.config.limits.time_windows.spans()[0][0] - 86_400.0).abs() < 1e-6);
}
