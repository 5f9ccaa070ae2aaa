//! Burn placement (Eq 95) and the control matrix B of Eqs (70)-(90); [`phase`]: B over a horizon of
//! revolutions with the mean-longitude row.

pub mod phase;

use alloc::vec::Vec;
use core::f64::consts::TAU;

use nalgebra::{DMatrix, Matrix5x3};

use crate::elements::{NonsingularElements, validate_mu};
use crate::gve::gve_matrix_unchecked;
use crate::math::{require_finite_result, round};
use crate::{Error, Result};

/// Number of burns per orbit, N = 360 deg / spacing (Sec IV.A).
///
/// # Errors
/// [`Error::BurnSpacing`] unless `spacing` (rad) is in (0, 2 pi] and divides 2 pi to 1e-9.
pub fn burn_count(spacing: f64) -> Result<usize> {
    let err = Error::BurnSpacing {
        spacing_deg: spacing.to_degrees(),
    };
    if !spacing.is_finite() || spacing <= 0.0 {
        return Err(err);
    }
    let n = TAU / spacing;
    let rounded = round(n);
    if rounded < 1.0 || (n - rounded).abs() > 1e-9 * rounded || rounded > u32::MAX as f64 {
        return Err(err);
    }
    Ok(rounded as usize)
}

/// True longitudes of the burns, `lambda_j = lambda_0 + j 2 pi / N`, j = 1..N (Eq 95); the last burn
/// is one full revolution after the start. Not wrapped.
///
/// # Errors
/// As [`burn_count`]; non-finite `lambda0`.
pub fn burn_longitudes(lambda0: f64, spacing: f64) -> Result<Vec<f64>> {
    crate::math::require_finite("lambda0", lambda0)?;
    let n = burn_count(spacing)?;
    // j * (2 pi / N) rather than a running sum, so the last burn is exactly one turn on.
    Ok((1..=n)
        .map(|j| lambda0 + TAU * j as f64 / n as f64)
        .collect())
}

/// Times of burns at true longitudes `longitudes` (rad, unwrapped, increasing from
/// `elements.lambda`) on the frozen orbit `elements`, s after it is at `elements.lambda`:
/// `t_j = (l(lambda_j) - l(lambda_0)) / n`, with the mean longitude l of
/// [`crate::kepler::mean_longitude`] (exact for a coast; the leg's earlier burns move the flown
/// times only to second order).
///
/// # Errors
/// Invalid elements or `mu`; non-finite longitudes.
pub fn burn_times(elements: &NonsingularElements, longitudes: &[f64], mu: f64) -> Result<Vec<f64>> {
    let (e, varpi) = crate::kepler::validated(elements, mu)?;
    let mean_longitude = |lambda| crate::kepler::mean_longitude_at(elements, lambda, e, varpi);
    let l0 = mean_longitude(elements.lambda)?;
    let n = elements.mean_motion(mu);
    longitudes
        .iter()
        .map(|&lambda| Ok((mean_longitude(lambda)? - l0) / n))
        .collect()
}

/// The 5 x 3N control matrix B of Eq (90): column block j maps the j-th burn (radial, in-track,
/// cross-track, m/s) to the change in (a \[m\], xi, eta, zeta, psi). Every element is frozen at the
/// start of the correction orbit except r_j and lambda_j (Eqs 70-74), so block j is the first five
/// rows of the GVE matrix (Eqs 62-66) at the frozen elements with lambda = lambda_j.
///
/// # Errors
/// Invalid elements, `mu` or spacing.
pub fn control_matrix(
    elements: &NonsingularElements,
    spacing: f64,
    mu: f64,
) -> Result<DMatrix<f64>> {
    elements.validate()?;
    validate_mu(mu)?;
    let longitudes = burn_longitudes(elements.lambda, spacing)?;
    control_matrix_at(elements, &longitudes, mu)
}

/// The 5 x 3K control matrix of burns at any true longitudes (rad, e.g. the free locations of
/// [`crate::plan::free`]): column block j is [`control_block`] at `longitudes[j]`. Eq (90) is the
/// case of the grid of Eq (95).
///
/// # Errors
/// Invalid elements or `mu`; a result that is not finite.
pub fn control_matrix_at(
    elements: &NonsingularElements,
    longitudes: &[f64],
    mu: f64,
) -> Result<DMatrix<f64>> {
    elements.validate()?;
    validate_mu(mu)?;
    let mut b = DMatrix::zeros(5, 3 * longitudes.len());
    for (j, &lambda) in longitudes.iter().enumerate() {
        b.view_mut((0, 3 * j), (5, 3))
            .copy_from(&control_block_unchecked(elements, lambda, mu));
    }
    require_finite_result("the control matrix B", b.iter())?;
    Ok(b)
}

/// One column block of B (Eqs 70-74): the first five rows of the GVE matrix (Eqs 62-66) at the
/// frozen `elements` with the true longitude moved to `lambda` (rad). Units: rows a \[m\], xi,
/// eta, zeta, psi per m/s of (radial, in-track, cross-track) velocity change.
///
/// # Errors
/// Invalid elements or `mu`; a non-finite `lambda` or result.
pub fn control_block(
    elements: &NonsingularElements,
    lambda: f64,
    mu: f64,
) -> Result<Matrix5x3<f64>> {
    elements.validate()?;
    validate_mu(mu)?;
    crate::math::require_finite("lambda", lambda)?;
    let block = control_block_unchecked(elements, lambda, mu);
    require_finite_result("the control matrix B", block.iter())?;
    Ok(block)
}

/// [`control_block`] for validated input.
pub(crate) fn control_block_unchecked(
    elements: &NonsingularElements,
    lambda: f64,
    mu: f64,
) -> Matrix5x3<f64> {
    gve_matrix_unchecked(&elements.with_lambda(lambda), mu)
        .fixed_rows::<5>(0)
        .into_owned()
}
