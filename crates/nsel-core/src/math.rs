//! Scalar math that works with `std` or with `libm` (no_std), plus angle helpers.

use core::f64::consts::{PI, TAU};

#[cfg(feature = "std")]
mod imp {
    pub fn sin(x: f64) -> f64 {
        x.sin()
    }
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
    pub fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    pub fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    pub fn hypot(x: f64, y: f64) -> f64 {
        x.hypot(y)
    }
    pub fn floor(x: f64) -> f64 {
        x.floor()
    }
    pub fn round(x: f64) -> f64 {
        x.round()
    }
    pub fn ln(x: f64) -> f64 {
        x.ln()
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    pub use libm::{atan2, cos, floor, hypot, log as ln, round, sin, sqrt};
}

pub(crate) use imp::*;

/// Wraps an angle to [0, 2 pi).
pub(crate) fn wrap_two_pi(x: f64) -> f64 {
    // `%` is the exact floating-point remainder, so huge angles do not lose the fraction.
    let r = x % TAU;
    let w = if r < 0.0 { r + TAU } else { r };
    if w >= TAU { 0.0 } else { w }
}

/// Wraps an angle to (-pi, pi].
pub(crate) fn wrap_pi(x: f64) -> f64 {
    let w = wrap_two_pi(x);
    if w > PI { w - TAU } else { w }
}

/// Returns an error naming `field` unless `value` is finite.
pub(crate) fn require_finite(field: &'static str, value: f64) -> crate::Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(crate::Error::NonFinite { field, value })
    }
}

/// Returns `Error::NonFiniteResult` unless every value is finite.
pub(crate) fn require_finite_result<'a>(
    what: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
) -> crate::Result<()> {
    if values.into_iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(crate::Error::NonFiniteResult { what })
    }
}
