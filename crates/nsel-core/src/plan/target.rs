//! The controlled elements of a correction: (a, xi, eta, zeta, psi); lambda is not controlled
//! (Sec IV, after Eq 69).

use nalgebra::Vector5;

use crate::elements::validate_shape;
use crate::math::require_finite;
use crate::{ClassicalElements, Error, NonsingularElements, Result};

/// Target orbit of a correction, as the five controlled nonsingular elements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetElements {
    /// Semi-major axis, m.
    pub a: f64,
    /// xi = e sin(argp + raan).
    pub xi: f64,
    /// eta = e cos(argp + raan).
    pub eta: f64,
    /// zeta = sin(i/2) sin(raan).
    pub zeta: f64,
    /// psi = sin(i/2) cos(raan).
    pub psi: f64,
}

impl TargetElements {
    /// From classical (a [m], e, i, raan, argp [rad]) through Eq (1).
    ///
    /// # Errors
    /// Elements outside the domain (see [`ClassicalElements::validate`]).
    pub fn from_classical(a: f64, e: f64, i: f64, raan: f64, argp: f64) -> Result<Self> {
        validate_shape(a, e, i)?;
        require_finite("raan", raan)?;
        require_finite("argp", argp)?;
        let n = ClassicalElements {
            a,
            e,
            i,
            raan,
            argp,
            f: 0.0,
        }
        .to_nonsingular()?;
        Ok(Self::from_nonsingular_unchecked(&n))
    }

    /// From nonsingular elements (a, xi, eta, zeta, psi).
    ///
    /// # Errors
    /// Elements outside the domain (see [`NonsingularElements::validate`]).
    pub fn from_nonsingular(a: f64, xi: f64, eta: f64, zeta: f64, psi: f64) -> Result<Self> {
        let n = NonsingularElements::new(a, xi, eta, zeta, psi, 0.0)?;
        Ok(Self::from_nonsingular_unchecked(&n))
    }

    fn from_nonsingular_unchecked(n: &NonsingularElements) -> Self {
        Self {
            a: n.a,
            xi: n.xi,
            eta: n.eta,
            zeta: n.zeta,
            psi: n.psi,
        }
    }

    /// The target as nonsingular elements with lambda = 0.
    pub fn elements(&self) -> NonsingularElements {
        NonsingularElements {
            a: self.a,
            xi: self.xi,
            eta: self.eta,
            zeta: self.zeta,
            psi: self.psi,
            lambda: 0.0,
        }
    }

    /// The target as (a, xi, eta, zeta, psi).
    pub fn to_vector(&self) -> Vector5<f64> {
        Vector5::new(self.a, self.xi, self.eta, self.zeta, self.psi)
    }

    /// The remaining error `target - current` over (a, xi, eta, zeta, psi).
    pub fn error_from(&self, current: &NonsingularElements) -> Vector5<f64> {
        self.to_vector()
            - Vector5::new(
                current.a,
                current.xi,
                current.eta,
                current.zeta,
                current.psi,
            )
    }

    /// The target's classical (a, e, i, raan, argp), with the conventions of [`ClassicalElements`].
    ///
    /// # Errors
    /// Never for a target built by the constructors; a hand-built invalid one is rejected.
    pub fn to_classical(&self) -> Result<ClassicalElements> {
        let n = NonsingularElements::new(self.a, self.xi, self.eta, self.zeta, self.psi, 0.0)?;
        ClassicalElements::from_nonsingular(&n)
    }

    /// A target that is the classical change (da [m], de, di, draan, dargp [rad]) from `initial`.
    ///
    /// # Errors
    /// A resulting orbit outside the domain.
    pub fn from_classical_change(initial: &ClassicalElements, change: [f64; 5]) -> Result<Self> {
        for (k, v) in change.iter().enumerate() {
            if !v.is_finite() {
                const NAMES: [&str; 5] = ["da", "de", "di", "draan", "dargp"];
                return Err(Error::NonFinite {
                    field: NAMES[k],
                    value: *v,
                });
            }
        }
        Self::from_classical(
            initial.a + change[0],
            initial.e + change[1],
            initial.i + change[2],
            initial.raan + change[3],
            initial.argp + change[4],
        )
    }
}
