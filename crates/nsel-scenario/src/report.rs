//! The JSON report of a plan: the schema the CLI prints with `--format json` and the Python
//! `Plan.to_dict()` returns. Units are in the key names.

use nsel_ccsds::TimeSystem;
use nsel_core::plan::Plan;
use nsel_core::validation::AccuracyReport;
use serde::Serialize;

use crate::Scenario;

const RAD_TO_DEG: f64 = 180.0 / std::f64::consts::PI;

/// The whole report.
#[derive(Debug, Serialize)]
pub struct PlanReport {
    /// Scenario name, if any.
    pub name: Option<String>,
    /// The epoch of the start (t = 0), ISO 8601 UTC to the millisecond; absent without an epoch.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub epoch_utc: Option<String>,
    /// "feedback" or "shooting".
    pub strategy: &'static str,
    /// The model the plan was flown through: "two-body" or "perturbed".
    pub dynamics: &'static str,
    /// "structured" or "clarabel".
    pub solver: &'static str,
    /// "grid" (burns on the grid of `burn_spacing_deg`) or "free" (anywhere on the orbit).
    pub burn_locations: &'static str,
    /// Gravitational parameter, km^3/s^2.
    pub mu_km3_s2: f64,
    /// Burn spacing, deg.
    pub burn_spacing_deg: f64,
    /// Burns per correction orbit.
    pub burns_per_revolution: usize,
    /// Whether every final error is within `tolerance`.
    pub converged: bool,
    /// The tolerance of `converged`.
    pub tolerance: ToleranceJson,
    /// Total velocity change, m/s.
    pub total_dv_m_s: f64,
    /// Sum of the certified per-orbit lower bounds, m/s.
    pub total_lower_bound_m_s: f64,
    /// Total propellant, kg, from `[spacecraft] mass_kg` and `isp_s` (rocket equation, burn by
    /// burn); absent without them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub propellant_kg: Option<f64>,
    /// The active `[limits]`; absent without limits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsJson>,
    /// One entry per correction orbit.
    pub revolutions: Vec<RevolutionJson>,
    /// Every burn, in order.
    pub burns: Vec<BurnJson>,
    /// Final classical errors, achieved - target.
    pub final_error: FinalErrorJson,
    /// Final nonsingular errors, achieved - target.
    pub final_error_nonsingular: NonsingularErrorJson,
    /// The state after the last burn.
    pub final_state: StateJson,
    /// Osculating classical elements along the flown trajectory, through the model it was flown
    /// in ([`crate::flown::history`]).
    pub history: Vec<HistoryJson>,
}

/// One correction orbit.
#[derive(Debug, Serialize)]
pub struct RevolutionJson {
    /// Orbit number, from 0.
    pub revolution: usize,
    /// Cost of the orbit, m/s.
    pub dv_m_s: f64,
    /// Certified lower bound on the orbit's optimal cost, m/s.
    pub lower_bound_m_s: f64,
    /// Duality gap, m/s.
    pub gap_m_s: f64,
    /// Solver status.
    pub status: &'static str,
    /// Solver iterations (of the final solve).
    pub iterations: u32,
    /// Solves in this orbit (1 for feedback).
    pub shooting_iterations: usize,
    /// Error left at the end of the orbit, target - achieved, (a \[m\], xi, eta, zeta, psi).
    pub residual: [f64; 5],
    /// Elements the orbit's burns cannot move, left out of its solve (their requested change was
    /// within the tolerance).
    pub dropped_elements: Vec<&'static str>,
    /// What the lower bound covers: "grid" (the burns of the grid) or "continuous" (every true
    /// longitude of the orbit, free locations).
    pub certificate: &'static str,
    /// Free locations with shooting: the largest primer-vector magnitude over the flown orbit
    /// (at most 1 at a nonlinear optimum); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub primer_max: Option<f64>,
    /// With `primer_max`: how far the burns' directions are from one primer vector.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub primer_burn_residual: Option<f64>,
}

/// When a plan counts as converged.
#[derive(Debug, Serialize)]
pub struct ToleranceJson {
    /// |da|, m.
    pub a_m: f64,
    /// xi, eta, zeta, psi.
    pub elements: f64,
}

/// One burn.
#[derive(Debug, Serialize)]
pub struct BurnJson {
    /// Orbit number, from 0.
    pub revolution: usize,
    /// Burn number within the orbit, from 1: j of Eq (95) on the grid; for free locations, the
    /// burn's order within the orbit (its true longitude is `longitude_deg`).
    pub index: usize,
    /// Planned true longitude, deg (not wrapped).
    pub longitude_deg: f64,
    /// Time since the start, s.
    pub t_s: f64,
    /// The burn's epoch, ISO 8601 UTC to the millisecond; absent without an epoch.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub epoch_utc: Option<String>,
    /// dv in the local radial / in-track / cross-track frame, m/s.
    pub dv_rtn_m_s: [f64; 3],
    /// dv in the inertial frame, m/s.
    pub dv_eci_m_s: [f64; 3],
    /// |dv|, m/s.
    pub magnitude_m_s: f64,
    /// The burn's propellant, kg; absent without `[spacecraft] mass_kg` and `isp_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub propellant_kg: Option<f64>,
    /// The caps the burn sits at (`max_dv_per_burn_m_s`, or an axis `r`, `t`, `n` of
    /// `axis_max_m_s`); absent when none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub at_cap: Vec<&'static str>,
}

/// The active limits of a plan (`[limits]`), in the scenario's keys and units.
#[derive(Debug, Serialize)]
pub struct LimitsJson {
    /// Cap on each burn's |dv|, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_dv_per_burn_m_s: Option<f64>,
    /// The allowed axes, e.g. "tn".
    pub axes: String,
    /// Caps on |dv| per axis, m/s (r, t, n; null where none).
    pub axis_max_m_s: [Option<f64>; 3],
    /// Burn windows in true longitude, deg (empty: always open).
    pub windows_deg: Vec<[f64; 2]>,
    /// Burn windows in time, ISO 8601 UTC to the millisecond; absent when always open.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub windows_utc: Vec<[String; 2]>,
}

impl LimitsJson {
    /// The report of `limits`, or None without limits; `utc` formats a time since the start
    /// (None without an epoch, when the time windows are left out).
    ///
    /// # Errors
    /// As `utc`.
    pub fn of(
        limits: &nsel_core::plan::Limits,
        utc: impl Fn(f64) -> nsel_core::Result<Option<String>>,
    ) -> nsel_core::Result<Option<Self>> {
        if limits.is_none() {
            return Ok(None);
        }
        let mut windows_utc = Vec::new();
        for &[start, end] in limits.time_windows.spans() {
            if let (Some(a), Some(b)) = (utc(start)?, utc(end)?) {
                windows_utc.push([a, b]);
            }
        }
        Ok(Some(Self {
            max_dv_per_burn_m_s: limits.max_dv_per_burn,
            axes: limits.axes.letters(),
            axis_max_m_s: limits.axis_max,
            windows_deg: limits
                .windows
                .spans()
                .iter()
                .map(|w| [w[0] * RAD_TO_DEG, w[1] * RAD_TO_DEG])
                .collect(),
            windows_utc,
        }))
    }
}

/// Final classical errors.
#[derive(Debug, Serialize)]
pub struct FinalErrorJson {
    /// m
    pub a_m: f64,
    /// eccentricity
    pub e: f64,
    /// deg
    pub i_deg: f64,
    /// deg
    pub raan_deg: f64,
    /// deg
    pub argp_deg: f64,
    /// Mean-longitude (phase) error at the end of the horizon, achieved minus target, deg, wrapped
    /// to (-180, 180]; absent when the phase is free.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda_deg: Option<f64>,
}

/// Final nonsingular errors.
#[derive(Debug, Serialize)]
pub struct NonsingularErrorJson {
    /// m
    pub a_m: f64,
    /// xi
    pub xi: f64,
    /// eta
    pub eta: f64,
    /// zeta
    pub zeta: f64,
    /// psi
    pub psi: f64,
    /// Mean-longitude error, rad (see [`FinalErrorJson::lambda_deg`]); absent when the phase is free.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
}

/// An inertial state.
#[derive(Debug, Serialize)]
pub struct StateJson {
    /// Position, m.
    pub r_m: [f64; 3],
    /// Velocity, m/s.
    pub v_m_s: [f64; 3],
}

/// One history sample.
#[derive(Debug, Serialize)]
pub struct HistoryJson {
    /// Time since the start, s.
    pub t_s: f64,
    /// m
    pub a_m: f64,
    /// eccentricity
    pub e: f64,
    /// deg
    pub i_deg: f64,
    /// deg
    pub raan_deg: f64,
    /// deg
    pub argp_deg: f64,
    /// deg
    pub f_deg: f64,
}

/// Builds the report of `plan`, planned from `scenario`.
///
/// # Errors
/// An invalid target (impossible for a validated scenario), or a perturbed coast that cannot be
/// re-flown for the history ([`crate::flown::history`]).
pub fn plan_report(scenario: &Scenario, plan: &Plan) -> nsel_core::Result<PlanReport> {
    let err = plan.final_error()?;
    let ns = plan.final_error_nonsingular();
    let phase = plan.final_phase_error()?;
    let config = &scenario.config;
    let propellant = scenario.spacecraft.propellant_kg(plan);
    let utc = |t: f64| -> nsel_core::Result<Option<String>> {
        scenario
            .epoch
            .map(|e| {
                e.add_seconds(t)
                    .map(|at| at.format(TimeSystem::Utc, 3))
                    .map_err(|_| nsel_core::Error::NonFiniteResult {
                        what: "a burn epoch",
                    })
            })
            .transpose()
    };
    Ok(PlanReport {
        name: scenario.name.clone(),
        epoch_utc: utc(0.0)?,
        strategy: config.strategy.as_str(),
        dynamics: scenario.dynamics.model.as_str(),
        solver: config.solver.kind.as_str(),
        burn_locations: config.burn_locations.as_str(),
        mu_km3_s2: config.mu * 1e-9,
        burn_spacing_deg: config.burn_spacing * RAD_TO_DEG,
        burns_per_revolution: nsel_core::plan::burn_count(config.burn_spacing)?,
        converged: plan.converged(),
        tolerance: ToleranceJson {
            a_m: plan.tolerance.a,
            elements: plan.tolerance.elements,
        },
        total_dv_m_s: plan.total_dv(),
        total_lower_bound_m_s: plan.total_lower_bound(),
        propellant_kg: propellant.as_ref().map(|p| p.iter().sum()),
        limits: LimitsJson::of(&config.limits, utc)?,
        revolutions: plan
            .revolutions
            .iter()
            .map(|r| RevolutionJson {
                revolution: r.revolution,
                dv_m_s: r.cost(),
                lower_bound_m_s: r.lower_bound(),
                gap_m_s: r.solution.gap(),
                status: r.status().as_str(),
                iterations: r.solution.iterations,
                shooting_iterations: r.shooting_iterations,
                residual: r.residual,
                dropped_elements: r.solution.dropped.names().collect(),
                certificate: r.burn_locations.certificate(),
                primer_max: r.primer.map(|p| p.max_norm),
                primer_burn_residual: r.primer.map(|p| p.burn_residual),
            })
            .collect(),
        burns: plan
            .burns
            .iter()
            .enumerate()
            .map(|(k, b)| {
                Ok(BurnJson {
                    revolution: b.revolution,
                    index: b.index,
                    longitude_deg: b.longitude * RAD_TO_DEG,
                    t_s: b.t,
                    epoch_utc: utc(b.t)?,
                    dv_rtn_m_s: b.dv_local.to_array(),
                    dv_eci_m_s: b.dv_inertial.to_array(),
                    magnitude_m_s: b.magnitude(),
                    propellant_kg: propellant.as_ref().map(|p| p[k]),
                    at_cap: config.limits.caps_reached(&b.dv_local.to_array()),
                })
            })
            .collect::<nsel_core::Result<_>>()?,
        final_error: FinalErrorJson {
            a_m: err.a,
            e: err.e,
            i_deg: err.i * RAD_TO_DEG,
            raan_deg: err.raan * RAD_TO_DEG,
            argp_deg: err.argp * RAD_TO_DEG,
            lambda_deg: phase.map(|p| p * RAD_TO_DEG),
        },
        final_error_nonsingular: NonsingularErrorJson {
            a_m: ns[0],
            xi: ns[1],
            eta: ns[2],
            zeta: ns[3],
            psi: ns[4],
            lambda: phase,
        },
        final_state: StateJson {
            r_m: plan.final_state.r.into(),
            v_m_s: plan.final_state.v.into(),
        },
        history: crate::flown::history(scenario, plan)?
            .iter()
            .map(|h| HistoryJson {
                t_s: h.t,
                a_m: h.classical.a,
                e: h.classical.e,
                i_deg: h.classical.i * RAD_TO_DEG,
                raan_deg: h.classical.raan * RAD_TO_DEG,
                argp_deg: h.classical.argp * RAD_TO_DEG,
                f_deg: h.classical.f * RAD_TO_DEG,
            })
            .collect(),
    })
}

/// The report as pretty-printed JSON.
///
/// # Errors
/// As [`plan_report`].
pub fn plan_json(scenario: &Scenario, plan: &Plan) -> nsel_core::Result<String> {
    let report = plan_report(scenario, plan)?;
    Ok(
        serde_json::to_string_pretty(&report)
            .expect("a report of finite numbers always serialises"),
    )
}

/// The JSON of the Sec II.D validation (`nsel validate --format json`).
pub fn validation_json(report: &AccuracyReport) -> String {
    let model = |m: &nsel_core::validation::ModelError| serde_json::json!({ "max_position_error_m": m.position_m, "max_velocity_error_m_s": m.velocity_m_s });
    let value = serde_json::json!({
        "linear_map": model(&report.linear_map_max),
        "hcw": model(&report.hcw_max),
    });
    serde_json::to_string_pretty(&value).expect("finite numbers always serialise")
}
