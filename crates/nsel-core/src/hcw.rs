//! The Hill / Clohessy-Wiltshire model (Eq 36), the baseline the linear map is compared with.

use nalgebra::Matrix6;

use crate::frames::HillState;
use crate::math::{cos, require_finite, require_finite_result, sin};
use crate::{Error, Result};

/// State transition matrix of Eq (36) over `t` seconds with mean motion `n` (rad/s): the closed-form
/// solution of `x'' - 2n y' - 3n^2 x = 0`, `y'' + 2n x' = 0`, `z'' + n^2 z = 0`.
///
/// # Errors
/// Non-finite `t` or `n`, or `n <= 0`.
pub fn hcw_transition(n: f64, t: f64) -> Result<Matrix6<f64>> {
    require_finite("n", n)?;
    require_finite("t", t)?;
    if n <= 0.0 {
        return Err(Error::OutOfDomain {
            field: "n",
            value: n,
            expected: "n > 0 rad/s",
        });
    }
    let nt = n * t;
    let (s, c) = (sin(nt), cos(nt));
    #[rustfmt::skip]
    let phi = Matrix6::new(
        4.0 - 3.0 * c,          0.0, 0.0, s / n,               2.0 * (1.0 - c) / n,       0.0,
        6.0 * (s - nt),         1.0, 0.0, -2.0 * (1.0 - c) / n, (4.0 * s - 3.0 * nt) / n, 0.0,
        0.0,                    0.0, c,   0.0,                  0.0,                       s / n,
        3.0 * n * s,            0.0, 0.0, c,                    2.0 * s,                   0.0,
        -6.0 * n * (1.0 - c),   0.0, 0.0, -2.0 * s,             4.0 * c - 3.0,             0.0,
        0.0,                    0.0, -n * s, 0.0,               0.0,                       c,
    );
    require_finite_result("the HCW transition matrix", phi.iter())?;
    Ok(phi)
}

/// Propagates a Hill state `t` seconds with the HCW model (Eq 36).
///
/// # Errors
/// As [`hcw_transition`]; non-finite state.
pub fn hcw_propagate(state: &HillState, n: f64, t: f64) -> Result<HillState> {
    let x = state.to_vector();
    if let Some(&value) = x.iter().find(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            field: "Hill state",
            value,
        });
    }
    let y = hcw_transition(n, t)? * x;
    require_finite_result("the HCW state", y.iter())?;
    Ok(HillState::from_vector(&y))
}
