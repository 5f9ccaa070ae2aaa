//! Writers to readers: what nsel writes reads back to the same values (1e-6 m, 1e-9 m/s).

use nsel_ccsds::{
    BurnOut, Epoch, Error, Frame, Interpolation, InterpolationMethod, ManeuverFrame, OemOut,
    OemSegmentOut, OemState, OpmOut, TimeSystem, parse_oem, parse_opm, rtn_basis, write_oem,
    write_opm,
};

fn utc(text: &str) -> Epoch {
    Epoch::parse_in(text, TimeSystem::Utc).unwrap()
}

fn geo_opm() -> OpmOut {
    let t0 = utc("2016-12-31T23:00:00");
    OpmOut {
        object_name: "GEOSAT-1".to_string(),
        object_id: "2020-001A".to_string(),
        creation_date: utc("2016-12-01T00:00:00"),
        comments: vec!["3 burns below 1e-6 m/s left out (sum 1.2e-6 m/s)".to_string()],
        epoch: t0,
        r_m: [42_164_136.987_654_3, -1_234.567_890_123, 0.001_234_567_8],
        v_m_s: [0.089_012_345_678, 3_074.659_876_543_21, -1.234e-7],
        mass_kg: Some(2000.0),
        srp_area_m2: Some(20.0),
        srp_coeff: Some(1.3),
        maneuvers: vec![
            BurnOut {
                epoch: t0.add_seconds(3599.5).unwrap(),
                delta_mass_kg: -0.123_456_789,
                dv_rtn_m_s: [1.0e-6, 1.234_567_890_123, -0.000_345],
            },
            BurnOut {
                epoch: t0.add_seconds(3601.0).unwrap(),
                delta_mass_kg: -0.05,
                dv_rtn_m_s: [0.0, -0.5, 0.25],
            },
        ],
    }
}

#[test]
fn opm_round_trip_keeps_state_and_burns() {
    let out = geo_opm();
    let text = write_opm(&out).unwrap();
    let back = parse_opm(&text, Some("written.opm")).unwrap();
    assert_eq!(back.header.version, "3.0");
    assert_eq!(back.header.originator, "nsel");
    assert_eq!(back.header.creation_date, out.creation_date);
    assert_eq!(back.header.comments, out.comments);
    assert_eq!(back.metadata.frame, Frame::Eme2000);
    assert_eq!(back.metadata.time_system, TimeSystem::Utc);
    assert_eq!(back.metadata.center_name, "EARTH");
    assert_eq!(back.epoch, out.epoch);
    for i in 0..3 {
        assert!((back.r_m[i] - out.r_m[i]).abs() < 1e-6, "r[{i}]");
        assert!((back.v_m_s[i] - out.v_m_s[i]).abs() < 1e-9, "v[{i}]");
    }
    let sc = back.spacecraft.unwrap();
    assert_eq!(
        (sc.mass_kg, sc.srp_area_m2, sc.srp_coeff),
        (Some(2000.0), Some(20.0), Some(1.3))
    );
    assert_eq!(back.maneuvers.len(), 2);
    for (read, written) in back.maneuvers.iter().zip(&out.maneuvers) {
        assert_eq!(read.epoch, written.epoch);
        assert_eq!(read.duration_s, 0.0);
        assert_eq!(read.frame, ManeuverFrame::Rtn);
        assert_eq!(read.delta_mass_kg, Some(written.delta_mass_kg));
        for i in 0..3 {
            assert!((read.dv_m_s[i] - written.dv_rtn_m_s[i]).abs() < 1e-12);
        }
    }
}

#[test]
fn opm_keys_are_in_the_standard_order() {
    let text = write_opm(&geo_opm()).unwrap();
    let keys: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split_once('=').map(|(k, _)| k.trim()))
        .collect();
    let expected = [
        "CCSDS_OPM_VERS",
        "CREATION_DATE",
        "ORIGINATOR",
        "OBJECT_NAME",
        "OBJECT_ID",
        "CENTER_NAME",
        "REF_FRAME",
        "TIME_SYSTEM",
        "EPOCH",
        "X",
        "Y",
        "Z",
        "X_DOT",
        "Y_DOT",
        "Z_DOT",
        "MASS",
        "SOLAR_RAD_AREA",
        "SOLAR_RAD_COEFF",
    ];
    assert_eq!(keys[..expected.len()], expected);
    let block = [
        "MAN_EPOCH_IGNITION",
        "MAN_DURATION",
        "MAN_DELTA_MASS",
        "MAN_REF_FRAME",
        "MAN_DV_1",
        "MAN_DV_2",
        "MAN_DV_3",
    ];
    assert_eq!(keys[expected.len()..expected.len() + 7], block);
    assert_eq!(keys[expected.len() + 7..], block);
    assert!(text.starts_with("CCSDS_OPM_VERS       = 3.0\nCOMMENT 3 burns"));
    assert!(text.contains("MAN_EPOCH_IGNITION   = 2016-12-31T23:59:59.500\n"));
    assert!(text.contains("MAN_DURATION         = 0.0 [s]\n"));
    assert!(text.contains("MAN_REF_FRAME        = RTN\n"));
    assert!(text.contains("X                    = 42164.13698765"));
}

#[test]
fn burns_straddling_the_leap_second_are_right_in_tai() {
    let out = geo_opm();
    let text = write_opm(&out).unwrap();
    // 3599.5 s after 23:00:00 is 23:59:59.5; 3601 s after it is 00:00:00 (the leap second counts).
    assert!(text.contains("= 2016-12-31T23:59:59.500\n"));
    assert!(text.contains("= 2017-01-01T00:00:00.000\n"));
    let back = parse_opm(&text, None).unwrap();
    assert_eq!(
        back.maneuvers[1]
            .epoch
            .seconds_since(back.maneuvers[0].epoch),
        1.5
    );
    let tai = back.maneuvers[1].epoch.format(TimeSystem::Tai, 3);
    assert_eq!(tai, "2017-01-01T00:00:37.000");
}

#[test]
fn the_opm_writer_refuses_invalid_messages() {
    let field_of = |out: &OpmOut| match write_opm(out).unwrap_err() {
        Error::Write {
            message: "OPM",
            field,
            ..
        } => field,
        other => panic!("{other}"),
    };
    let mut out = geo_opm();
    out.mass_kg = None;
    assert_eq!(field_of(&out), "mass_kg");
    out.maneuvers.clear();
    assert!(
        write_opm(&out)
            .unwrap()
            .lines()
            .all(|l| !l.starts_with("MASS"))
    );
    let mut out = geo_opm();
    out.maneuvers[1].delta_mass_kg = 0.0;
    assert_eq!(field_of(&out), "maneuvers[1].delta_mass_kg");
    let mut out = geo_opm();
    out.maneuvers[0].delta_mass_kg = -2000.0;
    assert_eq!(field_of(&out), "maneuvers[0].delta_mass_kg");
    let mut out = geo_opm();
    out.r_m[2] = f64::NAN;
    assert_eq!(field_of(&out), "r_m");
    let mut out = geo_opm();
    out.object_name = "A\nEPOCH = x".to_string();
    assert_eq!(field_of(&out), "object_name");
    let mut out = geo_opm();
    out.comments.push("two\nlines".to_string());
    assert_eq!(field_of(&out), "comments[1]");
}

#[test]
fn rtn_dv_of_the_opm_is_applied_in_the_pre_burn_basis() {
    // A reader applies MAN_DV_1..3 along R, T, N of the pre-burn state; check with a known case.
    let r = [0.0, 42_164_137.0, 0.0];
    let v = [-3074.66, 0.0, 0.0];
    let [radial, transverse, normal] = rtn_basis(r, v).unwrap();
    assert_eq!(radial, [0.0, 1.0, 0.0]);
    assert_eq!(transverse, [-1.0, 0.0, 0.0]);
    assert_eq!(normal, [0.0, 0.0, 1.0]);
    let text = write_opm(&geo_opm()).unwrap();
    let burn = parse_opm(&text, None).unwrap().maneuvers[1];
    let dv = burn.dv_eme2000(r, v).unwrap();
    assert_eq!(dv, [0.5, 0.0, 0.25]);
}

fn states(t0: Epoch, first: usize, n: usize, dv: f64) -> Vec<OemState> {
    (first..first + n)
        .map(|k| {
            let t = 600.0 * k as f64;
            let angle = 7.292_115e-5 * t;
            let (s, c) = angle.sin_cos();
            OemState {
                epoch: t0.add_seconds(t).unwrap(),
                r_m: [
                    42_164_137.123_456 * c,
                    42_164_137.123_456 * s,
                    1_234.567_891,
                ],
                v_m_s: [-3074.66 * s, 3074.66 * c + dv, 1e-7],
                a_m_s2: None,
            }
        })
        .collect()
}

fn two_arcs() -> OemOut {
    let t0 = utc("2016-12-31T23:30:00");
    let first = states(t0, 0, 4, 0.0);
    let second = states(t0, 3, 3, 1.5);
    OemOut {
        object_name: "GEOSAT-1".to_string(),
        object_id: "2020-001A".to_string(),
        creation_date: utc("2016-12-01T00:00:00"),
        comments: vec!["executed trajectory, two-body".to_string()],
        interpolation: Interpolation {
            method: InterpolationMethod::Hermite,
            degree: 5,
        },
        segments: vec![
            OemSegmentOut {
                comments: vec!["coast 1".to_string()],
                states: first,
            },
            OemSegmentOut {
                comments: vec![],
                states: second,
            },
        ],
    }
}

#[test]
fn oem_round_trip_keeps_every_state() {
    let out = two_arcs();
    let text = write_oem(&out).unwrap();
    let back = parse_oem(&text, Some("written.oem")).unwrap();
    assert_eq!(back.header.version, "3.0");
    assert_eq!(back.header.originator, "nsel");
    assert_eq!(back.segments.len(), 2);
    for (read, written) in back.segments.iter().zip(&out.segments) {
        let meta = &read.metadata;
        assert_eq!(meta.frame, Frame::Eme2000);
        assert_eq!(meta.time_system, TimeSystem::Utc);
        assert_eq!(meta.interpolation, Some(out.interpolation));
        assert_eq!(meta.start_time, written.states[0].epoch);
        assert_eq!(meta.stop_time, written.states.last().unwrap().epoch);
        assert_eq!(meta.useable_start_time, Some(meta.start_time));
        assert_eq!(meta.useable_stop_time, Some(meta.stop_time));
        assert_eq!(read.comments, written.comments);
        assert_eq!(read.states.len(), written.states.len());
        for (a, b) in read.states.iter().zip(&written.states) {
            assert_eq!(a.epoch, b.epoch);
            for i in 0..3 {
                assert!((a.r_m[i] - b.r_m[i]).abs() < 1e-6);
                assert!((a.v_m_s[i] - b.v_m_s[i]).abs() < 1e-9);
            }
        }
    }
    // The burn's epoch appears twice: the end of one arc, the start of the next (in the leap second).
    let stop = back.segments[0].metadata.stop_time;
    assert_eq!(stop, back.segments[1].metadata.start_time);
    assert_eq!(stop.format(TimeSystem::Utc, 3), "2016-12-31T23:59:60.000");
    assert!(text.contains("\nSTOP_TIME            = 2016-12-31T23:59:60.000\n"));
    let jump = back.segments[1].states[0].v_m_s[1] - back.segments[0].states[3].v_m_s[1];
    assert!((jump - 1.5).abs() < 1e-9);
}

#[test]
fn oem_layout_follows_the_standard() {
    let text = write_oem(&two_arcs()).unwrap();
    let meta: Vec<&str> = text
        .split("META_START\n")
        .nth(1)
        .unwrap()
        .split("META_STOP")
        .next()
        .unwrap()
        .lines()
        .map(|l| l.split('=').next().unwrap().trim())
        .collect();
    assert_eq!(
        meta,
        [
            "OBJECT_NAME",
            "OBJECT_ID",
            "CENTER_NAME",
            "REF_FRAME",
            "TIME_SYSTEM",
            "START_TIME",
            "USEABLE_START_TIME",
            "USEABLE_STOP_TIME",
            "STOP_TIME",
            "INTERPOLATION",
            "INTERPOLATION_DEGREE",
        ]
    );
    let data = text
        .lines()
        .find(|l| l.starts_with("2016-12-31T23:30:00.000 "))
        .unwrap();
    assert_eq!(data.split_whitespace().count(), 7);
    assert!(text.starts_with("CCSDS_OEM_VERS       = 3.0\n"));
}

#[test]
fn the_oem_writer_refuses_invalid_messages() {
    let field_of = |out: &OemOut| match write_oem(out).unwrap_err() {
        Error::Write {
            message: "OEM",
            field,
            ..
        } => field,
        other => panic!("{other}"),
    };
    let mut out = two_arcs();
    out.segments[1].states.clear();
    assert_eq!(field_of(&out), "segments[1].states");
    let mut out = two_arcs();
    out.segments[0].states.swap(1, 2);
    assert_eq!(field_of(&out), "segments[0].states[2]");
    let mut out = two_arcs();
    out.segments.swap(0, 1);
    assert_eq!(field_of(&out), "segments[1].states[0].epoch");
    let mut out = two_arcs();
    out.segments[0].states[0].v_m_s[0] = f64::INFINITY;
    assert_eq!(field_of(&out), "segments[0].states[0]");
    let mut out = two_arcs();
    out.segments.clear();
    assert_eq!(field_of(&out), "segments");
}
