//! The perturbed propagator: force models, the central attraction added last, DOP853, events and
//! step handlers.

use core::f64::consts::TAU;

use nalgebra::{SVector, Vector3};
use nsel_core::CartesianState;

use crate::constants::MU_EARTH;
use crate::earth::{EarthOrientation, SubSatellitePoint};
use crate::ephemeris::{Interpolated, SunLowPrecision};
use crate::events::find_crossing;
use crate::forces::{ForceModel, Geopotential, GravityField, SolarRadiationPressure, ThirdBody};
use crate::integrator::{DenseStep, Ode, Settings};
use crate::interpolation::Evaluation;
use crate::{Error, Result, wrap_pi};

mod driver;
mod flight;
mod handlers;

use driver::{Never, Terminal};
pub use flight::PerturbedFlight;
pub use handlers::{AtTimes, NoHandler, Sample, Sampler, StepHandler, StepInterpolator};

/// The state vector of the integration: (r, v) in EME2000, m and m/s.
pub type State = SVector<f64, 6>;

fn to_vector(s: &CartesianState) -> State {
    State::from_iterator(s.r.iter().chain(s.v.iter()).copied())
}

fn to_state(y: &State) -> CartesianState {
    CartesianState {
        r: y.fixed_rows::<3>(0).into_owned(),
        v: y.fixed_rows::<3>(3).into_owned(),
    }
}

/// The spacecraft properties that solar radiation pressure needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spacecraft {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Cross-section lit by the Sun, m^2.
    pub srp_area_m2: f64,
    /// Radiation-pressure coefficient (1 absorbing, 2 mirror).
    pub cr: f64,
}

/// Which forces to include (the scenario `[dynamics]` table, in code).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSelection {
    /// Geopotential degree and order (None: no non-central gravity).
    pub gravity: Option<(usize, usize)>,
    /// Sun point mass.
    pub sun: bool,
    /// Moon point mass.
    pub moon: bool,
    /// Solar radiation pressure with this spacecraft.
    pub srp: Option<Spacecraft>,
}

impl ForceSelection {
    /// Every force: the geopotential to `gravity` = (degree, order), the Sun, the Moon, and solar
    /// pressure on `spacecraft`.
    pub fn full(gravity: (usize, usize), spacecraft: Spacecraft) -> Self {
        Self {
            gravity: Some(gravity),
            sun: true,
            moon: true,
            srp: Some(spacecraft),
        }
    }
}

/// The perturbed dynamics: `a = sum of force models - mu r/|r|^3`, the central term added last.
struct Dynamics<'a> {
    forces: &'a [Box<dyn ForceModel>],
    mu: f64,
    t_ref: f64,
}

impl Ode<6> for Dynamics<'_> {
    fn derivative(&self, t: f64, y: &State) -> State {
        let r = y.fixed_rows::<3>(0).into_owned();
        let v = y.fixed_rows::<3>(3).into_owned();
        let a = acceleration(self.forces, self.mu, self.t_ref + t, &r, &v);
        State::new(v.x, v.y, v.z, a.x, a.y, a.z)
    }
}

fn acceleration(
    forces: &[Box<dyn ForceModel>],
    mu: f64,
    t: f64,
    r: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    let perturbation: Vector3<f64> = forces.iter().map(|f| f.acceleration(t, r, v)).sum();
    let r2 = r.norm_squared();
    perturbation - mu / (r2 * r2.sqrt()) * r
}

/// The perturbed propagator.
pub struct Perturbed {
    forces: Vec<Box<dyn ForceModel>>,
    mu: f64,
    settings: Settings,
    orientation: EarthOrientation,
    max_coast_s: f64,
}

impl core::fmt::Debug for Perturbed {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Perturbed")
            .field("forces", &self.forces.len())
            .field("mu", &self.mu)
            .field("settings", &self.settings)
            .field("orientation", &self.orientation)
            .field("max_coast_s", &self.max_coast_s)
            .finish()
    }
}

impl Perturbed {
    /// Two-body motion with GM `mu` (m^3/s^2) and no perturbation yet; add forces with
    /// [`Perturbed::with_force`]. `orientation` is used by the sub-satellite point.
    /// A longitude coast gives up after 30 days.
    ///
    /// # Errors
    /// Invalid settings or a non-positive `mu`.
    pub fn new(mu: f64, settings: Settings, orientation: EarthOrientation) -> Result<Self> {
        settings.validate()?;
        if !(mu > 0.0 && mu.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "mu",
                value: mu,
                reason: "must be positive and finite",
            });
        }
        Ok(Self {
            forces: Vec::new(),
            mu,
            settings,
            orientation,
            max_coast_s: 30.0 * 86_400.0,
        })
    }

    /// The GEO model of a [`ForceSelection`]: EIGEN-6S gravity, the Sun of Montenbruck & Gill and
    /// the Moon of Meeus, cannonball pressure, with GM = [`MU_EARTH`] and default settings. The
    /// Sun, the Moon and precession-nutation are interpolated ([`crate::interpolation`]).
    ///
    /// # Errors
    /// A degree beyond the embedded field or invalid spacecraft data.
    pub fn from_selection(
        selection: &ForceSelection,
        orientation: EarthOrientation,
    ) -> Result<Self> {
        Self::from_selection_with(selection, orientation, Evaluation::Interpolated)
    }

    /// [`Perturbed::from_selection`] with the slowly varying terms evaluated as `evaluation`
    /// says ([`Evaluation::Exact`]: the series at every force call, the reference).
    ///
    /// # Errors
    /// As [`Perturbed::from_selection`].
    pub fn from_selection_with(
        selection: &ForceSelection,
        orientation: EarthOrientation,
        evaluation: Evaluation,
    ) -> Result<Self> {
        let mut p = Self::new(MU_EARTH, Settings::default(), orientation)?;
        if let Some((n, m)) = selection.gravity {
            let field = GravityField::eigen_6s()?;
            p = p.with_force(
                Geopotential::new(&field, n, m, orientation)?.with_evaluation(evaluation),
            );
        }
        if selection.sun {
            p = p.with_force(ThirdBody::sun_with(evaluation));
        }
        if selection.moon {
            p = p.with_force(ThirdBody::moon_with(evaluation));
        }
        if let Some(sc) = selection.srp {
            let sun = Interpolated::new(SunLowPrecision, evaluation);
            p = p.with_force(SolarRadiationPressure::with_ephemeris(
                sc.mass_kg,
                sc.srp_area_m2,
                sc.cr,
                Box::new(sun),
            )?);
        }
        Ok(p)
    }

    /// Adds a force model.
    pub fn with_force(mut self, force: impl ForceModel + 'static) -> Self {
        self.forces.push(Box::new(force));
        self
    }

    /// Sets the longest coast that [`Perturbed::coast_to_true_longitude`] tries, s (> 0; the
    /// default is 30 days).
    pub fn with_max_coast(mut self, max_coast_s: f64) -> Self {
        self.max_coast_s = max_coast_s;
        self
    }

    /// The total acceleration (perturbations, then the central term), m/s^2, EME2000.
    pub fn acceleration(
        &self,
        t_tt_j2000_s: f64,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
    ) -> Vector3<f64> {
        acceleration(&self.forces, self.mu, t_tt_j2000_s, r, v)
    }

    /// Geocentric sub-satellite longitude and latitude of `r` (EME2000, m) at `t_tt_j2000_s`.
    pub fn sub_satellite_point(&self, t_tt_j2000_s: f64, r: &Vector3<f64>) -> SubSatellitePoint {
        self.orientation.sub_satellite_point(t_tt_j2000_s, r)
    }

    /// The first step of a coast from `state`, s: `rtol^(1/8) / omega`, with `omega =
    /// sqrt(mu / r^3)` the local orbital rate, the step over which the Taylor terms of an
    /// eighth-order method fall to the relative tolerance (770 s at GEO and rtol = 1e-10; the step
    /// control settles near 3000 s there). Hairer's generic estimate, which does not know the
    /// time scale, starts GEO coasts at about 0.1 s and needs six steps to grow out of it: most
    /// of the cost of the hour-long coasts between a plan's candidate burns.
    fn first_step(&self, state: &CartesianState) -> f64 {
        let r = state.r.norm();
        self.settings.rtol.powf(0.125) * (r * r * r / self.mu).sqrt()
    }

    /// Coasts `state` from `t0_tt_j2000_s` for `dt_s` >= 0 seconds, stopping exactly at the end, and
    /// hands every step to `handler`. Returns the final state. Steps also end exactly on the
    /// switching functions of the force models (shadow entry and exit).
    ///
    /// # Errors
    /// Invalid input or an integration failure.
    pub fn coast(
        &self,
        state: &CartesianState,
        t0_tt_j2000_s: f64,
        dt_s: f64,
        handler: &mut dyn StepHandler,
    ) -> Result<CartesianState> {
        if !(dt_s >= 0.0 && dt_s.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "dt_s",
                value: dt_s,
                reason: "must be non-negative and finite",
            });
        }
        state.validate()?;
        if dt_s == 0.0 {
            return Ok(*state);
        }
        let ode = Dynamics {
            forces: &self.forces,
            mu: self.mu,
            t_ref: t0_tt_j2000_s,
        };
        let end = driver::run(
            &ode,
            to_vector(state),
            self.settings,
            self.first_step(state),
            dt_s,
            &mut Never,
            handler,
        )?;
        Ok(to_state(&end.y))
    }

    /// Coasts `state` from `t0_tt_j2000_s` until its osculating true longitude
    /// (lambda = f + argp + raan, as in [`nsel_core::NonsingularElements`]) reaches
    /// `lambda_target` (rad, unwrapped), and stops exactly there (root finding on the dense
    /// output, to 1 us). `lambda_start` is the unwrapped value of the state's own true longitude;
    /// it fixes the branch, and the 2 pi wraps are counted along the way (steps are capped at an
    /// eighth of the osculating period for that). For prograde orbits, whose longitude increases.
    /// Returns the time (s of TT since J2000) and the state at the event.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `lambda_start` is not the state's longitude (mod 2 pi, to
    /// 1e-6 rad) or the target is behind it; [`Error::EventNotFound`] past the coast limit; element
    /// conversion or integration failures.
    pub fn coast_to_true_longitude(
        &self,
        state: &CartesianState,
        t0_tt_j2000_s: f64,
        lambda_start: f64,
        lambda_target: f64,
        handler: &mut dyn StepHandler,
    ) -> Result<(f64, CartesianState)> {
        let elements = state.to_nonsingular(self.mu)?;
        let mismatch = wrap_pi(elements.lambda - lambda_start);
        if mismatch.is_nan() || mismatch.abs() >= 1e-6 {
            return Err(Error::InvalidParameter {
                name: "lambda_start",
                value: lambda_start,
                reason: "must equal the state's true longitude modulo 2 pi",
            });
        }
        if lambda_target.is_nan() || lambda_target < lambda_start {
            return Err(Error::InvalidParameter {
                name: "lambda_target",
                value: lambda_target,
                reason: "must not be behind lambda_start",
            });
        }
        if lambda_target == lambda_start {
            return Ok((t0_tt_j2000_s, *state));
        }
        // Keep every step under an eighth of an orbit so the unwrapping is unambiguous.
        let period = TAU * (elements.a.powi(3) / self.mu).sqrt();
        let settings = Settings {
            h_max: self.settings.h_max.min(period / 8.0),
            ..self.settings
        };
        let ode = Dynamics {
            forces: &self.forces,
            mu: self.mu,
            t_ref: t0_tt_j2000_s,
        };
        let mut event = Longitude {
            mu: self.mu,
            target: lambda_target,
            unwrapped: lambda_start,
            wrapped: elements.lambda,
        };
        let end = driver::run(
            &ode,
            to_vector(state),
            settings,
            self.first_step(state),
            self.max_coast_s,
            &mut event,
            handler,
        )?;
        if !end.terminated {
            return Err(Error::EventNotFound {
                limit_s: self.max_coast_s,
            });
        }
        Ok((t0_tt_j2000_s + end.t, to_state(&end.y)))
    }

    /// Samples the free drift of `state` every `step_s` seconds over `duration_s`, from the dense
    /// output (no re-integration). The first sample is the initial state.
    ///
    /// # Errors
    /// As [`Perturbed::coast`] and [`Sampler::new`].
    pub fn sample(
        &self,
        state: &CartesianState,
        t0_tt_j2000_s: f64,
        duration_s: f64,
        step_s: f64,
    ) -> Result<Vec<Sample>> {
        let mut sampler = Sampler::new(t0_tt_j2000_s, step_s)?;
        self.coast(state, t0_tt_j2000_s, duration_s, &mut sampler)?;
        if sampler.samples.is_empty() {
            sampler.samples.push(Sample {
                t_tt_j2000_s: t0_tt_j2000_s,
                state: *state,
            });
        }
        Ok(sampler.samples)
    }
}

/// The true-longitude event: the unwrapped longitude at the start of the part of a step being
/// searched, and its wrapped value; the 2 pi wraps are counted from one to the next.
struct Longitude {
    mu: f64,
    target: f64,
    unwrapped: f64,
    wrapped: f64,
}

impl Longitude {
    fn wrapped_at(&self, y: &State) -> Result<f64> {
        Ok(to_state(y).to_nonsingular(self.mu)?.lambda)
    }
}

impl Terminal for Longitude {
    fn search(&mut self, step: &DenseStep<6>, t_end: f64, y_end: &State) -> Result<Option<f64>> {
        let w_end = self.wrapped_at(y_end)?;
        let u_end = self.unwrapped + wrap_pi(w_end - self.wrapped);
        if u_end >= self.target {
            let (base_u, base_w, target, mu) = (self.unwrapped, self.wrapped, self.target, self.mu);
            let g = |_t: f64, y: &State| match to_state(y).to_nonsingular(mu) {
                Ok(n) => base_u + wrap_pi(n.lambda - base_w) - target,
                Err(_) => f64::NAN,
            };
            let t = find_crossing(
                step,
                &g,
                (step.t0, base_u - target),
                (t_end, u_end - target),
            );
            return Ok(Some(t));
        }
        self.unwrapped = u_end;
        self.wrapped = w_end;
        Ok(None)
    }
}
