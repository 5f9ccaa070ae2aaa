//! Issue 11's acceptance: a plan's OPM read back as an initial state gives the same plan, the OEM is
//! the executed trajectory, burn epochs count leap seconds, and OPMs in GCRF are accepted.
#![allow(clippy::needless_range_loop)]

use std::path::{Path, PathBuf};

use nsel_ccsds::{Epoch, TimeSystem, parse_oem, parse_opm, rtn_to_inertial};
use nsel_scenario::messages::{plan_oem, plan_opm};
use nsel_scenario::{Scenario, ScenarioError};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nsel-messages-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn created() -> Epoch {
    Epoch::parse("2027-01-01T00:00:00 UTC").unwrap()
}

const PLAN: &str = r#"
[target]
a_km = 42164.17
e = 0.0
i_deg = 0.0
raan_deg = 0.0
argp_deg = 0.0
[plan]
burn_spacing_deg = 10.0
revolutions = 2
[spacecraft]
mass_kg = 3000.0
isp_s = 300.0
"#;

fn geo_scenario(epoch: &str) -> String {
    format!(
        "name = \"geo\"\nepoch = \"{epoch}\"\n[initial]\na_km = 42166.0\ne = 4e-4\ni_deg = 0.05\nraan_deg = 80.0\nargp_deg = 30.0\nf_deg = 10.0\n{PLAN}"
    )
}

fn parse(text: &str, path: &Path) -> Scenario {
    Scenario::parse(text, false, path).unwrap()
}

#[test]
fn opm_round_trip_gives_the_same_plan() {
    let path = scratch("geo.toml");
    let s = parse(&geo_scenario("2027-01-01T00:00:00 UTC"), &path);
    let p = s.plan().unwrap();
    let opm = plan_opm(&s, &p, created()).unwrap();
    std::fs::write(scratch("state.opm"), &opm).unwrap();
    // The OPM as the initial state of the same scenario: same epoch, state and mass.
    let text = format!("name = \"geo\"\n[initial]\nopm = \"state.opm\"\n{PLAN}");
    let back = parse(&text, &path);
    assert_eq!(back.epoch, s.epoch);
    assert_eq!(back.spacecraft.mass_kg, Some(3000.0));
    let (r0, r1) = (s.initial_state().unwrap(), back.initial_state().unwrap());
    assert!((r0.r - r1.r).norm() < 1e-6 && (r0.v - r1.v).norm() < 1e-9);
    let q = back.plan().unwrap();
    assert!((q.total_dv() - p.total_dv()).abs() <= 1e-12 * p.total_dv());
    // The message read back: one block per burn above 1e-6 m/s, dv in RTN km/s, delta mass from
    // the rocket equation.
    let read = parse_opm(&opm, None).unwrap();
    let kept: Vec<_> = p.burns.iter().filter(|b| b.magnitude() >= 1e-6).collect();
    assert_eq!(read.maneuvers.len(), kept.len());
    let propellant = s.spacecraft.propellant_kg(&p).unwrap();
    let mut mass = 3000.0;
    for (m, b) in read.maneuvers.iter().zip(&kept) {
        let dv = b.dv_local.to_array();
        for k in 0..3 {
            assert!((m.dv_m_s[k] - dv[k]).abs() < 1e-12);
        }
        assert!((m.epoch.seconds_since(s.epoch.unwrap()) - b.t).abs() < 1e-6);
        let expected = -mass * (-b.magnitude() / (300.0 * 9.80665)).exp_m1();
        assert!(
            (m.delta_mass_kg.unwrap() + expected).abs() < 1e-9 * expected.max(1e-300),
            "{:?} {expected}",
            m.delta_mass_kg
        );
        mass -= expected;
    }
    let total: f64 = propellant.iter().sum();
    let rocket = -3000.0 * (-p.total_dv() / (300.0 * 9.80665)).exp_m1();
    assert!(
        (total - rocket).abs() <= 1e-12 * rocket,
        "{total} vs {rocket}"
    );
}

/// Fixed-step RK4 of two-body motion: an integration independent of nsel's Kepler solver.
fn rk4(r: [f64; 3], v: [f64; 3], dt: f64, mu: f64) -> ([f64; 3], [f64; 3]) {
    let accel = |r: &[f64; 3]| {
        let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let k = -mu / (n * n * n);
        [k * r[0], k * r[1], k * r[2]]
    };
    let steps = (dt.abs() / 5.0).ceil().max(1.0) as usize;
    let h = dt / steps as f64;
    let (mut r, mut v) = (r, v);
    let add =
        |a: [f64; 3], b: [f64; 3], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
    for _ in 0..steps {
        let (k1r, k1v) = (v, accel(&r));
        let (k2r, k2v) = (add(v, k1v, h / 2.0), accel(&add(r, k1r, h / 2.0)));
        let (k3r, k3v) = (add(v, k2v, h / 2.0), accel(&add(r, k2r, h / 2.0)));
        let (k4r, k4v) = (add(v, k3v, h), accel(&add(r, k3r, h)));
        for k in 0..3 {
            r[k] += h / 6.0 * (k1r[k] + 2.0 * k2r[k] + 2.0 * k3r[k] + k4r[k]);
            v[k] += h / 6.0 * (k1v[k] + 2.0 * k2v[k] + 2.0 * k3v[k] + k4v[k]);
        }
    }
    (r, v)
}

#[test]
fn oem_is_the_executed_trajectory() {
    let s = parse(
        &geo_scenario("2027-01-01T00:00:00 UTC"),
        &scratch("geo.toml"),
    );
    let p = s.plan().unwrap();
    let start = s.epoch.unwrap();
    let oem = parse_oem(&plan_oem(&s, &p, 1800.0, created()).unwrap(), None).unwrap();
    let kept: Vec<_> = p.burns.iter().filter(|b| b.magnitude() >= 1e-6).collect();
    assert_eq!(oem.segments.len(), kept.len() + 1);
    let meta = &oem.segments[0].metadata;
    assert_eq!(meta.time_system, TimeSystem::Utc);
    assert!(meta.interpolation.is_some());
    for seg in &oem.segments {
        let first = seg.states[0];
        for st in &seg.states {
            let dt = st.epoch.seconds_since(first.epoch);
            let (r, v) = rk4(first.r_m, first.v_m_s, dt, p.mu);
            let dr = (0..3)
                .map(|k| (r[k] - st.r_m[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            let dv = (0..3)
                .map(|k| (v[k] - st.v_m_s[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(dr < 1e-3 && dv < 1e-6, "{dr} m, {dv} m/s after {dt} s");
        }
    }
    // At each kept burn: the state before ends a segment, the state after starts the next, at the
    // burn's epoch, and the jump is the burn's dv rotated from RTN of the pre-burn state.
    for (k, b) in kept.iter().enumerate() {
        let before = *oem.segments[k].states.last().unwrap();
        let after = oem.segments[k + 1].states[0];
        assert_eq!(before.epoch, after.epoch);
        assert!((before.epoch.seconds_since(start) - b.t).abs() < 1e-6);
        let rotated = rtn_to_inertial(before.r_m, before.v_m_s, b.dv_local.to_array()).unwrap();
        for i in 0..3 {
            assert!((after.r_m[i] - before.r_m[i]).abs() < 1e-6);
            let jump = after.v_m_s[i] - before.v_m_s[i];
            assert!((jump - rotated[i]).abs() < 1e-9, "{jump} vs {}", rotated[i]);
            assert!((jump - b.dv_inertial.to_array()[i]).abs() < 1e-9);
        }
    }
}

#[test]
fn burn_epochs_count_the_leap_second() {
    // A LEO plan (burns every 30 deg, about 8 minutes apart) from 23:00:00 UTC on the day that
    // ended with 23:59:60.
    let text = "epoch = \"2016-12-31T23:00:00 UTC\"\n[initial]\na_km = 7000.0\ne = 0.01\ni_deg = 50.0\nraan_deg = 10.0\nargp_deg = 20.0\nf_deg = 0.0\n[change]\nda_km = 1.0\n[plan]\nburn_spacing_deg = 30.0\nrevolutions = 1\n";
    let s = parse(text, &scratch("leo.toml"));
    let p = s.plan().unwrap();
    let start = s.epoch.unwrap();
    let report: serde_json::Value =
        serde_json::from_str(&nsel_scenario::report::plan_json(&s, &p).unwrap()).unwrap();
    let leap = Epoch::parse("2017-01-01T00:00:00 UTC").unwrap();
    // 23:00:00 to 00:00:00 across the leap second is 3601 s of elapsed time.
    assert_eq!(leap.seconds_since(start), 3601.0);
    let mut straddles = (false, false);
    for (b, json) in p.burns.iter().zip(report["burns"].as_array().unwrap()) {
        let epoch = Epoch::parse(&format!("{} UTC", json["epoch_utc"].as_str().unwrap())).unwrap();
        assert!((epoch.seconds_since(start) - b.t).abs() < 1e-3);
        straddles.0 |= b.t < 3601.0;
        straddles.1 |= b.t > 3601.0;
    }
    assert!(
        straddles.0 && straddles.1,
        "the burns straddle the leap second"
    );
    // 1 s of elapsed time at the leap second is 23:59:60, not a jump to 00:00:00.
    let inside = start.add_seconds(3600.5).unwrap();
    assert_eq!(inside.format(TimeSystem::Utc, 3), "2016-12-31T23:59:60.500");
    assert_eq!(report["epoch_utc"], "2016-12-31T23:00:00.000");
}

#[test]
fn gcrf_opm_is_rotated_and_other_frames_are_refused() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../nsel-ccsds/tests/data");
    let text = format!(
        "[initial]\nopm = \"{}\"\n{PLAN}",
        data.join("gcrf.opm").display()
    );
    let s = parse(&text, &scratch("gcrf.toml"));
    let r = s.initial_state().unwrap().r;
    // The frame bias moves the GEO position by about 23 mas: 4.7 m.
    let shift = (r - nalgebra::Vector3::new(42_164_137.0, 0.0, 0.0)).norm();
    assert!((3.0..6.0).contains(&shift), "{shift} m");
    assert!(s.plan().is_ok());
    let bad = format!(
        "[initial]\nopm = \"{}\"\n{PLAN}",
        data.join("bad_frame.opm").display()
    );
    let err = Scenario::parse(&bad, false, &scratch("bad.toml")).unwrap_err();
    assert!(matches!(err, ScenarioError::Value { ref key, .. } if key == "initial.opm"));
    assert!(err.to_string().contains("REF_FRAME"), "{err}");
}

#[test]
fn epochs_need_their_time_scale_and_must_agree_with_the_opm() {
    let err = Scenario::parse(
        &geo_scenario("2027-01-01T00:00:00"),
        false,
        &scratch("noscale.toml"),
    )
    .unwrap_err();
    assert!(err.to_string().contains("time-scale suffix"), "{err}");
    let path = scratch("geo.toml");
    let s = parse(&geo_scenario("2027-01-01T00:00:00 TT"), &path);
    std::fs::write(
        scratch("tt.opm"),
        plan_opm(&s, &s.plan().unwrap(), created()).unwrap(),
    )
    .unwrap();
    let text = format!("epoch = \"2027-01-01T00:00:00 UTC\"\n[initial]\nopm = \"tt.opm\"\n{PLAN}");
    let err = Scenario::parse(&text, false, &path).unwrap_err();
    assert!(
        err.to_string().contains("differs from the OPM's EPOCH"),
        "{err}"
    );
    // Without an epoch, messages are a usage error that says how to add one.
    let text = geo_scenario("x").replace("epoch = \"x\"\n", "");
    let s = parse(&text, &path);
    let err = plan_oem(&s, &s.plan().unwrap(), 600.0, created()).unwrap_err();
    assert!(
        err.is_usage() && err.to_string().contains("epoch = "),
        "{err}"
    );
}
