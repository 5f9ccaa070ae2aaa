//! An adaptive DOP853 integrator with dense output, generic over the ODE. It knows nothing of the
//! physics or of events: [`Dop853::step`] takes one accepted step and hands back its
//! [`DenseStep`], which the event search and the step handlers interpolate.

mod dop853;
mod tableau;

pub use dop853::Dop853;

use nalgebra::SVector;

use crate::{Error, Result};

/// A first-order system y' = f(t, y) of dimension `N`.
pub trait Ode<const N: usize> {
    /// The derivative f(t, y).
    fn derivative(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;
}

/// Step-size control settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component (in the units of y).
    pub atol: f64,
    /// Largest step, in the units of t (> 0).
    pub h_max: f64,
    /// Step budget of one integration.
    pub max_steps: usize,
}

impl Default for Settings {
    /// rtol = 1e-10, atol = 1e-4 (0.1 mm and 0.1 mm/s for an orbit in SI), h_max = 3 h, 1e6
    /// steps. At GEO this is 4 mm from a run at rtol = 1e-12 after 14 days of the full model
    /// (396 steps instead of 704), far below the model's own errors.
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-4,
            h_max: 10_800.0,
            max_steps: 1_000_000,
        }
    }
}

impl Settings {
    /// Checks that the tolerances and the step limit are positive and finite.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field.
    pub fn validate(&self) -> Result<()> {
        let check = |name, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    name,
                    value,
                    reason: "must be positive and finite",
                })
            }
        };
        check("rtol", self.rtol)?;
        check("atol", self.atol)?;
        check("h_max", self.h_max)
    }
}

/// One accepted step with its 7th-order continuous extension (Hairer, Norsett & Wanner 1993,
/// Sec II.6 and the DOP853 dense output `CONTD8`).
#[derive(Debug, Clone, PartialEq)]
pub struct DenseStep<const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// Step size (> 0).
    pub h: f64,
    coefficients: [SVector<f64, N>; 8],
}

impl<const N: usize> DenseStep<N> {
    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// The state at the start of the step.
    pub fn y0(&self) -> &SVector<f64, N> {
        &self.coefficients[0]
    }

    /// The interpolated state at `t`, which should lie in [t0, t0 + h] (extrapolation is allowed
    /// but loses accuracy).
    pub fn interpolate(&self, t: f64) -> SVector<f64, N> {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let r = &self.coefficients;
        let conpar = r[4] + (r[5] + (r[6] + r[7] * s) * s1) * s;
        r[0] + (r[1] + (r[2] + (r[3] + conpar * s1) * s) * s1) * s
    }
}
