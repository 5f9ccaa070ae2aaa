//! The linear map `X = A(e_c) de` from nonsingular element differences to the deputy's Hill state
//! (Eq 35), and its inverse.
//!
//! Eq (35) was checked row by row against central finite differences of the exact Hill state of a
//! perturbed deputy (tests `hill_map_matches_finite_differences`); it is correct as printed. The
//! intermediate Eq (31) has a sign typo (the leading minus must be a plus: it follows from Eq (15b)
//! and `di = 2 (zeta dzeta + psi dpsi) / (sin(i/2) cos(i/2))`), which does not reach Eq (34)/(35).

use nalgebra::{Matrix6, Vector6};

use crate::elements::{NonsingularElements, OrbitPoint, validate_mu};
use crate::frames::HillState;
use crate::math::{require_finite_result, wrap_pi};
use crate::{Error, Result};

/// Element difference `de = e_d - e_c` (Eq 3) as (da, dxi, deta, dzeta, dpsi, dlambda); dlambda is
/// wrapped to (-pi, pi].
pub fn element_difference(
    deputy: &NonsingularElements,
    chief: &NonsingularElements,
) -> Vector6<f64> {
    Vector6::new(
        deputy.a - chief.a,
        deputy.xi - chief.xi,
        deputy.eta - chief.eta,
        deputy.zeta - chief.zeta,
        deputy.psi - chief.psi,
        wrap_pi(deputy.lambda - chief.lambda),
    )
}

/// The 6x6 matrix A(e_c) of Eq (35): Hill state (m, m/s) = A * (da \[m\], dxi, deta, dzeta, dpsi,
/// dlambda \[rad\]).
///
/// # Errors
/// Invalid chief elements or `mu`.
pub fn hill_map(chief: &NonsingularElements, mu: f64) -> Result<Matrix6<f64>> {
    chief.validate()?;
    validate_mu(mu)?;
    let NonsingularElements {
        a,
        xi,
        eta,
        zeta,
        psi,
        ..
    } = *chief;
    let OrbitPoint {
        sin_l: sl,
        cos_l: cl,
        p,
        r,
        h,
        c,
    } = chief.orbit_point(mu);
    let vr = chief.radial_velocity(mu);
    let vt = chief.transverse_velocity(mu);
    let rho = r / p;
    let nu = vr / vt;
    let mut m = Matrix6::zeros();
    // x (Eq 11)
    m[(0, 0)] = r / a;
    m[(0, 1)] = -rho * (2.0 * a * xi + r * sl);
    m[(0, 2)] = -rho * (2.0 * a * eta + r * cl);
    m[(0, 5)] = r * nu;
    // y (Eq 14)
    m[(1, 3)] = -2.0 * r * psi;
    m[(1, 4)] = 2.0 * r * zeta;
    m[(1, 5)] = r;
    // z (Eq 22)
    let kz = 2.0 * r / c;
    m[(2, 3)] = kz * ((psi * psi - 1.0) * cl + zeta * psi * sl);
    m[(2, 4)] = -kz * ((zeta * zeta - 1.0) * sl + zeta * psi * cl);
    // x' (Eq 26)
    m[(3, 0)] = -vr / (2.0 * a);
    m[(3, 1)] = (vr * a * xi - h * cl) / p;
    m[(3, 2)] = (vr * a * eta + h * sl) / p;
    m[(3, 5)] = (1.0 / r - 1.0 / p) * h;
    // y' (Eq 30)
    m[(4, 0)] = -3.0 * vt / (2.0 * a);
    m[(4, 1)] = (3.0 * vt * a * xi + 2.0 * h * sl) / p;
    m[(4, 2)] = (3.0 * vt * a * eta + 2.0 * h * cl) / p;
    m[(4, 3)] = -2.0 * vr * psi;
    m[(4, 4)] = 2.0 * vr * zeta;
    m[(4, 5)] = -vr;
    // z' (Eq 34)
    let kzd = 2.0 * h / (p * c);
    m[(5, 3)] = kzd * ((1.0 - psi * psi) * (xi + sl) + zeta * psi * (eta + cl));
    m[(5, 4)] = kzd * ((1.0 - zeta * zeta) * (eta + cl) + zeta * psi * (xi + sl));
    require_finite_result("the Hill map A(e_c)", m.iter())?;
    Ok(m)
}

/// The inverse map A(e_c)^-1: element difference from a Hill state.
///
/// # Errors
/// Invalid chief elements or `mu`; [`Error::Singular`] if A is not invertible to working precision.
pub fn hill_map_inverse(chief: &NonsingularElements, mu: f64) -> Result<Matrix6<f64>> {
    let a = hill_map(chief, mu)?;
    // Entries span metres to radians: equilibrate columns then rows before the LU inverse,
    // inv(A) = Dc inv(Dr A Dc) Dr.
    let col_scale = Vector6::from_fn(|k, _| 1.0 / a.column(k).amax());
    let scaled = a * Matrix6::from_diagonal(&col_scale);
    let row_scale = Vector6::from_fn(|k, _| 1.0 / scaled.row(k).amax());
    let singular = Error::Singular {
        what: "the Hill map A(e_c) of Eq (35)",
    };
    if col_scale
        .iter()
        .chain(row_scale.iter())
        .any(|x| !x.is_finite())
    {
        return Err(singular);
    }
    let inner = (Matrix6::from_diagonal(&row_scale) * scaled)
        .try_inverse()
        .ok_or(singular.clone())?;
    let inv = Matrix6::from_diagonal(&col_scale) * inner * Matrix6::from_diagonal(&row_scale);
    if inv.iter().all(|x| x.is_finite()) {
        Ok(inv)
    } else {
        Err(singular)
    }
}

/// The linearised Hill state of a deputy whose elements differ from the chief's by `de` (Eq 2).
///
/// # Errors
/// As [`hill_map`]; non-finite `de`.
pub fn hill_state_from_element_difference(
    chief: &NonsingularElements,
    de: &Vector6<f64>,
    mu: f64,
) -> Result<HillState> {
    require_finite_vector("de", de)?;
    let x = hill_map(chief, mu)? * de;
    require_finite_result("the Hill state", x.iter())?;
    Ok(HillState::from_vector(&x))
}

/// The element difference that the linear map sends to `state` (inverse of Eq 2).
///
/// # Errors
/// As [`hill_map_inverse`]; non-finite state.
pub fn element_difference_from_hill_state(
    chief: &NonsingularElements,
    state: &HillState,
    mu: f64,
) -> Result<Vector6<f64>> {
    let x = state.to_vector();
    require_finite_vector("Hill state", &x)?;
    let de = hill_map_inverse(chief, mu)? * x;
    require_finite_result("the element difference", de.iter())?;
    Ok(de)
}

fn require_finite_vector(field: &'static str, v: &Vector6<f64>) -> Result<()> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(Error::NonFinite { field, value }),
        None => Ok(()),
    }
}
