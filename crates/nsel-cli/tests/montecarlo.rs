//! `nsel montecarlo`: the same runs for any number of workers, in every format; bad usage is
//! exit code 2.

use std::path::Path;
use std::process::Command;

fn montecarlo(args: &[&str]) -> (i32, String, String) {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/montecarlo/example3-one-orbit.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_nsel"))
        .arg("montecarlo")
        .arg(scenario)
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn results_do_not_depend_on_the_workers() {
    let (code, one, err) = montecarlo(&["--runs", "24", "--workers", "1", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let (_, three, _) = montecarlo(&["--runs", "24", "--workers", "3", "--format", "csv"]);
    assert_eq!(one, three);
    assert_eq!(one.lines().count(), 25);
    assert!(one.starts_with("run,total_dv (m/s),error a (m)"));
    // Not a terminal: no progress bar on stderr.
    assert!(err.is_empty(), "{err}");
}

#[test]
fn table_and_json_summarise() {
    let (code, table, _) = montecarlo(&["--runs", "8", "--quiet"]);
    assert_eq!(code, 0);
    assert!(table.contains("8 runs, seed 42, 0 failed"), "{table}");
    assert!(table.contains("total_dv (m/s)"));
    let (code, json, _) = montecarlo(&["--runs", "8", "--format", "json", "--seed", "7"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["seed"], 7);
    assert_eq!(v["runs"], 8);
    assert_eq!(v["summary"].as_array().unwrap().len(), 6);
    assert_eq!(v["total_dv_m_s"].as_array().unwrap().len(), 8);
}

#[test]
fn bad_usage_is_exit_code_2() {
    assert_eq!(montecarlo(&["--runs", "0"]).0, 2);
    assert_eq!(montecarlo(&["--runs", "3", "--format", "opm"]).0, 2);
    assert_eq!(montecarlo(&["--runs", "3", "--workers", "0"]).0, 2);
}
