//! Dispersed Monte Carlo runs of a scenario: zero sigmas reproduce the plan, results do not depend
//! on the pool or the chunking, feedback corrects the errors, failures are recorded per run.

use std::path::Path;

use nsel_core::plan::Strategy;
use nsel_core::plan::dispersion::ExecutionErrors;
use nsel_scenario::{Errors, Scenario};

fn example3(revolutions: usize, sigmas: ExecutionErrors) -> Scenario {
    let mut s = Scenario::paper_example(3).unwrap();
    s.config.revolutions = revolutions;
    s.errors = Errors { sigmas, seed: 42 };
    s
}

fn issue_sigmas() -> ExecutionErrors {
    ExecutionErrors {
        dv_magnitude_sigma: 0.01,
        dv_pointing_sigma: 0.5_f64.to_radians(),
        position_sigma: 100.0,
        velocity_sigma: 1e-3,
    }
}

#[test]
fn zero_sigmas_reproduce_the_plan_bit_for_bit() {
    for strategy in [Strategy::Feedback, Strategy::Shooting] {
        let mut s = example3(2, ExecutionErrors::default());
        s.config.strategy = strategy;
        let plan = s.plan().unwrap();
        for run in [0, 5] {
            assert_eq!(s.plan_dispersed(42, run).unwrap(), plan, "{strategy}");
        }
        let runs = s.monte_carlo(42, 3, 2, &|_| ());
        assert!(runs.total_dv.iter().all(|&dv| dv == plan.total_dv()));
        assert_eq!(&runs.final_error[..5], &plan.final_error_nonsingular());
    }
}

#[test]
fn results_do_not_depend_on_workers_or_chunks() {
    let s = example3(1, issue_sigmas());
    let serial = s.monte_carlo_chunk(42, 0, 40);
    let pooled = s.monte_carlo(42, 40, 3, &|_| ());
    let mut pieces = s.monte_carlo_chunk(42, 0, 13);
    let tail = s.monte_carlo_chunk(42, 13, 27);
    assert_eq!(tail.start, 13);
    pieces.total_dv.extend(&tail.total_dv);
    pieces.final_error.extend(&tail.final_error);
    for runs in [&pooled, &pieces] {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&runs.total_dv), bits(&serial.total_dv));
        assert_eq!(bits(&runs.final_error), bits(&serial.final_error));
    }
    assert_eq!(pooled.converged, serial.converged);
    assert_eq!(pooled.error, serial.error);
    // The runs differ from one another and from the undispersed plan.
    let nominal = s.plan().unwrap().total_dv();
    assert!(serial.total_dv.iter().all(|&dv| dv != nominal));
    assert_ne!(serial.total_dv[0], serial.total_dv[1]);
    assert_eq!(serial.failures(), 0);
}

/// Feedback corrects what the errors did: with burn errors alone, three orbits end far closer to
/// the target than one; with navigation errors too, the last orbit plans on a state 100 m and
/// 1 mm/s off, so the final error is that of the navigation (hundreds of metres in a), no longer
/// the kilometres of one orbit's linearisation.
#[test]
fn feedback_corrects_the_dispersions() {
    let burns_only = ExecutionErrors {
        position_sigma: 0.0,
        velocity_sigma: 0.0,
        ..issue_sigmas()
    };
    let worst_a = |revolutions: usize, sigmas: ExecutionErrors| {
        let r = example3(revolutions, sigmas).monte_carlo_chunk(42, 0, 20);
        assert_eq!(r.failures(), 0, "{:?}", r.error);
        r.final_error
            .chunks(r.columns)
            .map(|e| e[0].abs())
            .fold(0.0, f64::max)
    };
    let (one, three) = (worst_a(1, burns_only), worst_a(3, burns_only));
    let (one_nav, three_nav) = (worst_a(1, issue_sigmas()), worst_a(3, issue_sigmas()));
    println!(
        "worst |da| (m): burn errors {one} -> {three}; with navigation {one_nav} -> {three_nav}"
    );
    assert!(three < 1e-2 * one);
    assert!(three_nav < 0.2 * one_nav && three_nav > 10.0 * three);
    // Shooting plans on the estimate and flies the truth: it no longer lands exactly.
    let mut shooting = example3(1, issue_sigmas());
    shooting.config.strategy = Strategy::Shooting;
    let runs = shooting.monte_carlo_chunk(42, 0, 5);
    assert_eq!(runs.failures(), 0, "{:?}", runs.error);
    assert!(runs.converged.iter().all(|c| !c));
}

#[test]
fn failed_runs_are_recorded_not_raised() {
    let mut s = example3(1, issue_sigmas());
    // A lowest perigee above the orbit's: every run fails, and says why.
    s.config.min_radius = 50_000e3;
    let runs = s.monte_carlo(42, 4, 2, &|_| ());
    assert_eq!(runs.len(), 4);
    assert_eq!(runs.failures(), 4);
    assert!(runs.error[0].contains("perigee"), "{}", runs.error[0]);
    assert!(runs.total_dv.iter().all(|x| x.is_nan()));
}

#[test]
fn errors_table_is_read_and_checked() {
    let text = |errors: &str| {
        format!(
            "[initial]\na_km = 42164.0\ne = 0.2\ni_deg = 10.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0\n\
             [target]\na_km = 42164.1\ne = 0.21\ni_deg = 10.1\nraan_deg = 0.1\nargp_deg = 0.1\n\
             [plan]\nburn_spacing_deg = 5.0\nrevolutions = 1\n[errors]\n{errors}"
        )
    };
    let s = Scenario::parse(
        &text("dv_magnitude_sigma = 0.01\ndv_pointing_sigma_deg = 0.5\nposition_sigma_m = 100\nvelocity_sigma_m_s = 0.001\nseed = 42\n"),
        false,
        Path::new("mc.toml"),
    )
    .unwrap();
    assert_eq!(s.errors.seed, 42);
    assert_eq!(s.errors.sigmas.dv_pointing_sigma, 0.5_f64.to_radians());
    assert_eq!(s.errors.sigmas.position_sigma, 100.0);
    let bad = Scenario::parse(
        &text("dv_magnitude_sigma = -0.1\n"),
        false,
        Path::new("mc.toml"),
    );
    assert!(
        bad.unwrap_err()
            .to_string()
            .contains("errors.dv_magnitude_sigma")
    );
    let bad = Scenario::parse(&text("seed = -1\n"), false, Path::new("mc.toml"));
    assert!(bad.unwrap_err().to_string().contains("errors.seed"));
    let bad = Scenario::parse(&text("sigma = 1\n"), false, Path::new("mc.toml"));
    assert!(bad.is_err());
}

/// A phase target adds the mean-longitude error as a sixth column: with zero sigmas, the plan's.
#[test]
fn a_phase_target_adds_the_phase_column() {
    let text = include_str!("../../../examples/scenarios/geo-relocation.toml")
        .replace("dlambda_deg = 10.0", "dlambda_deg = 1.0")
        .replace("revolutions = 10", "revolutions = 3")
        .replace("strategy = \"shooting\"", "strategy = \"feedback\"");
    let mut s = Scenario::parse(&text, false, Path::new("relocation.toml")).unwrap();
    let plan = s.plan().unwrap();
    let runs = s.monte_carlo(42, 2, 2, &|_| ());
    assert_eq!(runs.columns, 6);
    assert_eq!(runs.names().last(), Some(&"error lambda (rad)"));
    assert_eq!(&runs.final_error[..5], &plan.final_error_nonsingular());
    assert_eq!(
        runs.final_error[5],
        plan.final_phase_error().unwrap().unwrap()
    );
    assert_eq!(runs.summary().len(), 7);
    // Dispersed, every column is filled and the phase error is of the order of the feedback's.
    s.errors = Errors {
        sigmas: issue_sigmas(),
        seed: 42,
    };
    let runs = s.monte_carlo(42, 4, 2, &|_| ());
    assert_eq!(runs.final_error.len(), 4 * 6);
    assert!(runs.final_error.iter().all(|x| x.is_finite()));
    assert!(
        runs.final_error
            .chunks(6)
            .all(|row| row[5] != 0.0 && row[5].abs() < 1e-2)
    );
    // Without a phase target, five columns, as before.
    assert_eq!(
        example3(1, issue_sigmas())
            .monte_carlo_chunk(42, 0, 1)
            .columns,
        5
    );
}
