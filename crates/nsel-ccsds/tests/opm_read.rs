//! Reading the example OPMs of `tests/data/`, written from the layout of CCSDS 502.0-B-3.

use nsel_ccsds::{
    Error, Frame, ManeuverFrame, Problem, TimeSystem, frame_bias, parse_opm, read_opm_file,
};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn utc(text: &str) -> nsel_ccsds::Epoch {
    nsel_ccsds::Epoch::parse_in(text, TimeSystem::Utc).unwrap()
}

#[test]
fn geo_opm_with_maneuvers_without_delta_mass() {
    let opm = read_opm_file(data("geo_maneuvers_no_delta_mass.opm")).unwrap();
    assert_eq!(opm.header.version, "3.0");
    assert_eq!(opm.header.originator, "OPERATOR-X");
    assert_eq!(
        opm.header.comments,
        ["GEO spacecraft, two planned station-keeping burns, no MAN_DELTA_MASS"]
    );
    assert_eq!(opm.metadata.object_name, "GEOSAT-1");
    assert_eq!(opm.metadata.object_id, "2020-001A");
    assert_eq!(opm.metadata.frame, Frame::Eme2000);
    assert_eq!(opm.metadata.time_system, TimeSystem::Utc);
    assert_eq!(opm.epoch, utc("2027-01-01T00:00:00"));
    assert_eq!(opm.r_m, [42_164_137.0, 0.0, 0.0]);
    assert!((opm.v_m_s[1] - 3074.6599).abs() < 1e-9);
    assert_eq!(opm.gm_m3_s2, None);
    let sc = opm.spacecraft.unwrap();
    assert_eq!(
        (sc.mass_kg, sc.srp_area_m2, sc.srp_coeff),
        (Some(2000.0), Some(20.0), Some(1.3))
    );
    assert_eq!(sc.drag_area_m2, None);
    assert_eq!(opm.maneuvers.len(), 2);
    let [first, second] = [opm.maneuvers[0], opm.maneuvers[1]];
    assert_eq!(first.epoch, utc("2027-01-01T06:00:00"));
    assert_eq!(second.epoch, utc("2027-01-01T18:00:00"), "day-of-year form");
    assert_eq!(first.delta_mass_kg, None);
    assert_eq!(first.frame, ManeuverFrame::Rtn);
    assert!((first.dv_m_s[1] - 1.2).abs() < 1e-12);
    assert!((second.dv_m_s[2] - 0.1).abs() < 1e-12);
    assert!(opm.comments.contains(&"Second burn".to_string()));
}

#[test]
fn keplerian_covariance_and_user_defined_are_accepted() {
    let opm = read_opm_file(data("keplerian_user_defined.opm")).unwrap();
    assert_eq!(opm.header.message_id.as_deref(), Some("OPM-2026-0042"));
    assert_eq!(opm.metadata.time_system, TimeSystem::Tai);
    // 00:00:37 TAI is midnight UTC in 2027.
    assert_eq!(opm.epoch, utc("2027-01-01T00:00:00"));
    assert_eq!(opm.gm_m3_s2, Some(3.986_004_415e14));
    assert_eq!(opm.r_m[1], -40_218_575.1);
    let sc = opm.spacecraft.unwrap();
    assert_eq!((sc.drag_area_m2, sc.drag_coeff), (Some(10.0), Some(2.3)));
    assert_eq!(opm.maneuvers[0].delta_mass_kg, Some(-0.5));
    assert_eq!(opm.maneuvers[0].duration_s, 132.6);
    assert_eq!(
        opm.user_defined,
        [
            ("EARTH_MODEL".to_string(), "WGS-84".to_string()),
            ("OPERATOR".to_string(), "Shift B".to_string())
        ]
    );
}

#[test]
fn gcrf_state_is_rotated_to_eme2000_by_the_frame_bias() {
    let opm = read_opm_file(data("gcrf.opm")).unwrap();
    assert_eq!(opm.metadata.frame, Frame::Gcrf);
    assert_eq!(opm.r_m, [42_164_137.0, 0.0, 0.0], "kept as read");
    let (r, v) = opm.state_eme2000();
    let b = frame_bias();
    for i in 0..3 {
        assert!((r[i] - b[i][0] * 42_164_137.0).abs() < 1e-6);
        assert!((v[i] - b[i][1] * opm.v_m_s[1]).abs() < 1e-12);
    }
    let moved = ((r[0] - opm.r_m[0]).powi(2) + r[1].powi(2) + r[2].powi(2)).sqrt();
    assert!((4.0..4.8).contains(&moved), "{moved} m");
}

#[test]
fn xml_opm_is_read_like_kvn() {
    let xml = read_opm_file(data("state.xml")).unwrap();
    let kvn = read_opm_file(data("geo_maneuvers_no_delta_mass.opm")).unwrap();
    assert_eq!(xml.header.comments, ["XML form of a GEO OPM"]);
    assert_eq!(xml.comments, ["State vector"]);
    assert_eq!(xml.metadata, kvn.metadata);
    assert_eq!(
        (xml.epoch, xml.r_m, xml.v_m_s),
        (kvn.epoch, kvn.r_m, kvn.v_m_s)
    );
    assert_eq!(xml.gm_m3_s2, Some(3.986_004_418e14));
    assert_eq!(xml.maneuvers.len(), 1);
    assert_eq!(xml.maneuvers[0].delta_mass_kg, Some(-0.1));
    assert_eq!(xml.maneuvers[0].dv_m_s, kvn.maneuvers[0].dv_m_s);
    assert_eq!(
        xml.user_defined,
        [("OPERATOR".to_string(), "Shift A".to_string())]
    );
}

#[test]
fn the_encoding_is_told_by_content_not_extension() {
    let text = std::fs::read_to_string(data("state.xml")).unwrap();
    let opm = parse_opm(&format!("\n  {text}"), Some("state.opm")).unwrap();
    assert_eq!(opm.metadata.object_name, "GEOSAT-1");
}

/// The error's source, line, keyword and problem.
fn rejection(name: &str) -> (Option<String>, usize, String, Problem) {
    match read_opm_file(data(name)).unwrap_err() {
        Error::Message {
            source_name,
            line,
            keyword,
            problem,
        } => (source_name, line, keyword, problem),
        other => panic!("{name}: {other}"),
    }
}

#[test]
fn a_missing_keyword_is_named_at_its_block() {
    let (source, line, keyword, problem) = rejection("bad_missing_keyword.opm");
    assert!(source.unwrap().ends_with("bad_missing_keyword.opm"));
    assert_eq!(
        (line, keyword.as_str(), problem),
        (9, "Y_DOT", Problem::Missing)
    );
}

#[test]
fn a_bad_number_is_named_at_its_line() {
    let (_, line, keyword, problem) = rejection("bad_number.opm");
    assert_eq!((line, keyword.as_str()), (11, "Y"));
    assert_eq!(
        problem,
        Problem::BadNumber {
            text: "0.0.1".to_string()
        }
    );
    let (_, line, keyword, _) = rejection("bad_number.xml");
    assert_eq!((line, keyword.as_str()), (27, "Y_DOT"));
}

#[test]
fn a_bad_date_is_named_at_its_line() {
    let (_, line, keyword, problem) = rejection("bad_date.opm");
    assert_eq!((line, keyword.as_str()), (9, "EPOCH"));
    assert!(matches!(problem, Problem::BadDate { ref text, .. } if text == "2027-02-30T00:00:00"));
}

#[test]
fn an_unsupported_frame_is_named() {
    let (_, line, keyword, problem) = rejection("bad_frame.opm");
    assert_eq!((line, keyword.as_str()), (7, "REF_FRAME"));
    assert_eq!(
        problem,
        Problem::UnsupportedFrame {
            frame: "ITRF2000".to_string()
        }
    );
    let message = read_opm_file(data("bad_frame.opm"))
        .unwrap_err()
        .to_string();
    assert!(
        message
            .contains("bad_frame.opm: line 7: REF_FRAME: unsupported reference frame `ITRF2000`"),
        "{message}"
    );
}

#[test]
fn other_rejections_name_line_and_keyword() {
    let base = std::fs::read_to_string(data("geo_maneuvers_no_delta_mass.opm")).unwrap();
    let cases = [
        ("X = 42164.137 [km]", "X = 42164.137 [m]", "X"),
        ("X = 42164.137 [km]", "X = nan [km]", "X"),
        ("TIME_SYSTEM = UTC", "TIME_SYSTEM = UT1", "TIME_SYSTEM"),
        ("CENTER_NAME = EARTH", "CENTER_NAME = MOON", "CENTER_NAME"),
        ("MASS = 2000.0 [kg]", "MASS = -1 [kg]", "MASS"),
        (
            "MAN_REF_FRAME = RTN",
            "MAN_REF_FRAME = TNW",
            "MAN_REF_FRAME",
        ),
        (
            "MAN_DURATION = 0.0 [s]",
            "MAN_DURATION = 0.0 [s]\nMAN_DELTA_MASS = 2 [kg]",
            "MAN_DELTA_MASS",
        ),
        (
            "SOLAR_RAD_COEFF = 1.3",
            "SOLAR_RAD_COEF = 1.3",
            "SOLAR_RAD_COEF",
        ),
        (
            "MASS = 2000.0 [kg]",
            "MASS = 2000.0 [kg]\nMASS = 1 [kg]",
            "MASS",
        ),
        ("X_DOT = 0.0 [km/s]", "X_DOT 0.0", "X_DOT"),
        ("ORIGINATOR = OPERATOR-X", "ORIGINATOR =", "ORIGINATOR"),
    ];
    for (from, to, keyword) in cases {
        let text = base.replacen(from, to, 1);
        let line = 1 + text[..text.find(to).unwrap()].matches('\n').count();
        let line = line + to.matches('\n').count();
        match parse_opm(&text, None).unwrap_err() {
            Error::Message {
                line: l,
                keyword: k,
                source_name,
                ..
            } => {
                assert_eq!((l, k.as_str(), source_name), (line, keyword, None), "{to}");
            }
            other => panic!("{to}: {other}"),
        }
    }
    let text = base.replacen("MAN_DV_3 = 0.0 [km/s]\n", "", 1);
    let err = parse_opm(&text, None).unwrap_err();
    assert!(
        matches!(err, Error::Message { line: 27, ref keyword, problem: Problem::Missing, .. } if keyword == "MAN_DV_3"),
        "{err}"
    );
    let err = parse_opm(
        &base.replacen("CCSDS_OPM_VERS = 3.0", "CCSDS_OEM_VERS = 3.0", 1),
        None,
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::Message { line: 1, ref keyword, .. } if keyword == "CCSDS_OPM_VERS"),
        "{err}"
    );
    let commented = format!("COMMENT first\nX = 1\n{base}");
    let err = parse_opm(&commented, None).unwrap_err();
    assert!(
        matches!(err, Error::Message { line: 2, ref keyword, .. } if keyword == "CCSDS_OPM_VERS"),
        "{err}"
    );
    let tnw = base.replacen("MAN_REF_FRAME = RTN", "MAN_REF_FRAME = TNW", 1);
    let err = parse_opm(&tnw, None).unwrap_err().to_string();
    assert!(
        err.contains("line 29: MAN_REF_FRAME: unsupported value `TNW`"),
        "{err}"
    );
}

#[test]
fn text_values_keep_brackets() {
    let base = std::fs::read_to_string(data("geo_maneuvers_no_delta_mass.opm")).unwrap();
    let named = parse_opm(&base.replacen("= GEOSAT-1", "= GEOSAT [1]", 1), None).unwrap();
    assert_eq!(named.metadata.object_name, "GEOSAT [1]");
}

#[test]
fn files_over_16_mib_are_refused() {
    let path = std::env::temp_dir().join(format!("nsel-ccsds-large-{}.opm", std::process::id()));
    let file = std::fs::File::create(&path).unwrap();
    file.set_len(nsel_ccsds::MAX_FILE_BYTES + 1).unwrap();
    let err = read_opm_file(&path).unwrap_err();
    std::fs::remove_file(&path).unwrap();
    assert!(matches!(err, Error::TooLarge { limit_bytes, .. } if limit_bytes == 16 * 1024 * 1024));
    let err = read_opm_file(data("no_such_file.opm")).unwrap_err();
    assert!(matches!(
        err,
        Error::Io {
            not_found: true,
            ..
        }
    ));
}
