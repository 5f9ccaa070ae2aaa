//! The execution-error model of `plan::dispersion`: its statistics match its sigmas, its draws are
//! pure functions of (seed, run, revolution, burn), zero sigmas leave everything exact.

use nsel_core::CartesianState;
use nsel_core::frames::{FrameVector, Hill};
use nsel_core::plan::dispersion::{Dispersion, ExecutionErrors};

fn dispersion(errors: ExecutionErrors, run: u64) -> Dispersion {
    Dispersion {
        errors,
        seed: 42,
        run,
    }
}

/// 1e4 burns of 1 m/s in varied directions: the executed magnitude error and the two
/// perpendicular pointing components have sample sigmas within 5% of their inputs.
#[test]
fn executed_errors_have_the_input_sigmas() {
    let errors = ExecutionErrors {
        dv_magnitude_sigma: 0.01,
        dv_pointing_sigma: 0.5_f64.to_radians(),
        ..ExecutionErrors::default()
    };
    let n = 10_000;
    let (mut sum_m, mut sum_m2, mut sum_theta2) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let a = k as f64 * 0.37;
        let commanded = FrameVector::<Hill>::new(a.cos(), a.sin() * 0.6, a.sin() * 0.8);
        let executed = dispersion(errors, k / 72).burn(0, (k % 72) as usize + 1, commanded);
        let (c, e) = (commanded.into_vector(), executed.into_vector());
        let m = e.norm() / c.norm() - 1.0;
        sum_m += m;
        sum_m2 += m * m;
        let theta = c.normalize().cross(&e.normalize()).norm().asin();
        sum_theta2 += theta * theta;
    }
    let nf = n as f64;
    let mean_m = sum_m / nf;
    let sigma_m = (sum_m2 / nf - mean_m * mean_m).sqrt();
    // theta^2 is the sum of the squares of the two perpendicular components.
    let sigma_p = (sum_theta2 / (2.0 * nf)).sqrt();
    println!(
        "magnitude sigma {sigma_m:.6} (input 0.01), pointing sigma {:.5} deg (input 0.5)",
        sigma_p.to_degrees()
    );
    assert!(
        (sigma_m / 0.01 - 1.0).abs() < 0.05,
        "magnitude sigma {sigma_m}"
    );
    assert!(
        mean_m.abs() < 3.0 * 0.01 / nf.sqrt() + 1e-12,
        "mean {mean_m}"
    );
    assert!(
        (sigma_p / errors.dv_pointing_sigma - 1.0).abs() < 0.05,
        "pointing sigma {sigma_p}"
    );
}

#[test]
fn draws_depend_on_the_run_and_burn_only() {
    let errors = ExecutionErrors {
        dv_magnitude_sigma: 0.01,
        dv_pointing_sigma: 0.01,
        position_sigma: 100.0,
        velocity_sigma: 1e-3,
    };
    let dv = FrameVector::<Hill>::new(0.1, -0.2, 0.3);
    let a = dispersion(errors, 7).burn(2, 5, dv);
    assert_eq!(a, dispersion(errors, 7).burn(2, 5, dv));
    assert_ne!(a, dispersion(errors, 8).burn(2, 5, dv));
    assert_ne!(a, dispersion(errors, 7).burn(2, 6, dv));
    let truth = CartesianState {
        r: [42_164e3, 0.0, 0.0].into(),
        v: [0.0, 3074.7, 0.0].into(),
    };
    let e1 = dispersion(errors, 7).navigation(0, &truth).unwrap();
    assert_eq!(e1, dispersion(errors, 7).navigation(0, &truth).unwrap());
    assert_ne!(e1, dispersion(errors, 7).navigation(1, &truth).unwrap());
    // Radial, in-track, cross-track: here x, y, z.
    let dr = e1.r - truth.r;
    assert!(dr.norm() > 1.0 && dr.norm() < 1000.0, "{dr}");
}

#[test]
fn zero_sigmas_are_exact() {
    let zero = dispersion(ExecutionErrors::default(), 3);
    let dv = FrameVector::<Hill>::new(-0.0, 1e-3, 2.5);
    assert_eq!(zero.burn(0, 1, dv).to_array(), dv.to_array());
    let truth = CartesianState {
        r: [1.0, -0.0, 4.2e7].into(),
        v: [3e3, 0.0, -0.0].into(),
    };
    assert_eq!(zero.navigation(0, &truth).unwrap(), truth);
    assert!(ExecutionErrors::default().is_zero());
    let bad = ExecutionErrors {
        position_sigma: -1.0,
        ..ExecutionErrors::default()
    };
    assert!(bad.validate().is_err());
}
