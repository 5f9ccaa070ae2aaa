//! Accuracy of the linear map against exact relative motion (Sec II.D, Table 1, Figs 2-3).

use alloc::vec::Vec;
use core::f64::consts::TAU;

use crate::elements::validate_mu;
use crate::frames::state_inertial_to_hill;
use crate::hcw::hcw_transition;
use crate::hill::{element_difference, hill_map};
use crate::kepler::propagate;
use crate::{CartesianState, ClassicalElements, Error, Result};

/// Position and velocity error of one model at one instant, m and m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelError {
    /// Norm of the Hill position error, m.
    pub position_m: f64,
    /// Norm of the Hill velocity error, m/s.
    pub velocity_m_s: f64,
}

/// One sample of the comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccuracySample {
    /// Time since the start, s.
    pub t: f64,
    /// Exact separation of the deputy from the chief, m.
    pub separation_m: f64,
    /// Error of the linear map of Eq (35).
    pub linear_map: ModelError,
    /// Error of the HCW model of Eq (36), started from the exact initial Hill state.
    pub hcw: ModelError,
}

/// The time history and the maxima of the comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyReport {
    /// Samples, evenly spaced in time.
    pub samples: Vec<AccuracySample>,
    /// Largest errors of the linear map over the span.
    pub linear_map_max: ModelError,
    /// Largest errors of HCW over the span.
    pub hcw_max: ModelError,
}

/// Table 1's chief: a = 42164 km, e = 1e-4, i = 0.001 deg, raan = argp = f = 0.
pub fn table1_chief() -> ClassicalElements {
    let deg = core::f64::consts::PI / 180.0;
    ClassicalElements {
        a: 42_164.0e3,
        e: 1e-4,
        i: 0.001 * deg,
        raan: 0.0,
        argp: 0.0,
        f: 0.0,
    }
}

/// Table 1's deputy: as the chief with e = 1.1e-4 and i = 0.002 deg.
pub fn table1_deputy() -> ClassicalElements {
    let deg = core::f64::consts::PI / 180.0;
    ClassicalElements {
        e: 1.1e-4,
        i: 0.002 * deg,
        ..table1_chief()
    }
}

/// Most samples [`linear_map_accuracy`] takes (each is a few hundred bytes).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Propagates chief and deputy exactly for `orbits` chief periods and compares, at `samples + 1`
/// evenly spaced instants, the exact Hill state (inertial differencing) with (a) the linear map
/// `A(e_c(t)) (e_d(t) - e_c(t))` of Eq (35) and (b) HCW (Eq 36) with the chief's mean motion.
///
/// # Errors
/// Invalid elements or `mu`; `orbits` not positive and finite; `samples` outside 1 to
/// [`MAX_SAMPLES`].
pub fn linear_map_accuracy(
    chief: &ClassicalElements,
    deputy: &ClassicalElements,
    orbits: f64,
    samples: usize,
    mu: f64,
) -> Result<AccuracyReport> {
    validate_mu(mu)?;
    crate::math::require_finite("orbits", orbits)?;
    if orbits <= 0.0 {
        return Err(Error::OutOfDomain {
            field: "orbits",
            value: orbits,
            expected: "> 0",
        });
    }
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(Error::OutOfDomain {
            field: "samples",
            value: samples as f64,
            expected: "1 to 10000000",
        });
    }
    let (c0, d0) = (chief.to_nonsingular()?, deputy.to_nonsingular()?);
    let n = c0.mean_motion(mu);
    let span = orbits * TAU / n;
    let exact_at = |t: f64| -> Result<_> {
        let (c, d) = (propagate(&c0, t, mu)?, propagate(&d0, t, mu)?);
        let hill = state_inertial_to_hill(
            &CartesianState::from_nonsingular(&c, mu)?,
            &CartesianState::from_nonsingular(&d, mu)?,
        )?;
        Ok((c, d, hill.to_vector()))
    };
    let x0 = exact_at(0.0)?.2;
    let error = |model: nalgebra::Vector6<f64>, exact: &nalgebra::Vector6<f64>| ModelError {
        position_m: (model.rows(0, 3) - exact.rows(0, 3)).norm(),
        velocity_m_s: (model.rows(3, 3) - exact.rows(3, 3)).norm(),
    };
    let mut out = Vec::with_capacity(samples + 1);
    for k in 0..=samples {
        let t = span * k as f64 / samples as f64;
        let (c, d, exact) = exact_at(t)?;
        let linear = hill_map(&c, mu)? * element_difference(&d, &c);
        let hcw = hcw_transition(n, t)? * x0;
        out.push(AccuracySample {
            t,
            separation_m: exact.rows(0, 3).norm(),
            linear_map: error(linear, &exact),
            hcw: error(hcw, &exact),
        });
    }
    let max_of = |pick: fn(&AccuracySample) -> ModelError| {
        out.iter().map(pick).fold(
            ModelError {
                position_m: 0.0,
                velocity_m_s: 0.0,
            },
            |m, e| ModelError {
                position_m: m.position_m.max(e.position_m),
                velocity_m_s: m.velocity_m_s.max(e.velocity_m_s),
            },
        )
    };
    Ok(AccuracyReport {
        linear_map_max: max_of(|s| s.linear_map),
        hcw_max: max_of(|s| s.hcw),
        samples: out,
    })
}
