//! Targets 1 and 2: the scenario parser (TOML and JSON) and the OPM/OEM readers, on arbitrary
//! bytes and on mutations of valid files. An accepted scenario small enough to plan quickly is
//! planned, and its plan and JSON report are checked.

use std::path::Path;

use nsel::plan::burn_count;
use nsel_scenario::Scenario;
use nsel_scenario::report::plan_json;

use crate::budget::{CI_TIME, Counter};
use crate::bytes::Bytes;
use crate::common::invariants::{check_plan, is_plan_error};
use crate::mutate::mutate;

/// The example scenarios: seeds of the mutation target.
const SCENARIOS: [&str; 4] = [
    include_str!("../../examples/scenarios/example1-inclination.toml"),
    include_str!("../../examples/scenarios/example2-circularize.toml"),
    include_str!("../../examples/scenarios/example3-general.toml"),
    include_str!("../../examples/scenarios/geo-station-keeping.toml"),
];

/// Valid messages of the reader tests: seeds of the mutation targets.
const OPMS: [&str; 4] = [
    include_str!("../../crates/nsel-ccsds/tests/data/gcrf.opm"),
    include_str!("../../crates/nsel-ccsds/tests/data/geo_maneuvers_no_delta_mass.opm"),
    include_str!("../../crates/nsel-ccsds/tests/data/keplerian_user_defined.opm"),
    include_str!("../../crates/nsel-ccsds/tests/data/state.xml"),
];
const OEM: &str = include_str!("../../crates/nsel-ccsds/tests/data/geo_ephemeris.oem");

/// Most burns (per orbit x revolutions) of a parsed scenario that the targets go on to plan.
const MAX_PLANNED_BURNS: usize = 72;

/// Parses `text`; an accepted scenario is planned when small, and an Ok plan must meet its
/// invariants and give a JSON report without NaN (serde writes NaN as `null`) that parses.
fn check_scenario(text: &str, json: bool) -> Option<Scenario> {
    let scenario = match Scenario::parse(text, json, Path::new("fuzz.toml")) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return None;
        }
    };
    let config = &scenario.config;
    let burns = burn_count(config.burn_spacing).expect("a validated spacing");
    if burns.saturating_mul(config.revolutions) <= MAX_PLANNED_BURNS {
        let initial = scenario
            .initial_state()
            .unwrap_or_else(|e| panic!("{e:?}: the state of a validated scenario\n{text}"));
        match scenario.plan() {
            Ok(plan) => {
                if let Err(broken) = check_plan(&initial, config, &plan) {
                    panic!("{broken}\nscenario:\n{text}");
                }
                let report = plan_json(&scenario, &plan).expect("a report of a valid plan");
                let value: serde_json::Value = serde_json::from_str(&report).expect("JSON parses");
                if let Some(path) = null_number(&value, "") {
                    panic!("NaN (null) at {path} in the report of\n{text}");
                }
            }
            Err(e) => assert!(is_plan_error(&e), "{e:?} from\n{text}"),
        }
    }
    Some(scenario)
}

/// The path of the first `null` in the report other than the optional `name`.
fn null_number(value: &serde_json::Value, path: &str) -> Option<String> {
    use serde_json::Value;
    match value {
        Value::Null if path != "/name" => Some(path.to_owned()),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(k, v)| null_number(v, &format!("{path}/{k}"))),
        Value::Object(map) => map
            .iter()
            .find_map(|(k, v)| null_number(v, &format!("{path}/{k}"))),
        _ => None,
    }
}

/// Scenario TOML from arbitrary bytes (invalid UTF-8 replaced, as a lossy reader would).
#[test]
fn scenario_toml() {
    static COUNT: Counter = Counter::new("scenario_toml");
    bolero::check!()
        .with_test_time(CI_TIME)
        .for_each(|input: &[u8]| {
            COUNT.run(|| {
                check_scenario(&String::from_utf8_lossy(input), false);
            })
        });
    COUNT.report();
}

/// Scenario JSON from arbitrary bytes.
#[test]
fn scenario_json() {
    static COUNT: Counter = Counter::new("scenario_json");
    bolero::check!()
        .with_test_time(CI_TIME)
        .for_each(|input: &[u8]| {
            COUNT.run(|| {
                check_scenario(&String::from_utf8_lossy(input), true);
            })
        });
    COUNT.report();
}

/// Mutated example scenarios; a mutant that is also valid TOML is checked as JSON too, and both
/// encodings of the same content must give the same scenario.
#[test]
fn scenario_mutations() {
    static COUNT: Counter = Counter::new("scenario_mutations");
    bolero::check!()
        .with_test_time(CI_TIME)
        .for_each(|input: &[u8]| {
            COUNT.run(|| {
                let mut b = Bytes::new(input);
                let seed = SCENARIOS[b.below(SCENARIOS.len())];
                let text = mutate(seed, &mut b);
                let from_toml = check_scenario(&text, false);
                // JSON has no NaN or infinity: only mutants without them translate.
                let value = toml::from_str::<toml::Value>(&text).ok().filter(all_finite);
                if let Some(value) = value {
                    let json = serde_json::to_string(&value).expect("JSON of a TOML value");
                    let from_json = check_scenario(&json, true);
                    assert_eq!(from_toml, from_json, "TOML and JSON disagree on\n{text}");
                }
            })
        });
    COUNT.report();
}

/// Whether every float in a TOML value is finite.
fn all_finite(value: &toml::Value) -> bool {
    match value {
        toml::Value::Float(x) => x.is_finite(),
        toml::Value::Array(items) => items.iter().all(all_finite),
        toml::Value::Table(table) => table.values().all(all_finite),
        _ => true,
    }
}

/// Checks a message reader on `text`: no panic, an error that names something, finite states.
fn check_opm(text: &str) {
    match nsel_ccsds::parse_opm(text, Some("fuzz.opm")) {
        Ok(opm) => {
            let (r, v) = opm.state_eme2000();
            assert!(r.iter().chain(&v).all(|x| x.is_finite()), "{opm:?}");
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

fn check_oem(text: &str) {
    match nsel_ccsds::parse_oem(text, Some("fuzz.oem")) {
        Ok(oem) => {
            for state in oem.segments.iter().flat_map(|s| &s.states) {
                let numbers = state.r_m.iter().chain(&state.v_m_s);
                assert!(numbers.into_iter().all(|x| x.is_finite()), "{state:?}");
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// OPM (KVN or XML) and OEM from arbitrary bytes, through the UTF-8 check the file readers use.
#[test]
fn ccsds_bytes() {
    static COUNT: Counter = Counter::new("ccsds_bytes");
    bolero::check!()
        .with_test_time(CI_TIME)
        .for_each(|input: &[u8]| {
            COUNT.run(|| match nsel_ccsds::utf8_text(input, None) {
                Ok(text) => {
                    check_opm(text);
                    check_oem(text);
                }
                Err(e) => assert!(e.to_string().contains("line")),
            })
        });
    COUNT.report();
}

/// Mutated valid OPMs (KVN and XML) and OEMs.
#[test]
fn ccsds_mutations() {
    static COUNT: Counter = Counter::new("ccsds_mutations");
    bolero::check!()
        .with_test_time(CI_TIME)
        .for_each(|input: &[u8]| {
            COUNT.run(|| {
                let mut b = Bytes::new(input);
                match b.below(OPMS.len() + 1) {
                    k if k < OPMS.len() => check_opm(&mutate(OPMS[k], &mut b)),
                    _ => check_oem(&mutate(OEM, &mut b)),
                }
            })
        });
    COUNT.report();
}
