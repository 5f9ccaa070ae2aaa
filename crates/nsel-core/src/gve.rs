//! Gauss variational equations of the nonsingular set (Eqs 56-61) and their impulsive form
//! (Eqs 62-67).
//!
//! Every row was checked against central finite differences of the exact element change after a small
//! impulse applied in the inertial frame (tests `gve_matches_exact_impulse`); Eqs 56-61 are correct
//! as printed.

use nalgebra::{Matrix6x3, Vector6};

use crate::elements::{NonsingularElements, OrbitPoint, validate_mu};
use crate::frames::{FrameVector, Hill};
use crate::math::require_finite_result;
use crate::{Error, Result};

/// The 6x3 matrix G(e) of Eqs (56)-(61): `de/dt = G a_d + (0, 0, 0, 0, 0, h/r^2)`, with the
/// disturbing acceleration `a_d = (a_r, a_i, a_c)` in the local radial / in-track / cross-track
/// frame (m/s^2). Rows: (a \[m\], xi, eta, zeta, psi, lambda \[rad\]) per m/s^2, times s.
///
/// # Errors
/// Invalid elements or `mu`.
pub fn gve_matrix(n: &NonsingularElements, mu: f64) -> Result<Matrix6x3<f64>> {
    n.validate()?;
    validate_mu(mu)?;
    let g = gve_matrix_unchecked(n, mu);
    require_finite_result("the GVE matrix", g.iter())?;
    Ok(g)
}

/// Eqs (56)-(61) for validated input; also used to fill the control matrix B.
pub(crate) fn gve_matrix_unchecked(n: &NonsingularElements, mu: f64) -> Matrix6x3<f64> {
    let NonsingularElements {
        a,
        xi,
        eta,
        zeta,
        psi,
        ..
    } = *n;
    let OrbitPoint {
        sin_l: sl,
        cos_l: cl,
        p,
        r,
        h,
        c,
    } = n.orbit_point(mu);
    // The cross-track lever shared by Eqs (57), (58) and (61).
    let lever = (zeta * cl - psi * sl) / c;
    let k = r / (2.0 * h * c);
    let mut g = Matrix6x3::zeros();
    // Eq (56)
    g[(0, 0)] = 2.0 * a * a / h * (eta * sl - xi * cl);
    g[(0, 1)] = 2.0 * a * a / h * p / r;
    // Eq (57)
    g[(1, 0)] = -p * cl / h;
    g[(1, 1)] = ((p + r) * sl + r * xi) / h;
    g[(1, 2)] = -r * eta * lever / h;
    // Eq (58)
    g[(2, 0)] = p * sl / h;
    g[(2, 1)] = ((p + r) * cl + r * eta) / h;
    g[(2, 2)] = r * xi * lever / h;
    // Eq (59)
    g[(3, 2)] = k * ((1.0 - zeta * zeta) * sl - zeta * psi * cl);
    // Eq (60)
    g[(4, 2)] = k * ((1.0 - psi * psi) * cl - zeta * psi * sl);
    // Eq (61), the perturbation part
    g[(5, 2)] = -r / h * lever;
    g
}

/// The Keplerian drift of lambda, h / r^2, rad/s (first term of Eq 61).
///
/// # Errors
/// Invalid elements or `mu`.
pub fn longitude_rate(n: &NonsingularElements, mu: f64) -> Result<f64> {
    n.validate()?;
    validate_mu(mu)?;
    let r = n.radius();
    let rate = n.angular_momentum(mu) / (r * r);
    require_finite_result("the longitude rate", &[rate])?;
    Ok(rate)
}

/// First-order element change of an impulse `dv` (m/s, local frame) applied at `n` (Eqs 62-67):
/// `de = G(e) dv` with (da \[m\], dxi, deta, dzeta, dpsi, dlambda \[rad\]).
///
/// # Errors
/// Invalid elements, `mu` or non-finite `dv`.
pub fn impulse_element_change(
    n: &NonsingularElements,
    dv: FrameVector<Hill>,
    mu: f64,
) -> Result<Vector6<f64>> {
    let v = dv.into_vector();
    if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
        return Err(Error::NonFinite { field: "dv", value });
    }
    let de = gve_matrix(n, mu)? * v;
    require_finite_result("the element change", de.iter())?;
    Ok(de)
}
