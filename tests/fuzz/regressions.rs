//! Inputs the fuzz targets found defects with (issue 17), minimised, as plain tests.

use std::path::Path;

use nsel_scenario::{Scenario, ScenarioError};

/// `scenario_mutations`: valid elements whose Cartesian state overflows (a = 1.7e308 m, apoapsis
/// radius 2.6e308 m) passed validation, and `Scenario::initial_state` then failed on a scenario
/// documented as valid. The scenario is now refused at `initial`.
#[test]
fn scenario_whose_state_overflows_is_refused() {
    let text = "[initial]\na_km = 1.7e305\ne = 0.5\ni_deg = 0\nraan_deg = 0\nargp_deg = 0\n\
                f_deg = 180\n[change]\n[plan]\nburn_spacing_deg = 90\nrevolutions = 1\n";
    match Scenario::parse(text, false, Path::new("overflow.toml")) {
        Err(ScenarioError::Value { key, problem, .. }) => {
            assert_eq!(key, "initial");
            assert!(problem.contains("Cartesian state"), "{problem}");
        }
        other => panic!("{other:?}"),
    }
    // The same orbit at an ordinary size is accepted.
    let ordinary = text.replace("1.7e305", "42164");
    assert!(Scenario::parse(&ordinary, false, Path::new("ok.toml")).is_ok());
}
