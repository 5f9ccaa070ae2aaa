//! Settings of a plan: strategy, tolerances, limits on the flown orbit.

use core::f64::consts::PI;
use core::fmt;
use core::str::FromStr;

use crate::elements::validate_mu;
use crate::math::require_finite;
use crate::plan::control::burn_count;
use crate::plan::limits::Limits;
use crate::plan::solve::{SolverKind, SolverOptions};
use crate::{Error, MU_EARTH, Result};

/// Most burns (burns per orbit x revolutions) one plan may contain.
pub const MAX_BURNS: usize = 100_000;

/// Most shooting iterations per orbit a plan may ask for.
pub const MAX_SHOOTING_ITERATIONS: usize = 1_000;

/// The default lowest perigee radius, m: the Earth's equatorial radius (WGS 84, 6378.137 km).
pub const EARTH_RADIUS: f64 = 6_378_137.0;

/// How each correction orbit chooses its commanded element change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Strategy {
    /// The paper's method: command `target - current` once per orbit (Examples 2 and 3).
    #[default]
    Feedback,
    /// Shooting on the exact trajectory: iterate the command until the orbit ends on the target.
    Shooting,
}

impl Strategy {
    /// Every strategy, in the order of [`Strategy::NAMES`].
    pub const ALL: [Self; 2] = [Self::Feedback, Self::Shooting];
    /// The names used in scenario files, the CLI and Python.
    pub const NAMES: [&'static str; 2] = ["feedback", "shooting"];

    /// The name of the strategy (`"feedback"` or `"shooting"`).
    pub fn as_str(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// `Display` and `FromStr` of a named setting through its `ALL` and `as_str`: the names of
/// scenario files, the CLI and Python, parsed in one place.
macro_rules! by_name {
    ($ty:ty, $what:literal, $expected:literal) => {
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl FromStr for $ty {
            type Err = Error;
            /// # Errors
            /// [`Error::UnknownName`] for a name not in `NAMES`.
            fn from_str(name: &str) -> Result<Self> {
                Self::ALL
                    .into_iter()
                    .find(|s| s.as_str() == name)
                    .ok_or(Error::UnknownName {
                        what: $what,
                        expected: $expected,
                    })
            }
        }
    };
}

by_name!(Strategy, "strategy", "\"feedback\" or \"shooting\"");

/// Where each correction orbit may place its burns: on the grid of Eq (95) or free
/// ([`crate::plan::free`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BurnLocations {
    /// The paper's grid of Eq (95), every `burn_spacing` of true longitude.
    #[default]
    Grid,
    /// Anywhere on the orbit: the exchange method of [`crate::plan::free`], started from the grid
    /// and certified over the continuum.
    Free,
}

impl BurnLocations {
    /// Every placement, in the order of [`BurnLocations::NAMES`].
    pub const ALL: [Self; 2] = [Self::Grid, Self::Free];
    /// The names used in scenario files, the CLI and Python.
    pub const NAMES: [&'static str; 2] = ["grid", "free"];

    /// The name of the placement (`"grid"` or `"free"`).
    pub fn as_str(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// What the certificate of a revolution covers: `"grid"` (the burns of the grid) or
    /// `"continuous"` (every true longitude of the orbit).
    pub fn certificate(self) -> &'static str {
        match self {
            Self::Grid => "grid",
            Self::Free => "continuous",
        }
    }
}

by_name!(BurnLocations, "burn locations", "\"grid\" or \"free\"");

/// Stopping rule of the shooting iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ShootingOptions {
    /// Iteration cap per orbit, 1 to [`MAX_SHOOTING_ITERATIONS`].
    pub max_iterations: usize,
    /// Tolerance on |a_achieved - a_target|, m.
    pub tol_a: f64,
    /// Tolerance on the errors in xi, eta, zeta, psi.
    pub tol_elements: f64,
}

impl Default for ShootingOptions {
    /// 25 iterations, 1 mm in a, 1e-12 in the other elements.
    fn default() -> Self {
        Self {
            max_iterations: 25,
            tol_a: 1e-3,
            tol_elements: 1e-12,
        }
    }
}

/// When a plan counts as having reached its target: every final error within these. A feedback
/// plan that ends outside them is reported as not converged. A change smaller than them in an
/// element the burns cannot move is dropped rather than declared infeasible.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TargetTolerance {
    /// |a_achieved - a_target|, m. Default 1 m.
    pub a: f64,
    /// Errors in xi, eta, zeta, psi (dimensionless). Default 1e-9 (about 4 cm at GEO radius).
    pub elements: f64,
}

impl Default for TargetTolerance {
    fn default() -> Self {
        Self {
            a: 1.0,
            elements: 1e-9,
        }
    }
}

impl TargetTolerance {
    /// The tolerance of each row (a \[m\], xi, eta, zeta, psi).
    pub fn rows(&self) -> nalgebra::Vector5<f64> {
        nalgebra::Vector5::new(
            self.a,
            self.elements,
            self.elements,
            self.elements,
            self.elements,
        )
    }

    /// Whether an error (a \[m\], xi, eta, zeta, psi) is within the tolerance.
    pub fn contains(&self, error: &[f64; 5]) -> bool {
        error[0].abs() <= self.a && error[1..].iter().all(|x| x.abs() <= self.elements)
    }
}

/// Settings of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlanConfig {
    /// True-longitude increment between burns, rad (Eq 95); must divide 2 pi.
    pub burn_spacing: f64,
    /// Number of correction orbits, each re-planned from the executed state.
    pub revolutions: usize,
    /// Gravitational parameter, m^3/s^2.
    pub mu: f64,
    /// Largest true-longitude step between samples of the element history, rad (used by
    /// [`crate::plan::Plan::history`] callers that sample at the plan's own step).
    pub history_step: f64,
    /// Feedback (the paper's) or shooting.
    pub strategy: Strategy,
    /// Stopping rule of the shooting strategy.
    pub shooting: ShootingOptions,
    /// When the plan counts as converged.
    pub tolerance: TargetTolerance,
    /// Lowest perigee radius allowed for the initial orbit, the target and every flown orbit, m.
    /// Default [`EARTH_RADIUS`].
    pub min_radius: f64,
    /// The SOCP back end and its tolerances.
    pub solver: SolverOptions,
    /// Operational limits applied in every revolution and shooting iteration (default
    /// [`Limits::NONE`]: the unlimited planner, bit for bit).
    pub limits: Limits,
    /// Burns on the grid of `burn_spacing` (default, the paper's) or free; with free locations
    /// `burn_spacing` sets the starting grid and the scan of [`crate::plan::free`].
    pub burn_locations: BurnLocations,
    /// With free locations, whether a burn may sit at the start of an orbit (lambda_0 itself)
    /// rather than one turn on. Default false.
    pub burn_at_start: bool,
}

impl PlanConfig {
    /// A configuration with the given spacing (rad) and revolutions: Earth's mu, the feedback
    /// strategy, the structured solver, history samples every 5 deg at most, default tolerances,
    /// perigees above the Earth's equatorial radius.
    pub fn new(burn_spacing: f64, revolutions: usize) -> Self {
        Self {
            burn_spacing,
            revolutions,
            mu: MU_EARTH,
            history_step: 5.0 * PI / 180.0,
            strategy: Strategy::Feedback,
            shooting: ShootingOptions::default(),
            tolerance: TargetTolerance::default(),
            min_radius: EARTH_RADIUS,
            solver: SolverOptions::default(),
            limits: Limits::NONE,
            burn_locations: BurnLocations::Grid,
            burn_at_start: false,
        }
    }

    /// Checks the settings: mu, a spacing that divides 2 pi, at least one revolution, at most
    /// [`MAX_BURNS`] burns in all, a positive history step, 1 to [`MAX_SHOOTING_ITERATIONS`]
    /// shooting iterations, and finite, non-negative tolerances and radius.
    ///
    /// # Errors
    /// [`Error::BurnSpacing`], [`Error::Revolutions`], [`Error::TooManyBurns`], or
    /// [`Error::OutOfDomain`] / [`Error::NonFinite`] naming the field.
    pub fn validate(&self) -> Result<()> {
        validate_mu(self.mu)?;
        self.limits.validate()?;
        let n = burn_count(self.burn_spacing)?;
        if self.revolutions == 0 {
            return Err(Error::Revolutions { revolutions: 0 });
        }
        let burns = n.saturating_mul(self.revolutions);
        if burns > MAX_BURNS {
            return Err(Error::TooManyBurns {
                burns,
                max: MAX_BURNS,
                per_orbit: n,
            });
        }
        let iterations = self.shooting.max_iterations;
        if !(1..=MAX_SHOOTING_ITERATIONS).contains(&iterations) {
            return Err(Error::OutOfDomain {
                field: "shooting max_iterations",
                value: iterations as f64,
                expected: "1 to 1000",
            });
        }
        for (field, value, expected) in [
            ("history_step", self.history_step, "> 0 rad"),
            ("shooting tol_a", self.shooting.tol_a, ">= 0 m"),
            ("shooting tol_elements", self.shooting.tol_elements, ">= 0"),
            ("tolerance a", self.tolerance.a, ">= 0 m"),
            ("tolerance elements", self.tolerance.elements, ">= 0"),
            ("min_radius", self.min_radius, ">= 0 m"),
        ] {
            require_finite(field, value)?;
            let bad = if field == "history_step" {
                value <= 0.0
            } else {
                value < 0.0
            };
            if bad {
                return Err(Error::OutOfDomain {
                    field,
                    value,
                    expected,
                });
            }
        }
        Ok(())
    }

    /// The same configuration with another strategy.
    pub fn with_strategy(self, strategy: Strategy) -> Self {
        Self { strategy, ..self }
    }

    /// The same configuration with other burn locations.
    pub fn with_burn_locations(self, burn_locations: BurnLocations) -> Self {
        Self {
            burn_locations,
            ..self
        }
    }

    /// The same configuration with another solver (default tolerances).
    pub fn with_solver(self, kind: SolverKind) -> Self {
        Self {
            solver: SolverOptions::new(kind),
            ..self
        }
    }
}
