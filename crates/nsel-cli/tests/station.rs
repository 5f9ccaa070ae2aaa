//! `nsel station-keep` through the real binary: a short campaign in every format, and bad
//! `[station]` tables.

use std::path::PathBuf;
use std::process::{Command, Output};

fn nsel(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nsel"))
        .args(args)
        .env("SOURCE_DATE_EPOCH", "1798761600")
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nsel-station-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Two 2-day cycles at 19.2 E with a 4x4 field: seconds in the test profile.
const SHORT: &str = r#"
name = "short"
epoch = "2027-01-01T00:00:00 UTC"
[spacecraft]
mass_kg = 3000.0
isp_s = 290.0
srp_area_m2 = 30.0
cr = 1.3
[dynamics]
model = "perturbed"
gravity = [4, 4]
[station]
longitude_deg = 19.2
cycle_days = 2
duration_days = 4
"#;

#[test]
fn a_short_campaign_in_every_format() {
    let path = scratch("short.toml", SHORT);
    let p = path.to_str().unwrap();
    let oem = path.with_extension("oem");
    let o = nsel(&[
        "station-keep",
        p,
        "--format",
        "json",
        "--oem",
        oem.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // stderr is not a terminal here: no progress line.
    assert!(o.stderr.is_empty());
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "dv_total_m_s",
        "dv_per_year_m_s",
        "dv_north_south_m_s",
        "dv_east_west_m_s",
        "dv_eccentricity_m_s",
        "max_abs_longitude_offset_deg",
        "max_abs_latitude_deg",
        "time_outside_box_s",
    ] {
        assert!(json[key].is_number(), "{key}");
    }
    assert_eq!(json["time_outside_box_s"], 0.0);
    assert_eq!(json["cycles"].as_array().unwrap().len(), 2);
    let maneuvers = json["maneuvers"].as_array().unwrap();
    assert!(!maneuvers.is_empty());
    for m in maneuvers {
        assert!(m["epoch_utc"].as_str().unwrap().starts_with("2027-01-0"));
        assert_eq!(m["dv_rtn_m_s"].as_array().unwrap().len(), 3);
        assert!(m["propellant_kg"].as_f64().unwrap() > 0.0);
    }
    let oem = std::fs::read_to_string(&oem).unwrap();
    // A segment from each cycle's start and from each maneuver.
    assert_eq!(oem.matches("META_START").count(), 2 + maneuvers.len());

    let csv = nsel(&["station-keep", p, "--format", "csv"]);
    let text = String::from_utf8_lossy(&csv.stdout);
    assert!(text.starts_with("cycle,epoch_utc,dv_r (m/s)"));
    assert_eq!(text.lines().count(), 1 + maneuvers.len());
    let opm = nsel(&["station-keep", p, "--format", "opm"]);
    assert_eq!(
        String::from_utf8_lossy(&opm.stdout)
            .matches("MAN_EPOCH_IGNITION")
            .count(),
        maneuvers.len()
    );
    let table = nsel(&["station-keep", p, "--quiet"]);
    assert!(String::from_utf8_lossy(&table.stdout).contains("time outside the box 0 s"));

    // --plot DIR: the four figures, each panel with its data; the box panels with dashed lines
    // at +-0.05 deg.
    let dir = path.with_file_name("plots");
    let _ = std::fs::remove_dir_all(&dir);
    let plotted = nsel(&["station-keep", p, "--plot", dir.to_str().unwrap()]);
    assert_eq!(plotted.status.code(), Some(0));
    let svg = |file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
    for (file, title, panels) in [
        ("longitude.svg", "short: longitude offset and box", 1),
        ("latitude.svg", "short: latitude and box", 1),
        (
            "vectors.svg",
            "short: inclination and eccentricity vectors",
            4,
        ),
        ("maneuvers.svg", "short: dv per maneuver", 2),
    ] {
        let text = svg(file);
        assert!(text.starts_with("<svg") && text.contains(title), "{file}");
        assert_eq!(text.matches(r##"stroke="#444""##).count(), panels, "{file}");
        let dashed = text.matches("stroke-dasharray").count();
        assert_eq!(dashed, if panels == 1 { 2 } else { 0 }, "{file}");
    }
    // A polyline of every sample (four days every 10 minutes) in each trajectory panel, and a
    // stem of every maneuver in each dv panel.
    let lon = svg("longitude.svg");
    let polyline = lon.split("<polyline points=\"").nth(1).unwrap();
    let samples = polyline.split('"').next().unwrap().split(' ').count();
    assert!(samples > 4 * 144, "{samples}");
    assert_eq!(
        svg("maneuvers.svg").matches("<circle").count(),
        2 * maneuvers.len()
    );
    let bad = nsel(&["station-keep", p, "--plot", p]);
    assert_eq!(bad.status.code(), Some(73));
}

#[test]
fn bad_station_tables_are_rejected_by_key() {
    let cases = [
        (
            "longitude_deg = 19.2",
            "longitude_deg = 19.2\nbox = 1",
            65,
            "box",
        ),
        ("longitude_deg = 19.2\n", "\n", 65, "station.longitude_deg"),
        ("cycle_days = 2", "cycle_days = 1", 65, "station.cycle_days"),
        (
            "model = \"perturbed\"\ngravity = [4, 4]",
            "model = \"two-body\"",
            65,
            "dynamics.model",
        ),
        (
            "[station]",
            "[station]\neccentricity = \"frozen\"",
            65,
            "station.eccentricity",
        ),
    ];
    for (from, to, code, key) in cases {
        let text = SHORT.replacen(from, to, 1);
        assert_ne!(text, SHORT, "{from}");
        let path = scratch("bad.toml", &text);
        let o = nsel(&["station-keep", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{to}: {err}");
        assert!(err.contains(key), "{to}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    let missing = nsel(&["station-keep", "/nonexistent/station.toml"]);
    assert_eq!(missing.status.code(), Some(66));
    let oem_format = nsel(&["station-keep", "x.toml", "--format", "oem"]);
    assert_eq!(oem_format.status.code(), Some(2));
}
