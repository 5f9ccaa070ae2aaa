//! The controlled elements of a correction: (a, xi, eta, zeta, psi); lambda is not controlled
//! (Sec IV, after Eq 69).

use nalgebra::Vector5;

use crate::elements::validate_shape;
use crate::math::require_finite;
use crate::{ClassicalElements, Error, NonsingularElements, Result};

/// Target orbit of a correction, as the five controlled nonsingular elements. Built only through
/// its validating constructors, so a target is always a valid orbit (a > 0, e < 1, i < 180 deg).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "NonsingularElements"))]
pub struct TargetElements {
    /// The elements, lambda = 0 (not controlled).
    elements: NonsingularElements,
}

impl TargetElements {
    /// From classical (a \[m\], e, i, raan, argp \[rad\]) through Eq (1).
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
            elements: n.with_lambda(0.0),
        }
    }

    /// Semi-major axis, m.
    pub fn a(&self) -> f64 {
        self.elements.a
    }

    /// The target as nonsingular elements with lambda = 0.
    pub fn elements(&self) -> NonsingularElements {
        self.elements
    }

    /// The target as (a, xi, eta, zeta, psi).
    pub fn to_vector(&self) -> Vector5<f64> {
        let n = &self.elements;
        Vector5::new(n.a, n.xi, n.eta, n.zeta, n.psi)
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
    /// Never in practice: a target is a valid orbit by construction.
    pub fn to_classical(&self) -> Result<ClassicalElements> {
        ClassicalElements::from_nonsingular(&self.elements)
    }

    /// A target that is the classical change (da \[m\], de, di, draan, dargp \[rad\]) from `initial`.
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

impl TryFrom<NonsingularElements> for TargetElements {
    type Error = Error;
    /// The target of nonsingular elements (lambda is ignored), validated.
    fn try_from(n: NonsingularElements) -> Result<Self> {
        Self::from_nonsingular(n.a, n.xi, n.eta, n.zeta, n.psi)
    }
}
