//! Operational limits of the impulse SOCP: a per-burn cap, the allowed thrust axes, per-axis caps
//! and burn windows (issue #15). All of them keep Eq (92) convex:
//!
//! ```text
//! minimise  sum_j ||dv_j||   subject to   B dv = de,
//!           ||dv_j|| <= u                 (max_dv_per_burn_m_s),
//!           dv_jk = 0 for k not in axes   (axes),
//!           |dv_jk| <= u_k                (axis_max_m_s),
//!           dv_j = 0 outside the windows  (windows_deg, windows_utc).
//! ```
//!
//! A slot is open when its true longitude is in a `windows_deg` window and its time (on the
//! leg's frozen orbit, [`crate::plan::burn_times`], from the leg's start) in a `windows_utc` one.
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

/// Sorted, pairwise disjoint spans `[start, end]` with start < end, at most [`MAX_WINDOWS`]: the
/// storage of [`Windows`] and [`TimeWindows`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Spans {
    spans: [[f64; 2]; MAX_WINDOWS],
    len: usize,
}

impl Spans {
    const NONE: Self = Self {
        spans: [[0.0; 2]; MAX_WINDOWS],
        len: 0,
    };

    /// The spans `given` (in the caller's unit), each bound checked by `bound`, stored times
    /// `scale`, sorted by start.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] naming `field` for a non-finite bound, one that `bound` refuses, an
    /// empty span (start >= end), overlapping spans or more than [`MAX_WINDOWS`].
    fn new(
        field: &'static str,
        given: &[[f64; 2]],
        scale: f64,
        bound: impl Fn(f64) -> Result<()>,
    ) -> Result<Self> {
        if given.len() > MAX_WINDOWS {
            return Err(Error::OutOfDomain {
                field,
                value: given.len() as f64,
                expected: "at most 16 windows",
            });
        }
        let mut spans = [[0.0; 2]; MAX_WINDOWS];
        for (out, &[start, end]) in spans.iter_mut().zip(given) {
            for x in [start, end] {
                require_finite(field, x)?;
                bound(x)?;
            }
            if start >= end {
                return Err(Error::OutOfDomain {
                    field,
                    value: start,
                    expected: "a window [start, end] with start < end (not empty)",
                });
            }
            *out = [start * scale, end * scale];
        }
        let len = given.len();
        spans[..len].sort_by(|a, b| a[0].total_cmp(&b[0]));
        if let Some(w) = spans[..len].windows(2).find(|w| w[1][0] <= w[0][1]) {
            return Err(Error::OutOfDomain {
                field,
                value: w[1][0] / scale,
                expected: "windows that do not overlap",
            });
        }
        Ok(Self { spans, len })
    }

    fn as_slice(&self) -> &[[f64; 2]] {
        &self.spans[..self.len]
    }
}

/// Ranges of true longitude (mod 2 pi, rad) in which burns may be placed; none means always open.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Windows(Spans);

impl Windows {
    /// No windows: every slot is open.
    pub const ALWAYS: Self = Self(Spans::NONE);

    /// Windows `[start, end]` in degrees of true longitude, each within 0 to 360 with
    /// start < end, sorted or not, pairwise disjoint. Units: deg in, rad stored.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] naming `windows_deg` for a non-finite bound, a bound outside 0-360,
    /// an empty window (start >= end), overlapping windows or more than [`MAX_WINDOWS`].
    pub fn from_deg(spans_deg: &[[f64; 2]]) -> Result<Self> {
        let field = "windows_deg";
        let within = |x: f64| {
            if (0.0..=360.0).contains(&x) {
                Ok(())
            } else {
                Err(Error::OutOfDomain {
                    field,
                    value: x,
                    expected: "each bound within 0 to 360 deg",
                })
            }
        };
        Spans::new(field, spans_deg, core::f64::consts::PI / 180.0, within).map(Self)
    }

    /// The windows, rad, sorted by start.
    pub fn spans(&self) -> &[[f64; 2]] {
        self.0.as_slice()
    }

    /// Whether there are none (every slot open).
    pub fn is_always(&self) -> bool {
        self.0.len == 0
    }

    /// Whether a burn at true longitude `lambda` (rad, any turn) may be placed: inside a window,
    /// bounds included to 1e-12 rad.
    pub fn contains(&self, lambda: f64) -> bool {
        const EDGE: f64 = 1e-12;
        if self.is_always() {
            return true;
        }
        let x = wrap_two_pi(lambda);
        self.spans().iter().any(|&[a, b]| {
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

/// Spans of time, s since the plan's start (t = 0), in which burns may be placed (the scenario's
/// `windows_utc`, converted with its epoch); none means always open. A span may lie partly or
/// wholly before the start: it then opens only what it covers after it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TimeWindows(Spans);

impl TimeWindows {
    /// No time windows: every slot is open.
    pub const ALWAYS: Self = Self(Spans::NONE);

    /// Windows `[start, end]`, s since the plan's start, finite with start < end, sorted or not,
    /// pairwise disjoint. Units: s.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] or [`Error::NonFinite`] naming `windows_utc` for a non-finite
    /// bound, an empty window (start >= end), overlapping windows or more than [`MAX_WINDOWS`].
    pub fn from_seconds(spans_s: &[[f64; 2]]) -> Result<Self> {
        Spans::new("windows_utc", spans_s, 1.0, |_| Ok(())).map(Self)
    }

    /// The windows, s since the plan's start, sorted by start.
    pub fn spans(&self) -> &[[f64; 2]] {
        self.0.as_slice()
    }

    /// Whether there are none (every slot open).
    pub fn is_always(&self) -> bool {
        self.0.len == 0
    }

    /// Whether a burn at time `t` (s since the plan's start) may be placed: inside a window,
    /// bounds included to 1 microsecond.
    pub fn contains(&self, t: f64) -> bool {
        const EDGE: f64 = 1e-6;
        self.is_always()
            || self
                .spans()
                .iter()
                .any(|&[a, b]| t >= a - EDGE && t <= b + EDGE)
    }
}

impl Default for TimeWindows {
    fn default() -> Self {
        Self::ALWAYS
    }
}

/// Which burns of a leg the windows leave open: slot j is open when it lies in a longitude
/// window ([`Windows`]) and in a time window ([`TimeWindows`]). Both masks are kept, so that an
/// infeasible change can be blamed on the windows that make it so.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenSlots {
    longitude: alloc::vec::Vec<bool>,
    time: alloc::vec::Vec<bool>,
}

impl OpenSlots {
    /// Whether slot j is open (a slot out of range is not).
    pub fn is_open(&self, j: usize) -> bool {
        self.longitude.get(j).copied().unwrap_or(false)
            && self.time.get(j).copied().unwrap_or(false)
    }

    /// The number of slots.
    pub fn len(&self) -> usize {
        self.longitude.len().min(self.time.len())
    }

    /// Whether there are no slots.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// One flag per slot: open or not (see [`Limits::violation`]).
    pub fn mask(&self) -> alloc::vec::Vec<bool> {
        (0..self.len()).map(|j| self.is_open(j)).collect()
    }

    /// Closes the slots whose times `times` (s since the plan's start, of the first
    /// `times.len()` slots: the times they were flown at) lie outside `windows`; returns the
    /// slots so closed. A slot is never reopened, so repeated retiming ends.
    pub fn retime(&mut self, windows: &TimeWindows, times: &[f64]) -> alloc::vec::Vec<usize> {
        let mut closed = alloc::vec::Vec::new();
        for (j, (open, &t)) in self.time.iter_mut().zip(times).enumerate() {
            if *open && !windows.contains(t) {
                *open = false;
                closed.push(j);
            }
        }
        closed
    }

    /// The slots open in longitude (whatever their time).
    pub(crate) fn open_in_longitude(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&j| self.longitude[j])
    }

    /// Whether the longitude windows close a slot; whether the time windows close one that
    /// the longitude windows leave open.
    pub(crate) fn closed_by(&self) -> (bool, bool) {
        let longitude = self.longitude.iter().any(|&x| !x);
        let time = (0..self.len()).any(|j| self.longitude[j] && !self.time[j]);
        (longitude, time)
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
    /// When burns may be placed, s since the plan's start (`windows_utc`).
    pub time_windows: TimeWindows,
}

impl Limits {
    /// No limits: the unlimited planner, bit for bit.
    pub const NONE: Self = Self {
        max_dv_per_burn: None,
        axes: Axes::RTN,
        axis_max: [None; 3],
        windows: Windows::ALWAYS,
        time_windows: TimeWindows::ALWAYS,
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

    /// Which of the burns at these true longitudes (rad) and times (s since the plan's start, one
    /// per burn) lie in a window of each kind. Without time windows every burn is open in time,
    /// and `times` is not read (it may be empty).
    pub fn open_slots(&self, longitudes: &[f64], times: &[f64]) -> OpenSlots {
        let time = if self.time_windows.is_always() {
            alloc::vec![true; longitudes.len()]
        } else {
            times
                .iter()
                .map(|&t| self.time_windows.contains(t))
                .collect()
        };
        OpenSlots {
            longitude: longitudes
                .iter()
                .map(|&l| self.windows.contains(l))
                .collect(),
            time,
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(e: Error) -> &'static str {
        match e {
            Error::OutOfDomain { field, .. } | Error::NonFinite { field, .. } => field,
            other => panic!("{other}"),
        }
    }

    #[test]
    fn time_windows_are_validated_naming_windows_utc() {
        for bad in [
            alloc::vec![[f64::NAN, 1.0]],
            alloc::vec![[0.0, f64::INFINITY]],
            alloc::vec![[5.0, 5.0]],
            alloc::vec![[6.0, 5.0]],
            alloc::vec![[0.0, 10.0], [9.0, 20.0]],
            alloc::vec![[0.0, 10.0], [10.0, 20.0]],
            (0..17)
                .map(|k| [2.0 * k as f64, 2.0 * k as f64 + 1.0])
                .collect(),
        ] {
            let e = TimeWindows::from_seconds(&bad).unwrap_err();
            assert_eq!(field_of(e), "windows_utc", "{bad:?}");
        }
        // Unsorted, before the start, up to 16: accepted and sorted.
        let w = TimeWindows::from_seconds(&[[100.0, 200.0], [-50.0, -10.0]]).unwrap();
        assert_eq!(w.spans(), &[[-50.0, -10.0], [100.0, 200.0]]);
        let many: alloc::vec::Vec<[f64; 2]> = (0..16)
            .map(|k| [2.0 * k as f64, 2.0 * k as f64 + 1.0])
            .collect();
        assert_eq!(TimeWindows::from_seconds(&many).unwrap().spans().len(), 16);
        // The longitude windows keep their key and their units in the messages.
        let e = Windows::from_deg(&[[0.0, 200.0], [100.0, 300.0]]).unwrap_err();
        assert!(
            matches!(e, Error::OutOfDomain { field: "windows_deg", value, .. } if value == 100.0)
        );
    }

    #[test]
    fn time_windows_contain_their_bounds_only() {
        let w = TimeWindows::from_seconds(&[[100.0, 200.0]]).unwrap();
        assert!(w.contains(100.0) && w.contains(200.0) && w.contains(150.0));
        assert!(!w.contains(99.99) && !w.contains(200.01) && !w.contains(f64::NAN));
        assert!(TimeWindows::ALWAYS.contains(-1e9) && TimeWindows::ALWAYS.is_always());
    }

    #[test]
    fn open_slots_need_both_windows_and_retiming_only_closes() {
        let limits = Limits {
            windows: Windows::from_deg(&[[0.0, 180.0]]).unwrap(),
            time_windows: TimeWindows::from_seconds(&[[10.0, 30.0]]).unwrap(),
            ..Limits::NONE
        };
        let lon = [1.0, 2.0, 4.0, 1.5];
        let mut open = limits.open_slots(&lon, &[20.0, 40.0, 20.0, 25.0]);
        assert_eq!(open.mask(), [true, false, false, true]);
        assert_eq!(open.closed_by(), (true, true));
        // Flown later than planned: slot 3 leaves the window, slot 1 cannot come back.
        let closed = open.retime(&limits.time_windows, &[20.0, 20.0, 20.0, 31.0]);
        assert_eq!(closed, [3]);
        assert_eq!(open.mask(), [true, false, false, false]);
        assert!(open.retime(&limits.time_windows, &[20.0]).is_empty());
    }
}
