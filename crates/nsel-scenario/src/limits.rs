//! The `[limits]` table of a scenario -> [`nsel_core::plan::Limits`]:
//!
//! ```toml
//! [limits]
//! max_dv_per_burn_m_s = 0.5               # ||dv_j|| <= 0.5 m/s for every burn
//! axes = ["t", "n"]                       # no radial burns (default: all of r, t, n)
//! axis_max_m_s = { n = 2.0, t = 0.3 }     # |dv_n| <= 2 m/s, |dv_t| <= 0.3 m/s
//! windows_deg = [[0.0, 180.0], [270.0, 300.0]]   # true longitude ranges (mod 360) for burns
//! windows_utc = [["2027-01-01T02:00:00 UTC", "2027-01-01T05:00:00 UTC"]]   # times for burns
//! ```
//!
//! `windows_utc` needs the scenario's `epoch` (t = 0 of the plan): each bound is an epoch with its
//! time scale, converted to seconds since it. A window may begin, or lie wholly, before the start.
//! Each bad value is a [`ScenarioError::Value`] naming its key (`limits.axes`, ...): exit 65.
//! The Python bindings' `nsel.Limits` reads the same keys through [`LimitsTable::limits`].

use std::collections::BTreeMap;
use std::path::Path;

use nsel_ccsds::Epoch;
use nsel_core::plan::{Axes, Limits, TimeWindows, Windows};
use serde::Deserialize;

use crate::error::ScenarioError;

/// The keys of a `[limits]` table as given, each optional.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsTable {
    /// Cap on every burn's |dv|, m/s.
    pub max_dv_per_burn_m_s: Option<f64>,
    /// The allowed components, letters of "rtn" (all three when absent).
    pub axes: Option<Vec<String>>,
    /// Per-component caps, m/s, keyed "r", "t" or "n".
    pub axis_max_m_s: Option<BTreeMap<String, f64>>,
    /// True-longitude windows `[start, end]`, deg (mod 360).
    pub windows_deg: Option<Vec<[f64; 2]>>,
    /// Time windows `[start, end]`, epochs with their time scale (`"2027-01-01T02:00:00 UTC"`).
    pub windows_utc: Option<Vec<[String; 2]>>,
}

impl LimitsTable {
    /// The planner's limits of these keys, with `windows_utc` in seconds since `epoch` (the
    /// plan's start).
    ///
    /// # Errors
    /// `(key, problem)` for the first bad value (`key` without the `limits.` prefix); for
    /// `windows_utc` without an epoch too.
    pub fn limits(&self, epoch: Option<Epoch>) -> Result<Limits, (&'static str, String)> {
        table_limits(self, epoch)
    }
}

/// The limits of a scenario's `[limits]` table (none without it), with the scenario's epoch.
pub(crate) fn limits(
    path: &Path,
    table: Option<&LimitsTable>,
    epoch: Option<Epoch>,
) -> Result<Limits, ScenarioError> {
    table
        .map_or(Ok(Limits::NONE), |t| table_limits(t, epoch))
        .map_err(|(key, problem)| ScenarioError::Value {
            path: path.to_path_buf(),
            key: format!("limits.{key}"),
            problem,
        })
}

fn table_limits(t: &LimitsTable, epoch: Option<Epoch>) -> Result<Limits, (&'static str, String)> {
    let error = |key: &'static str, problem: String| (key, problem);
    let positive = |key: &'static str, u: f64| {
        if u.is_finite() && u > 0.0 {
            Ok(u)
        } else {
            Err(error(
                key,
                format!("{u} is out of range: must be a finite cap > 0 m/s"),
            ))
        }
    };
    let mut limits = Limits::NONE;
    if let Some(u) = t.max_dv_per_burn_m_s {
        limits.max_dv_per_burn = Some(positive("max_dv_per_burn_m_s", u)?);
    }
    if let Some(axes) = &t.axes {
        limits.axes =
            Axes::parse(&axes.concat()).map_err(|e| error("axes", format!("{axes:?}: {e}")))?;
    }
    if let Some(caps) = &t.axis_max_m_s {
        limits.axis_max = axis_caps(caps).map_err(|problem| error("axis_max_m_s", problem))?;
        for u in limits.axis_max.iter().flatten() {
            positive("axis_max_m_s", *u)?;
        }
    }
    if let Some(w) = &t.windows_deg {
        limits.windows = Windows::from_deg(w).map_err(|e| error("windows_deg", e.to_string()))?;
    }
    if let Some(w) = &t.windows_utc {
        limits.time_windows =
            time_windows(w, epoch).map_err(|problem| error("windows_utc", problem))?;
    }
    Ok(limits)
}

/// Time windows given as epochs, in seconds since `epoch`.
fn time_windows(windows: &[[String; 2]], epoch: Option<Epoch>) -> Result<TimeWindows, String> {
    let epoch = epoch.ok_or(
        "needs the scenario's `epoch` (the plan's start, t = 0): add `epoch = \"2027-01-01T00:00:00 UTC\"` at the top of the scenario, or start from an OPM",
    )?;
    let seconds = windows
        .iter()
        .map(|w| -> Result<[f64; 2], String> {
            let at = |text: &String| {
                Epoch::parse(text)
                    .map(|t| t.seconds_since(epoch))
                    .map_err(|e| e.to_string())
            };
            Ok([at(&w[0])?, at(&w[1])?])
        })
        .collect::<Result<Vec<_>, _>>()?;
    TimeWindows::from_seconds(&seconds)
        .map_err(|e| format!("{e} (s since the epoch {})", epoch.format_utc()))
}

/// Per-axis caps from a table keyed r, t, n.
fn axis_caps(caps: &BTreeMap<String, f64>) -> Result<[Option<f64>; 3], String> {
    let mut out = [None; 3];
    for (key, &u) in caps {
        let k = Axes::LETTERS
            .iter()
            .position(|l| key.len() == 1 && key.starts_with(*l))
            .ok_or_else(|| format!("unknown axis {key:?}: expected r, t or n"))?;
        out[k] = Some(u);
    }
    Ok(out)
}
