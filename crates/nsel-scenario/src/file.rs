//! The on-disk structure of a scenario: every key optional here, so that missing keys are reported
//! by name (`initial.e`) rather than by the parser; unknown keys are rejected by the parser.

use serde::Deserialize;

use crate::limits::LimitsTable;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScenarioFile {
    pub name: Option<String>,
    pub epoch: Option<String>,
    pub mu_km3_s2: Option<f64>,
    pub initial: Option<InitialTable>,
    pub target: Option<TargetTable>,
    pub change: Option<ChangeTable>,
    pub plan: Option<PlanTable>,
    pub spacecraft: Option<SpacecraftTable>,
    pub dynamics: Option<DynamicsTable>,
    pub errors: Option<ErrorsTable>,
    pub limits: Option<LimitsTable>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ErrorsTable {
    pub dv_magnitude_sigma: Option<f64>,
    pub dv_pointing_sigma_deg: Option<f64>,
    pub position_sigma_m: Option<f64>,
    pub velocity_sigma_m_s: Option<f64>,
    pub seed: Option<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DynamicsTable {
    pub model: Option<String>,
    pub gravity: Option<[i64; 2]>,
    pub sun: Option<bool>,
    pub moon: Option<bool>,
    pub srp: Option<bool>,
    pub ut1_minus_utc_s: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpacecraftTable {
    pub object_name: Option<String>,
    pub object_id: Option<String>,
    pub mass_kg: Option<f64>,
    pub isp_s: Option<f64>,
    pub srp_area_m2: Option<f64>,
    pub cr: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InitialTable {
    pub a_km: Option<f64>,
    pub e: Option<f64>,
    pub i_deg: Option<f64>,
    pub raan_deg: Option<f64>,
    pub argp_deg: Option<f64>,
    pub f_deg: Option<f64>,
    pub r_km: Option<[f64; 3]>,
    pub v_km_s: Option<[f64; 3]>,
    pub opm: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TargetTable {
    pub a_km: Option<f64>,
    pub e: Option<f64>,
    pub i_deg: Option<f64>,
    pub raan_deg: Option<f64>,
    pub argp_deg: Option<f64>,
    pub xi: Option<f64>,
    pub eta: Option<f64>,
    pub zeta: Option<f64>,
    pub psi: Option<f64>,
    pub lambda_deg: Option<f64>,
    pub mean_longitude_deg: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ChangeTable {
    pub da_km: Option<f64>,
    pub de: Option<f64>,
    pub di_deg: Option<f64>,
    pub draan_deg: Option<f64>,
    pub dargp_deg: Option<f64>,
    pub dlambda_deg: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PlanTable {
    pub burn_spacing_deg: Option<f64>,
    pub revolutions: Option<i64>,
    pub strategy: Option<String>,
    pub solver: Option<String>,
    pub burn_locations: Option<String>,
    pub burn_at_start: Option<bool>,
    pub min_radius_km: Option<f64>,
    pub min_burn_m_s: Option<f64>,
}
