//! The `[limits]` table of a scenario -> [`nsel_core::plan::Limits`]:
//!
//! ```toml
//! [limits]
//! max_dv_per_burn_m_s = 0.5               # ||dv_j|| <= 0.5 m/s for every burn
//! axes = ["t", "n"]                       # no radial burns (default: all of r, t, n)
//! axis_max_m_s = { n = 2.0, t = 0.3 }     # |dv_n| <= 2 m/s, |dv_t| <= 0.3 m/s
//! windows_deg = [[0.0, 180.0], [270.0, 300.0]]   # true longitude ranges (mod 360) for burns
//! ```
//!
//! Each bad value is a [`ScenarioError::Value`] naming its key (`limits.axes`, ...): exit 65.
//! The Python bindings' `nsel.Limits` reads the same keys through [`LimitsTable::limits`].

use std::collections::BTreeMap;
use std::path::Path;

use nsel_core::plan::{Axes, Limits, Windows};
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
}

impl LimitsTable {
    /// The planner's limits of these keys.
    ///
    /// # Errors
    /// `(key, problem)` for the first bad value (`key` without the `limits.` prefix).
    pub fn limits(&self) -> Result<Limits, (&'static str, String)> {
        table_limits(self)
    }
}

/// The limits of a scenario's `[limits]` table (none without it).
pub(crate) fn limits(path: &Path, table: Option<&LimitsTable>) -> Result<Limits, ScenarioError> {
    table
        .map_or(Ok(Limits::NONE), table_limits)
        .map_err(|(key, problem)| ScenarioError::Value {
            path: path.to_path_buf(),
            key: format!("limits.{key}"),
            problem,
        })
}

fn table_limits(t: &LimitsTable) -> Result<Limits, (&'static str, String)> {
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
    Ok(limits)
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
