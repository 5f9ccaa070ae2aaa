//! The real `nsel` binary: outputs, exit codes, and at least 20 bad scenarios.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn nsel(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nsel"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nsel-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const GOOD: &str = r#"
name = "good"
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
burn_spacing_deg = 30.0
revolutions = 2
"#;

#[test]
fn default_plan_is_example_3_with_a_hint() {
    let o = nsel(&["plan"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("paper-example-3") && out.contains("total dv: 16.828"),
        "{out}"
    );
    assert!(out.contains("dv_r (m/s)") && out.contains("lower bound (m/s)"));
    assert!(stderr(&o).contains("nsel plan SCENARIO.toml"));
}

#[test]
fn json_report_has_the_documented_keys() {
    let o = nsel(&["plan", "--example", "2", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let total = v["total_dv_m_s"].as_f64().unwrap();
    assert!((total - 15.451_260_835_751).abs() < 1e-8, "{total}");
    let revs = v["revolutions"].as_array().unwrap();
    assert_eq!(revs.len(), 3);
    for key in ["dv_m_s", "lower_bound_m_s", "status", "iterations"] {
        assert!(revs[0].get(key).is_some(), "{key}");
    }
    let burns = v["burns"].as_array().unwrap();
    assert_eq!(burns.len(), 36);
    for key in [
        "revolution",
        "index",
        "longitude_deg",
        "t_s",
        "dv_rtn_m_s",
        "dv_eci_m_s",
        "magnitude_m_s",
    ] {
        assert!(burns[0].get(key).is_some(), "{key}");
    }
    for key in ["a_m", "e", "i_deg", "raan_deg", "argp_deg"] {
        assert!(
            v["final_error"][key].as_f64().unwrap().abs() < 1e-3,
            "{key}"
        );
    }
    let sum: f64 = burns
        .iter()
        .map(|b| b["magnitude_m_s"].as_f64().unwrap())
        .sum();
    assert!((sum - total).abs() < 1e-9 * total);
}

#[test]
fn scenario_files_csv_output_file_and_plots() {
    let file = repo().join("examples/scenarios/example3-general.toml");
    let out_file = scratch("plan.csv");
    let plots = scratch("plots");
    let o = nsel(&[
        "plan",
        file.to_str().unwrap(),
        "--format",
        "csv",
        "-o",
        out_file.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
    let csv = std::fs::read_to_string(&out_file).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().contains("dv_r (m/s)"));
    assert_eq!(lines.count(), 216);
    for svg in ["burns.svg", "errors.svg"] {
        let text = std::fs::read_to_string(plots.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("polyline") | text.contains("<line"),
            "{svg}"
        );
    }
    for f in [
        "example1-inclination.toml",
        "example2-circularize.toml",
        "geo-station-keeping.toml",
    ] {
        let o = nsel(&[
            "plan",
            repo().join("examples/scenarios").join(f).to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{f}: {}", stderr(&o));
    }
    let json = scratch("good.json");
    std::fs::write(&json, r#"{"initial": {"a_km": 42164.0, "e": 0.01, "i_deg": 0.001, "raan_deg": 0, "argp_deg": 0, "f_deg": 0},
        "target": {"a_km": 42164.1, "e": 0.0, "i_deg": 0.001, "raan_deg": 0, "argp_deg": 0},
        "plan": {"burn_spacing_deg": 30, "revolutions": 1, "strategy": "shooting"}}"#).unwrap();
    let o = nsel(&["plan", json.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!((v["total_dv_m_s"].as_f64().unwrap() - 15.3544).abs() < 1e-3);
}

#[test]
fn solver_flag_and_key_select_the_back_end() {
    let json = |args: &[&str]| -> serde_json::Value {
        serde_json::from_str(&stdout(&nsel(args))).unwrap()
    };
    let s = json(&["plan", "--example", "3", "--format", "json"]);
    let c = json(&[
        "plan",
        "--example",
        "3",
        "--solver",
        "clarabel",
        "--format",
        "json",
    ]);
    assert_eq!(
        (s["solver"].as_str(), c["solver"].as_str()),
        (Some("structured"), Some("clarabel"))
    );
    let (ts, tc) = (
        s["total_dv_m_s"].as_f64().unwrap(),
        c["total_dv_m_s"].as_f64().unwrap(),
    );
    assert!((ts - tc).abs() <= 1e-9 * tc, "{ts} vs {tc}");
    let path = scratch("clarabel.toml");
    std::fs::write(
        &path,
        GOOD.replace("revolutions = 2", "revolutions = 2\nsolver = \"clarabel\""),
    )
    .unwrap();
    assert_eq!(
        json(&["plan", path.to_str().unwrap(), "--format", "json"])["solver"],
        "clarabel"
    );
}

#[test]
fn strategy_flag_overrides_the_file() {
    let o = nsel(&[
        "plan",
        "--example",
        "2",
        "--strategy",
        "shooting",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["strategy"], "shooting");
    assert!(v["revolutions"][0]["shooting_iterations"].as_u64().unwrap() >= 2);
}

#[test]
fn validate_reproduces_table_1() {
    let o = nsel(&["validate", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let lin = v["linear_map"]["max_position_error_m"].as_f64().unwrap();
    let hcw = v["hcw"]["max_position_error_m"].as_f64().unwrap();
    assert!(lin < 0.03 && hcw > 100.0 * lin, "{lin} {hcw}");
    assert!(v["linear_map"]["max_velocity_error_m_s"].as_f64().unwrap() < 1e-5);
    assert!(v["hcw"]["max_velocity_error_m_s"].as_f64().is_some());
    let t = nsel(&["validate"]);
    assert!(stdout(&t).contains("max position error (m)"));
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["plan", "--format", "xml"][..],
        &["plan", "--example", "4"],
        &["frobnicate"],
        &["plan", "a.toml", "--example", "1"],
    ] {
        let o = nsel(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}

/// Each bad scenario: (label, file content or None for a missing file, exit code, text the message
/// must contain).
#[test]
fn bad_scenarios_give_one_line_and_a_distinct_code() {
    let replace = |from: &str, to: &str| GOOD.replace(from, to);
    let cases: Vec<(&str, Option<String>, i32, &str)> = vec![
        ("missing-file", None, 66, "cannot read"),
        ("syntax", Some("[initial\na_km = 1".into()), 65, "TOML"),
        (
            "unknown-top-key",
            Some(format!("colour = 3\n{GOOD}")),
            65,
            "colour",
        ),
        (
            "unknown-initial-key",
            Some(replace(
                "a_km = 42164.0\ne = 0.2",
                "a_kmm = 42164.0\ne = 0.2",
            )),
            65,
            "a_kmm",
        ),
        (
            "missing-initial",
            Some(
                GOOD.split("[target]")
                    .nth(1)
                    .map(|s| format!("[target]{s}"))
                    .unwrap(),
            ),
            65,
            "initial",
        ),
        (
            "missing-initial-e",
            Some(replace("e = 0.2\n", "")),
            65,
            "initial.e",
        ),
        (
            "classical-and-cartesian",
            Some(replace(
                "f_deg = 0.0",
                "f_deg = 0.0\nr_km = [42164.0, 0, 0]",
            )),
            65,
            "not both",
        ),
        (
            "cartesian-without-v",
            Some(replace(
                "a_km = 42164.0\ne = 0.2\ni_deg = 10.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0",
                "r_km = [42164.0, 0, 0]",
            )),
            65,
            "initial.v_km_s",
        ),
        (
            "hyperbolic",
            Some(replace(
                "a_km = 42164.0\ne = 0.2\ni_deg = 10.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0",
                "r_km = [42164.0, 0, 0]\nv_km_s = [0, 9.0, 0]",
            )),
            65,
            "energy",
        ),
        (
            "e-one",
            Some(replace("e = 0.2", "e = 1.0")),
            65,
            "initial.e",
        ),
        (
            "a-negative",
            Some(replace("a_km = 42164.0\n", "a_km = -42164.0\n")),
            65,
            "initial.a_km",
        ),
        (
            "i-180",
            Some(replace("i_deg = 10.0", "i_deg = 180.0")),
            65,
            "initial.i_deg",
        ),
        (
            "missing-target",
            Some(
                GOOD.replace("[target]", "[dropped]")
                    .split("[dropped]")
                    .next()
                    .unwrap()
                    .to_string()
                    + "[plan]\nburn_spacing_deg = 30.0\nrevolutions = 2\n",
            ),
            65,
            "target",
        ),
        (
            "target-and-change",
            Some(format!("{GOOD}\n[change]\nda_km = 1.0\n")),
            65,
            "not both",
        ),
        (
            "target-e",
            Some(replace("e = 0.21", "e = 1.5")),
            65,
            "target.e",
        ),
        (
            "target-f",
            Some(replace("argp_deg = 0.1", "argp_deg = 0.1\nf_deg = 3.0")),
            65,
            "f_deg",
        ),
        (
            "missing-plan",
            Some(GOOD.split("[plan]").next().unwrap().to_string()),
            65,
            "plan",
        ),
        (
            "spacing-7",
            Some(replace("burn_spacing_deg = 30.0", "burn_spacing_deg = 7.0")),
            65,
            "plan.burn_spacing_deg",
        ),
        (
            "spacing-0",
            Some(replace("burn_spacing_deg = 30.0", "burn_spacing_deg = 0.0")),
            65,
            "plan.burn_spacing_deg",
        ),
        (
            "revolutions-0",
            Some(replace("revolutions = 2", "revolutions = 0")),
            65,
            "plan.revolutions",
        ),
        (
            "revolutions-float",
            Some(replace("revolutions = 2", "revolutions = 2.5")),
            65,
            "revolutions",
        ),
        (
            "too-many-burns",
            Some(replace(
                "burn_spacing_deg = 30.0\nrevolutions = 2",
                "burn_spacing_deg = 0.01\nrevolutions = 10",
            )),
            65,
            "cap",
        ),
        (
            "strategy",
            Some(replace(
                "revolutions = 2",
                "revolutions = 2\nstrategy = \"magic\"",
            )),
            65,
            "plan.strategy",
        ),
        (
            "string-number",
            Some(replace("e = 0.2\n", "e = \"0.2\"\n")),
            65,
            "expected f64",
        ),
        ("nan", Some(replace("e = 0.21", "e = nan")), 65, "target.e"),
        (
            "mu-negative",
            Some(format!("mu_km3_s2 = -1.0\n{GOOD}")),
            65,
            "mu_km3_s2",
        ),
        (
            "mixed-target",
            Some(replace("argp_deg = 0.1", "argp_deg = 0.1\nxi = 0.0")),
            65,
            "not both",
        ),
        ("empty", Some(String::new()), 65, "initial"),
        (
            "infeasible",
            Some(replace(
                "burn_spacing_deg = 30.0",
                "burn_spacing_deg = 360.0",
            )),
            1,
            "infeasible",
        ),
        (
            "change-invalid",
            Some(
                GOOD.split("[target]").next().unwrap().to_string()
                    + "[change]\nde = 0.9\n[plan]\nburn_spacing_deg = 30.0\nrevolutions = 1\n",
            ),
            65,
            "change",
        ),
    ];
    assert!(cases.len() >= 20);
    for (label, content, code, needle) in cases {
        let path = scratch(&format!("{label}.toml"));
        match &content {
            Some(c) => std::fs::write(&path, c).unwrap(),
            None => {
                let _ = std::fs::remove_file(&path);
            }
        }
        let o = nsel(&["plan", path.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{label}: {err}");
        assert!(!err.contains("panicked"), "{label}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{label}: {err}");
        assert!(
            err.contains(path.file_name().unwrap().to_str().unwrap()),
            "{label}: {err}"
        );
        assert!(
            err.contains(needle),
            "{label}: expected {needle:?} in {err}"
        );
    }
    // JSON with an unknown key.
    let path = scratch("bad.json");
    std::fs::write(
        &path,
        r#"{"initial": {"a_km": 42164.0, "eccentricity": 0.1}}"#,
    )
    .unwrap();
    let o = nsel(&["plan", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(65));
    assert!(stderr(&o).contains("eccentricity"));
}

/// Issue 17's hostile inputs: each is one line on stderr, a precise exit code, and no panic.
#[test]
fn hostile_inputs_are_rejected_precisely() {
    let write = |name: &str, bytes: &[u8]| {
        let path = scratch(name);
        std::fs::write(&path, bytes).unwrap();
        path
    };
    let run = |path: &Path| nsel(&["plan", path.to_str().unwrap()]);
    let check = |o: &Output, code: i32, needle: &str| {
        let err = stderr(o);
        assert_eq!(o.status.code(), Some(code), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "expected {needle:?} in {err}");
    };
    // Not UTF-8: bad data (65), not "cannot read" (66).
    let mut latin1 = GOOD.as_bytes().to_vec();
    latin1.extend_from_slice(b"# caf\xe9\n");
    check(&run(&write("latin1.toml", &latin1)), 65, "UTF-8");
    // Over the 1 MiB cap: refused after reading 1 MiB + 1 bytes, whatever the file's size.
    let mut big = GOOD.as_bytes().to_vec();
    big.resize(3 << 20, b'\n');
    check(
        &run(&write("big.toml", &big)),
        65,
        "larger than 1048576 bytes",
    );
    // A UTF-8 byte-order mark is accepted in JSON as in TOML.
    let json = r#"{"initial": {"a_km": 42164.0, "e": 0.2, "i_deg": 10.0, "raan_deg": 0.0,
        "argp_deg": 0.0, "f_deg": 0.0}, "change": {"da_km": 0.1},
        "plan": {"burn_spacing_deg": 30.0, "revolutions": 2}}"#;
    for (name, text) in [("bom.json", json), ("bom.toml", GOOD)] {
        let mut bytes = b"\xef\xbb\xbf".to_vec();
        bytes.extend_from_slice(text.as_bytes());
        let o = run(&write(name, &bytes));
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    // A mu that overflows in SI names its key and prints in exponent form.
    let o = run(&write(
        "mu.toml",
        format!("mu_km3_s2 = 1e300\n{GOOD}").as_bytes(),
    ));
    check(&o, 65, "mu_km3_s2");
    assert!(stderr(&o).contains("1e300"), "{}", stderr(&o));
    // Too many burns in one revolution: the spacing is at fault, not the revolutions.
    let fine = GOOD.replace(
        "burn_spacing_deg = 30.0\nrevolutions = 2",
        "burn_spacing_deg = 0.001\nrevolutions = 1",
    );
    check(
        &run(&write("fine.toml", fine.as_bytes())),
        65,
        "plan.burn_spacing_deg",
    );
    // Burns that cannot move zeta, with a zeta change: infeasible (1), naming zeta.
    let half = GOOD.replace("burn_spacing_deg = 30.0", "burn_spacing_deg = 180.0");
    check(
        &run(&write("half.toml", half.as_bytes())),
        1,
        "cannot change zeta",
    );
    // A 90 deg plane change in one orbit of 10 deg burns escapes: its own error, exit 1.
    let plane = "[initial]\na_km = 42164.0\ne = 0.0\ni_deg = 0.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0\n[change]\ndi_deg = 90.0\n[plan]\nburn_spacing_deg = 10.0\nrevolutions = 3\n";
    check(
        &run(&write("plane.toml", plane.as_bytes())),
        1,
        "elliptic regime in revolution 0",
    );
    // A sub-surface initial orbit is bad data; min_radius_km moves the limit.
    let low = GOOD.replace("a_km = 42164.0\ne = 0.2", "a_km = 7000.0\ne = 0.2");
    check(
        &run(&write("low.toml", low.as_bytes())),
        65,
        "initial orbit has its perigee",
    );
    // Feedback that ends far from its target: the report says so, and the exit code is 1.
    let far = plane.replace("di_deg = 90.0", "da_km = -30000.0");
    let path = write("far.toml", far.as_bytes());
    let o = nsel(&["plan", path.to_str().unwrap(), "--format", "json"]);
    check(&o, 1, "target was not reached");
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(report["converged"], false);
    // Counts are capped before any work: a usage error, at once.
    let o = nsel(&["validate", "--samples", "18446744073709551615"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = nsel(&["validate", "--samples", "1000000000000"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// Issue 12: a plan flown through the perturbed model writes its OEM and plots from the flown
/// trajectory (the coasts re-flown through nsel-sim), not from a Kepler resampling.
#[test]
fn perturbed_plan_oem_and_plots_are_the_flown_trajectory() {
    let file = repo().join("examples/scenarios/geo-drift-30e.toml");
    let f = file.to_str().unwrap();
    let created = ["--creation-date", "2027-01-02T00:00:00 UTC"];
    let o = nsel(
        &[
            &["plan", f, "--format", "oem", "--step-s", "1800"][..],
            &created,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let oem = stdout(&o);
    assert!(oem.contains("executed perturbed trajectory"), "{oem}");
    assert!(oem.matches("META_START").count() >= 2);
    let dir = scratch("perturbed-plots");
    let o = nsel(&["plan", f, "--plot", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(dir.join("errors.svg"))
            .unwrap()
            .contains("<svg")
    );
}

/// Issue 11: OPM and OEM output, and the usage errors when the scenario lacks what they need.
#[test]
fn opm_and_oem_formats() {
    let with_epoch = format!(
        "epoch = \"2027-01-01T00:00:00 UTC\"\n{GOOD}[spacecraft]\nmass_kg = 3000.0\nisp_s = 300.0\n"
    );
    let path = scratch("epoch.toml");
    std::fs::write(&path, &with_epoch).unwrap();
    let p = path.to_str().unwrap();
    let created = ["--creation-date", "2027-01-02T00:00:00 UTC"];
    let o = nsel(&[&["plan", p, "--format", "opm"][..], &created].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let opm = stdout(&o);
    assert!(opm.starts_with("CCSDS_OPM_VERS"), "{opm}");
    assert!(opm.contains("CREATION_DATE        = 2027-01-02T00:00:00.000"));
    assert!(opm.contains("MAN_REF_FRAME        = RTN") && opm.contains("MAN_DELTA_MASS"));
    // The same bytes again (a fixed creation date makes output reproducible).
    let again = nsel(&[&["plan", p, "--format", "opm"][..], &created].concat());
    assert_eq!(stdout(&again), opm);
    let o = nsel(
        &[
            &["plan", p, "--format", "oem", "--step-s", "900"][..],
            &created,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("INTERPOLATION        = HERMITE"));
    // No epoch, no mass: usage errors (exit 2) naming what to add.
    let path = scratch("noepoch.toml");
    std::fs::write(&path, GOOD).unwrap();
    let o = nsel(&["plan", path.to_str().unwrap(), "--format", "oem"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("epoch = "), "{}", stderr(&o));
    let path = scratch("nomass.toml");
    std::fs::write(
        &path,
        format!("epoch = \"2027-01-01T00:00:00 UTC\"\n{GOOD}"),
    )
    .unwrap();
    let o = nsel(&["plan", path.to_str().unwrap(), "--format", "opm"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("spacecraft.mass_kg"), "{}", stderr(&o));
    // An OPM in a frame nsel does not handle: bad data (65), naming the frame.
    let data = repo().join("crates/nsel-ccsds/tests/data/bad_frame.opm");
    let path = scratch("itrf.toml");
    let scenario = GOOD.replace(
        "a_km = 42164.0\ne = 0.2\ni_deg = 10.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0\n",
        &format!("opm = \"{}\"\n", data.display()),
    );
    std::fs::write(&path, scenario).unwrap();
    let o = nsel(&["plan", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(65), "{}", stderr(&o));
    assert!(stderr(&o).contains("REF_FRAME"), "{}", stderr(&o));
}

/// A geostationary scenario at about 30 E with the full perturbed model.
const DRIFT: &str = r#"
name = "drift"
epoch = "2027-01-01T00:00:00 UTC"
[initial]
a_km = 42164.17
e = 0.0
i_deg = 0.0
raan_deg = 0.0
argp_deg = 130.0
f_deg = 0.0
[change]
da_km = 1.0
[plan]
burn_spacing_deg = 30.0
revolutions = 1
[spacecraft]
mass_kg = 3000.0
srp_area_m2 = 30.0
cr = 1.3
[dynamics]
model = "perturbed"
"#;

#[test]
fn propagate_formats_table_json_csv_oem_and_plots() {
    let path = scratch("drift.toml");
    std::fs::write(&path, DRIFT).unwrap();
    let p = path.to_str().unwrap();
    let base = ["propagate", p, "--days", "0.5", "--step-s", "3600"];
    let run = |extra: &[&str]| {
        let o = nsel(&[&base[..], extra].concat());
        assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
        stdout(&o)
    };
    let table = run(&[]);
    assert!(
        table.contains("perturbed model, 13 samples")
            && table.contains("mean rate")
            && table.contains("inclination change")
            && table.contains("longitude (deg)"),
        "{table}"
    );
    let v: serde_json::Value = serde_json::from_str(&run(&["--format", "json"])).unwrap();
    assert_eq!(v["model"], "perturbed");
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 13);
    for key in [
        "t_s",
        "epoch_utc",
        "r_m",
        "v_m_s",
        "longitude_deg",
        "latitude_deg",
        "a_m",
        "e",
        "i_deg",
        "raan_deg",
        "argp_deg",
        "f_deg",
        "xi",
        "eta",
        "zeta",
        "psi",
        "lambda_deg",
    ] {
        assert!(samples[0].get(key).is_some(), "{key}");
    }
    assert_eq!(samples[12]["epoch_utc"], "2027-01-01T12:00:00.000");
    assert_eq!(samples[0]["r_m"].as_array().unwrap().len(), 3);
    let lon = samples[0]["longitude_deg"].as_f64().unwrap();
    assert!((lon - 29.92).abs() < 0.01, "{lon}");
    let csv = run(&["--format", "csv"]);
    assert_eq!(csv.lines().count(), 14);
    assert!(csv.starts_with("t (s),epoch (UTC),x (m)") && csv.contains("longitude (deg)"));
    let oem = run(&[
        "--format",
        "oem",
        "--creation-date",
        "2027-01-01T00:00:00 UTC",
    ]);
    assert!(oem.contains("REF_FRAME            = EME2000") && oem.contains("free drift"));
    assert_eq!(oem.matches("META_START").count(), 1);
    let dir = scratch("drift-plots");
    run(&["--plot", dir.to_str().unwrap()]);
    for file in ["longitude.svg", "vectors.svg"] {
        let svg = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("time (days)"),
            "{file}"
        );
    }
}

#[test]
fn propagate_bad_arguments_are_usage_errors() {
    let path = scratch("drift-args.toml");
    std::fs::write(&path, DRIFT).unwrap();
    let p = path.to_str().unwrap();
    for (args, named) in [
        (&["--days", "0"][..], "--days"),
        (&["--days", "-1"][..], "--days"),
        (&["--days", "40000"][..], "--days"),
        (&["--days", "1", "--step-s", "0.5"][..], "--step-s"),
        (&["--days", "1", "--format", "opm"][..], "opm"),
    ] {
        let o = nsel(&[&["propagate", p][..], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(named), "{args:?}: {}", stderr(&o));
    }
    // Without an epoch: usage (2), naming it; missing SRP keys: bad data (65), naming the key.
    let no_epoch = scratch("drift-noepoch.toml");
    std::fs::write(&no_epoch, GOOD).unwrap();
    let o = nsel(&["propagate", no_epoch.to_str().unwrap(), "--days", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("epoch"), "{}", stderr(&o));
    let no_area = scratch("drift-noarea.toml");
    std::fs::write(&no_area, DRIFT.replace("srp_area_m2 = 30.0\n", "")).unwrap();
    let o = nsel(&["propagate", no_area.to_str().unwrap(), "--days", "1"]);
    assert_eq!(o.status.code(), Some(65), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("spacecraft.srp_area_m2"),
        "{}",
        stderr(&o)
    );
}

/// The GEO relocation example (issue 13): a phase target from `[change] dlambda_deg`; the JSON and
/// the table report the final mean-longitude error, and the cost is within 1% of the two-burn
/// drift formula 2 a |dlambda| / (3 T).
#[test]
fn geo_relocation_reports_the_phase_error() {
    let file = repo().join("examples/scenarios/geo-relocation.toml");
    let o = nsel(&["plan", file.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let lambda_deg = v["final_error"]["lambda_deg"].as_f64().unwrap();
    assert!(lambda_deg.abs() < 1e-6, "{lambda_deg}");
    assert!(v["final_error_nonsingular"]["lambda"].as_f64().is_some());
    let total = v["total_dv_m_s"].as_f64().unwrap();
    let t = v["burns"].as_array().unwrap().last().unwrap()["t_s"]
        .as_f64()
        .unwrap();
    let formula = 2.0 * 42_164.0e3 * 10f64.to_radians() / (3.0 * t);
    assert!(total <= 1.01 * formula, "{total} vs {formula}");
    let o = nsel(&["plan", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains(", lambda "), "{}", stdout(&o));
    // A phase-free plan has no lambda_deg.
    let file = repo().join("examples/scenarios/example2-circularize.toml");
    let o = nsel(&["plan", file.to_str().unwrap(), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["final_error"].get("lambda_deg").is_none());
}

#[test]
fn plan_under_a_cap_below_the_smallest_feasible_one_exits_1_naming_it() {
    let out = nsel(&["plan", "--example", "2", "--max-dv-per-burn", "0.5"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        // Example 2's three revolutions, planned as one problem when one orbit cannot make the
        // change (which needs 1.66 m/s): a third of it.
        err.contains("max_dv_per_burn_m_s")
            && err.contains("smallest feasible cap is 0.554")
            && err.contains("3 revolutions planned as one problem"),
        "{err}"
    );
    // Above it the plan is made, and the table states the limit and the burns at the cap.
    let out = nsel(&[
        "plan",
        "--example",
        "2",
        "--max-dv-per-burn",
        "1.7",
        "--axes",
        "rtn",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("limits: max_dv_per_burn_m_s = 1.7") && table.contains("at cap"),
        "{table}"
    );
    assert!(table.contains("  max_dv_per_burn_m_s\n"), "{table}");
}

#[test]
fn bad_limit_flags_exit_65_naming_them() {
    let out = nsel(&["plan", "--example", "1", "--axes", "tx"]);
    assert_eq!(out.status.code(), Some(65));
    assert!(String::from_utf8_lossy(&out.stderr).contains("axes"));
    let out = nsel(&["plan", "--example", "1", "--max-dv-per-burn=-1"]);
    assert_eq!(out.status.code(), Some(65));
    assert!(String::from_utf8_lossy(&out.stderr).contains("max_dv_per_burn_m_s"));
}

#[test]
fn windows_utc_in_the_json_report_and_the_table() {
    let example = std::fs::read_to_string(repo().join("examples/scenarios/example3-general.toml"))
        .unwrap()
        .replace(
            "mu_km3_s2",
            "epoch = \"2027-01-01T00:00:00 UTC\"\nmu_km3_s2",
        )
        .replace(
            "revolutions = 3",
            "revolutions = 3\nstrategy = \"shooting\"",
        );
    let path = scratch("windows-utc.toml");
    std::fs::write(
        &path,
        format!(
            "{example}\n[limits]\nwindows_utc = [[\"2027-01-02T00:00:00 UTC\", \"2027-01-02T12:00:00 UTC\"]]\n"
        ),
    )
    .unwrap();
    let file = path.to_str().unwrap();
    let out = nsel(&["plan", file, "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let report: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(
        report["limits"]["windows_utc"][0],
        serde_json::json!(["2027-01-02T00:00:00.000", "2027-01-02T12:00:00.000"])
    );
    for b in report["burns"].as_array().unwrap() {
        if b["magnitude_m_s"].as_f64().unwrap() > 0.0 {
            let t = b["t_s"].as_f64().unwrap();
            assert!((86_400.0..=129_600.0).contains(&t), "{b}");
        }
    }
    let table = stdout(&nsel(&["plan", file]));
    assert!(
        table.contains("limits: windows_utc (s after the epoch) = [86400, 129600]"),
        "{table}"
    );
    // Without the epoch: exit 65 naming the key.
    std::fs::write(
        &path,
        std::fs::read_to_string(&path)
            .unwrap()
            .replace("epoch = \"2027-01-01T00:00:00 UTC\"\n", ""),
    )
    .unwrap();
    let out = nsel(&["plan", file]);
    assert_eq!(out.status.code(), Some(65));
    assert!(
        stderr(&out).contains("limits.windows_utc"),
        "{}",
        stderr(&out)
    );
}
