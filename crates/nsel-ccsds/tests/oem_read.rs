//! Reading OEMs in KVN: an example from the layout of CCSDS 502.0-B-3 section 5, and rejections.

use nsel_ccsds::{
    Error, Frame, InterpolationMethod, Problem, TimeSystem, parse_oem, read_oem_file,
};
use std::path::PathBuf;

fn example() -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/geo_ephemeris.oem");
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn example_oem_with_covariance_and_accelerations() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/geo_ephemeris.oem");
    let oem = read_oem_file(path).unwrap();
    assert_eq!(oem.header.originator, "OPERATOR-X");
    assert_eq!(oem.segments.len(), 2);
    let [first, second] = [&oem.segments[0], &oem.segments[1]];
    assert_eq!(first.metadata.frame, Frame::Eme2000);
    let interpolation = first.metadata.interpolation.unwrap();
    assert_eq!(
        (interpolation.method, interpolation.degree),
        (InterpolationMethod::Lagrange, 2)
    );
    assert_eq!(first.states.len(), 3);
    assert_eq!(first.states[1].r_m[1], 1_843_700.0);
    assert_eq!(first.states[0].a_m_s2, None);
    assert_eq!(first.comments, ["epoch x y z vx vy vz (km, km/s)"]);
    assert_eq!(second.metadata.frame, Frame::Gcrf);
    assert_eq!(second.metadata.time_system, TimeSystem::Tai);
    assert_eq!(second.metadata.interpolation, None);
    assert_eq!(second.states[0].a_m_s2, Some([-0.2, -0.02, 0.0]));
    // 00:20:37 TAI is 00:20:00 UTC: the last state of the first arc.
    assert_eq!(second.states[0].epoch, first.states[2].epoch);
}

fn rejected(text: &str) -> (usize, String, Problem) {
    match parse_oem(text, Some("x.oem")).unwrap_err() {
        Error::Message {
            line,
            keyword,
            problem,
            ..
        } => (line, keyword, problem),
        other => panic!("{other}"),
    }
}

#[test]
fn oem_rejections_name_line_and_keyword() {
    let base = example();
    let cases = [
        ("REF_FRAME = EME2000", "REF_FRAME = TOD", 11, "REF_FRAME"),
        (
            "START_TIME = 2027-01-01T00:00:00",
            "START_TIME = 2027-01-01T00:00:61",
            13,
            "START_TIME",
        ),
        (
            "0.0 3.0746599 0.0",
            "0.0 3.07x 0.0",
            22,
            "ephemeris data line",
        ),
        (
            "42131.8 1843.7 0.0 -0.13442",
            "42131.8 1843.7 -0.13442",
            23,
            "ephemeris data line",
        ),
        (
            "2027-001T00:20:00",
            "2027-001T00:20:01",
            24,
            "ephemeris data line",
        ),
        (
            "OBJECT_ID = 2020-001A\nCENTER_NAME = EARTH\nREF_FRAME = EME2000",
            "CENTER_NAME = EARTH\nREF_FRAME = EME2000",
            6,
            "OBJECT_ID",
        ),
        (
            "INTERPOLATION_DEGREE = 2",
            "INTERPOLATION_DEGREE = two",
            18,
            "INTERPOLATION_DEGREE",
        ),
        ("COVARIANCE_STOP", "", 47, "COVARIANCE_STOP"),
    ];
    for (from, to, line, keyword) in cases {
        let text = base.replacen(from, to, 1);
        let (l, k, problem) = rejected(&text);
        assert_eq!((l, k.as_str()), (line, keyword), "{to}: {problem}");
    }
    let (line, keyword, problem) =
        rejected("CCSDS_OEM_VERS = 3.0\nCREATION_DATE = 2027-01-01T00:00:00\nORIGINATOR = X\n");
    assert_eq!(
        (line, keyword.as_str(), problem),
        (3, "META_START", Problem::Missing)
    );
    let (line, keyword, _) = rejected("CCSDS_OPM_VERS = 3.0\n");
    assert_eq!((line, keyword.as_str()), (1, "CCSDS_OEM_VERS"));
}

#[test]
fn repeated_epochs_are_read_and_decreasing_ones_rejected() {
    let base = example();
    let line_24 = "2027-001T00:20:00 42034.9 3684.6 0.0 -0.26864 3.06521 0.0";
    let repeated = base.replacen(line_24, &format!("{line_24}\n{line_24}"), 1);
    assert_eq!(
        parse_oem(&repeated, None).unwrap().segments[0].states.len(),
        4
    );
    let swapped = base.replacen("2027-01-01T00:00:00.000", "2027-01-01T00:15:00.000", 1);
    let (line, keyword, _) = rejected(&swapped);
    assert_eq!((line, keyword.as_str()), (23, "ephemeris data line"));
}
