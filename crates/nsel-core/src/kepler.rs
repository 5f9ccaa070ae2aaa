//! Exact two-body (Keplerian) propagation.
//!
//! In two-body motion every nonsingular element but lambda is constant, so propagating is advancing
//! the true longitude through Kepler's equation. The anomalies are measured from the longitude of
//! periapsis `varpi = atan2(xi, eta)`, which is well defined as a smooth limit at e = 0 (there all
//! anomalies coincide), so nothing here is singular at e = 0 or i = 0.

use core::f64::consts::{PI, TAU};

use crate::elements::{NonsingularElements, validate_mu};
use crate::math::{
    atan2, cos, floor, hypot, require_finite, require_finite_result, sin, sqrt, wrap_pi,
    wrap_two_pi,
};
use crate::{CartesianState, Error, Result};

/// Solves Kepler's equation `M = E - e sin(E)` for the eccentric anomaly E, rad.
///
/// Safeguarded Halley iteration inside the bracket `[M, M + e]` (or `[M - e, M]`), falling back to
/// bisection, so it converges to machine precision for every `0 <= e < 1`. The returned E is on the
/// same revolution as `M` (E - M is within e of zero).
///
/// # Errors
/// Non-finite `mean_anomaly`, or `e` outside [0, 1).
pub fn eccentric_anomaly(mean_anomaly: f64, e: f64) -> Result<f64> {
    require_finite("mean anomaly", mean_anomaly)?;
    validate_e(e)?;
    let m = wrap_pi(mean_anomaly);
    let offset = mean_anomaly - m;
    if e == 0.0 || m == 0.0 {
        return Ok(mean_anomaly);
    }
    // E - M = e sin(E) has the sign of M on (-pi, pi]: bracket the root.
    let (mut lo, mut hi) = if m > 0.0 {
        (m, (m + e).min(PI))
    } else {
        ((m - e).max(-PI), m)
    };
    // Danby's starting value, clamped into the bracket.
    let mut x = (m + 0.85 * e * m.signum()).clamp(lo, hi);
    for _ in 0..100 {
        let (sx, cx) = (sin(x), cos(x));
        let fx = x - e * sx - m;
        if fx == 0.0 {
            break;
        }
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let d1 = 1.0 - e * cx;
        let newton = fx / d1;
        let step = fx / (d1 - 0.5 * newton * e * sx);
        // A step below the rounding level of x is convergence (the bracket test would reject it).
        if step.abs() <= 4.0 * f64::EPSILON * x.abs().max(1.0) {
            x -= step;
            break;
        }
        let next = x - step;
        x = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo <= f64::EPSILON * x.abs() {
            break;
        }
    }
    Ok(x + offset)
}

/// Eccentric anomaly from true anomaly: `E = 2 atan2(sqrt(1-e) sin(f/2), sqrt(1+e) cos(f/2))`, rad.
pub fn eccentric_from_true(f: f64, e: f64) -> f64 {
    2.0 * atan2(sqrt(1.0 - e) * sin(0.5 * f), sqrt(1.0 + e) * cos(0.5 * f))
}

/// True anomaly from eccentric anomaly: `f = 2 atan2(sqrt(1+e) sin(E/2), sqrt(1-e) cos(E/2))`, rad.
pub fn true_from_eccentric(ecc: f64, e: f64) -> f64 {
    2.0 * atan2(
        sqrt(1.0 + e) * sin(0.5 * ecc),
        sqrt(1.0 - e) * cos(0.5 * ecc),
    )
}

/// Mean anomaly at the elements' true longitude, rad, in (-pi, pi].
fn mean_anomaly(n: &NonsingularElements, e: f64, varpi: f64) -> f64 {
    let ecc = eccentric_from_true(wrap_pi(n.lambda - varpi), e);
    ecc - e * sin(ecc)
}

/// Mean longitude `l = M + varpi` (varpi = argp + raan), rad, continued from the true longitude:
/// `l = lambda + (M - f)` with f and M on the same revolution, so l is unwrapped wherever lambda is
/// (Vallado, *Fundamentals of Astrodynamics*, 4th ed., Sec 2.4.2; Kepler's equation as in
/// [`eccentric_anomaly`]). In two-body motion it grows at the mean motion: `l(t) = l(0) + n t`.
///
/// # Errors
/// Invalid elements.
pub fn mean_longitude(n: &NonsingularElements) -> Result<f64> {
    n.validate()?;
    let (e, varpi) = (hypot(n.xi, n.eta), atan2(n.xi, n.eta));
    mean_longitude_at(n, n.lambda, e, varpi)
}

/// [`mean_longitude`] of `n` with its true longitude set to `lambda`, for valid elements of
/// eccentricity `e` and longitude of periapsis `varpi` (computed once for many longitudes).
pub(crate) fn mean_longitude_at(
    n: &NonsingularElements,
    lambda: f64,
    e: f64,
    varpi: f64,
) -> Result<f64> {
    require_finite("true longitude", lambda)?;
    let f = wrap_pi(lambda - varpi);
    let l = lambda + (mean_anomaly(&n.with_lambda(lambda), e, varpi) - f);
    require_finite_result("the mean longitude", &[l])?;
    Ok(l)
}

fn validate_e(e: f64) -> Result<()> {
    require_finite("e", e)?;
    if !(0.0..1.0).contains(&e) {
        return Err(Error::OutOfDomain {
            field: "e",
            value: e,
            expected: "0 <= e < 1",
        });
    }
    Ok(())
}

/// The eccentricity and longitude of periapsis of valid elements `n`, with `mu` checked.
pub(crate) fn validated(n: &NonsingularElements, mu: f64) -> Result<(f64, f64)> {
    n.validate()?;
    validate_mu(mu)?;
    Ok((hypot(n.xi, n.eta), atan2(n.xi, n.eta)))
}

/// Orbital period 2 pi sqrt(a^3 / mu), s.
///
/// # Errors
/// Invalid elements or `mu`.
pub fn period(n: &NonsingularElements, mu: f64) -> Result<f64> {
    validated(n, mu)?;
    let t = TAU / n.mean_motion(mu);
    require_finite_result("the period", &[t])?;
    Ok(t)
}

/// The elements after `dt` seconds of two-body motion (only lambda changes; it is wrapped to
/// [0, 2 pi)). `dt` may be negative.
///
/// # Errors
/// Invalid elements, `mu` or non-finite `dt`.
pub fn propagate(n: &NonsingularElements, dt: f64, mu: f64) -> Result<NonsingularElements> {
    let (e, varpi) = validated(n, mu)?;
    require_finite("dt", dt)?;
    // Reduce the number of whole revolutions before adding, to keep the angle small.
    let turns = dt * n.mean_motion(mu) / TAU;
    let m = mean_anomaly(n, e, varpi) + TAU * (turns - floor(turns));
    let f = true_from_eccentric(eccentric_anomaly(m, e)?, e);
    let lambda = wrap_two_pi(f + varpi);
    require_finite_result("the propagated longitude", &[lambda])?;
    Ok(n.with_lambda(lambda))
}

/// Time until the true longitude next reaches `lambda_target`, s, in (0, period]. A target equal to
/// the current longitude is one full period away.
///
/// # Errors
/// Invalid elements, `mu` or non-finite target.
pub fn time_to_true_longitude(n: &NonsingularElements, lambda_target: f64, mu: f64) -> Result<f64> {
    LongitudeCoast::new(n, mu)?.advance_to(lambda_target)
}

/// A two-body coast on fixed elements from true longitude to true longitude: the times of
/// [`time_to_true_longitude`] from each longitude reached to the next, with the mean anomaly of
/// each carried to the next step instead of recomputed.
pub(crate) struct LongitudeCoast {
    elements: NonsingularElements,
    e: f64,
    varpi: f64,
    mean_motion: f64,
    /// Mean anomaly at the longitude reached last, rad.
    mean_anomaly: f64,
}

impl LongitudeCoast {
    /// The coast on `n`, at its longitude.
    ///
    /// # Errors
    /// Invalid elements or `mu`.
    pub(crate) fn new(n: &NonsingularElements, mu: f64) -> Result<Self> {
        let (e, varpi) = validated(n, mu)?;
        Ok(Self {
            elements: *n,
            e,
            varpi,
            mean_motion: n.mean_motion(mu),
            mean_anomaly: mean_anomaly(n, e, varpi),
        })
    }

    /// Moves on to the next time the true longitude reaches `lambda_target` and returns the time
    /// that takes, s, in (0, period] (a full period to the longitude already reached).
    ///
    /// # Errors
    /// A non-finite target or time.
    pub(crate) fn advance_to(&mut self, lambda_target: f64) -> Result<f64> {
        require_finite("lambda target", lambda_target)?;
        let m1 = mean_anomaly(
            &self.elements.with_lambda(lambda_target),
            self.e,
            self.varpi,
        );
        let mut dm = wrap_two_pi(m1 - self.mean_anomaly);
        if dm == 0.0 {
            dm = TAU;
        }
        let dt = dm / self.mean_motion;
        require_finite_result("the time to the longitude", &[dt])?;
        self.mean_anomaly = m1;
        Ok(dt)
    }
}

/// Propagates to the next time the true longitude reaches `lambda_target`; returns the elapsed time
/// (s, in (0, period]) and the elements there, whose lambda is exactly `lambda_target` wrapped.
///
/// # Errors
/// As [`time_to_true_longitude`].
pub fn propagate_to_true_longitude(
    n: &NonsingularElements,
    lambda_target: f64,
    mu: f64,
) -> Result<(f64, NonsingularElements)> {
    let dt = time_to_true_longitude(n, lambda_target, mu)?;
    Ok((dt, n.with_lambda(wrap_two_pi(lambda_target))))
}

/// Propagates a Cartesian state by `dt` seconds of two-body motion.
///
/// # Errors
/// A state that is not a bound orbit, invalid `mu`, non-finite `dt`.
pub fn propagate_cartesian(state: &CartesianState, dt: f64, mu: f64) -> Result<CartesianState> {
    let n = state.to_nonsingular(mu)?;
    CartesianState::from_nonsingular(&propagate(&n, dt, mu)?, mu)
}
