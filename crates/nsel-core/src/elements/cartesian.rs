use nalgebra::Vector3;

use crate::elements::{ClassicalElements, NonsingularElements, validate_mu};
use crate::frames::{FrameVector, Inertial};
use crate::math::{atan2, cos, require_finite, require_finite_result, sin, sqrt, wrap_two_pi};
use crate::{Error, Result};

/// Inertial Cartesian state: position `r` (m) and velocity `v` (m/s), both in the inertial frame.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CartesianState {
    /// Inertial position, m.
    pub r: Vector3<f64>,
    /// Inertial velocity, m/s.
    pub v: Vector3<f64>,
}

/// Unit vectors (f, g, w) of the equinoctial frame, in inertial coordinates.
///
/// With p = tan(i/2) sin(raan) and q = tan(i/2) cos(raan) the textbook frame is
/// f = (1 - p^2 + q^2, 2pq, -2p) / (1 + p^2 + q^2), etc.; multiplying through by
/// cos^2(i/2) = 1 / (1 + p^2 + q^2) gives the polynomial form in (zeta, psi, c = cos(i/2)) used here,
/// which has no division and no singularity anywhere.
fn equinoctial_frame(zeta: f64, psi: f64, c: f64) -> [Vector3<f64>; 3] {
    let c2 = c * c;
    let f = Vector3::new(
        c2 - zeta * zeta + psi * psi,
        2.0 * zeta * psi,
        -2.0 * zeta * c,
    );
    let g = Vector3::new(
        2.0 * zeta * psi,
        c2 + zeta * zeta - psi * psi,
        2.0 * psi * c,
    );
    let w = Vector3::new(2.0 * zeta * c, -2.0 * psi * c, c2 - zeta * zeta - psi * psi);
    [f, g, w]
}

impl CartesianState {
    /// Builds a state from position (m) and velocity (m/s) arrays; validated.
    ///
    /// # Errors
    /// See [`CartesianState::validate`].
    pub fn new(r: [f64; 3], v: [f64; 3]) -> Result<Self> {
        let s = Self {
            r: Vector3::from(r),
            v: Vector3::from(v),
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks that every component is finite and that the position is not the origin.
    /// Whether the state is a bound orbit is checked by the conversions.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::DegenerateState`].
    pub fn validate(&self) -> Result<()> {
        const R: [&str; 3] = ["r.x", "r.y", "r.z"];
        const V: [&str; 3] = ["v.x", "v.y", "v.z"];
        for k in 0..3 {
            require_finite(R[k], self.r[k])?;
            require_finite(V[k], self.v[k])?;
        }
        if self.r.norm_squared() == 0.0 {
            return Err(Error::DegenerateState {
                reason: "position is at the origin",
            });
        }
        Ok(())
    }

    /// Cartesian state of a nonsingular element set, through the equinoctial frame (exact at e = 0
    /// and i = 0). `r = r(lambda) (cos(lambda) f + sin(lambda) g)` with r from Eq (7), and
    /// `v = sqrt(mu/p) (-(xi + sin(lambda)) f + (eta + cos(lambda)) g)`.
    ///
    /// Units: m, m/s; `mu` in m^3/s^2.
    ///
    /// # Errors
    /// Invalid elements or `mu`.
    pub fn from_nonsingular(n: &NonsingularElements, mu: f64) -> Result<Self> {
        n.validate()?;
        validate_mu(mu)?;
        let [f, g, _] = equinoctial_frame(n.zeta, n.psi, n.cos_half_inclination());
        let (sl, cl) = (sin(n.lambda), cos(n.lambda));
        let p = n.semi_latus_rectum();
        let radius = p / (1.0 + n.eta * cl + n.xi * sl);
        let speed = sqrt(mu / p);
        let s = Self {
            r: (f * cl + g * sl) * radius,
            v: (g * (n.eta + cl) - f * (n.xi + sl)) * speed,
        };
        require_finite_result("the Cartesian state", s.r.iter().chain(s.v.iter()))?;
        Ok(s)
    }

    /// Nonsingular elements of this state, through the equinoctial frame (never classical angles).
    ///
    /// The orbit normal w = h/|h| gives cos^2(i/2) = (1 + w_z)/2, evaluated without cancellation
    /// for retrograde orbits, then zeta = w_x / (2 cos(i/2)) and psi = -w_y / (2 cos(i/2)). The
    /// eccentricity vector projected on (g, f) gives (xi, eta) and the position gives lambda.
    ///
    /// # Errors
    /// [`Error::DegenerateState`] for a rectilinear state, [`Error::OutOfDomain`] for an unbound
    /// orbit (energy >= 0) or i = pi; non-finite input.
    pub fn to_nonsingular(&self, mu: f64) -> Result<NonsingularElements> {
        self.validate()?;
        validate_mu(mu)?;
        let h = self.r.cross(&self.v);
        let hn = h.norm();
        if hn == 0.0 {
            return Err(Error::DegenerateState {
                reason: "position and velocity are parallel (rectilinear orbit)",
            });
        }
        let rn = self.r.norm();
        let energy = 0.5 * self.v.norm_squared() - mu / rn;
        if energy >= 0.0 {
            return Err(Error::OutOfDomain {
                field: "specific energy",
                value: energy,
                expected: "< 0 J/kg (a bound, elliptic orbit)",
            });
        }
        // 1 + w_z, without cancellation when h_z < 0.
        let one_plus_wz = if h.z >= 0.0 {
            (hn + h.z) / hn
        } else {
            (h.x * h.x + h.y * h.y) / (hn * (hn - h.z))
        };
        if one_plus_wz == 0.0 {
            return Err(Error::OutOfDomain {
                field: "i",
                value: core::f64::consts::PI,
                expected: "0 <= i < pi rad",
            });
        }
        let c = sqrt(0.5 * one_plus_wz);
        let zeta = h.x / (hn * 2.0 * c);
        let psi = -h.y / (hn * 2.0 * c);
        let [f, g, _] = equinoctial_frame(zeta, psi, c);
        let e_vec = self.v.cross(&h) / mu - self.r / rn;
        let n = NonsingularElements {
            a: -mu / (2.0 * energy),
            xi: e_vec.dot(&g),
            eta: e_vec.dot(&f),
            zeta,
            psi,
            lambda: wrap_two_pi(atan2(self.r.dot(&g), self.r.dot(&f))),
        };
        require_finite_result("the nonsingular elements", &n.to_array())?;
        n.validate()?;
        Ok(n)
    }

    /// Cartesian state of classical elements (through the nonsingular set).
    ///
    /// # Errors
    /// Invalid elements or `mu`.
    pub fn from_classical(c: &ClassicalElements, mu: f64) -> Result<Self> {
        Self::from_nonsingular(&c.to_nonsingular()?, mu)
    }

    /// Classical elements of this state, with the conventions of [`ClassicalElements`].
    ///
    /// # Errors
    /// As [`CartesianState::to_nonsingular`].
    pub fn to_classical(&self, mu: f64) -> Result<ClassicalElements> {
        ClassicalElements::from_nonsingular(&self.to_nonsingular(mu)?)
    }

    /// The state just after an instantaneous velocity change given in the inertial frame.
    pub fn with_impulse(&self, dv: FrameVector<Inertial>) -> Self {
        Self {
            r: self.r,
            v: self.v + dv.into_vector(),
        }
    }
}
