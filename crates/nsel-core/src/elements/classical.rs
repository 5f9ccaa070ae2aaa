use core::f64::consts::PI;

use crate::elements::NonsingularElements;
use crate::math::{atan2, cos, hypot, require_finite, sin, sqrt, wrap_two_pi};
use crate::{Error, Result};

/// Classical Keplerian elements. Units: m, rad.
///
/// Conventions where an angle is undefined (applied by every conversion to this set):
/// * i = 0 (equatorial): `raan = 0`, so `argp` is measured from the inertial x axis;
/// * e = 0 (circular): `argp = 0`, so `f` is the argument of latitude.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ClassicalElements {
    /// Semi-major axis a, m (> 0).
    pub a: f64,
    /// Eccentricity e, in [0, 1).
    pub e: f64,
    /// Inclination i, rad, in [0, pi).
    pub i: f64,
    /// Right ascension of the ascending node, rad.
    pub raan: f64,
    /// Argument of periapsis, rad.
    pub argp: f64,
    /// True anomaly f, rad.
    pub f: f64,
}

impl ClassicalElements {
    /// Builds and validates a classical element set.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfDomain`] naming the first offending field.
    pub fn new(a: f64, e: f64, i: f64, raan: f64, argp: f64, f: f64) -> Result<Self> {
        let c = Self {
            a,
            e,
            i,
            raan,
            argp,
            f,
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks the domain: a > 0, 0 <= e < 1, 0 <= i < pi, all angles finite.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfDomain`] naming the first offending field.
    pub fn validate(&self) -> Result<()> {
        validate_shape(self.a, self.e, self.i)?;
        require_finite("raan", self.raan)?;
        require_finite("argp", self.argp)?;
        require_finite("f", self.f)?;
        Ok(())
    }

    /// The classical elements of a nonsingular set (inverse of Eq 1), with the conventions above.
    ///
    /// # Errors
    /// The nonsingular set is validated first; see [`NonsingularElements::validate`].
    pub fn from_nonsingular(n: &NonsingularElements) -> Result<Self> {
        n.validate()?;
        let e = hypot(n.xi, n.eta);
        let s = hypot(n.zeta, n.psi);
        // i = 2 atan2(sin(i/2), cos(i/2)) keeps full precision at small i (Eq 17).
        let i = 2.0 * atan2(s, sqrt((1.0 - s) * (1.0 + s)));
        let raan = if s == 0.0 {
            0.0
        } else {
            wrap_two_pi(atan2(n.zeta, n.psi))
        };
        let varpi = if e == 0.0 { raan } else { atan2(n.xi, n.eta) };
        let argp = wrap_two_pi(varpi - raan);
        let f = wrap_two_pi(n.lambda - varpi);
        Ok(Self {
            a: n.a,
            e,
            i,
            raan,
            argp,
            f,
        })
    }

    /// The nonsingular set of these elements (Eq 1).
    ///
    /// # Errors
    /// The elements are validated first; see [`ClassicalElements::validate`].
    pub fn to_nonsingular(&self) -> Result<NonsingularElements> {
        self.validate()?;
        let varpi = self.argp + self.raan;
        let s = sin(0.5 * self.i);
        let n = NonsingularElements {
            a: self.a,
            xi: self.e * sin(varpi),
            eta: self.e * cos(varpi),
            zeta: s * sin(self.raan),
            psi: s * cos(self.raan),
            lambda: wrap_two_pi(self.f + varpi),
        };
        // i within an ulp of pi can round to sin(i/2) = 1: reject it rather than divide by zero later.
        n.validate()?;
        Ok(n)
    }
}

impl TryFrom<&NonsingularElements> for ClassicalElements {
    type Error = Error;
    fn try_from(n: &NonsingularElements) -> Result<Self> {
        Self::from_nonsingular(n)
    }
}

/// Domain of (a, e, i) shared by the classical set and the planner's targets.
pub(crate) fn validate_shape(a: f64, e: f64, i: f64) -> Result<()> {
    require_finite("a", a)?;
    require_finite("e", e)?;
    require_finite("i", i)?;
    if a <= 0.0 {
        return Err(Error::OutOfDomain {
            field: "a",
            value: a,
            expected: "a > 0 m",
        });
    }
    if !(0.0..1.0).contains(&e) {
        return Err(Error::OutOfDomain {
            field: "e",
            value: e,
            expected: "0 <= e < 1",
        });
    }
    if !(0.0..PI).contains(&i) {
        return Err(Error::OutOfDomain {
            field: "i",
            value: i,
            expected: "0 <= i < pi rad",
        });
    }
    Ok(())
}
