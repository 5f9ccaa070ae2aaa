//! Free drift (`nsel_scenario::propagate`): two-body constants and longitude drift, the
//! triaxiality acceleration at 30 E, equality with nsel-sim's own sampling, and the scenario keys
//! the models need.

use std::path::Path;

use nsel_core::{CartesianState, MU_EARTH};
use nsel_scenario::propagate::{Trajectory, propagate, propagate_state};
use nsel_scenario::{Dynamics, Epoch, Model, Scenario, ScenarioError, Spacecraft};
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::forces::GravityField;
use nsel_sim::propagator::Perturbed;

const DAY: f64 = 86_400.0;

/// 2027-01-01T00:00:00 UTC in TT seconds since J2000.
const T0: f64 = 852_033_669.184;

fn start() -> Epoch {
    Epoch::parse("2027-01-01T00:00:00 UTC").unwrap()
}

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::parse(text, false, Path::new("test.toml"))
}

/// A geostationary scenario (a = 42164.17 km, circular, equatorial) with `extra` appended.
fn geo_scenario(extra: &str) -> String {
    format!(
        r#"
epoch = "2027-01-01T00:00:00 UTC"
[initial]
a_km = 42164.17
e = 0.0
i_deg = 0.0
raan_deg = 0.0
argp_deg = 0.0
f_deg = 0.0
[change]
da_km = 1.0
[plan]
burn_spacing_deg = 30.0
revolutions = 1
{extra}
"#
    )
}

/// The radius of a circular equatorial orbit whose mean motion, J2 included, is the Earth's
/// rate (Vallado 2013, Eq 9-41), as in nsel-sim's acceptance tests.
fn geostationary_radius() -> f64 {
    let f = GravityField::eigen_6s().unwrap();
    let j2 = -5f64.sqrt() * f.c[2][0];
    let mut r = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    for _ in 0..5 {
        r = (MU_EARTH * (1.0 + 1.5 * j2 * (f.radius / r).powi(2)) / EARTH_ROTATION_RATE.powi(2))
            .cbrt();
    }
    r
}

fn geostationary_at(lon_deg: f64) -> CartesianState {
    EarthOrientation::default().earth_fixed_equatorial_state(
        T0,
        lon_deg.to_radians(),
        geostationary_radius(),
    )
}

/// Least-squares parabola lon(t) = c0 + c1 t + c2 t^2 over the trajectory (t in days); returns
/// (c1, 2 c2): the rate (deg/day) and the acceleration (deg/day^2).
fn fit(traj: &Trajectory) -> (f64, f64) {
    let lon = traj.unwrapped_longitude_deg();
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    for (s, &y) in traj.samples.iter().zip(&lon) {
        let t = s.t_s / DAY;
        let p = nalgebra::Vector3::new(1.0, t, t * t);
        m += p * p.transpose();
        b += p * y;
    }
    let c = m.lu().solve(&b).unwrap();
    (c[1], 2.0 * c[2])
}

#[test]
fn two_body_geostationary_keeps_its_elements_and_drifts_at_n_minus_earth_rate() {
    let scenario = parse(&geo_scenario("")).unwrap();
    assert_eq!(scenario.dynamics.model, Model::TwoBody);
    let traj = propagate(&scenario, 2.0 * DAY, 600.0).unwrap();
    assert_eq!(traj.samples.len(), 289);
    assert_eq!(traj.samples[288].t_s, 2.0 * DAY);
    let c0 = traj.samples[0].classical;
    for s in &traj.samples {
        assert!((s.classical.a - c0.a).abs() < 1e-6, "{}", s.classical.a);
        assert!(s.classical.e < 1e-12 && s.classical.i.abs() < 1e-12);
        // Equatorial in EME2000 is not in the equator of date: precession since J2000 tilts it
        // by about 0.15 deg in 2027.
        assert!(s.latitude_deg.abs() < 0.2, "{}", s.latitude_deg);
        assert!(s.longitude_deg > -180.0 && s.longitude_deg <= 180.0);
    }
    // The longitude moves at n - (the Earth's sidereal rate), with the sidereal rate of GMST
    // (IERS 2010 Eq 5.32: 1.002737909350795 ERA turns per UT1 day, 7.2921158553e-5 rad/s).
    let n = (MU_EARTH / 42_164_170f64.powi(3)).sqrt();
    let expected = (n - 7.292_115_855_3e-5).to_degrees() * DAY;
    let (rate, acc) = fit(&traj);
    let mean = traj.mean_longitude_drift_deg_day();
    println!("two-body drift: fit {rate:.6e}, mean {mean:.6e}, expected {expected:.6e} deg/day");
    assert!((rate - expected).abs() < 5e-5, "{rate} vs {expected}");
    assert!((mean - expected).abs() < 5e-5, "{mean} vs {expected}");
    assert!(acc.abs() < 1e-6, "{acc}");
    // The sub-satellite longitude of the first sample is the state's own.
    let eo = EarthOrientation::default();
    let ssp = eo.sub_satellite_point(T0, &traj.samples[0].state.r);
    assert_eq!(traj.samples[0].longitude_deg, ssp.longitude.to_degrees());
}

#[test]
fn perturbed_drift_at_30_east_accelerates_east_towards_75_east() {
    let gravity_only = Dynamics {
        sun: false,
        moon: false,
        srp: false,
        ..Dynamics::perturbed()
    };
    let traj = propagate_state(
        &geostationary_at(30.0),
        start(),
        &gravity_only,
        &Spacecraft::default(),
        MU_EARTH,
        2.0 * DAY,
        1800.0,
    )
    .unwrap();
    let (rate, acc) = fit(&traj);
    println!("8x8 at 30 E over 2 days: rate {rate:.4e} deg/day, acceleration {acc:.4e} deg/day^2");
    // Classical 1.77e-3 deg/day^2 (nsel-sim's 14-day fit: 1.776e-3); a 2-day fit sees the daily
    // terms too, so the band is wide, but the sign is the point: towards 75 E.
    assert!(acc > 0.0, "{acc}");
    assert!((acc - 1.77e-3).abs() < 0.3 * 1.77e-3, "{acc}");
    assert!((traj.samples[0].longitude_deg - 30.0).abs() < 1e-9);
}

#[test]
fn perturbed_samples_are_nsel_sims_own() {
    let text = geo_scenario(
        "[spacecraft]\nmass_kg = 3000.0\nsrp_area_m2 = 30.0\ncr = 1.3\n[dynamics]\nmodel = \"perturbed\"\ngravity = [4, 4]\n",
    );
    let scenario = parse(&text).unwrap();
    let traj = propagate(&scenario, 0.5 * DAY, 3600.0).unwrap();
    assert_eq!(traj.model, Model::Perturbed);
    let selection = scenario
        .dynamics
        .force_selection(&scenario.spacecraft)
        .unwrap();
    assert_eq!(selection.gravity, Some((4, 4)));
    let p = Perturbed::from_selection(&selection, EarthOrientation::default()).unwrap();
    let s0 = scenario.initial_state().unwrap();
    let theirs = p.sample(&s0, T0, 0.5 * DAY, 3600.0).unwrap();
    assert_eq!(traj.samples.len(), theirs.len());
    assert_eq!(traj.samples.len(), 13);
    for (ours, theirs) in traj.samples.iter().zip(&theirs) {
        assert_eq!(ours.state, theirs.state);
        assert_eq!(ours.t_s, theirs.t_tt_j2000_s - T0);
        let ssp = p.sub_satellite_point(theirs.t_tt_j2000_s, &theirs.state.r);
        assert_eq!(ours.latitude_deg, ssp.latitude.to_degrees());
    }
    assert_eq!(
        traj.samples[12].epoch.format_utc(),
        "2027-01-01T12:00:00.000000000"
    );
}

#[test]
fn perturbed_defaults_and_dynamics_keys() {
    let s = parse(&geo_scenario(
        "[dynamics]\nmodel = \"perturbed\"\nsrp = false\nut1_minus_utc_s = 0.1\n",
    ))
    .unwrap();
    assert_eq!(
        s.dynamics,
        Dynamics {
            srp: false,
            ut1_minus_utc_s: 0.1,
            ..Dynamics::perturbed()
        }
    );
    let bad = |extra: &str, key: &str| {
        let e = parse(&geo_scenario(extra)).unwrap_err();
        assert!(e.to_string().contains(key), "{extra}: {e}");
    };
    bad("[dynamics]\nmodel = \"n-body\"\n", "dynamics.model");
    bad(
        "[dynamics]\nmodel = \"perturbed\"\nsrp = false\ngravity = [13, 13]\n",
        "dynamics.gravity",
    );
    bad(
        "[dynamics]\nmodel = \"perturbed\"\nsrp = false\ngravity = [4, 5]\n",
        "dynamics.gravity",
    );
    bad("[dynamics]\nsun = false\n", "dynamics.sun");
    bad(
        "[dynamics]\nut1_minus_utc_s = 1.0\n",
        "dynamics.ut1_minus_utc_s",
    );
    bad("[dynamics]\nmodel = \"perturbed\"\ndrag = true\n", "drag");
}

#[test]
fn missing_srp_keys_are_named() {
    for (given, missing) in [
        ("", "spacecraft.mass_kg"),
        ("mass_kg = 3000.0\n", "spacecraft.srp_area_m2"),
        ("mass_kg = 3000.0\nsrp_area_m2 = 30.0\n", "spacecraft.cr"),
    ] {
        let text = geo_scenario(&format!(
            "[spacecraft]\n{given}[dynamics]\nmodel = \"perturbed\"\n"
        ));
        let e = parse(&text).unwrap_err();
        assert!(
            matches!(&e, ScenarioError::Key { key, .. } if key == missing),
            "{missing}: {e}"
        );
    }
    // Through the state-level entry (the Python path) the same key is named.
    let e = propagate_state(
        &geostationary_at(30.0),
        start(),
        &Dynamics::perturbed(),
        &Spacecraft::default(),
        MU_EARTH,
        DAY,
        600.0,
    )
    .unwrap_err();
    assert!(
        e.is_usage() && e.to_string().contains("spacecraft.mass_kg"),
        "{e}"
    );
}

#[test]
fn missing_epoch_is_named() {
    let without = geo_scenario("").replace("epoch = \"2027-01-01T00:00:00 UTC\"", "");
    let perturbed = format!("{without}[dynamics]\nmodel = \"perturbed\"\nsrp = false\n");
    let e = parse(&perturbed).unwrap_err();
    assert!(
        matches!(&e, ScenarioError::Key { key, problem, .. } if key == "epoch" && problem.contains("epoch = ")),
        "{e}"
    );
    // Two-body parses, but propagating it needs the epoch for the longitude.
    let s = parse(&without).unwrap();
    let e = propagate(&s, DAY, 600.0).unwrap_err();
    assert!(
        e.is_usage() && e.to_string().contains("epoch") && e.to_string().contains("longitude"),
        "{e}"
    );
}

#[test]
fn duration_and_step_limits() {
    let s = parse(&geo_scenario("")).unwrap();
    for (d, step, name) in [
        (0.0, 600.0, "duration_s"),
        (-DAY, 600.0, "duration_s"),
        (f64::NAN, 600.0, "duration_s"),
        (101.0 * 365.25 * DAY, 1e5, "duration_s"),
        (DAY, 0.5, "step_s"),
        (DAY, f64::INFINITY, "step_s"),
        (100.0 * 365.25 * DAY, 1.0, "step_s"),
    ] {
        let e = propagate(&s, d, step).unwrap_err();
        assert!(
            matches!(&e, ScenarioError::Argument { name: n, .. } if *n == name) && e.is_usage(),
            "{d} {step}: {e}"
        );
    }
    // A step longer than the span gives the start alone.
    assert_eq!(propagate(&s, 100.0, 600.0).unwrap().samples.len(), 1);
}

#[test]
fn scenario_with_dynamics_round_trips_through_postcard() {
    let s = parse(&geo_scenario(
        "[dynamics]\nmodel = \"perturbed\"\nsrp = false\ngravity = [6, 6]\n",
    ))
    .unwrap();
    // postcard, as the Python pickles.
    let bytes = postcard::to_allocvec(&s).unwrap();
    let back: Scenario = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(back, s);
}
