//! The paper's Examples 1-3 (Tables 2-4), shared by the tests, the CLI, the bindings and the benches.

use core::f64::consts::PI;

use crate::plan::target::TargetElements;
use crate::{ClassicalElements, Error, Result};

/// A correction problem: where the spacecraft is, where it should be, and how to get there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperExample {
    /// Initial osculating classical elements.
    pub initial: ClassicalElements,
    /// Target classical elements (a, e, i, raan, argp); f is not controlled and is ignored.
    pub target: ClassicalElements,
    /// Burn spacing, rad.
    pub burn_spacing: f64,
    /// Correction orbits.
    pub revolutions: usize,
}

impl PaperExample {
    /// The target as controlled nonsingular elements.
    ///
    /// # Errors
    /// A target outside the element domain.
    pub fn target_elements(&self) -> Result<TargetElements> {
        let t = &self.target;
        TargetElements::from_classical(t.a, t.e, t.i, t.raan, t.argp)
    }
}

/// Example `k` (1, 2 or 3) of Sec IV.B: Table 2 (inclination change, 10 deg spacing, 1 orbit),
/// Table 3 (circularising at GEO, 30 deg, 3 orbits), Table 4 (general transfer, 5 deg, 3 orbits).
///
/// # Errors
/// [`Error::OutOfDomain`] for any other `k`.
pub fn paper_example(k: u32) -> Result<PaperExample> {
    let deg = PI / 180.0;
    let a = 42_164.0e3;
    let coe = |a, e, i_deg: f64, raan_deg: f64, argp_deg: f64| ClassicalElements {
        a,
        e,
        i: i_deg * deg,
        raan: raan_deg * deg,
        argp: argp_deg * deg,
        f: 0.0,
    };
    let (initial, target, spacing_deg, revolutions) = match k {
        1 => (
            coe(a, 1e-4, 10.0, 0.0, 0.0),
            coe(a, 1e-4, 10.001, 0.0, 0.0),
            10.0,
            1,
        ),
        2 => (
            coe(a, 0.01, 0.001, 0.0, 0.0),
            coe(a + 100.0, 0.0, 0.001, 0.0, 0.0),
            30.0,
            3,
        ),
        3 => (
            coe(a, 0.2, 10.0, 0.0, 0.0),
            coe(a + 100.0, 0.21, 10.1, 0.1, 0.1),
            5.0,
            3,
        ),
        _ => {
            return Err(Error::OutOfDomain {
                field: "example",
                value: k as f64,
                expected: "1, 2 or 3",
            });
        }
    };
    Ok(PaperExample {
        initial,
        target,
        burn_spacing: spacing_deg * deg,
        revolutions,
    })
}
