use crate::elements::ClassicalElements;
use crate::math::{cos, require_finite, sin, sqrt};
use crate::{Error, Result};

/// The nonsingular element set of Eq (1). Units: m, rad; xi, eta, zeta, psi are dimensionless.
///
/// * `xi = e sin(argp + raan)`, `eta = e cos(argp + raan)`
/// * `zeta = sin(i/2) sin(raan)`, `psi = sin(i/2) cos(raan)`
/// * `lambda = f + argp + raan` (true longitude)
///
/// Valid at e = 0 and i = 0. The domain is a > 0, xi^2 + eta^2 < 1 and zeta^2 + psi^2 < 1 (i < pi).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NonsingularElements {
    /// Semi-major axis a, m.
    pub a: f64,
    /// xi = e sin(argp + raan).
    pub xi: f64,
    /// eta = e cos(argp + raan).
    pub eta: f64,
    /// zeta = sin(i/2) sin(raan).
    pub zeta: f64,
    /// psi = sin(i/2) cos(raan).
    pub psi: f64,
    /// True longitude lambda = f + argp + raan, rad.
    pub lambda: f64,
}

impl NonsingularElements {
    /// Builds and validates a nonsingular element set.
    ///
    /// # Errors
    /// See [`NonsingularElements::validate`].
    pub fn new(a: f64, xi: f64, eta: f64, zeta: f64, psi: f64, lambda: f64) -> Result<Self> {
        let n = Self {
            a,
            xi,
            eta,
            zeta,
            psi,
            lambda,
        };
        n.validate()?;
        Ok(n)
    }

    /// The elements as an array (a, xi, eta, zeta, psi, lambda).
    pub fn to_array(&self) -> [f64; 6] {
        [self.a, self.xi, self.eta, self.zeta, self.psi, self.lambda]
    }

    /// Builds and validates the set from an array (a, xi, eta, zeta, psi, lambda).
    ///
    /// # Errors
    /// See [`NonsingularElements::validate`].
    pub fn from_array(x: [f64; 6]) -> Result<Self> {
        Self::new(x[0], x[1], x[2], x[3], x[4], x[5])
    }

    /// Checks the domain: everything finite, a > 0, e < 1 and i < pi.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfDomain`] naming the first offending field.
    pub fn validate(&self) -> Result<()> {
        require_finite("a", self.a)?;
        require_finite("xi", self.xi)?;
        require_finite("eta", self.eta)?;
        require_finite("zeta", self.zeta)?;
        require_finite("psi", self.psi)?;
        require_finite("lambda", self.lambda)?;
        if self.a <= 0.0 {
            return Err(Error::OutOfDomain {
                field: "a",
                value: self.a,
                expected: "a > 0 m",
            });
        }
        let e2 = self.xi * self.xi + self.eta * self.eta;
        if e2 >= 1.0 {
            return Err(Error::OutOfDomain {
                field: "xi^2 + eta^2",
                value: e2,
                expected: "e^2 = xi^2 + eta^2 < 1",
            });
        }
        let s2 = self.zeta * self.zeta + self.psi * self.psi;
        if s2 >= 1.0 {
            return Err(Error::OutOfDomain {
                field: "zeta^2 + psi^2",
                value: s2,
                expected: "sin^2(i/2) = zeta^2 + psi^2 < 1 (i < pi)",
            });
        }
        Ok(())
    }

    /// The same orbit at another true longitude.
    pub fn with_lambda(&self, lambda: f64) -> Self {
        Self { lambda, ..*self }
    }

    /// Semi-latus rectum p = a (1 - xi^2 - eta^2), m (Eq 28).
    pub fn semi_latus_rectum(&self) -> f64 {
        self.a * (1.0 - self.xi * self.xi - self.eta * self.eta)
    }

    /// cos(i/2) = sqrt(1 - zeta^2 - psi^2) (Sec II.A, after Eq 15).
    pub fn cos_half_inclination(&self) -> f64 {
        sqrt(1.0 - self.zeta * self.zeta - self.psi * self.psi)
    }

    /// Orbit radius at true longitude `lambda`, m (Eq 7 / Eq 49).
    pub fn radius_at(&self, lambda: f64) -> f64 {
        self.semi_latus_rectum() / (1.0 + self.eta * cos(lambda) + self.xi * sin(lambda))
    }

    /// Orbit radius at the current true longitude, m (Eq 7).
    pub fn radius(&self) -> f64 {
        self.radius_at(self.lambda)
    }

    /// Specific angular momentum h = sqrt(mu p), m^2/s.
    pub fn angular_momentum(&self, mu: f64) -> f64 {
        sqrt(mu * self.semi_latus_rectum())
    }

    /// Radial velocity V_r = (h/p)(eta sin(lambda) - xi cos(lambda)), m/s (Eq 9).
    pub fn radial_velocity(&self, mu: f64) -> f64 {
        sqrt(mu / self.semi_latus_rectum())
            * (self.eta * sin(self.lambda) - self.xi * cos(self.lambda))
    }

    /// Transverse velocity V_t = (h/p)(1 + eta cos(lambda) + xi sin(lambda)), m/s (Eq 10).
    pub fn transverse_velocity(&self, mu: f64) -> f64 {
        sqrt(mu / self.semi_latus_rectum())
            * (1.0 + self.eta * cos(self.lambda) + self.xi * sin(self.lambda))
    }

    /// The quantities at the current true longitude that Eqs (35) and (56)-(61) share.
    pub(crate) fn orbit_point(&self, mu: f64) -> OrbitPoint {
        OrbitPoint {
            sin_l: sin(self.lambda),
            cos_l: cos(self.lambda),
            p: self.semi_latus_rectum(),
            r: self.radius(),
            h: self.angular_momentum(mu),
            c: self.cos_half_inclination(),
        }
    }

    /// Mean motion n = sqrt(mu / a^3), rad/s.
    pub fn mean_motion(&self, mu: f64) -> f64 {
        sqrt(mu / (self.a * self.a * self.a))
    }

    /// The nonsingular set of classical elements (Eq 1).
    ///
    /// # Errors
    /// See [`ClassicalElements::validate`].
    pub fn from_classical(c: &ClassicalElements) -> Result<Self> {
        c.to_nonsingular()
    }
}

/// sin and cos of lambda, p, r (Eq 7), h, and c = cos(i/2) at one point of an orbit.
pub(crate) struct OrbitPoint {
    pub sin_l: f64,
    pub cos_l: f64,
    pub p: f64,
    pub r: f64,
    pub h: f64,
    pub c: f64,
}

impl TryFrom<&ClassicalElements> for NonsingularElements {
    type Error = Error;
    fn try_from(c: &ClassicalElements) -> Result<Self> {
        c.to_nonsingular()
    }
}

/// Checks a gravitational parameter: finite and > 0.
pub(crate) fn validate_mu(mu: f64) -> Result<()> {
    require_finite("mu", mu)?;
    if mu <= 0.0 {
        return Err(Error::OutOfDomain {
            field: "mu",
            value: mu,
            expected: "mu > 0 m^3/s^2",
        });
    }
    Ok(())
}
