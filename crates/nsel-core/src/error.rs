//! The one error type of nsel-core.

use core::fmt;

use crate::plan::RowSet;

/// Result alias used throughout nsel-core.
pub type Result<T> = core::result::Result<T, Error>;

/// Termination status of a conic solver, independent of any solver crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum SolverStatus {
    /// Solved to the requested tolerances.
    Solved,
    /// Solved to reduced accuracy only.
    AlmostSolved,
    /// The solver produced a certificate that the equality constraints cannot be met.
    PrimalInfeasible,
    /// As `PrimalInfeasible`, to reduced accuracy.
    AlmostPrimalInfeasible,
    /// The objective is unbounded below (cannot happen for a norm objective).
    DualInfeasible,
    /// As `DualInfeasible`, to reduced accuracy.
    AlmostDualInfeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// A numerical failure inside the solver.
    NumericalError,
    /// The solver stopped making progress.
    InsufficientProgress,
    /// Any other status.
    Other,
}

impl SolverStatus {
    /// The status name as a stable, lower-case string (`"solved"`, `"primal_infeasible"`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Solved => "solved",
            Self::AlmostSolved => "almost_solved",
            Self::PrimalInfeasible => "primal_infeasible",
            Self::AlmostPrimalInfeasible => "almost_primal_infeasible",
            Self::DualInfeasible => "dual_infeasible",
            Self::AlmostDualInfeasible => "almost_dual_infeasible",
            Self::MaxIterations => "max_iterations",
            Self::MaxTime => "max_time",
            Self::NumericalError => "numerical_error",
            Self::InsufficientProgress => "insufficient_progress",
            Self::Other => "other",
        }
    }
}

impl fmt::Display for SolverStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Everything that can go wrong in nsel-core. Bad input is reported here, never by a panic or a NaN.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input was NaN or infinite.
    #[error("{field} must be finite, got {}", Num(*value))]
    NonFinite {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// An input lies outside the domain of the element sets or of the planner.
    #[error("{field} = {} is out of range: {expected}", Num(*value))]
    OutOfDomain {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
    /// Valid inputs whose result overflows or underflows to a non-finite value (inputs far outside
    /// any physical range, such as a = 1e-300 m).
    #[error("the result of {what} is not finite: the inputs are outside the representable range")]
    NonFiniteResult {
        /// The computation.
        what: &'static str,
    },
    /// A Cartesian state that has no (elliptic, non-rectilinear) orbit.
    #[error("degenerate state: {reason}")]
    DegenerateState {
        /// Why the state has no orbit.
        reason: &'static str,
    },
    /// A matrix that must be inverted is singular to working precision.
    #[error("singular matrix: {what}")]
    Singular {
        /// Which matrix.
        what: &'static str,
    },
    /// Array dimensions do not match.
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// The burn spacing is not in (0, 360] deg or does not divide 360 deg.
    #[error(
        "burn spacing {} deg must be in (0, 360] deg and divide 360 deg (to 1e-9)",
        Num(*spacing_deg)
    )]
    BurnSpacing {
        /// The requested spacing, in degrees.
        spacing_deg: f64,
    },
    /// Zero correction orbits were requested.
    #[error("revolutions must be at least 1, got {revolutions}")]
    Revolutions {
        /// The requested number of correction orbits.
        revolutions: usize,
    },
    /// More burns than the planner accepts in one call.
    #[error("{burns} burns requested (burns per orbit x revolutions), more than the cap of {max}")]
    TooManyBurns {
        /// Burns per orbit times revolutions.
        burns: usize,
        /// The cap.
        max: usize,
        /// Burns per orbit.
        per_orbit: usize,
    },
    /// The element change cannot be produced by the burns (it is outside the range of B).
    #[error(
        "infeasible: the requested element change cannot be reached with these burns (relative residual {residual:.3e}); use more burns per orbit"
    )]
    Infeasible {
        /// Relative distance of the requested change from the reachable set.
        residual: f64,
    },
    /// The element change cannot be made within the operational limits of
    /// [`crate::plan::limits`]: `limit` names the one that binds (its scenario key).
    #[error(
        "infeasible under the limits: {limit}{cap} binds{min}{horizon}; evidence: {evidence}",
        cap = cap_m_s.map(|u| alloc::format!(" = {} m/s", Num(u))).unwrap_or_default(),
        min = min_feasible_cap_m_s
            .map(|u| alloc::format!("; the smallest feasible cap is {} m/s", Num(u)))
            .unwrap_or_default(),
        horizon = horizon_hint(*cap_m_s, *min_feasible_cap_m_s, *revolutions)
    )]
    Limited {
        /// The scenario key of the binding limit (`max_dv_per_burn_m_s`, `axes`, `windows_deg`,
        /// `windows_utc`, `axis_max_m_s`).
        limit: &'static str,
        /// The cap that binds, m/s, for a cap.
        cap_m_s: Option<f64>,
        /// The smallest feasible per-burn cap under the other limits, m/s (certified to within
        /// the solver tolerance by [`crate::plan::limits::min_feasible_cap`]), for a cap.
        min_feasible_cap_m_s: Option<f64>,
        /// The revolutions of the problem found infeasible: 1 for one orbit, more for a horizon
        /// planned as one problem (a phase target, or limits under which one orbit cannot make
        /// the change), for the hint on spreading the change.
        revolutions: Option<usize>,
        /// What shows it.
        evidence: LimitEvidence,
    },
    /// The burns cannot move these elements at all (their rows of B are round-off: see
    /// [`crate::plan::problem`]), and a change of them was requested.
    #[error(
        "infeasible: these burns cannot change {elements}; choose another burn spacing or drop that change"
    )]
    Unreachable {
        /// The elements.
        elements: RowSet,
    },
    /// The one-orbit shooting iteration did not reach the target within its iteration cap.
    #[error(
        "shooting did not converge in {iterations} iterations (residual: a {residual_a_m:.3e} m, tolerance {tol_a_m:.1e} m; other elements {residual_max:.3e}, tolerance {tol_elements:.1e}); {hint}",
        hint = stop.hint()
    )]
    ShootingNotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Remaining semi-major axis error, m.
        residual_a_m: f64,
        /// Largest remaining error in xi, eta, zeta, psi.
        residual_max: f64,
        /// The tolerance on a, m.
        tol_a_m: f64,
        /// The tolerance on xi, eta, zeta, psi.
        tol_elements: f64,
        /// How it stopped: still converging, stalled at round-off, or stalled far from the target.
        stop: ShootingStop,
    },
    /// A burn of the executed plan left the elliptic regime (the flown orbit became parabolic or
    /// hyperbolic).
    #[error(
        "execution left the elliptic regime in revolution {revolution}; the change is too large for the linear model at this spacing: use more revolutions or a finer burn spacing"
    )]
    Escaped {
        /// The revolution (from 0) of the burn.
        revolution: usize,
    },
    /// An orbit whose perigee lies below the lowest allowed radius.
    #[error(
        "the {what}{at} has its perigee at {perigee_km:.3} km, below the lowest allowed radius {min_km:.3} km (plan.min_radius_km)",
        at = revolution.map(|r| alloc::format!(" in revolution {r}")).unwrap_or_default(),
        perigee_km = perigee_radius_m / 1e3,
        min_km = min_radius_m / 1e3
    )]
    SubSurface {
        /// Which orbit: initial, target, or flown.
        what: &'static str,
        /// The revolution (from 0), for a flown orbit.
        revolution: Option<usize>,
        /// Its perigee radius a (1 - e), m.
        perigee_radius_m: f64,
        /// The lowest allowed radius, m.
        min_radius_m: f64,
    },
    /// The caller's observer stopped the plan (e.g. Ctrl-C in Python).
    #[error("interrupted after revolution {revolution}")]
    Interrupted {
        /// The last revolution completed (from 0).
        revolution: usize,
    },
    /// The execution model (a [`crate::plan::Dynamics`] implementation) failed to coast, e.g.
    /// an integration failure or a burn longitude not reached within its coast limit.
    #[error("the {model} dynamics failed: {message}")]
    Dynamics {
        /// The model's name (e.g. "perturbed").
        model: &'static str,
        /// The model's own description of the failure.
        message: alloc::string::String,
    },
    /// A name (of a strategy, a solver ...) that is not one of the known ones.
    #[error("unknown {what}: expected {expected}")]
    UnknownName {
        /// What was named.
        what: &'static str,
        /// The valid names, in words.
        expected: &'static str,
    },
    /// A combination of settings nsel does not plan (yet), named in words.
    #[error("not supported: {what}")]
    Unsupported {
        /// The combination.
        what: &'static str,
    },
    /// The conic solver rejected its settings or data; the message is the solver's own.
    #[error("the solver rejected the problem: {message}")]
    SolverSetup {
        /// The solver's message.
        message: alloc::string::String,
    },
    /// The conic solver stopped with a status other than solved.
    #[error("the solver stopped with status {status}")]
    Solver {
        /// The solver's status.
        status: SolverStatus,
    },
}

impl Error {
    /// The error with the revolutions of the infeasible problem filled in, for the hint of a
    /// [`Error::Limited`] cap; any other error is returned as it is.
    pub fn with_horizon(self, horizon: usize) -> Self {
        match self {
            Self::Limited {
                limit,
                cap_m_s,
                min_feasible_cap_m_s,
                evidence,
                ..
            } => Self::Limited {
                limit,
                cap_m_s,
                min_feasible_cap_m_s,
                revolutions: Some(horizon),
                evidence,
            },
            other => other,
        }
    }
}

/// What shows that a problem is infeasible under its limits.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum LimitEvidence {
    /// A dual ray p (one entry per row of B, caller's units) with `sum_j ||B_j^T p|| <= 1` and
    /// `p . de` above the cap: no plan within the cap exists (Cauchy-Schwarz, see
    /// [`crate::plan::limits::min_feasible_cap`]).
    DualRay {
        /// The ray.
        ray: alloc::vec::Vec<f64>,
        /// `p . de`, m/s: a lower bound on every feasible cap.
        bound_m_s: f64,
    },
    /// The change lies outside the range of the allowed burns and axes (relative residual).
    Range {
        /// Relative distance of de from the range.
        residual: f64,
    },
    /// The conic solver's status.
    Status(SolverStatus),
}

impl fmt::Display for LimitEvidence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::DualRay { bound_m_s, .. } => write!(
                f,
                "a dual ray p with sum_j ||B_j^T p|| <= 1 and p.de = {} m/s above the cap",
                Num(*bound_m_s)
            ),
            Self::Range { residual } => write!(
                f,
                "the change is outside the range of the allowed burns and axes (relative residual {residual:.3e})"
            ),
            Self::Status(s) => write!(f, "the solver status {s}"),
        }
    }
}

/// What to do about a binding cap: after one orbit, spread the change over more revolutions
/// (each then needs about 1/revolutions of it); after a horizon planned as one problem (which
/// already spreads it), raise the cap or plan more revolutions.
fn horizon_hint(
    cap: Option<f64>,
    min: Option<f64>,
    revolutions: Option<usize>,
) -> alloc::string::String {
    match (cap, min, revolutions) {
        (Some(_), Some(_), Some(r)) if r > 1 => alloc::format!(
            " (for the {r} revolutions planned as one problem, which spreads the change over them): raise the cap or plan more revolutions"
        ),
        (Some(_), Some(_), _) => alloc::string::String::from(
            "; raise the cap, or spread the change over more revolutions (about the smallest cap / revolutions per orbit)",
        ),
        _ => alloc::string::String::new(),
    }
}

/// How a shooting iteration that reached its cap stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShootingStop {
    /// The last iteration still halved the best error so far: more iterations would help.
    StillConverging,
    /// It stalled within the round-off of the flown orbit (or 100 tolerances): the tolerance is
    /// tighter than the arithmetic allows.
    RoundOff,
    /// It stalled far from the target: the change is too large for one orbit.
    Stalled,
}

impl ShootingStop {
    /// The advice of the error message.
    pub fn hint(self) -> &'static str {
        match self {
            Self::StillConverging => "it was still converging: allow more iterations",
            Self::RoundOff => {
                "it stalled at the round-off of the flown orbit, just above its tolerance: loosen the shooting tolerance"
            }
            Self::Stalled => {
                "it stalled: the change may be too large for one orbit; use more revolutions or the feedback strategy"
            }
        }
    }
}

/// A number for messages: plain for ordinary magnitudes, in exponent form for huge or tiny ones
/// (so 1e300 does not print as three hundred digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if self.0 == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}
