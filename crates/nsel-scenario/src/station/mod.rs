//! Station-keeping scenarios: the `[station]` table beside `epoch`, `[spacecraft]` and
//! `[dynamics]`, and the campaign it runs (nsel-sim's [`nsel_sim::stationkeeping`]).
//!
//! ```toml
//! [station]
//! longitude_deg = 19.2          # the slot, east positive
//! longitude_box_deg = 0.05      # half-width (default 0.05)
//! latitude_box_deg = 0.05       # half-width (default 0.05)
//! cycle_days = 14               # (default 14)
//! duration_days = 365           # (default 365)
//! eccentricity = "sun-pointing" # the only strategy (default)
//! eccentricity_radius = 1.45e-4 # optional; default min(natural SRP radius, box / 4)
//! burn_spacing_deg = 15         # candidate burns of the planning orbit (default 15)
//! ```
//! `[initial]` is optional: without it the campaign starts from the slot's geostationary state at
//! the epoch (radius 42164.17 km above the true equator, turning with the Earth). `[target]` and
//! `[plan]` are not used (each cycle makes its own); `[dynamics] model` must be `"perturbed"`.

mod report;

use std::ops::ControlFlow;
use std::path::Path;

use nsel_sim::earth::EarthOrientation;
use nsel_sim::stationkeeping::{Campaign, CycleReport, StationSettings, station_keep};
use serde::Deserialize;

pub use report::{
    CycleJson, ManeuverJson, StationReport, station_csv, station_json, station_oem, station_opm,
    station_report, station_table,
};

use crate::dynamics::Model;
use crate::{Epoch, Scenario, ScenarioError};

/// The geostationary radius of the default start, m (Soop 1994, Sec 2.2: 42164.17 km).
pub const GEOSTATIONARY_RADIUS_M: f64 = 42_164_170.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StationTable {
    longitude_deg: Option<f64>,
    longitude_box_deg: Option<f64>,
    latitude_box_deg: Option<f64>,
    cycle_days: Option<f64>,
    duration_days: Option<f64>,
    eccentricity: Option<String>,
    eccentricity_radius: Option<f64>,
    burn_spacing_deg: Option<f64>,
}

/// A station-keeping scenario: the scenario (epoch, spacecraft, dynamics, initial state) and the
/// campaign settings.
#[derive(Debug, Clone, PartialEq)]
pub struct StationScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// The campaign settings (SI).
    pub settings: StationSettings,
}

impl StationScenario {
    /// Reads a station-keeping scenario file (TOML, or JSON if the name ends in `.json`; at most
    /// [`crate::MAX_SCENARIO_BYTES`]).
    ///
    /// # Errors
    /// [`ScenarioError`] naming the file, the key and the problem.
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let (text, json) = crate::scenario::read_scenario_text(path)?;
        Self::parse(&text, json, path)
    }

    /// Parses station-keeping scenario text; `origin` names it in errors.
    ///
    /// # Errors
    /// [`ScenarioError`] naming `origin`, the key and the problem.
    pub fn parse(text: &str, json: bool, origin: &Path) -> Result<Self, ScenarioError> {
        let syntax = |message: String| ScenarioError::Syntax {
            path: origin.to_path_buf(),
            message,
        };
        let key = |key: &str, problem: String| ScenarioError::Key {
            path: origin.to_path_buf(),
            key: key.into(),
            problem,
        };
        let value = |key: &str, problem: String| ScenarioError::Value {
            path: origin.to_path_buf(),
            key: key.into(),
            problem,
        };
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut table: toml::Table = if json {
            serde_json::from_str(text).map_err(|e| syntax(e.to_string()))?
        } else {
            toml::from_str(text).map_err(|e| syntax(e.to_string()))?
        };
        let station: StationTable = table
            .remove("station")
            .ok_or_else(|| key("station", "missing table [station]".into()))?
            .try_into()
            .map_err(|e: toml::de::Error| syntax(format!("[station]: {e}")))?;
        let longitude_deg = station
            .longitude_deg
            .ok_or_else(|| key("station.longitude_deg", "missing key".into()))?;
        if let Some(e) = &station.eccentricity
            && e != "sun-pointing"
        {
            return Err(value(
                "station.eccentricity",
                format!("{e:?}: the strategies are \"sun-pointing\""),
            ));
        }
        for unused in ["target", "change", "plan"] {
            if table.contains_key(unused) {
                return Err(key(
                    unused,
                    "not used by station keeping (each cycle plans its own target)".into(),
                ));
            }
        }
        if !table.contains_key("initial") {
            let epoch_text = table
                .get("epoch")
                .and_then(toml::Value::as_str)
                .ok_or_else(|| {
                    key(
                        "epoch",
                        "missing key: the slot's geostationary start needs the epoch".into(),
                    )
                })?;
            let epoch = Epoch::parse(epoch_text).map_err(|e| value("epoch", e.to_string()))?;
            let ut1 = table
                .get("dynamics")
                .and_then(|d| d.get("ut1_minus_utc_s"))
                .and_then(toml::Value::as_float)
                .unwrap_or(0.0);
            let eo = EarthOrientation::new(ut1, epoch.tai_minus_utc_s())?;
            let s = eo.earth_fixed_equatorial_state(
                epoch.seconds_since(crate::propagate::j2000_tt()),
                longitude_deg.to_radians(),
                GEOSTATIONARY_RADIUS_M,
            );
            let km = |x: nsel_sim::nalgebra::Vector3<f64>| {
                toml::Value::Array(x.iter().map(|c| toml::Value::Float(c * 1e-3)).collect())
            };
            let mut initial = toml::Table::new();
            initial.insert("r_km".into(), km(s.r));
            initial.insert("v_km_s".into(), km(s.v));
            table.insert("initial".into(), toml::Value::Table(initial));
        }
        // The planner's own target and settings are made per cycle; the scenario's are
        // placeholders that its builder needs (the nominal geostationary orbit, one orbit).
        table.insert(
            "target".into(),
            toml::toml! { a_km = 42164.17 e = 0.0 i_deg = 0.0 raan_deg = 0.0 argp_deg = 0.0 }
                .into(),
        );
        table.insert(
            "plan".into(),
            toml::toml! { burn_spacing_deg = 15.0 revolutions = 1 }.into(),
        );
        let rebuilt = toml::to_string(&table).map_err(|e| syntax(e.to_string()))?;
        let scenario = Scenario::parse(&rebuilt, false, origin)?;
        if scenario.dynamics.model != Model::Perturbed {
            return Err(value(
                "dynamics.model",
                "station keeping flies the perturbed model: set `model = \"perturbed\"`".into(),
            ));
        }
        let days = 86_400.0;
        let defaults = StationSettings::new(longitude_deg);
        let settings = StationSettings {
            longitude: longitude_deg.to_radians(),
            longitude_box: station
                .longitude_box_deg
                .map_or(defaults.longitude_box, f64::to_radians),
            latitude_box: station
                .latitude_box_deg
                .map_or(defaults.latitude_box, f64::to_radians),
            cycle_s: station.cycle_days.map_or(defaults.cycle_s, |d| d * days),
            duration_s: station
                .duration_days
                .map_or(defaults.duration_s, |d| d * days),
            eccentricity_radius: station.eccentricity_radius,
            burn_spacing: station
                .burn_spacing_deg
                .map_or(defaults.burn_spacing, f64::to_radians),
            sample_step_s: defaults.sample_step_s,
            mass_kg: scenario.spacecraft.mass_kg,
            isp_s: scenario.spacecraft.isp_s,
        };
        settings.validate().map_err(|e| match e {
            nsel_sim::Error::InvalidParameter { name, .. } => {
                value(&format!("station.{}", station_key(name)), e.to_string())
            }
            other => ScenarioError::Sim(other),
        })?;
        Ok(Self { scenario, settings })
    }

    /// Runs the campaign, calling `progress` after each cycle.
    ///
    /// # Errors
    /// [`ScenarioError::Needs`] for SRP without the spacecraft's data; [`ScenarioError::Sim`] for
    /// a planning or integration failure, or an interruption.
    pub fn run(
        &self,
        progress: &mut dyn FnMut(&CycleReport) -> ControlFlow<()>,
    ) -> Result<Campaign, ScenarioError> {
        let s = &self.scenario;
        let epoch = s.epoch.ok_or_else(|| {
            crate::messages::needs(
                "station keeping",
                "epoch",
                "add `epoch = \"2027-01-01T00:00:00 UTC\"`",
            )
        })?;
        let selection = s.dynamics.force_selection(&s.spacecraft).map_err(|key| {
            crate::messages::needs(
                "solar radiation pressure",
                key,
                "give the spacecraft's mass_kg, srp_area_m2 and cr, or switch srp off",
            )
        })?;
        let eo = EarthOrientation::new(s.dynamics.ut1_minus_utc_s, epoch.tai_minus_utc_s())?;
        let t0 = epoch.seconds_since(crate::propagate::j2000_tt());
        Ok(station_keep(
            &s.initial_state()?,
            t0,
            &selection,
            eo,
            &self.settings,
            progress,
        )?)
    }
}

/// The `[station]` key of a settings field.
fn station_key(field: &str) -> &str {
    match field {
        "longitude" => "longitude_deg",
        "longitude_box" => "longitude_box_deg",
        "latitude_box" => "latitude_box_deg",
        "cycle_s" => "cycle_days",
        "duration_s" => "duration_days",
        "burn_spacing" => "burn_spacing_deg",
        other => other,
    }
}
