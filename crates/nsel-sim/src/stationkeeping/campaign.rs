//! The cycle loop of a station-keeping campaign and its report.

use core::f64::consts::TAU;
use core::ops::ControlFlow;

use nalgebra::Vector5;
use nsel_core::kepler::mean_longitude;
use nsel_core::plan::{Plan, PlanConfig, Strategy, TargetElements, plan_with_warm_start};
use nsel_core::{CartesianState, FrameVector, Inertial, NonsingularElements};

use super::mean::{LongitudeFit, Point, SIDEREAL_DAY_S, mean_elements};
use super::strategy::{
    BoxStrategy, FreeDrift, MeanTarget, longitude_shift, natural_eccentricity_radius,
    osculating_target,
};
use super::{STANDARD_GRAVITY, StationSettings, with_mass};
use crate::constants::MU_EARTH;
use crate::earth::{EarthOrientation, InterpolatedOrientation};
use crate::interpolation::Evaluation;
use crate::propagator::{ForceSelection, Perturbed, PerturbedFlight, Sample, Sampler};
use crate::{Error, Result, wrap_pi};

/// Burns of the optimal plan below this magnitude are numerically zero and not flown, m/s.
const MIN_BURN_M_S: f64 = 1e-7;

/// One executed maneuver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maneuver {
    /// The cycle it belongs to, from 0.
    pub cycle: usize,
    /// Epoch of the burn, s of TT since J2000.
    pub t_tt_j2000_s: f64,
    /// Velocity change in the local radial / in-track / cross-track frame, m/s.
    pub dv_rtn: [f64; 3],
    /// The same velocity change in EME2000, m/s.
    pub dv_inertial: [f64; 3],
    /// The EME2000 state just before the burn.
    pub state_before: CartesianState,
    /// Spacecraft mass before the burn, kg (if known).
    pub mass_before_kg: Option<f64>,
    /// Propellant of the burn, kg (with a mass and an Isp).
    pub propellant_kg: Option<f64>,
}

impl Maneuver {
    /// |dv|, m/s.
    pub fn magnitude(&self) -> f64 {
        let [r, t, n] = self.dv_rtn;
        (r * r + t * t + n * n).sqrt()
    }

    /// The out-of-plane (north-south) part, |dv_n|, m/s.
    pub fn north_south(&self) -> f64 {
        self.dv_rtn[2].abs()
    }

    /// The in-plane (east-west) part, |(dv_r, dv_t)|, m/s.
    pub fn east_west(&self) -> f64 {
        self.dv_rtn[0].hypot(self.dv_rtn[1])
    }
}

/// One cycle of the campaign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleReport {
    /// Index, from 0.
    pub index: usize,
    /// Number of cycles in the campaign.
    pub count: usize,
    /// Start, s of TT since J2000.
    pub t_start: f64,
    /// End, s of TT since J2000.
    pub t_end: f64,
    /// Total |dv| of the cycle, m/s.
    pub dv: f64,
    /// Its out-of-plane part (sum of |dv_n|), m/s.
    pub dv_north_south: f64,
    /// Its in-plane part (sum of |(dv_r, dv_t)|), m/s.
    pub dv_east_west: f64,
    /// The part of the in-plane dv above what the drift change alone needs,
    /// `v |da| / (2 a)`: the eccentricity control, m/s.
    pub dv_eccentricity: f64,
    /// Largest |longitude - slot| of the flown cycle, rad.
    pub max_abs_longitude_offset: f64,
    /// Largest |latitude| of the flown cycle, rad.
    pub max_abs_latitude: f64,
    /// The free drift's fitted longitude acceleration, rad/s^2.
    pub longitude_acceleration: f64,
    /// The mean target after the burns.
    pub target: MeanTarget,
    /// Total dv of the campaign so far, m/s.
    pub dv_so_far: f64,
}

/// A station-keeping campaign: its cycles, maneuvers and the flown trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    /// The settings it ran with.
    pub settings: StationSettings,
    /// Start, s of TT since J2000.
    pub t_start: f64,
    /// The cycles.
    pub cycles: Vec<CycleReport>,
    /// The executed maneuvers, in time order.
    pub maneuvers: Vec<Maneuver>,
    /// The flown trajectory as segments: one starts at each cycle's start and after each
    /// maneuver; each holds its start state, samples every `sample_step_s`, and its end state.
    pub segments: Vec<Vec<Sample>>,
    /// The flown trajectory's points (longitude, latitude, osculating a, e and i vectors), in time
    /// order, segment by segment.
    pub points: Vec<Point>,
    /// The eccentricity radius used.
    pub eccentricity_radius: f64,
}

impl Campaign {
    /// Total |dv|, m/s.
    pub fn dv_total(&self) -> f64 {
        self.maneuvers.iter().map(Maneuver::magnitude).sum()
    }

    /// Sum of the out-of-plane parts, m/s.
    pub fn dv_north_south(&self) -> f64 {
        self.maneuvers.iter().map(Maneuver::north_south).sum()
    }

    /// Sum of the in-plane parts, m/s.
    pub fn dv_east_west(&self) -> f64 {
        self.maneuvers.iter().map(Maneuver::east_west).sum()
    }

    /// The eccentricity-control part of the in-plane dv, m/s.
    pub fn dv_eccentricity(&self) -> f64 {
        self.cycles.iter().map(|c| c.dv_eccentricity).sum()
    }

    /// Total dv scaled to a year of 365.25 days, m/s.
    pub fn dv_per_year(&self) -> f64 {
        self.dv_total() * 365.25 * 86_400.0 / self.settings.duration_s
    }

    /// Largest |longitude - slot| over the flown trajectory, rad.
    pub fn max_abs_longitude_offset(&self) -> f64 {
        max_abs(&self.points, |p| p.longitude_offset)
    }

    /// Largest |latitude| over the flown trajectory, rad.
    pub fn max_abs_latitude(&self) -> f64 {
        max_abs(&self.points, |p| p.latitude)
    }

    /// Time outside the box, s: over each interval between consecutive points, the part where
    /// the larger of `|lon| - box_lon` and `|lat| - box_lat` is positive (linear in between).
    pub fn time_outside_box_s(&self) -> f64 {
        let s = &self.settings;
        let g = |p: &Point| {
            (p.longitude_offset.abs() - s.longitude_box).max(p.latitude.abs() - s.latitude_box)
        };
        self.points
            .windows(2)
            .map(|w| {
                let dt = w[1].t_tt_j2000_s - w[0].t_tt_j2000_s;
                let (g0, g1) = (g(&w[0]), g(&w[1]));
                match (g0 > 0.0, g1 > 0.0) {
                    (false, false) => 0.0,
                    (true, true) => dt,
                    _ => dt * g0.max(g1) / (g0.abs() + g1.abs()),
                }
            })
            .sum()
    }
}

fn max_abs(points: &[Point], f: impl Fn(&Point) -> f64) -> f64 {
    points.iter().map(|p| f(p).abs()).fold(0.0, f64::max)
}

/// Runs a campaign from `initial` (EME2000) at `t0_tt_j2000_s` under the forces of `selection`,
/// calling `progress` after each cycle; a `Break` stops it with [`Error::Interrupted`].
///
/// # Errors
/// Invalid settings ([`Error::InvalidParameter`]); [`Error::Planning`] if a cycle's plan fails;
/// integration failures.
pub fn station_keep(
    initial: &CartesianState,
    t0_tt_j2000_s: f64,
    selection: &ForceSelection,
    orientation: EarthOrientation,
    settings: &StationSettings,
    progress: &mut dyn FnMut(&CycleReport) -> ControlFlow<()>,
) -> Result<Campaign> {
    settings.validate()?;
    initial.validate()?;
    let mu = MU_EARTH;
    let mut mass = settings.mass_kg.or(selection.srp.map(|s| s.mass_kg));
    let start = initial.to_nonsingular(mu)?;
    let eccentricity_radius = settings.eccentricity_radius.unwrap_or_else(|| {
        let natural = selection.srp.map_or(0.0, |sc| {
            natural_eccentricity_radius(&sc, start.a, start.mean_motion(mu))
        });
        natural.min(0.25 * settings.longitude_box)
    });
    let strategy = BoxStrategy {
        eccentricity_radius,
        cycle_s: settings.cycle_s,
    };
    let mut config = PlanConfig::new(settings.burn_spacing, 1).with_strategy(Strategy::Shooting);
    config.mu = mu;
    // 0.1 m in a is 1.3e-6 deg/day of drift; 1e-9 in the other elements is 4 cm.
    config.shooting.tol_a = 0.1;
    config.shooting.tol_elements = 1e-9;
    config.validate()?;
    let mut campaign = Campaign {
        settings: *settings,
        t_start: t0_tt_j2000_s,
        cycles: Vec::new(),
        maneuvers: Vec::new(),
        segments: Vec::new(),
        points: Vec::new(),
        eccentricity_radius,
    };
    // The points' true equator and GAST on cached one-day pieces (within 2e-15 rad of the
    // series, `tests/interpolation.rs`), not the series at every sample.
    let frames = InterpolatedOrientation::new(orientation, Evaluation::Interpolated);
    let cycles = settings.cycles();
    let mut state = *initial;
    let mut dv_so_far = 0.0;
    for (index, &(s0, s1)) in cycles.iter().enumerate() {
        let (t_start, t_end) = (t0_tt_j2000_s + s0, t0_tt_j2000_s + s1);
        let p = Perturbed::from_selection(&with_mass(selection, mass), orientation)?;
        let free = predict(&p, &state, t_start, t_end, settings, &frames)?;
        let flight = PerturbedFlight::new(p, t_start);
        let here = state.to_nonsingular(mu)?;
        // Both plans start shooting next to their answer (`plan_with_warm_start`): the command
        // is the target minus the start plus what the orbit adds on its own.
        let plan_for = |target: &TargetElements, warm: [f64; 6]| -> Result<Plan> {
            plan_with_warm_start(&state, target, &config, &flight, warm, &mut |_| {
                ControlFlow::Continue(())
            })
            .map_err(|source| Error::Planning {
                cycle: index,
                source,
            })
        };
        let osculating =
            |target: &MeanTarget| osculating_target(&free, target, &orientation, t_start, mu);
        // A first plan over the five elements, its phase free, with the burns' longitude shift
        // estimated; then the flown plan over the six elements, its phase target the shift the
        // first one's burns make (`BoxStrategy::target`), which it reaches on the flown orbit, so
        // the dead-beat aim holds for the burns flown. The shift is the first plan's own (free)
        // phase: a shift forced otherwise costs in-track dv (+40% E-W with the estimate's).
        // The first one starts from the free drift over the orbit, the prediction's (its command
        // is the change of mean elements, target minus the free drift's osculating elements).
        let osc = &free.osculating;
        let drift = [
            here.a - osc.a,
            here.xi - osc.xi,
            here.eta - osc.eta,
            here.zeta - osc.zeta,
            here.psi - osc.psi,
            0.0,
        ];
        let first = plan_for(
            &osculating(&strategy.target(&free, t_end, mu, &orientation, None))?.without_phase(),
            drift,
        )?;
        let v = free.at_burns.a * start.mean_motion(mu);
        let burns: Vec<(f64, [f64; 3])> = first
            .burns
            .iter()
            .map(|b| (b.t, b.dv_local.to_array()))
            .collect();
        let shift = longitude_shift(&burns, first.final_time, free.at_burns.a, v);
        let target = strategy.target(&free, t_end, mu, &orientation, Some(shift));
        // The second one from what the first one's converged command adds to its error: the
        // drift over the orbit and the nonlinearity of nearly the same burns, and in the phase
        // row the same two ([`phase_warm_start`]).
        let learned =
            Vector5::from(first.revolutions[0].commanded) - first.target.error_from(&here);
        let elements = osculating(&target)?;
        let phase = phase_warm_start(&here, &free, &elements, t_start, &first, mu)?;
        let plan = plan_for(
            &elements,
            [
                learned[0], learned[1], learned[2], learned[3], learned[4], phase,
            ],
        )?;
        let first_maneuver = campaign.maneuvers.len();
        for burn in plan.burns.iter().filter(|b| b.magnitude() > MIN_BURN_M_S) {
            let magnitude = burn.magnitude();
            let propellant = mass
                .zip(settings.isp_s)
                .map(|(m, isp)| m * (1.0 - (-magnitude / (isp * STANDARD_GRAVITY)).exp()));
            campaign.maneuvers.push(Maneuver {
                cycle: index,
                t_tt_j2000_s: t_start + burn.t,
                dv_rtn: burn.dv_local.to_array(),
                dv_inertial: burn.dv_inertial.to_array(),
                state_before: burn.state_before,
                mass_before_kg: mass,
                propellant_kg: propellant,
            });
            mass = mass.zip(propellant).map(|(m, dm)| m - dm).or(mass);
        }
        let first_point = campaign.points.len();
        state = execute(
            &flight.propagator,
            &state,
            t_start,
            t_end,
            &mut campaign,
            first_maneuver,
            &frames,
        )?;
        let flown = &campaign.points[first_point..];
        let burns = &campaign.maneuvers[first_maneuver..];
        let dv: f64 = burns.iter().map(Maneuver::magnitude).sum();
        let dv_east_west: f64 = burns.iter().map(Maneuver::east_west).sum();
        let drift_only = v * target.da.abs() / (2.0 * free.at_burns.a);
        dv_so_far += dv;
        let report = CycleReport {
            index,
            count: cycles.len(),
            t_start,
            t_end,
            dv,
            dv_north_south: burns.iter().map(Maneuver::north_south).sum(),
            dv_east_west,
            dv_eccentricity: (dv_east_west - drift_only).max(0.0),
            max_abs_longitude_offset: max_abs(flown, |p| p.longitude_offset),
            max_abs_latitude: max_abs(flown, |p| p.latitude),
            longitude_acceleration: free.longitude.acceleration,
            target,
            dv_so_far,
        };
        campaign.cycles.push(report);
        if progress(&report).is_break() {
            return Err(Error::Interrupted { cycle: index });
        }
    }
    Ok(campaign)
}

/// The phase row's warm start of the six-element plan to `target` (mean longitude at the plan's
/// start `t_start`, TT s since J2000) from `here`, the start's osculating elements, rad: what the
/// orbit adds on its own, the free drift's mean longitude at `t_b` less the one the horizon's
/// phase row predicts (the start's Kepler orbit at the same true longitude one turn on, the
/// target moved to `t_b`), and what the burns of `first`, the five-element plan of nearly the
/// same burns, add beyond the linear map (their phase error against `target`).
///
/// # Errors
/// Invalid elements.
fn phase_warm_start(
    here: &NonsingularElements,
    free: &FreeDrift,
    target: &TargetElements,
    t_start: f64,
    first: &Plan,
    mu: f64,
) -> Result<f64> {
    let kepler = mean_longitude(&here.with_lambda(here.lambda + TAU))?;
    let t_kepler = (kepler - mean_longitude(here)?) / here.mean_motion(mu);
    let late = free.at_burns.t_tt_j2000_s - t_start - t_kepler;
    let drift =
        target.elements().mean_motion(mu) * late + kepler - mean_longitude(&free.osculating)?;
    let burns = target
        .phase_error(&first.final_elements, first.final_time, mu)?
        .unwrap_or(0.0);
    Ok(wrap_pi(drift) - burns)
}

/// The free drift of a cycle: coasted to the end of the first orbit (where the plan ends), then
/// on to half a sidereal day past the cycle's end, sampled every `sample_step_s`.
fn predict(
    p: &Perturbed,
    state: &CartesianState,
    t_start: f64,
    t_end: f64,
    settings: &StationSettings,
    frames: &InterpolatedOrientation,
) -> Result<FreeDrift> {
    let mu = MU_EARTH;
    let lambda = state.to_nonsingular(mu)?.lambda;
    let mut sampler = Sampler::new(t_start, settings.sample_step_s)?;
    let (t_b, at_b) =
        p.coast_to_true_longitude(state, t_start, lambda, lambda + TAU, &mut sampler)?;
    let stop = t_end.max(t_b + SIDEREAL_DAY_S) + 0.5 * SIDEREAL_DAY_S + settings.sample_step_s;
    p.coast(&at_b, t_b, stop - t_b, &mut sampler)?;
    let points = sampler
        .samples
        .iter()
        .map(|s| Point::new(s, settings.longitude, mu, frames))
        .collect::<Result<Vec<_>>>()?;
    Ok(FreeDrift {
        longitude: LongitudeFit::new(&points)?,
        at_burns: mean_elements(&points, t_b)?,
        at_end: mean_elements(&points, t_end.max(t_b + SIDEREAL_DAY_S))?,
        osculating: at_b.to_nonsingular(mu)?,
    })
}

/// Flies the cycle's maneuvers (from `first` on in `campaign.maneuvers`) at their epochs and
/// coasts to `t_end`, appending the segments and points; returns the state at `t_end`.
fn execute(
    p: &Perturbed,
    state: &CartesianState,
    t_start: f64,
    t_end: f64,
    campaign: &mut Campaign,
    first: usize,
    frames: &InterpolatedOrientation,
) -> Result<CartesianState> {
    let step = campaign.settings.sample_step_s;
    let slot = campaign.settings.longitude;
    let mut here = (t_start, *state);
    let stops: Vec<(f64, Option<[f64; 3]>)> = campaign.maneuvers[first..]
        .iter()
        .map(|m| (m.t_tt_j2000_s, Some(m.dv_inertial)))
        .chain(core::iter::once((t_end, None)))
        .collect();
    for (k, (t_stop, dv)) in stops.into_iter().enumerate() {
        let mut sampler = Sampler::new(here.0, step)?;
        let end = p.coast(&here.1, here.0, (t_stop - here.0).max(0.0), &mut sampler)?;
        let mut samples = sampler.samples;
        if samples.first().is_none_or(|s| s.t_tt_j2000_s > here.0) {
            samples.insert(
                0,
                Sample {
                    t_tt_j2000_s: here.0,
                    state: here.1,
                },
            );
        }
        if samples
            .last()
            .is_some_and(|s| s.t_tt_j2000_s < t_stop - 1e-6)
        {
            samples.push(Sample {
                t_tt_j2000_s: t_stop,
                state: end,
            });
        }
        for s in &samples {
            campaign.points.push(Point::new(s, slot, MU_EARTH, frames)?);
        }
        campaign.segments.push(samples);
        let after = match dv {
            Some(dv) => {
                let m = &mut campaign.maneuvers[first + k];
                m.state_before = end;
                end.with_impulse(FrameVector::<Inertial>::new(dv[0], dv[1], dv[2]))
            }
            None => end,
        };
        here = (t_stop, after);
    }
    Ok(here.1)
}
