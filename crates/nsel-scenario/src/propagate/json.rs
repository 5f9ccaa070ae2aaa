//! The JSON report of a free drift (`nsel propagate --format json`). Units are in the key names.

use nsel_ccsds::TimeSystem;
use serde::Serialize;

use super::{Trajectory, TrajectorySample};
use crate::Scenario;

/// The whole report.
#[derive(Debug, Serialize)]
pub struct TrajectoryReport {
    /// Scenario name, if any.
    pub name: Option<String>,
    /// "two-body" or "perturbed".
    pub model: &'static str,
    /// The GM of the elements, km^3/s^2.
    pub mu_km3_s2: f64,
    /// Mean longitude drift rate over the span, deg/day.
    pub mean_longitude_drift_deg_day: f64,
    /// The samples, the first at the start.
    pub samples: Vec<SampleJson>,
}

/// One sample.
#[derive(Debug, Serialize)]
pub struct SampleJson {
    /// Time since the start, s.
    pub t_s: f64,
    /// Epoch, ISO 8601 UTC to the millisecond.
    pub epoch_utc: String,
    /// EME2000 position, m.
    pub r_m: [f64; 3],
    /// EME2000 velocity, m/s.
    pub v_m_s: [f64; 3],
    /// Sub-satellite east longitude, deg, in (-180, 180].
    pub longitude_deg: f64,
    /// Sub-satellite geocentric latitude, deg.
    pub latitude_deg: f64,
    /// Semi-major axis, m.
    pub a_m: f64,
    /// Eccentricity.
    pub e: f64,
    /// Inclination, deg.
    pub i_deg: f64,
    /// Right ascension of the ascending node, deg.
    pub raan_deg: f64,
    /// Argument of perigee, deg.
    pub argp_deg: f64,
    /// True anomaly, deg.
    pub f_deg: f64,
    /// e sin(argp + raan).
    pub xi: f64,
    /// e cos(argp + raan).
    pub eta: f64,
    /// sin(i/2) sin(raan).
    pub zeta: f64,
    /// sin(i/2) cos(raan).
    pub psi: f64,
    /// True longitude f + argp + raan, deg.
    pub lambda_deg: f64,
}

impl From<&TrajectorySample> for SampleJson {
    fn from(s: &TrajectorySample) -> Self {
        let (c, n) = (&s.classical, &s.nonsingular);
        Self {
            t_s: s.t_s,
            epoch_utc: s.epoch.format(TimeSystem::Utc, 3),
            r_m: s.state.r.into(),
            v_m_s: s.state.v.into(),
            longitude_deg: s.longitude_deg,
            latitude_deg: s.latitude_deg,
            a_m: c.a,
            e: c.e,
            i_deg: c.i.to_degrees(),
            raan_deg: c.raan.to_degrees(),
            argp_deg: c.argp.to_degrees(),
            f_deg: c.f.to_degrees(),
            xi: n.xi,
            eta: n.eta,
            zeta: n.zeta,
            psi: n.psi,
            lambda_deg: n.lambda.to_degrees(),
        }
    }
}

/// The report of `trajectory`, propagated from `scenario`.
pub fn trajectory_report(scenario: &Scenario, trajectory: &Trajectory) -> TrajectoryReport {
    TrajectoryReport {
        name: scenario.name.clone(),
        model: trajectory.model.as_str(),
        mu_km3_s2: trajectory.mu * 1e-9,
        mean_longitude_drift_deg_day: trajectory.mean_longitude_drift_deg_day(),
        samples: trajectory.samples.iter().map(SampleJson::from).collect(),
    }
}

/// The report as pretty JSON.
pub fn trajectory_json(scenario: &Scenario, trajectory: &Trajectory) -> String {
    // Plain numbers and strings: serialisation cannot fail (non-finite numbers become null).
    serde_json::to_string_pretty(&trajectory_report(scenario, trajectory)).unwrap_or_default()
}
