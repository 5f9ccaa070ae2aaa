//! Gauss variational equations of the nonsingular set (Eqs 56-61) and their impulsive form
//! (Eqs 62-67).
//!
//! Every row was checked against central finite differences of the exact element change after a small
//! impulse applied in the inertial frame (tests `gve_matches_exact_impulse`); Eqs 56-61 are correct
//! as printed.

use nalgebra::{Matrix6x3, Vector6};

use crate::elements::{NonsingularElements, OrbitPoint, validate_mu};
use crate::frames::{FrameVector, Hill};
use crate::math::{atan2, cos, hypot, require_finite_result, sin, sqrt};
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

/// The impulsive change of the mean longitude `l = M + varpi` per unit impulse, rad per m/s, in
/// the local (radial, in-track, cross-track) frame: the chain rule of `l(xi, eta, lambda)` through
/// the xi, eta and lambda rows of Eqs (63), (64) and (67) (the impulse moves lambda only through
/// the cross-track lever of Eq 61). The partials, with `e cos f = eta cos(lambda) + xi sin(lambda)`,
/// `beta = sqrt(1 - e^2)` and `D = 1 + e cos f`, are `dl/dlambda = dM/df = beta^3 / D^2` and
/// `dl/de = dM/de = -sin f (2 + e cos f) beta / D^2` at fixed f (Battin, *An Introduction to the
/// Mathematics and Methods of Astrodynamics*, 1999, Sec 10.3), and `dl/dvarpi = 1 - dM/df`, written
/// without the 1/e of the polar form so that it is regular at e = 0. Checked against finite
/// differences of exact impulses (`tests/phase.rs`).
///
/// # Errors
/// Invalid elements or `mu`.
pub fn mean_longitude_row(n: &NonsingularElements, mu: f64) -> Result<[f64; 3]> {
    n.validate()?;
    validate_mu(mu)?;
    let row = mean_longitude_row_unchecked(n, mu);
    require_finite_result("the mean-longitude row", row.iter())?;
    Ok(row)
}

/// [`mean_longitude_row`] for validated input; also used to fill the phase row of B.
pub(crate) fn mean_longitude_row_unchecked(n: &NonsingularElements, mu: f64) -> [f64; 3] {
    let e = hypot(n.xi, n.eta);
    let varpi = atan2(n.xi, n.eta);
    let (sw, cw) = (sin(varpi), cos(varpi));
    let f = n.lambda - varpi;
    let (sf, cf) = (sin(f), cos(f));
    let e2 = e * e;
    let beta = sqrt(1.0 - e2);
    let d = 1.0 + e * cf;
    let d2 = d * d;
    // dM/df, dM/de at fixed f, and (1 - dM/df) / e without the cancellation near e = 0:
    // D^2 - beta^3 = 2 e cos f + e^2 cos^2 f + e^2 (1 + beta + beta^2) / (1 + beta).
    let m_f = beta * beta * beta / d2;
    let m_e = -sf * (2.0 + e * cf) * beta / d2;
    let w = (2.0 * cf + e * cf * cf + e * (1.0 + beta + beta * beta) / (1.0 + beta)) / d2;
    let l_xi = sw * m_e + cw * w;
    let l_eta = cw * m_e - sw * w;
    let g = gve_matrix_unchecked(n, mu);
    core::array::from_fn(|k| l_xi * g[(1, k)] + l_eta * g[(2, k)] + m_f * g[(5, k)])
}
