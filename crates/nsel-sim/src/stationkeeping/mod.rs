//! GEO station keeping: a campaign of maneuver cycles that keeps a satellite in its longitude and
//! latitude box under the perturbed dynamics.
//!
//! Each cycle of [`StationSettings::cycle_s`] (the last one takes the remainder of the duration):
//! 1. **Predict** the free drift over the cycle (and half a day beyond) with the perturbed model,
//!    sampled every [`StationSettings::sample_step_s`]; fit its longitude parabola and take its
//!    mean elements ([`mean`]) at the end of the first orbit, where the burns end, and at the
//!    cycle's end.
//! 2. **Choose** the mean elements after the burns with the classical box strategy ([`strategy`]:
//!    drift parabola, inclination vector across the circle, Sun-pointing perigee), and turn them
//!    into the osculating target of the planning orbit.
//! 3. **Plan** the burns over the first orbit with nsel's optimal SOCP over the six elements
//!    (a, xi, eta, zeta, psi and the mean longitude), shooting on the perturbed trajectory through
//!    the core's [`nsel_core::plan::Dynamics`] seam ([`crate::propagator::PerturbedFlight`]), so
//!    the plan reaches its target on the flown orbit; a first five-element plan gives the
//!    longitude shift its burns make, the mean-longitude target.
//! 4. **Execute** the burns at their epochs under the perturbed model and coast to the cycle's
//!    end, sampling the flown trajectory every `sample_step_s` (at most 10 minutes) for the box.
//!
//! The spacecraft's mass falls by the rocket equation at each burn (with an Isp), and solar
//! pressure uses the mass at the start of each cycle.

mod campaign;
pub mod mean;
pub mod strategy;

use core::f64::consts::PI;

pub use campaign::{Campaign, CycleReport, Maneuver, station_keep};

use crate::propagator::ForceSelection;
use crate::{Error, Result};

/// The standard gravity of the rocket equation, m/s^2 (3rd CGPM, 1901).
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Largest sampling step of the flown trajectory for the box, s (10 minutes).
pub const MAX_SAMPLE_STEP_S: f64 = 600.0;

/// The settings of a station-keeping campaign. Units: rad, s, kg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationSettings {
    /// The slot's east longitude, rad.
    pub longitude: f64,
    /// Half-width of the longitude box, rad.
    pub longitude_box: f64,
    /// Half-width of the latitude box, rad.
    pub latitude_box: f64,
    /// Cycle length, s (at least two days).
    pub cycle_s: f64,
    /// Campaign length, s (at least one cycle).
    pub duration_s: f64,
    /// Radius of the Sun-pointing eccentricity circle; `None`: the default,
    /// `min(e_n, longitude_box / 4)`, with `e_n` the natural radius of solar pressure
    /// ([`strategy::natural_eccentricity_radius`], 0 without solar pressure). The daily longitude
    /// oscillation is 2e, so the default leaves at least half the box to the drift parabola.
    pub eccentricity_radius: Option<f64>,
    /// True-longitude spacing of the candidate burns of the planning orbit, rad (divides 2 pi).
    pub burn_spacing: f64,
    /// Sampling step of the prediction and of the flown trajectory, s (at most
    /// [`MAX_SAMPLE_STEP_S`]).
    pub sample_step_s: f64,
    /// Spacecraft mass at the start, kg (for propellant; solar pressure takes its own from the
    /// force selection, updated from this one as propellant is spent).
    pub mass_kg: Option<f64>,
    /// Thrusters' specific impulse, s (for propellant).
    pub isp_s: Option<f64>,
}

impl StationSettings {
    /// The settings of the issue: boxes of +-0.05 deg, 14-day cycles, a year, burns every 15 deg,
    /// samples every 10 minutes, the default eccentricity radius, at `longitude_deg` east.
    pub fn new(longitude_deg: f64) -> Self {
        Self {
            longitude: longitude_deg.to_radians(),
            longitude_box: 0.05_f64.to_radians(),
            latitude_box: 0.05_f64.to_radians(),
            cycle_s: 14.0 * 86_400.0,
            duration_s: 365.0 * 86_400.0,
            eccentricity_radius: None,
            burn_spacing: 15.0_f64.to_radians(),
            sample_step_s: MAX_SAMPLE_STEP_S,
            mass_kg: None,
            isp_s: None,
        }
    }

    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field.
    pub fn validate(&self) -> Result<()> {
        let check = |name: &'static str, value: f64, ok: bool, reason: &'static str| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    name,
                    value,
                    reason,
                })
            }
        };
        check(
            "longitude",
            self.longitude,
            self.longitude.abs() <= 2.0 * PI,
            "must be within +-360 deg",
        )?;
        check(
            "longitude_box",
            self.longitude_box,
            self.longitude_box > 0.0 && self.longitude_box < 0.1,
            "must be positive and below 0.1 rad",
        )?;
        check(
            "latitude_box",
            self.latitude_box,
            self.latitude_box > 0.0 && self.latitude_box < 0.1,
            "must be positive and below 0.1 rad",
        )?;
        check(
            "cycle_s",
            self.cycle_s,
            self.cycle_s >= 2.0 * 86_400.0 && self.cycle_s <= 60.0 * 86_400.0,
            "must be 2 to 60 days",
        )?;
        check(
            "duration_s",
            self.duration_s,
            self.duration_s >= self.cycle_s && self.duration_s <= 20.0 * 366.0 * 86_400.0,
            "must be at least one cycle and at most 20 years",
        )?;
        if let Some(e) = self.eccentricity_radius {
            check(
                "eccentricity_radius",
                e,
                (0.0..0.01).contains(&e),
                "must be within 0 to 0.01",
            )?;
        }
        check(
            "burn_spacing",
            self.burn_spacing,
            self.burn_spacing > 0.0,
            "must be positive",
        )?;
        check(
            "sample_step_s",
            self.sample_step_s,
            self.sample_step_s >= 1.0 && self.sample_step_s <= MAX_SAMPLE_STEP_S,
            "must be 1 to 600 s",
        )?;
        if let Some(m) = self.mass_kg {
            check("mass_kg", m, m > 0.0, "must be positive")?;
        }
        if let Some(isp) = self.isp_s {
            check("isp_s", isp, isp > 0.0, "must be positive")?;
        }
        Ok(())
    }

    /// The cycles' start and end, s from the campaign's start: `floor(duration / cycle)` cycles,
    /// the last one taking the remainder.
    pub fn cycles(&self) -> Vec<(f64, f64)> {
        let n = ((self.duration_s / self.cycle_s).floor() as usize).max(1);
        (0..n)
            .map(|k| {
                let start = k as f64 * self.cycle_s;
                let end = if k + 1 == n {
                    self.duration_s
                } else {
                    start + self.cycle_s
                };
                (start, end)
            })
            .collect()
    }
}

/// The force selection with the spacecraft's solar-pressure mass set to `mass_kg`.
fn with_mass(selection: &ForceSelection, mass_kg: Option<f64>) -> ForceSelection {
    let mut s = *selection;
    if let (Some(sc), Some(m)) = (s.srp.as_mut(), mass_kg) {
        sc.mass_kg = m;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_year_is_26_cycles_the_last_one_longer() {
        let s = StationSettings::new(19.2);
        s.validate().unwrap();
        let c = s.cycles();
        assert_eq!(c.len(), 26);
        assert_eq!(c[25].1, 365.0 * 86_400.0);
        assert_eq!(c[25].1 - c[25].0, 15.0 * 86_400.0);
        let bad = StationSettings {
            sample_step_s: 900.0,
            ..s
        };
        assert!(bad.validate().is_err());
    }
}
