//! Free drift: the initial state flown without burns through the scenario's `[dynamics]` model,
//! sampled on a fixed grid, with the sub-satellite point and both element sets at each sample.
//!
//! Two-body samples are exact Kepler propagations ([`nsel_core::kepler::propagate`]) with the
//! scenario's GM. Perturbed samples come from nsel-sim's dense output
//! ([`nsel_sim::propagator::Perturbed::sample`], DOP853), with GM = [`nsel_core::MU_EARTH`].
//! The sample times are the same in both: `k step_s` for `k step_s <= duration_s`.
//!
//! Time: the start epoch gives `t_tt_j2000_s` (TT seconds since J2000.0) and TAI - UTC (from the
//! leap-second table at the start, held for the whole span); UT1 - UTC is the scenario's
//! `[dynamics] ut1_minus_utc_s`. Both models need the epoch, for the Earth-fixed longitude.

use nsel_ccsds::Epoch;
use nsel_core::kepler;
use nsel_core::{CartesianState, ClassicalElements, MU_EARTH, NonsingularElements, Num};
use nsel_sim::earth::EarthOrientation;
use nsel_sim::propagator::{Perturbed, PerturbedFlight};

mod json;

pub use json::{SampleJson, TrajectoryReport, trajectory_json, trajectory_report};

use crate::dynamics::{Dynamics, Model};
use crate::messages::needs;
use crate::{Scenario, ScenarioError, Spacecraft};

/// Longest propagation, s (100 Julian years).
pub const MAX_DURATION_S: f64 = 100.0 * 365.25 * 86_400.0;

/// Smallest sample step, s.
pub const MIN_STEP_S: f64 = 1.0;

/// Most samples of one propagation.
pub const MAX_SAMPLES: usize = 10_000_000;

/// One sample of a free drift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// Time since the start, s.
    pub t_s: f64,
    /// The sample's epoch (start + `t_s`, counted in TAI).
    pub epoch: Epoch,
    /// EME2000 position (m) and velocity (m/s).
    pub state: CartesianState,
    /// Geocentric sub-satellite east longitude, deg, in (-180, 180].
    pub longitude_deg: f64,
    /// Geocentric sub-satellite latitude, deg.
    pub latitude_deg: f64,
    /// Osculating classical elements (m, rad).
    pub classical: ClassicalElements,
    /// Osculating nonsingular elements (m, rad).
    pub nonsingular: NonsingularElements,
}

/// A sampled free drift.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The model it was flown through.
    pub model: Model,
    /// The GM of the elements, m^3/s^2.
    pub mu: f64,
    /// The samples, the first at the start.
    pub samples: Vec<TrajectorySample>,
}

impl Trajectory {
    /// The longitude of each sample with the 360 deg jumps removed (continuous from the first).
    pub fn unwrapped_longitude_deg(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::with_capacity(self.samples.len());
        for s in &self.samples {
            let l = match out.last() {
                Some(&last) => last + (s.longitude_deg - last + 180.0).rem_euclid(360.0) - 180.0,
                None => s.longitude_deg,
            };
            out.push(l);
        }
        out
    }

    /// Mean longitude drift rate, deg/day: the unwrapped longitude change over the span (0 for a
    /// single sample).
    pub fn mean_longitude_drift_deg_day(&self) -> f64 {
        let lon = self.unwrapped_longitude_deg();
        match (
            self.samples.first(),
            self.samples.last(),
            lon.first(),
            lon.last(),
        ) {
            (Some(a), Some(b), Some(l0), Some(l1)) if b.t_s > a.t_s => {
                (l1 - l0) / ((b.t_s - a.t_s) / 86_400.0)
            }
            _ => 0.0,
        }
    }
}

/// The free drift of the scenario's initial state over `duration_s`, sampled every `step_s`,
/// through its `[dynamics]` model.
///
/// # Errors
/// [`ScenarioError::Needs`] without an epoch; as [`propagate_state`].
pub fn propagate(
    scenario: &Scenario,
    duration_s: f64,
    step_s: f64,
) -> Result<Trajectory, ScenarioError> {
    let epoch = scenario.epoch.ok_or_else(|| {
        needs(
            "a propagation",
            "epoch",
            "the sub-satellite longitude needs the Earth's orientation, in the two-body model too; add `epoch = \"2027-01-01T00:00:00 UTC\"` at the top of the scenario (any of UTC, TAI, TT, TDB, GPST), or start from an OPM with `[initial] opm = \"state.opm\"`",
        )
    })?;
    propagate_state(
        &scenario.initial_state()?,
        epoch,
        &scenario.dynamics,
        &scenario.spacecraft,
        scenario.config.mu,
        duration_s,
        step_s,
    )
}

/// The free drift of `state` (EME2000) from `epoch` over `duration_s`, sampled every `step_s`.
/// `mu` (m^3/s^2) is the two-body GM; the perturbed model uses [`MU_EARTH`].
///
/// Units: s.
///
/// # Errors
/// [`ScenarioError::Argument`] for `duration_s` outside (0, [`MAX_DURATION_S`]], `step_s` below
/// [`MIN_STEP_S`] or more than [`MAX_SAMPLES`] samples; [`ScenarioError::Needs`] for SRP without
/// the spacecraft's mass, area or Cr; [`ScenarioError::Core`] for a state that is not a bound
/// orbit; [`ScenarioError::Sim`] for an integration failure.
pub fn propagate_state(
    state: &CartesianState,
    epoch: Epoch,
    dynamics: &Dynamics,
    spacecraft: &Spacecraft,
    mu: f64,
    duration_s: f64,
    step_s: f64,
) -> Result<Trajectory, ScenarioError> {
    let count = sample_count(duration_s, step_s)?;
    let t0 = epoch.seconds_since(j2000_tt());
    let eo = EarthOrientation::new(dynamics.ut1_minus_utc_s, epoch.tai_minus_utc_s())?;
    state.to_nonsingular(mu)?;
    let (mu, raw): (f64, Vec<(f64, CartesianState)>) = match dynamics.model {
        Model::TwoBody => {
            let n0 = state.to_nonsingular(mu)?;
            let raw = (0..count)
                .map(|k| {
                    let t = (k as f64 * step_s).min(duration_s);
                    let s = if k == 0 {
                        *state
                    } else {
                        CartesianState::from_nonsingular(&kepler::propagate(&n0, t, mu)?, mu)?
                    };
                    Ok((t, s))
                })
                .collect::<nsel_core::Result<_>>()?;
            (mu, raw)
        }
        Model::Perturbed => {
            let selection = dynamics.force_selection(spacecraft).map_err(|key| {
                needs(
                    "solar radiation pressure",
                    key,
                    "give the spacecraft's mass_kg, srp_area_m2 and cr, or switch srp off",
                )
            })?;
            let p = Perturbed::from_selection(&selection, eo)?;
            let raw = p
                .sample(state, t0, duration_s, step_s)?
                .into_iter()
                .map(|s| (s.t_tt_j2000_s - t0, s.state))
                .collect();
            (MU_EARTH, raw)
        }
    };
    let samples = raw
        .into_iter()
        .map(|(t_s, s)| sample(&eo, epoch, t0, t_s, s, mu))
        .collect::<Result<_, _>>()?;
    Ok(Trajectory {
        model: dynamics.model,
        mu,
        samples,
    })
}

/// The scenario's perturbed model as the core's execution seam, starting at the scenario's epoch
/// (t = 0 is `epoch`, converted to TT seconds since J2000; TAI - UTC from the leap-second table
/// at the epoch, UT1 - UTC from `[dynamics]`).
///
/// # Errors
/// [`nsel_core::Error::Dynamics`] without an epoch, for SRP without the spacecraft's mass, area
/// or Cr, for a scenario mu other than [`MU_EARTH`] (the propagator's GM, which the planner's
/// element conversions must share), or if the propagator cannot be built.
pub fn perturbed_flight(scenario: &Scenario) -> nsel_core::Result<PerturbedFlight> {
    let fail = |message: String| nsel_core::Error::Dynamics {
        model: "perturbed",
        message,
    };
    let epoch = scenario.epoch.ok_or_else(|| {
        fail("the perturbed model needs the scenario's epoch (add `epoch = \"2027-01-01T00:00:00 UTC\"`)".into())
    })?;
    if scenario.config.mu != MU_EARTH {
        return Err(fail(format!(
            "the perturbed model flies with GM = {} m^3/s^2; the scenario's mu is {} m^3/s^2 (remove `[plan] mu`, or fly two-body)",
            Num(MU_EARTH),
            Num(scenario.config.mu)
        )));
    }
    let dynamics = &scenario.dynamics;
    let selection = dynamics.force_selection(&scenario.spacecraft).map_err(|key| {
        fail(format!(
            "solar radiation pressure needs `{key}`: give the spacecraft's mass_kg, srp_area_m2 and cr, or set `srp = false` in [dynamics]"
        ))
    })?;
    let sim = |e: nsel_sim::Error| fail(e.to_string());
    let eo =
        EarthOrientation::new(dynamics.ut1_minus_utc_s, epoch.tai_minus_utc_s()).map_err(sim)?;
    let p = Perturbed::from_selection(&selection, eo).map_err(sim)?;
    Ok(PerturbedFlight::new(p, epoch.seconds_since(j2000_tt())))
}

/// J2000.0, 2000-01-01T12:00:00 TT.
pub(crate) fn j2000_tt() -> Epoch {
    // A constant text: it parses.
    Epoch::parse("2000-01-01T12:00:00 TT").unwrap_or_else(|_| unreachable!())
}

/// The number of samples `k step_s <= duration_s`, after the range checks.
fn sample_count(duration_s: f64, step_s: f64) -> Result<usize, ScenarioError> {
    let argument = |name, problem: String| ScenarioError::Argument { name, problem };
    if !(duration_s > 0.0 && duration_s <= MAX_DURATION_S) {
        return Err(argument(
            "duration_s",
            format!(
                "{} s is out of range: must be > 0 and at most 100 years ({MAX_DURATION_S} s)",
                Num(duration_s)
            ),
        ));
    }
    if !(step_s >= MIN_STEP_S && step_s.is_finite()) {
        return Err(argument(
            "step_s",
            format!("{} s is out of range: must be at least 1 s", Num(step_s)),
        ));
    }
    // Within 1 us of the end counts as on it, as nsel-sim's sampler does.
    let count = ((duration_s + 1e-6) / step_s).floor() + 1.0;
    if count > MAX_SAMPLES as f64 {
        return Err(argument(
            "step_s",
            format!(
                "{} s gives {count} samples over {} s, more than {MAX_SAMPLES}: use a longer step",
                Num(step_s),
                Num(duration_s)
            ),
        ));
    }
    Ok(count as usize)
}

fn sample(
    eo: &EarthOrientation,
    start: Epoch,
    t0_tt_j2000_s: f64,
    t_s: f64,
    state: CartesianState,
    mu: f64,
) -> Result<TrajectorySample, ScenarioError> {
    let ssp = eo.sub_satellite_point(t0_tt_j2000_s + t_s, &state.r);
    let mut longitude_deg = ssp.longitude.to_degrees();
    if longitude_deg <= -180.0 {
        longitude_deg += 360.0;
    }
    Ok(TrajectorySample {
        t_s,
        epoch: start.add_seconds(t_s)?,
        state,
        longitude_deg,
        latitude_deg: ssp.latitude.to_degrees(),
        classical: state.to_classical(mu)?,
        nonsingular: state.to_nonsingular(mu)?,
    })
}
