//! The one error type of nsel-sim.

/// Result alias used throughout nsel-sim.
pub type Result<T> = core::result::Result<T, Error>;

/// Everything that can go wrong in the simulation layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An element conversion of nsel-core failed (for example a hyperbolic state).
    #[error("element conversion failed")]
    Core {
        /// The core error.
        #[from]
        source: nsel_core::Error,
    },
    /// A parameter is outside its physical range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The embedded gravity-field file could not be read.
    #[error("gravity field, line {line}: {reason}")]
    GravityField {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// The requested degree or order exceeds what the embedded field holds.
    #[error("gravity field degree/order {degree}x{order} exceeds the embedded {max}x{max}")]
    DegreeTooHigh {
        /// Requested degree.
        degree: usize,
        /// Requested order.
        order: usize,
        /// Largest degree available.
        max: usize,
    },
    /// The step size fell below its floor (stiffness or a singularity).
    #[error("step size {h_s} s too small at t = {t_s} s")]
    StepTooSmall {
        /// Time reached, s since the integration start reference.
        t_s: f64,
        /// The rejected step, s.
        h_s: f64,
    },
    /// The step budget ran out.
    #[error("more than {max_steps} steps")]
    TooManySteps {
        /// The budget.
        max_steps: usize,
    },
    /// The state became non-finite.
    #[error("non-finite state at t = {t_s} s")]
    NonFinite {
        /// Time, s.
        t_s: f64,
    },
    /// An event was not found within the coast limit.
    #[error("event not reached within {limit_s} s of coast")]
    EventNotFound {
        /// The coast limit, s.
        limit_s: f64,
    },
    /// A station-keeping cycle could not be planned.
    #[error("station-keeping cycle {cycle}: planning failed")]
    Planning {
        /// The cycle, from 0.
        cycle: usize,
        /// The planner's error.
        source: nsel_core::Error,
    },
    /// A campaign was stopped by its progress callback.
    #[error("station keeping interrupted after cycle {cycle}")]
    Interrupted {
        /// The last cycle completed, from 0.
        cycle: usize,
    },
}
