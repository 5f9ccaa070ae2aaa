//! The campaign report: JSON, table and CSV (one row per maneuver), and the CCSDS messages (an
//! OPM with every maneuver, an OEM of the flown trajectory).

use std::fmt::Write as _;

use nsel_ccsds::{BurnOut, Epoch, OemSegmentOut, OemState, OpmOut, write_opm};
use nsel_sim::stationkeeping::Campaign;

use super::StationScenario;
use crate::ScenarioError;
use crate::messages::{names, needs, scenario_oem};

/// One maneuver of the JSON report.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ManeuverJson {
    /// Cycle, from 0.
    pub cycle: usize,
    /// Ignition epoch (impulsive), ISO 8601 UTC.
    pub epoch_utc: String,
    /// dv in the RTN frame of the pre-burn state, m/s.
    pub dv_rtn_m_s: [f64; 3],
    /// |dv|, m/s.
    pub magnitude_m_s: f64,
    /// Propellant, kg (null without `[spacecraft] mass_kg` and `isp_s`).
    pub propellant_kg: Option<f64>,
}

/// One cycle of the JSON report.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CycleJson {
    /// Start, ISO 8601 UTC.
    pub start_utc: String,
    /// End, ISO 8601 UTC.
    pub end_utc: String,
    /// Total |dv| of the cycle, m/s.
    pub dv_m_s: f64,
    /// Out-of-plane part, m/s.
    pub dv_north_south_m_s: f64,
    /// In-plane part, m/s.
    pub dv_east_west_m_s: f64,
    /// Largest |longitude - slot|, deg.
    pub max_abs_longitude_offset_deg: f64,
    /// Largest |latitude|, deg.
    pub max_abs_latitude_deg: f64,
    /// Longitude acceleration of the cycle's free drift, deg/day^2.
    pub longitude_acceleration_deg_day2: f64,
}

/// The JSON report of a campaign.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StationReport {
    /// Scenario name.
    pub name: Option<String>,
    /// The slot, deg east.
    pub longitude_deg: f64,
    /// Box half-widths, deg.
    pub longitude_box_deg: f64,
    /// Box half-widths, deg.
    pub latitude_box_deg: f64,
    /// Start and end, ISO 8601 UTC.
    pub start_utc: String,
    /// End, ISO 8601 UTC.
    pub end_utc: String,
    /// Eccentricity radius of the Sun-pointing strategy.
    pub eccentricity_radius: f64,
    /// Total |dv|, m/s.
    pub dv_total_m_s: f64,
    /// Total scaled to 365.25 days, m/s.
    pub dv_per_year_m_s: f64,
    /// Sum of |dv_n|, m/s.
    pub dv_north_south_m_s: f64,
    /// Sum of |(dv_r, dv_t)|, m/s.
    pub dv_east_west_m_s: f64,
    /// The E-W dv above what the drift changes alone need, m/s.
    pub dv_eccentricity_m_s: f64,
    /// Propellant, kg (null without mass and Isp).
    pub propellant_kg: Option<f64>,
    /// Largest |longitude - slot| of the flown trajectory (sampled every 10 minutes), deg.
    pub max_abs_longitude_offset_deg: f64,
    /// Largest |latitude|, deg.
    pub max_abs_latitude_deg: f64,
    /// Time outside the box, s.
    pub time_outside_box_s: f64,
    /// The maneuvers.
    pub maneuvers: Vec<ManeuverJson>,
    /// The cycles.
    pub cycles: Vec<CycleJson>,
}

fn utc(t_tt_j2000_s: f64) -> Result<String, ScenarioError> {
    Ok(epoch(t_tt_j2000_s)?.format_utc())
}

fn epoch(t_tt_j2000_s: f64) -> Result<Epoch, ScenarioError> {
    Ok(crate::propagate::j2000_tt().add_seconds(t_tt_j2000_s)?)
}

/// The report of `campaign`.
///
/// # Errors
/// An epoch outside the calendar's range.
pub fn station_report(
    scenario: &StationScenario,
    campaign: &Campaign,
) -> Result<StationReport, ScenarioError> {
    let s = &campaign.settings;
    let day2 = 86_400.0_f64 * 86_400.0;
    let maneuvers = campaign
        .maneuvers
        .iter()
        .map(|m| {
            Ok(ManeuverJson {
                cycle: m.cycle,
                epoch_utc: utc(m.t_tt_j2000_s)?,
                dv_rtn_m_s: m.dv_rtn,
                magnitude_m_s: m.magnitude(),
                propellant_kg: m.propellant_kg,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let cycles = campaign
        .cycles
        .iter()
        .map(|c| {
            Ok(CycleJson {
                start_utc: utc(c.t_start)?,
                end_utc: utc(c.t_end)?,
                dv_m_s: c.dv,
                dv_north_south_m_s: c.dv_north_south,
                dv_east_west_m_s: c.dv_east_west,
                max_abs_longitude_offset_deg: c.max_abs_longitude_offset.to_degrees(),
                max_abs_latitude_deg: c.max_abs_latitude.to_degrees(),
                longitude_acceleration_deg_day2: c.longitude_acceleration.to_degrees() * day2,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let propellant = campaign
        .maneuvers
        .iter()
        .map(|m| m.propellant_kg)
        .sum::<Option<f64>>();
    Ok(StationReport {
        name: scenario.scenario.name.clone(),
        longitude_deg: s.longitude.to_degrees(),
        longitude_box_deg: s.longitude_box.to_degrees(),
        latitude_box_deg: s.latitude_box.to_degrees(),
        start_utc: utc(campaign.t_start)?,
        end_utc: utc(campaign.t_start + s.duration_s)?,
        eccentricity_radius: campaign.eccentricity_radius,
        dv_total_m_s: campaign.dv_total(),
        dv_per_year_m_s: campaign.dv_per_year(),
        dv_north_south_m_s: campaign.dv_north_south(),
        dv_east_west_m_s: campaign.dv_east_west(),
        dv_eccentricity_m_s: campaign.dv_eccentricity(),
        propellant_kg: propellant,
        max_abs_longitude_offset_deg: campaign.max_abs_longitude_offset().to_degrees(),
        max_abs_latitude_deg: campaign.max_abs_latitude().to_degrees(),
        time_outside_box_s: campaign.time_outside_box_s(),
        maneuvers,
        cycles,
    })
}

/// The report as pretty-printed JSON.
pub fn station_json(report: &StationReport) -> String {
    // A struct of numbers, strings and options always serialises (non-finite numbers become null).
    serde_json::to_string_pretty(report).expect("a report of numbers and strings always serialises")
}

/// The summary and one line per cycle, units in the headers.
pub fn station_table(report: &StationReport) -> String {
    let mut out = String::new();
    let r = report;
    let _ = writeln!(
        out,
        "station keeping at {:.3} E, box +-{} deg (lon) x +-{} deg (lat), {} to {}",
        r.longitude_deg, r.longitude_box_deg, r.latitude_box_deg, r.start_utc, r.end_utc
    );
    let _ = writeln!(
        out,
        "dv total {:.3} m/s ({:.3} m/s per year): N-S {:.3} m/s, E-W {:.3} m/s (of which eccentricity {:.3} m/s); {} maneuvers",
        r.dv_total_m_s,
        r.dv_per_year_m_s,
        r.dv_north_south_m_s,
        r.dv_east_west_m_s,
        r.dv_eccentricity_m_s,
        r.maneuvers.len()
    );
    if let Some(kg) = r.propellant_kg {
        let _ = writeln!(out, "propellant {kg:.3} kg");
    }
    let _ = writeln!(
        out,
        "max |longitude offset| {:.4} deg, max |latitude| {:.4} deg, time outside the box {} s",
        r.max_abs_longitude_offset_deg, r.max_abs_latitude_deg, r.time_outside_box_s
    );
    let _ = writeln!(
        out,
        "{:>5} {:>24} {:>10} {:>11} {:>11} {:>14} {:>14}",
        "cycle",
        "start (UTC)",
        "dv (m/s)",
        "N-S (m/s)",
        "E-W (m/s)",
        "max|lon| (deg)",
        "max|lat| (deg)"
    );
    for (k, c) in r.cycles.iter().enumerate() {
        let _ = writeln!(
            out,
            "{k:>5} {:>24} {:>10.4} {:>11.4} {:>11.4} {:>14.4} {:>14.4}",
            c.start_utc,
            c.dv_m_s,
            c.dv_north_south_m_s,
            c.dv_east_west_m_s,
            c.max_abs_longitude_offset_deg,
            c.max_abs_latitude_deg
        );
    }
    out
}

/// One CSV row per maneuver, units in the headers.
pub fn station_csv(report: &StationReport) -> String {
    let mut out = String::from(
        "cycle,epoch_utc,dv_r (m/s),dv_t (m/s),dv_n (m/s),magnitude (m/s),propellant (kg)\n",
    );
    for m in &report.maneuvers {
        let kg = m.propellant_kg.map_or(String::new(), |x| format!("{x:.9}"));
        let _ = writeln!(
            out,
            "{},{},{:.9},{:.9},{:.9},{:.9},{kg}",
            m.cycle,
            m.epoch_utc,
            m.dv_rtn_m_s[0],
            m.dv_rtn_m_s[1],
            m.dv_rtn_m_s[2],
            m.magnitude_m_s
        );
    }
    out
}

/// Every maneuver as one OPM (KVN 3.0): the initial state, the spacecraft, one maneuver block per
/// burn with the rocket equation's `MAN_DELTA_MASS`.
///
/// # Errors
/// [`ScenarioError::Needs`] without `[spacecraft] mass_kg` and `isp_s`;
/// [`ScenarioError::Message`] if the writer refuses a value.
pub fn station_opm(
    scenario: &StationScenario,
    campaign: &Campaign,
    creation_date: Epoch,
) -> Result<String, ScenarioError> {
    let need = || {
        needs(
            "an OPM",
            "spacecraft.mass_kg, spacecraft.isp_s",
            "give the spacecraft's mass at the start and its thrusters' Isp in [spacecraft]: every maneuver block carries MAN_DELTA_MASS",
        )
    };
    let maneuvers = campaign
        .maneuvers
        .iter()
        .map(|m| {
            Ok(BurnOut {
                epoch: epoch(m.t_tt_j2000_s)?,
                delta_mass_kg: -m.propellant_kg.ok_or_else(need)?,
                dv_rtn_m_s: m.dv_rtn,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let s = &scenario.scenario;
    let start = s.initial_state()?;
    let (object_name, object_id) = names(s);
    Ok(write_opm(&OpmOut {
        object_name,
        object_id,
        creation_date,
        comments: vec![format!(
            "nsel station-keep: {} maneuvers over {} cycles, total dv {:.9} m/s",
            campaign.maneuvers.len(),
            campaign.cycles.len(),
            campaign.dv_total()
        )],
        epoch: epoch(campaign.t_start)?,
        r_m: start.r.into(),
        v_m_s: start.v.into(),
        mass_kg: s.spacecraft.mass_kg,
        srp_area_m2: s.spacecraft.srp_area_m2,
        srp_coeff: s.spacecraft.cr,
        maneuvers,
    })?)
}

/// The flown trajectory as an OEM (KVN 3.0, EME2000, UTC): a segment from each cycle's start and
/// from each maneuver, with the states sampled every 10 minutes and at the segment's ends.
///
/// # Errors
/// [`ScenarioError::Message`] if the writer refuses a value.
pub fn station_oem(
    scenario: &StationScenario,
    campaign: &Campaign,
    creation_date: Epoch,
) -> Result<String, ScenarioError> {
    let segments = campaign
        .segments
        .iter()
        .map(|samples| {
            Ok(OemSegmentOut {
                comments: Vec::new(),
                states: samples
                    .iter()
                    .map(|s| {
                        Ok(OemState {
                            epoch: epoch(s.t_tt_j2000_s)?,
                            r_m: s.state.r.into(),
                            v_m_s: s.state.v.into(),
                            a_m_s2: None,
                        })
                    })
                    .collect::<Result<Vec<_>, ScenarioError>>()?,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    scenario_oem(
        &scenario.scenario,
        creation_date,
        format!(
            "nsel station-keep: flown perturbed trajectory, {} segments (one per cycle start and per maneuver)",
            segments.len()
        ),
        segments,
    )
}
