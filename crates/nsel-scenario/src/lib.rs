//! Scenario files and plan reports of nsel, shared by the `nsel` command line and the Python
//! bindings so both read the same files and write the same JSON.
//!
//! A scenario file is TOML (or JSON with the same structure; chosen by the `.json` extension) with
//! units in the keys. See `examples/scenarios/` and the README for the format.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod dispersion;
mod dynamics;
mod epoch_serde;
mod error;
mod file;
pub mod flown;
mod limits;
pub mod messages;
pub mod propagate;
pub mod report;
mod scenario;
mod spacecraft;
pub mod station;

pub use dispersion::{Errors, MonteCarloRuns, SUMMARY_NAMES, Statistic, monte_carlo_json};
pub use dynamics::{Dynamics, MAX_GRAVITY_DEGREE, Model};
pub use error::ScenarioError;
pub use limits::LimitsTable;
pub use nsel_ccsds::{Epoch, TimeSystem};
/// The error of the perturbed propagation (nsel-sim), carried by [`ScenarioError::Sim`].
pub use nsel_sim::Error as SimError;
pub use scenario::{DEFAULT_MIN_BURN_M_S, Initial, MAX_SCENARIO_BYTES, Scenario, config_error_key};
pub use spacecraft::Spacecraft;
