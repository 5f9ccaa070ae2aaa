//! Operational limits of the impulse SOCP: a per-burn cap, the allowed thrust axes, per-axis caps
//! and burn windows (issue #15). All of them keep Eq (92) convex:
//!
//! ```text
//! minimise  sum_j ||dv_j||   subject to   B dv = de,
//!           ||dv_j|| <= u                 (max_dv_per_burn_m_s),
//!           dv_jk = 0 for k not in axes   (axes),
//!           |dv_jk| <= u_k                (axis_max_m_s),
//!           dv_j = 0 outside the windows  (windows_deg).
//! ```
//!
//! [`Limits`] only describes them (as [`crate::plan::problem::ConicProgram`] describes the cones);
//! [`LimitedProblem`] applies them to an [`crate::plan::ImpulseProblem`] and hands the result to a back end.
//! Axes and windows act on B itself: a closed slot is a column block removed, a forbidden axis a
//! column zeroed (for the structured solver) or removed (for Clarabel, where each burn's cone
//! then has one entry per allowed axis, so with one axis it is exactly `|dv| <= t`). The problem
//! left is again Eq (92), with its dual `max p.de s.t. ||B_j^T p|| <= 1` over the open burns and
//! allowed axes. The per-burn cap changes the dual ([`crate::plan::structured::capped`]); the
//! smallest cap that is feasible at all is [`min_feasible_cap`].
//!
//! With [`Limits::NONE`] (the default) nothing is changed: the problem, the back end and every
//! bit of the result are those of the unlimited planner.

#[cfg(feature = "clarabel")]
mod conic;
mod min_cap;
mod problem;

pub use min_cap::{MinCap, min_feasible_cap, min_feasible_cap_of};
pub use problem::{LIMIT_TOLERANCE, LimitedProblem};

use crate::math::{require_finite, wrap_two_pi};
use crate::{Error, Result};

/// Largest number of burn windows per orbit.
pub const MAX_WINDOWS: usize = 16;

/// The RTN components a burn may use: radial (r), in-track (t) and cross-track (n).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Axes([bool; 3]);

impl Axes {
    /// All three axes (the default).
    pub const RTN: Self = Self([true; 3]);
    /// The axis letters, in component order.
    pub const LETTERS: [char; 3] = ['r', 't', 'n'];

    /// Parses letters from "rtn" (any order, each at most once, at least one), e.g. `"tn"`.
    ///
    /// # Errors
    /// [`Error::UnknownName`] for another letter, a repeated one, or none.
    pub fn parse(letters: &str) -> Result<Self> {
        let mut on = [false; 3];
        let bad = Error::UnknownName {
            what: "axes",
            expected: "one or more distinct letters of \"rtn\" (radial, in-track, cross-track)",
        };
        for c in letters.chars() {
            let k = Self::LETTERS
                .iter()
                .position(|&l| l == c)
                .ok_or(bad.clone())?;
            if on[k] {
                return Err(bad);
            }
            on[k] = true;
        }
        if on.iter().any(|&x| x) {
            Ok(Self(on))
        } else {
            Err(bad)
        }
    }

    /// Whether component k (0 r, 1 t, 2 n) is allowed.
    pub fn contains(self, k: usize) -> bool {
        self.0.get(k).copied().unwrap_or(false)
    }

    /// The number of allowed axes (1 to 3).
    pub fn count(self) -> usize {
        self.0.iter().filter(|&&x| x).count()
    }

    /// Whether all three axes are allowed.
    pub fn is_all(self) -> bool {
        self == Self::RTN
    }

    /// The allowed letters, in component order, e.g. `"tn"`.
    pub fn letters(self) -> alloc::string::String {
        (0..3)
            .filter(|&k| self.0[k])
            .map(|k| Self::LETTERS[k])
            .collect()
    }
}

impl Default for Axes {
    fn default() -> Self {
        Self::RTN
    }
}

/// Ranges of true longitude (mod 2 pi, rad) in which burns may be placed; none means always open.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Windows {
    spans: [[f64; 2]; MAX_WINDOWS],
    len: usize,
}

impl Windows {
    /// No windows: every slot is open.
    pub const ALWAYS: Self = Self {
        spans: [[0.0; 2]; MAX_WINDOWS],
        len: 0,
    };

    /// Windows `[start, end]` in degrees of true longitude, each within 0 to 360 with
    /// start < end, sorted or not, pairwise disjoint. Units: deg in, rad stored.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] naming `windows_deg` for a non-finite bound, a bound outside 0-360,
    /// an empty window (start >= end), overlapping windows or more than [`MAX_WINDOWS`].
    pub fn from_deg(spans_deg: &[[f64; 2]]) -> Result<Self> {
        let field = "windows_deg";
        if spans_deg.len() > MAX_WINDOWS {
            return Err(Error::OutOfDomain {
                field,
                value: spans_deg.len() as f64,
                expected: "at most 16 windows",
            });
        }
        let mut spans = [[0.0; 2]; MAX_WINDOWS];
        for (out, &[start, end]) in spans.iter_mut().zip(spans_deg) {
            for x in [start, end] {
                require_finite(field, x)?;
                if !(0.0..=360.0).contains(&x) {
                    return Err(Error::OutOfDomain {
                        field,
                        value: x,
                        expected: "each bound within 0 to 360 deg",
                    });
                }
            }
            if start >= end {
                return Err(Error::OutOfDomain {
                    field,
                    value: start,
                    expected: "a window [start, end] with start < end (not empty)",
                });
            }
            *out = [start.to_radians(), end.to_radians()];
        }
        let len = spans_deg.len();
        spans[..len].sort_by(|a, b| a[0].total_cmp(&b[0]));
        if let Some(w) = spans[..len].windows(2).find(|w| w[1][0] <= w[0][1]) {
            return Err(Error::OutOfDomain {
                field,
                value: w[1][0].to_degrees(),
                expected: "windows that do not overlap",
            });
        }
        Ok(Self { spans, len })
    }

    /// The windows, rad, sorted by start.
    pub fn spans(&self) -> &[[f64; 2]] {
        &self.spans[..self.len]
    }

    /// Whether there are none (every slot open).
    pub fn is_always(&self) -> bool {
        self.len == 0
    }

    /// Whether a burn at true longitude `lambda` (rad, any turn) may be placed: inside a window,
    /// bounds included to 1e-12 rad.
    pub fn contains(&self, lambda: f64) -> bool {
        const EDGE: f64 = 1e-12;
        let x = wrap_two_pi(lambda);
        self.is_always()
            || self.spans().iter().any(|&[a, b]| {
                let turn = 2.0 * core::f64::consts::PI;
                (x >= a - EDGE && x <= b + EDGE)
                    || (b >= turn - EDGE && x <= EDGE)
                    || (a <= EDGE && x >= turn - EDGE)
            })
    }
}

impl Default for Windows {
    fn default() -> Self {
        Self::ALWAYS
    }
}

/// The operational limits of a plan (see the module docs). SI units: m/s, rad.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Limits {
    /// Cap u on every burn's `||dv_j||`, m/s (`max_dv_per_burn_m_s`); `None` for no cap.
    pub max_dv_per_burn: Option<f64>,
    /// The components a burn may use (`axes`); the others are fixed at 0.
    pub axes: Axes,
    /// Caps on `|dv_jk|` per component r, t, n, m/s (`axis_max_m_s`).
    pub axis_max: [Option<f64>; 3],
    /// Where burns may be placed (`windows_deg`).
    pub windows: Windows,
}

impl Limits {
    /// No limits: the unlimited planner, bit for bit.
    pub const NONE: Self = Self {
        max_dv_per_burn: None,
        axes: Axes::RTN,
        axis_max: [None; 3],
        windows: Windows::ALWAYS,
    };

    /// Whether no limit is set.
    pub fn is_none(&self) -> bool {
        *self == Self::NONE
    }

    /// Whether any per-axis cap is set on an allowed axis.
    pub fn has_axis_caps(&self) -> bool {
        (0..3).any(|k| self.axes.contains(k) && self.axis_max[k].is_some())
    }

    /// Checks the caps: finite and > 0.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] or [`Error::NonFinite`] naming `max_dv_per_burn_m_s` or
    /// `axis_max_m_s`.
    pub fn validate(&self) -> Result<()> {
        let caps = core::iter::once(("max_dv_per_burn_m_s", self.max_dv_per_burn))
            .chain(self.axis_max.iter().map(|&u| ("axis_max_m_s", u)));
        for (field, cap) in caps {
            if let Some(u) = cap {
                require_finite(field, u)?;
                if u <= 0.0 {
                    return Err(Error::OutOfDomain {
                        field,
                        value: u,
                        expected: "> 0 m/s",
                    });
                }
            }
        }
        Ok(())
    }

    /// Which of the burns at these true longitudes (rad) lie in a window.
    pub fn open_slots(&self, longitudes: &[f64]) -> alloc::vec::Vec<bool> {
        longitudes
            .iter()
            .map(|&l| self.windows.contains(l))
            .collect()
    }

    /// The caps that burn `dv` (m/s) sits at, to 1e-6 relative: `"max_dv_per_burn_m_s"` and
    /// the axis letters `"r"`, `"t"`, `"n"` of `axis_max_m_s`.
    pub fn caps_reached(&self, dv: &[f64; 3]) -> alloc::vec::Vec<&'static str> {
        const AT: f64 = 1.0 - 1e-6;
        let norm = crate::math::sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
        let mut out = alloc::vec::Vec::new();
        if self.max_dv_per_burn.is_some_and(|u| norm >= AT * u) {
            out.push("max_dv_per_burn_m_s");
        }
        for (k, name) in ["r", "t", "n"].into_iter().enumerate() {
            if self.axes.contains(k) && self.axis_max[k].is_some_and(|u| dv[k].abs() >= AT * u) {
                out.push(name);
            }
        }
        out
    }

    /// The largest violation of the limits by burns `dv` (m/s), relative to the violated cap (0
    /// when none is violated); closed slots and forbidden axes count relative to 1 m/s.
    pub fn violation(&self, dv: &[[f64; 3]], open: &[bool]) -> f64 {
        let mut worst: f64 = 0.0;
        for (j, d) in dv.iter().enumerate() {
            let norm = crate::math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if !open.get(j).copied().unwrap_or(true) {
                worst = worst.max(norm);
            }
            if let Some(u) = self.max_dv_per_burn {
                worst = worst.max((norm - u) / u);
            }
            for (k, (x, cap)) in d.iter().zip(&self.axis_max).enumerate() {
                if !self.axes.contains(k) {
                    worst = worst.max(x.abs());
                } else if let Some(u) = cap {
                    worst = worst.max((x.abs() - u) / u);
                }
            }
        }
        worst
    }
}
