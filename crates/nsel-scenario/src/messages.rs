//! A plan as CCSDS messages (CCSDS 502.0-B-3): an OPM with the initial state and one maneuver
//! block per burn, and an OEM of the executed trajectory, one segment per coast arc.
//!
//! Burn epochs are the scenario's epoch plus the burn's time since the start, added in TAI, so a
//! plan across a leap second counts it. Maneuvers are impulsive (`MAN_DURATION = 0`) in the RTN
//! frame of the pre-burn state (R along r, N along r x v, T = N x R): nsel's local frame (radial,
//! in-track, cross-track) is that frame, so `MAN_DV_1..3` are the burn's local components.

use nsel_ccsds::{
    BurnOut, Epoch, Interpolation, InterpolationMethod, OemOut, OemSegmentOut, OemState, OpmOut,
    write_oem, write_opm,
};
use nsel_core::Num;
use nsel_core::plan::Plan;

use crate::flown::{Replay, coasts};
use crate::propagate::Trajectory;
use crate::{Scenario, ScenarioError};

/// The OEM's interpolation hint: Hermite (positions and velocities) of degree 5, which needs three
/// states and reproduces a GEO coast sampled every 600 s far below a millimetre.
const OEM_INTERPOLATION: Interpolation = Interpolation {
    method: InterpolationMethod::Hermite,
    degree: 5,
};

/// Smallest and largest OEM step, s.
const OEM_STEP_RANGE: (f64, f64) = (1e-3, 1e7);

/// Most states one OEM may hold.
pub const MAX_OEM_STATES: usize = 10_000_000;

/// The `CREATION_DATE` of messages written now: `SOURCE_DATE_EPOCH` (Unix seconds) when set, for
/// reproducible output, else the system clock (UTC).
///
/// # Errors
/// [`ScenarioError::Value`] for a `SOURCE_DATE_EPOCH` that is not a Unix time.
pub fn creation_date_now() -> Result<Epoch, ScenarioError> {
    let bad = |problem: String| ScenarioError::Value {
        path: "SOURCE_DATE_EPOCH".into(),
        key: "SOURCE_DATE_EPOCH".into(),
        problem,
    };
    let seconds = match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(text) => text
            .trim()
            .parse::<i64>()
            .map_err(|e| bad(format!("{text:?} is not a Unix time in seconds: {e}")))?,
        Err(_) => std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| i64::try_from(d.as_secs()).unwrap_or(i64::MAX)),
    };
    Epoch::from_unix_seconds(seconds).map_err(|e| bad(e.to_string()))
}

pub(crate) fn needs(output: &'static str, keys: &str, hint: &str) -> ScenarioError {
    ScenarioError::Needs {
        output,
        keys: keys.to_string(),
        hint: hint.to_string(),
    }
}

/// The scenario's epoch, which every message needs.
fn epoch(scenario: &Scenario, output: &'static str) -> Result<Epoch, ScenarioError> {
    scenario.epoch.ok_or_else(|| {
        needs(
            output,
            "epoch",
            "add `epoch = \"2027-01-01T00:00:00 UTC\"` at the top of the scenario (any of UTC, TAI, TT, TDB, GPST), or start from an OPM with `[initial] opm = \"state.opm\"`",
        )
    })
}

pub(crate) fn names(scenario: &Scenario) -> (String, String) {
    let s = &scenario.spacecraft;
    (
        s.object_name
            .clone()
            .or_else(|| scenario.name.clone())
            .unwrap_or_else(|| "nsel".to_string()),
        s.object_id.clone().unwrap_or_else(|| "UNKNOWN".to_string()),
    )
}

/// The plan as an OPM (KVN, version 3.0): the initial state in EME2000 and UTC, the spacecraft's
/// mass and solar-pressure properties, and one maneuver block per burn of at least
/// `scenario.min_burn_m_s` (a header comment counts the burns left out and their summed dv).
/// `MAN_DELTA_MASS` is the rocket equation's, burn by burn.
///
/// # Errors
/// [`ScenarioError::Needs`] without an epoch, or without `[spacecraft] mass_kg` and `isp_s` (the
/// standard requires MASS and a MAN_DELTA_MASS with maneuvers, and nsel never invents a mass);
/// [`ScenarioError::Message`] if the writer refuses a value.
pub fn plan_opm(
    scenario: &Scenario,
    plan: &Plan,
    creation_date: Epoch,
) -> Result<String, ScenarioError> {
    let start = epoch(scenario, "an OPM")?;
    let propellant = scenario.spacecraft.propellant_kg(plan).ok_or_else(|| {
        needs(
            "an OPM",
            "spacecraft.mass_kg, spacecraft.isp_s",
            "give the spacecraft's mass at the start and its thrusters' Isp in [spacecraft] (mass_kg, isp_s): every maneuver block carries MAN_DELTA_MASS",
        )
    })?;
    let mut maneuvers = Vec::new();
    let (mut dropped, mut dropped_dv) = (0usize, 0.0);
    for (burn, used) in plan.burns.iter().zip(&propellant) {
        if burn.magnitude() < scenario.min_burn_m_s {
            dropped += 1;
            dropped_dv += burn.magnitude();
            continue;
        }
        maneuvers.push(BurnOut {
            epoch: start.add_seconds(burn.t)?,
            delta_mass_kg: -used,
            dv_rtn_m_s: burn.dv_local.to_array(),
        });
    }
    let mut comments = vec![format!(
        "nsel plan: {} burns, total dv {:.9} m/s, certified lower bound {:.9} m/s",
        plan.burns.len(),
        plan.total_dv(),
        plan.total_lower_bound()
    )];
    if dropped > 0 {
        comments.push(format!(
            "{dropped} burns below {} m/s left out, summed dv {} m/s",
            Num(scenario.min_burn_m_s),
            Num(dropped_dv)
        ));
    }
    let (object_name, object_id) = names(scenario);
    let s = &scenario.spacecraft;
    Ok(write_opm(&OpmOut {
        object_name,
        object_id,
        creation_date,
        comments,
        epoch: start,
        r_m: plan.initial_state.r.into(),
        v_m_s: plan.initial_state.v.into(),
        mass_kg: s.mass_kg,
        srp_area_m2: s.srp_area_m2,
        srp_coeff: s.cr,
        maneuvers,
    })?)
}

/// The plan's executed trajectory as an OEM (KVN, version 3.0, EME2000, UTC), sampled every
/// `step_s` from the start of each segment. A segment ends at each burn of at least
/// `scenario.min_burn_m_s`, where the next begins: the states before and after the burn both
/// appear at its epoch. The last segment coasts one period of the final orbit past the plan's
/// end. The states are the flown trajectory, re-flown through the scenario's `[dynamics]` model
/// ([`crate::flown`]): exact two-body propagations of the executed burns, or nsel-sim's dense
/// output of the perturbed coasts.
///
/// # Errors
/// [`ScenarioError::Needs`] without an epoch; [`ScenarioError::Value`] for a step outside
/// 1 ms to 1e7 s or more than [`MAX_OEM_STATES`] states; [`ScenarioError::Core`] if a coast
/// cannot be re-flown; [`ScenarioError::Message`] if the writer refuses a value.
pub fn plan_oem(
    scenario: &Scenario,
    plan: &Plan,
    step_s: f64,
    creation_date: Epoch,
) -> Result<String, ScenarioError> {
    let start = epoch(scenario, "an OEM")?;
    let step_error = |problem: String| ScenarioError::Value {
        path: "--step-s".into(),
        key: "step_s".into(),
        problem,
    };
    if !(step_s.is_finite() && (OEM_STEP_RANGE.0..=OEM_STEP_RANGE.1).contains(&step_s)) {
        return Err(step_error(format!(
            "{} s is out of range: 0.001 to 1e7 s",
            Num(step_s)
        )));
    }
    let mu = plan.mu;
    let period = std::f64::consts::TAU / plan.final_elements.mean_motion(mu);
    let end = plan.final_time + period;
    if (end / step_s) + plan.burns.len() as f64 > MAX_OEM_STATES as f64 {
        return Err(step_error(format!(
            "{} s gives more than {MAX_OEM_STATES} states over {} s",
            Num(step_s),
            Num(end)
        )));
    }
    let replay = Replay::of(scenario)?;
    // The coasts between all burns, and the segment breaks at the significant ones.
    let arcs = coasts(plan, period)?;
    let breaks: Vec<usize> = plan
        .burns
        .iter()
        .enumerate()
        .filter(|(_, burn)| burn.magnitude() >= scenario.min_burn_m_s)
        .map(|(k, _)| k + 1)
        .collect();
    let mut segments = Vec::with_capacity(breaks.len() + 1);
    let mut first = 0;
    for last in breaks.iter().copied().chain([arcs.len()]) {
        let group = &arcs[first..last];
        let (t0, t1) = (group[0].t, group[group.len() - 1].end_time());
        // The sample times (and offsets into their coast) of each coast of the segment. At a
        // burn's epoch the last coast of a segment gives the state before the burn, the first
        // coast of the next the state after it.
        let mut at: Vec<Vec<(f64, f64)>> = vec![Vec::new(); group.len()];
        let mut k = 0usize;
        loop {
            let t = t0 + k as f64 * step_s;
            if t >= t1 {
                break;
            }
            let i = group.iter().rposition(|a| a.t <= t).unwrap_or(0);
            at[i].push((t, t - group[i].t));
            k += 1;
        }
        at[group.len() - 1].push((t1, t1 - group[group.len() - 1].t));
        let mut states = Vec::new();
        for (coast, times) in group.iter().zip(&at) {
            if times.is_empty() {
                continue;
            }
            let offsets: Vec<f64> = times.iter().map(|&(_, tau)| tau).collect();
            for (&(t, _), s) in times.iter().zip(replay.states(coast, &offsets)?) {
                states.push(OemState {
                    epoch: start.add_seconds(t)?,
                    r_m: s.r.into(),
                    v_m_s: s.v.into(),
                    a_m_s2: None,
                });
            }
        }
        segments.push(OemSegmentOut {
            comments: Vec::new(),
            states,
        });
        first = last;
    }
    let comment = format!(
        "nsel plan: executed {} trajectory, {} segments split at burns of at least {} m/s; the last coasts one orbit past the plan's end",
        scenario.dynamics.model.as_str(),
        segments.len(),
        Num(scenario.min_burn_m_s)
    );
    scenario_oem(scenario, creation_date, comment, segments)
}

/// The OEM of the scenario's spacecraft: its names, one header comment, nsel's interpolation.
pub(crate) fn scenario_oem(
    scenario: &Scenario,
    creation_date: Epoch,
    comment: String,
    segments: Vec<OemSegmentOut>,
) -> Result<String, ScenarioError> {
    let (object_name, object_id) = names(scenario);
    Ok(write_oem(&OemOut {
        object_name,
        object_id,
        creation_date,
        comments: vec![comment],
        interpolation: OEM_INTERPOLATION,
        segments,
    })?)
}

/// A free drift ([`crate::propagate::propagate`]) as an OEM (KVN, version 3.0, EME2000, UTC):
/// one segment with every sample.
///
/// # Errors
/// [`ScenarioError::Needs`] without an epoch; [`ScenarioError::Message`] if the writer refuses a
/// value.
pub fn trajectory_oem(
    scenario: &Scenario,
    trajectory: &Trajectory,
    creation_date: Epoch,
) -> Result<String, ScenarioError> {
    epoch(scenario, "an OEM")?;
    let states = trajectory
        .samples
        .iter()
        .map(|s| OemState {
            epoch: s.epoch,
            r_m: s.state.r.into(),
            v_m_s: s.state.v.into(),
            a_m_s2: None,
        })
        .collect();
    let comment = format!(
        "nsel propagate: free drift, {} model, no burns",
        trajectory.model.as_str()
    );
    let segment = OemSegmentOut {
        comments: Vec::new(),
        states,
    };
    scenario_oem(scenario, creation_date, comment, vec![segment])
}
