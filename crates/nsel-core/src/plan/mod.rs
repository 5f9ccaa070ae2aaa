//! The N-impulse planner of Sec IV.
//!
//! * [`control`]: burn longitudes (Eq 95) and the control matrix B (Eqs 70-90);
//! * [`problem`]: the minimum-fuel problem of Eq (92), `min sum ||dv_j|| s.t. B dv = de`, its scaling,
//!   its certificate, and its alloc-only conic formulation (no solver dependency);
//! * [`structured`]: the structured active-set interior-point back end (no_std, the default);
//! * [`free`]: burns at free true longitudes, by an exchange method on top of [`structured`],
//!   certified over the continuum;
//! * [`clarabel_backend`] (feature `clarabel`): the Clarabel back end, the reference;
//! * [`limits`]: operational limits (per-burn cap, axes, per-axis caps, windows) applied to the
//!   problem, the smallest feasible cap, and their dispatch to the back ends;
//! * [`mod@solve`]: the choice of back end, and [`solve_impulses`] for your own B;
//! * [`flight`]: correction orbits planned from the executed state, executed exactly.
//! * [`dispersion`]: navigation and execution errors for Monte Carlo runs, through the flight's seam.
//!
//! Everything but the Clarabel back end builds without `std` (`--no-default-features --features
//! libm`), the whole planner included.

pub mod control;
pub mod dispersion;
pub mod examples;
pub mod flight;
pub mod free;
pub mod limits;
pub mod problem;
pub mod rows;
pub mod solve;
pub mod structured;
pub mod target;

#[cfg(feature = "clarabel")]
pub mod clarabel_backend;

pub use control::{
    burn_count, burn_longitudes, burn_times, control_block, control_matrix, control_matrix_at,
};
pub use flight::{
    Burn, BurnLocations, CoastVisit, Dynamics, EARTH_RADIUS, ElementErrors, HistorySample,
    MAX_BURNS, Plan, PlanConfig, PrimerCheck, RevolutionReport, ShootingOptions, Strategy,
    TargetTolerance, TwoBody, plan, plan_observed, plan_with, plan_with_warm_start,
};
pub use free::{FreeOptions, FreeSolution, certify_continuum, solve_free};
pub use limits::{
    Axes, LimitedProblem, Limits, MinCap, OpenSlots, TimeWindows, Windows, min_feasible_cap,
};
pub use problem::{ConeSpec, ConicProgram, ImpulseProblem, ImpulseSolution};
pub use rows::{ELEMENT_NAMES, MAX_ROWS, RowSet};
pub use solve::{SolverKind, SolverOptions, solve, solve_impulses};
pub use structured::{StructuredOptions, solve_structured};
pub use target::TargetElements;
