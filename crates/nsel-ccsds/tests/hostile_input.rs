//! Arbitrary and mangled input never panics the readers: it parses or it is a typed error.

use nsel_ccsds::{Epoch, TimeSystem, parse_oem, parse_opm, utf8_text};
use proptest::prelude::*;
use std::path::PathBuf;

fn example(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    std::fs::read_to_string(path).unwrap()
}

fn read_all(text: &str) {
    let _ = parse_opm(text, Some("fuzz"));
    let _ = parse_oem(text, Some("fuzz"));
    for line in text.lines().take(4) {
        let _ = Epoch::parse(line);
        let _ = Epoch::parse_in(line, TimeSystem::Utc);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        if let Ok(text) = utf8_text(&bytes, None) {
            read_all(text);
        }
        read_all(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mangled_messages_never_panic(
        which in 0usize..4,
        at in any::<prop::sample::Index>(),
        cut in 0usize..64,
        insert in "[ -~\n<>&;=\\[\\]]{0,24}",
    ) {
        let names = ["geo_maneuvers_no_delta_mass.opm", "keplerian_user_defined.opm", "state.xml", "geo_ephemeris.oem"];
        let text = example(names[which]);
        let mut start = at.index(text.len());
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = (start + cut).min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let mangled = format!("{}{}{}", &text[..start], insert, &text[end..]);
        read_all(&mangled);
    }

    #[test]
    fn epoch_strings_never_panic(text in "[0-9]{1,5}-[0-9]{1,3}(-[0-9]{1,2})?T[0-9]{1,2}:[0-9]{1,2}:[0-9]{1,2}(\\.[0-9]{0,12})?( (UTC|TAI|TT|TDB|GPST))?") {
        let _ = Epoch::parse(&text);
        if let Ok(e) = Epoch::parse_in(&text, TimeSystem::Utc) {
            let _ = e.format_utc();
        }
    }
}

#[test]
fn invalid_utf8_is_a_typed_error_with_its_line() {
    let err = utf8_text(b"CCSDS_OPM_VERS = 3.0\nX = \xff\n", Some("f.opm")).unwrap_err();
    assert!(
        matches!(err, nsel_ccsds::Error::Message { line: 2, .. }),
        "{err}"
    );
}

#[test]
fn xml_with_a_doctype_or_unknown_entity_is_refused() {
    let xml = example("state.xml");
    let doctype = xml.replacen("<opm ", "<!DOCTYPE opm [<!ENTITY x \"y\">]>\n<opm ", 1);
    assert!(parse_opm(&doctype, None).is_err());
    let entity = xml.replacen("GEOSAT-1", "GEO&x;", 1);
    assert!(parse_opm(&entity, None).is_err());
    let escaped = xml.replacen("GEOSAT-1", "GEO&amp;SAT&#45;1", 1);
    assert_eq!(
        parse_opm(&escaped, None).unwrap().metadata.object_name,
        "GEO&SAT-1"
    );
}

/// Found by the `ccsds_mutations` fuzz target (issue 17): a finite number in km whose value in m
/// overflows (`Y = 1e308`) was read as an infinite position. It is now an error at its line.
#[test]
fn numbers_that_overflow_in_si_units_are_refused() {
    let overflow = |text: &str, err: nsel_ccsds::Error| {
        let shown = err.to_string();
        assert!(shown.contains("overflows"), "{text}: {shown}");
    };
    for (file, from, to) in [
        ("gcrf.opm", "Y = 0.0", "Y = 1e308"),
        ("gcrf.opm", "Y_DOT = 3.0746599", "Y_DOT = -1.7e306"),
        (
            "geo_maneuvers_no_delta_mass.opm",
            "MAN_DV_2 = 0.0012 [km/s]",
            "MAN_DV_2 = 1e306 [km/s]",
        ),
        (
            "keplerian_user_defined.opm",
            "GM = 398600.4415 [km**3/s**2]",
            "GM = 1e300 [km**3/s**2]",
        ),
    ] {
        let text = example(file);
        assert!(parse_opm(&text, None).is_ok());
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text);
        overflow(to, parse_opm(&bad, None).unwrap_err());
    }
    let oem = example("geo_ephemeris.oem");
    let bad = oem.replacen(" 42164.137 0.0", " 42164.137 2e306", 1);
    assert_ne!(bad, oem);
    overflow("OEM line", parse_oem(&bad, None).unwrap_err());
}
