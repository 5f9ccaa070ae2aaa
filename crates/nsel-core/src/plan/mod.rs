//! The N-impulse planner of Sec IV.
//!
//! * [`control`]: burn longitudes (Eq 95) and the control matrix B (Eqs 70-90);
//! * [`problem`]: the minimum-fuel problem of Eq (92), `min sum ||dv_j|| s.t. B dv = de`, its scaling,
//!   its certificate, and its alloc-only conic formulation (no solver dependency);
//! * [`clarabel_backend`] (feature `clarabel`): the Clarabel back end;
//! * [`feedback`]: correction orbits planned from the executed state, executed exactly.

pub mod control;
pub mod examples;
pub mod problem;

#[cfg(feature = "clarabel")]
pub mod clarabel_backend;
#[cfg(feature = "clarabel")]
pub mod feedback;
pub mod target;

pub use control::{burn_count, burn_longitudes, control_matrix};
pub use problem::{Cone, ConicProgram, ImpulseProblem, ImpulseSolution};

#[cfg(feature = "clarabel")]
pub use feedback::{
    Burn, ElementErrors, HistorySample, Plan, PlanConfig, RevolutionReport, ShootingOptions,
    Strategy, plan,
};
pub use target::TargetElements;
