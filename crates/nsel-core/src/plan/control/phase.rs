//! The control matrix over a horizon of several revolutions with the phase row: B of Eq (90)
//! repeated for every revolution, plus a sixth row, the change of the mean longitude at the end of
//! the horizon.
//!
//! The mean longitude `l = M + varpi` grows at the mean motion n, so a burn at time t_j changes
//! l at the horizon's end t_f through the impulse itself and through the drift of the changed a:
//!
//! ```text
//! dl(t_f) = sum_j [ dl/ddv_j + (dn/da) (da/ddv_j) (t_f - t_j) ] dv_j,   dn/da = -3 n / (2 a)
//! ```
//!
//! with dl/ddv_j from [`crate::gve::mean_longitude_row`] and da/ddv_j the a row of Eq (62), every
//! element frozen at the horizon's start as in Eqs (70)-(74). The times are those of the frozen
//! orbit: t_j = (l(lambda_j) - l(lambda_0)) / n, exact for a coast. Burns affect the later burn
//! times only to second order, so the row is the exact first-order map; shooting removes the rest.

use alloc::vec::Vec;

use nalgebra::DMatrix;

use crate::elements::{NonsingularElements, validate_mu};
use crate::gve::mean_longitude_row_unchecked;
use crate::kepler::mean_longitude;
use crate::math::require_finite_result;
use crate::plan::control::{burn_longitudes, burn_times, control_matrix};
use crate::{Error, Result};

/// Row of the mean longitude in a horizon's B (after the five rows of Eq 90).
pub const PHASE_ROW: usize = 5;

/// The linear map of a horizon of burns to the six controlled elements at its end.
#[derive(Debug, Clone, PartialEq)]
pub struct Horizon {
    /// The 6 x 3NR matrix: rows (a \[m\], xi, eta, zeta, psi, l \[rad\]) per burn (radial,
    /// in-track, cross-track, m/s), for N burns per revolution over R revolutions.
    pub b: DMatrix<f64>,
    /// True longitude of each burn, rad, not wrapped (Eq 95, continued over the revolutions).
    pub longitudes: Vec<f64>,
    /// Time of each burn on the frozen orbit, s after the horizon's start.
    pub times: Vec<f64>,
    /// Mean longitude of the frozen (unburnt) orbit at the last burn, rad, unwrapped: the phase
    /// the horizon would end with without burns.
    pub free_mean_longitude: f64,
}

impl Horizon {
    /// Duration of the horizon on the frozen orbit: the time of its last burn, s.
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

/// The horizon of `revolutions` correction orbits from `elements` with burns every `spacing`
/// (rad): B of Eq (90) for each revolution, then the phase row (see the module docs).
///
/// Units: m, rad, s, m/s; `mu` in m^3/s^2.
///
/// # Errors
/// Invalid elements, `mu` or spacing; [`Error::Revolutions`] for zero revolutions.
pub fn horizon_matrix(
    elements: &NonsingularElements,
    spacing: f64,
    revolutions: usize,
    mu: f64,
) -> Result<Horizon> {
    if revolutions == 0 {
        return Err(Error::Revolutions { revolutions: 0 });
    }
    let one = control_matrix(elements, spacing, mu)?;
    validate_mu(mu)?;
    let per_orbit = one.ncols() / 3;
    let orbit = burn_longitudes(elements.lambda, spacing)?;
    let l0 = mean_longitude(elements)?;
    let n = elements.mean_motion(mu);
    let dn_da = -1.5 * n / elements.a;
    let longitudes: Vec<f64> = (0..revolutions)
        .flat_map(|k| {
            orbit
                .iter()
                .map(move |&lambda| lambda + core::f64::consts::TAU * k as f64)
        })
        .collect();
    let times = burn_times(elements, &longitudes, mu)?;
    let t_final = times.last().copied().unwrap_or(0.0);
    let mut b = DMatrix::zeros(PHASE_ROW + 1, 3 * longitudes.len());
    for (j, (&lambda, &t)) in longitudes.iter().zip(&times).enumerate() {
        let column = 3 * j;
        let at = 3 * (j % per_orbit);
        // The five rows do not depend on the revolution (Eqs 70-74): copied, so they are the
        // one-orbit B bit for bit.
        b.view_mut((0, column), (PHASE_ROW, 3))
            .copy_from(&one.columns(at, 3));
        let impulsive = mean_longitude_row_unchecked(&elements.with_lambda(lambda), mu);
        for k in 0..3 {
            b[(PHASE_ROW, column + k)] = impulsive[k] + dn_da * one[(0, at + k)] * (t_final - t);
        }
    }
    require_finite_result("the horizon matrix B", b.iter())?;
    Ok(Horizon {
        b,
        longitudes,
        free_mean_longitude: l0 + n * t_final,
        times,
    })
}
