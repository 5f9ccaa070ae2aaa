//! The `[dynamics]` table: which model free drift and plan execution fly through.
//!
//! "two-body" is Kepler motion with the scenario's GM (today's behaviour). "perturbed" is the GEO
//! environment of nsel-sim (`crates/nsel-sim/README.md`): an EIGEN-6S geopotential of the chosen
//! degree and order, the Sun and the Moon as point masses, and cannonball solar radiation
//! pressure with a conical Earth shadow.

use nsel_sim::propagator::{ForceSelection, Spacecraft as SimSpacecraft};

use crate::Spacecraft;

/// Largest geopotential degree (and order) of the field embedded in nsel-sim.
pub const MAX_GRAVITY_DEGREE: usize = nsel_sim::forces::gravity_field::MAX_DEGREE;

/// The dynamical model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Model {
    /// Keplerian motion about a point mass.
    #[default]
    TwoBody,
    /// nsel-sim's perturbed GEO environment.
    Perturbed,
}

impl Model {
    /// The scenario spelling: "two-body" or "perturbed".
    pub fn as_str(self) -> &'static str {
        match self {
            Self::TwoBody => "two-body",
            Self::Perturbed => "perturbed",
        }
    }
}

impl core::str::FromStr for Model {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "two-body" => Ok(Self::TwoBody),
            "perturbed" => Ok(Self::Perturbed),
            _ => Err("expected \"two-body\" or \"perturbed\"".into()),
        }
    }
}

/// The validated `[dynamics]` settings. The force switches apply to [`Model::Perturbed`] only.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dynamics {
    /// The model.
    pub model: Model,
    /// Geopotential (degree, order); (0, 0) is the central term alone.
    pub gravity: (usize, usize),
    /// Sun point mass.
    pub sun: bool,
    /// Moon point mass.
    pub moon: bool,
    /// Solar radiation pressure (needs the spacecraft's mass, area and Cr).
    pub srp: bool,
    /// UT1 - UTC, s (|value| < 0.9 s), for the Earth rotation angle.
    pub ut1_minus_utc_s: f64,
}

impl Default for Dynamics {
    /// Two-body; the perturbed defaults are 8x8 gravity, Sun, Moon and SRP on, UT1 = UTC.
    fn default() -> Self {
        Self {
            model: Model::TwoBody,
            gravity: (8, 8),
            sun: true,
            moon: true,
            srp: true,
            ut1_minus_utc_s: 0.0,
        }
    }
}

impl Dynamics {
    /// The perturbed model with the default forces.
    pub fn perturbed() -> Self {
        Self {
            model: Model::Perturbed,
            ..Self::default()
        }
    }

    /// The problem with a degree and order, if any: `None` when `order <= degree <=`
    /// [`MAX_GRAVITY_DEGREE`] and the degree is 0 or at least 2.
    pub fn gravity_problem(gravity: (usize, usize)) -> Option<String> {
        let (n, m) = gravity;
        if n > MAX_GRAVITY_DEGREE || m > n || n == 1 {
            Some(format!(
                "[{n}, {m}] is out of range: [degree, order] with order <= degree <= {MAX_GRAVITY_DEGREE} and degree 0 (central term only) or >= 2"
            ))
        } else {
            None
        }
    }

    /// The nsel-sim force selection, with the spacecraft that SRP needs.
    ///
    /// # Errors
    /// The first spacecraft key that SRP needs and `spacecraft` lacks, as `spacecraft.key`.
    pub fn force_selection(&self, spacecraft: &Spacecraft) -> Result<ForceSelection, &'static str> {
        let srp = if self.srp {
            Some(SimSpacecraft {
                mass_kg: spacecraft.mass_kg.ok_or("spacecraft.mass_kg")?,
                srp_area_m2: spacecraft.srp_area_m2.ok_or("spacecraft.srp_area_m2")?,
                cr: spacecraft.cr.ok_or("spacecraft.cr")?,
            })
        } else {
            None
        };
        Ok(ForceSelection {
            gravity: (self.gravity.0 >= 2).then_some(self.gravity),
            sun: self.sun,
            moon: self.moon,
            srp,
        })
    }
}
