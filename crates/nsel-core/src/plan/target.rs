//! The controlled elements of a correction: (a, xi, eta, zeta, psi); lambda is not controlled
//! (Sec IV, after Eq 69) unless a phase is given: then the target is a virtual satellite with
//! that mean longitude at the plan's start, moving on its own Kepler orbit, and the plan also
//! matches its mean longitude at the end of the horizon ([`crate::plan::control::phase`]).

use nalgebra::Vector5;

use crate::elements::validate_shape;
use crate::kepler::mean_longitude;
use crate::math::{require_finite, wrap_pi};
use crate::{ClassicalElements, Error, NonsingularElements, Result};

/// Target orbit of a correction, as the five controlled nonsingular elements. Built only through
/// its validating constructors, so a target is always a valid orbit (a > 0, e < 1, i < 180 deg).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "TargetRepr", into = "TargetRepr"))]
pub struct TargetElements {
    /// The elements, lambda = 0 (not controlled).
    elements: NonsingularElements,
    /// The mean longitude at the plan's start (t = 0), rad, when the phase is controlled.
    mean_longitude: Option<f64>,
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
            mean_longitude: None,
        }
    }

    /// The same orbit as a virtual satellite whose mean longitude `l = M + argp + raan` at the
    /// plan's start (t = 0) is `l0` (rad): the plan then also matches its mean longitude at the end
    /// of the horizon.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `l0`.
    pub fn with_mean_longitude(self, l0: f64) -> Result<Self> {
        require_finite("target mean longitude", l0)?;
        Ok(Self {
            mean_longitude: Some(l0),
            ..self
        })
    }

    /// As [`TargetElements::with_mean_longitude`], the phase given as the virtual satellite's true
    /// longitude `lambda0` (rad) at the plan's start.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `lambda0`.
    pub fn with_true_longitude(self, lambda0: f64) -> Result<Self> {
        require_finite("target true longitude", lambda0)?;
        let l0 = mean_longitude(&self.elements.with_lambda(lambda0))?;
        self.with_mean_longitude(l0)
    }

    /// The target without a phase (the five-element target).
    pub fn without_phase(self) -> Self {
        Self {
            mean_longitude: None,
            ..self
        }
    }

    /// The virtual satellite's mean longitude at the plan's start, rad, if the phase is controlled.
    pub fn mean_longitude(&self) -> Option<f64> {
        self.mean_longitude
    }

    /// The virtual satellite's mean longitude at `t` (s since the plan's start), rad, not wrapped:
    /// `l0 + n t` with n its mean motion for `mu` (m^3/s^2).
    pub fn mean_longitude_at(&self, t: f64, mu: f64) -> Option<f64> {
        self.mean_longitude
            .map(|l0| l0 + self.elements.mean_motion(mu) * t)
    }

    /// Phase error of `achieved` (elements at time `t`, s since the plan's start): its mean
    /// longitude minus the virtual satellite's there, wrapped to (-pi, pi], rad. `None` without a
    /// phase target.
    ///
    /// # Errors
    /// Invalid `achieved` elements.
    pub fn phase_error(
        &self,
        achieved: &NonsingularElements,
        t: f64,
        mu: f64,
    ) -> Result<Option<f64>> {
        match self.mean_longitude_at(t, mu) {
            None => Ok(None),
            Some(l) => Ok(Some(wrap_pi(mean_longitude(achieved)? - l))),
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
    /// The target of nonsingular elements (lambda is ignored, the phase is free), validated.
    fn try_from(n: NonsingularElements) -> Result<Self> {
        Self::from_nonsingular(n.a, n.xi, n.eta, n.zeta, n.psi)
    }
}

/// The serialized form of a target: its elements and its phase, validated on the way in.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct TargetRepr {
    elements: NonsingularElements,
    mean_longitude: Option<f64>,
}

#[cfg(feature = "serde")]
impl From<TargetElements> for TargetRepr {
    fn from(t: TargetElements) -> Self {
        Self {
            elements: t.elements,
            mean_longitude: t.mean_longitude,
        }
    }
}

#[cfg(feature = "serde")]
impl TryFrom<TargetRepr> for TargetElements {
    type Error = Error;
    fn try_from(r: TargetRepr) -> Result<Self> {
        let target = Self::try_from(r.elements)?;
        match r.mean_longitude {
            None => Ok(target),
            Some(l0) => target.with_mean_longitude(l0),
        }
    }
}
