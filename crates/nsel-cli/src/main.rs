//! `nsel`: plan fuel-optimal impulsive maneuvers from the command line.
//!
//! Data goes to stdout (or `-o FILE`), diagnostics to stderr. Exit codes: 0 success, 1 infeasible
//! plan or solver failure, 2 usage, 65 bad scenario data, 66 missing input file, 73 output file
//! not writable, 74 stdout not writable.
#![forbid(unsafe_code)]

mod drift_output;
mod montecarlo;
mod output;
mod plot;
mod progress;
mod station;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use nsel_core::plan::{BurnLocations, SolverKind, Strategy};
use nsel_core::validation::{linear_map_accuracy, table1_chief, table1_deputy};
use nsel_scenario::{Epoch, Scenario, ScenarioError, SimError, messages, propagate, report};

/// Fuel-optimal N-impulse maneuver planning with nonsingular elements (Anderson & Schaub 2012).
#[derive(Parser, Debug)]
#[command(name = "nsel", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan and execute a maneuver sequence. Without a scenario, plans the paper's Example 3.
    Plan(PlanArgs),
    /// Reproduce Sec II.D (Table 1): accuracy of the linear map and of HCW over 5 orbits.
    Validate(ValidateArgs),
    /// Free drift of the scenario's initial state (no burns) through its `[dynamics]` model, with
    /// the sub-satellite point and the elements at each sample. Needs the scenario's epoch.
    Propagate(PropagateArgs),
    /// A station-keeping campaign in the perturbed environment: maneuver cycles that keep the
    /// satellite in its longitude/latitude box (the scenario's [station] table).
    StationKeep(station::StationArgs),
    /// A dispersed Monte Carlo of the scenario (its `[errors]` table) on a local pool of threads:
    /// the summary of total dv and final errors (table, json) or one row per run (csv).
    Montecarlo(montecarlo::MonteCarloArgs),
}

#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
struct PropagateArgs {
    /// Scenario file (TOML, or JSON with a .json extension); see docs/dynamics.md.
    scenario: PathBuf,
    /// Span, days (> 0, at most 36525).
    #[arg(long, value_name = "D")]
    days: f64,
    /// Sample step, s (>= 1; at most 10^7 samples).
    #[arg(long, default_value_t = 600.0, value_name = "S")]
    step_s: f64,
    /// Output format: table, json, csv or oem.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the output to FILE instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Write SVG figures (longitude.svg, vectors.svg) into DIR.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// CREATION_DATE of the OEM, e.g. "2027-01-01T00:00:00 UTC" (default: SOURCE_DATE_EPOCH
    /// when set, else now).
    #[arg(long, value_name = "EPOCH")]
    creation_date: Option<String>,
}

#[derive(clap::Args, Debug)]
struct PlanArgs {
    /// Scenario file (TOML, or JSON with a .json extension); see examples/scenarios/.
    scenario: Option<PathBuf>,
    /// Plan one of the paper's examples instead of a file.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=3), conflicts_with = "scenario")]
    example: Option<u32>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the output to FILE instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Write SVG figures (burns.svg, errors.svg) into DIR.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Override the scenario's strategy.
    #[arg(long, value_enum)]
    strategy: Option<StrategyArg>,
    /// Override the scenario's SOCP solver.
    #[arg(long, value_enum)]
    solver: Option<SolverArg>,
    /// Cap on every burn's |dv|, m/s (overrides `[limits] max_dv_per_burn_m_s`).
    #[arg(long, value_name = "M_S")]
    max_dv_per_burn: Option<f64>,
    /// The thrust axes burns may use, letters of "rtn" (overrides `[limits] axes`), e.g. `tn`.
    #[arg(long, value_name = "AXES")]
    axes: Option<String>,
    /// Override the scenario's burn locations: the grid of burn_spacing_deg, or free (anywhere on
    /// the orbit, certified over the continuum).
    #[arg(long, value_enum)]
    burn_locations: Option<BurnLocationsArg>,
    /// OEM sample step, s (with --format oem).
    #[arg(long, default_value_t = 600.0, value_name = "S")]
    step_s: f64,
    /// CREATION_DATE of an OPM or OEM, e.g. "2027-01-01T00:00:00 UTC" (default: SOURCE_DATE_EPOCH
    /// when set, else now).
    #[arg(long, value_name = "EPOCH")]
    creation_date: Option<String>,
}

#[derive(clap::Args, Debug)]
struct ValidateArgs {
    /// Output format (table or json).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the output to FILE instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Orbits of the chief to propagate.
    #[arg(long, default_value_t = 5.0)]
    orbits: f64,
    /// Samples over the span (1 to 10^7).
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..=nsel_core::validation::MAX_SAMPLES as u64))]
    samples: u64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum Format {
    /// A readable table.
    Table,
    /// The JSON report.
    Json,
    /// One row per burn (plan) or per sample (propagate).
    Csv,
    /// A CCSDS OPM (KVN 3.0): the initial state and one maneuver block per burn (plan only; needs
    /// an epoch and the scenario keys spacecraft.mass_kg and spacecraft.isp_s).
    Opm,
    /// A CCSDS OEM (KVN 3.0) of the executed (plan) or drifting (propagate) trajectory, every
    /// --step-s (needs an epoch).
    Oem,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum StrategyArg {
    /// The paper's: command target - current once per orbit.
    Feedback,
    /// Iterate each orbit on the exact trajectory until it ends on the target.
    Shooting,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum BurnLocationsArg {
    /// The paper's grid of burn_spacing_deg (Eq 95).
    Grid,
    /// Anywhere on the orbit (exchange method), started from that grid.
    Free,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum SolverArg {
    /// The structured active-set interior-point solver (the default).
    Structured,
    /// Clarabel, the general conic solver (the reference).
    Clarabel,
}

/// A failure with its exit code; the message is printed on one line to stderr.
pub(crate) struct Failure {
    pub(crate) code: u8,
    pub(crate) message: String,
}

impl From<ScenarioError> for Failure {
    fn from(e: ScenarioError) -> Self {
        let code = if e.is_missing_file() {
            66
        } else if e.is_usage() {
            2
        } else {
            65
        };
        Self {
            code,
            message: e.to_string(),
        }
    }
}

fn core_failure(origin: &str, e: nsel_core::Error) -> Failure {
    use nsel_core::Error as E;
    let code = match e {
        E::Infeasible { .. }
        | E::Limited { .. }
        | E::Unreachable { .. }
        | E::Solver { .. }
        | E::SolverSetup { .. }
        | E::ShootingNotConverged { .. }
        | E::Escaped { .. }
        | E::SubSurface {
            revolution: Some(_),
            ..
        } => 1,
        _ => 65,
    };
    Failure {
        code,
        message: format!("{origin}: {e}"),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Plan(args) => run_plan(&args),
        Command::Validate(args) => run_validate(&args),
        Command::Propagate(args) => run_propagate(&args),
        Command::StationKeep(args) => station::run_station(&args),
        Command::Montecarlo(args) => montecarlo::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("nsel: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

fn run_plan(args: &PlanArgs) -> Result<(), Failure> {
    let (mut scenario, origin) = match (&args.scenario, args.example) {
        (Some(path), _) => (Scenario::from_path(path)?, path.display().to_string()),
        (None, k) => {
            let k = k.unwrap_or(3);
            if args.example.is_none() {
                eprintln!(
                    "nsel: no scenario given: planning the paper's Example 3. Plan your own with `nsel plan SCENARIO.toml` (see examples/scenarios/)."
                );
            }
            let s = Scenario::paper_example(k).map_err(|e| core_failure("example", e))?;
            (s, format!("example {k}"))
        }
    };
    if let Some(s) = args.strategy {
        scenario.config.strategy = match s {
            StrategyArg::Feedback => Strategy::Feedback,
            StrategyArg::Shooting => Strategy::Shooting,
        };
    }
    if let Some(b) = args.burn_locations {
        scenario.config.burn_locations = match b {
            BurnLocationsArg::Grid => BurnLocations::Grid,
            BurnLocationsArg::Free => BurnLocations::Free,
        };
    }
    if let Some(s) = args.solver {
        scenario.config = scenario.config.with_solver(match s {
            SolverArg::Structured => SolverKind::Structured,
            SolverArg::Clarabel => SolverKind::Clarabel,
        });
    }
    if let Some(u) = args.max_dv_per_burn {
        scenario.config.limits.max_dv_per_burn = Some(u);
    }
    if let Some(a) = &args.axes {
        scenario.config.limits.axes =
            nsel_core::plan::Axes::parse(a).map_err(|e| core_failure("--axes", e))?;
    }
    scenario
        .config
        .limits
        .validate()
        .map_err(|e| core_failure("--max-dv-per-burn", e))?;
    let plan = scenario.plan().map_err(|e| core_failure(&origin, e))?;
    let text = match args.format {
        Format::Table => {
            output::plan_table(&scenario, &plan).map_err(|e| core_failure(&origin, e))?
        }
        Format::Json => {
            report::plan_json(&scenario, &plan).map_err(|e| core_failure(&origin, e))? + "\n"
        }
        Format::Csv => output::plan_csv(&plan),
        Format::Opm | Format::Oem => {
            let created = creation_date(args.creation_date.as_deref())?;
            let context = |e: ScenarioError| match e {
                ScenarioError::Core(e) => core_failure(&origin, e),
                other => {
                    let mut f = Failure::from(other);
                    f.message = format!("{origin}: {}", f.message);
                    f
                }
            };
            if args.format == Format::Opm {
                messages::plan_opm(&scenario, &plan, created).map_err(context)?
            } else {
                messages::plan_oem(&scenario, &plan, args.step_s, created).map_err(context)?
            }
        }
    };
    if let Some(dir) = &args.plot {
        plot::write_figures(dir, &scenario, &plan)
            .map_err(|message| Failure { code: 73, message })?;
    }
    emit(args.output.as_deref(), &text)?;
    if plan.converged() {
        Ok(())
    } else {
        let e = plan.final_error_nonsingular();
        Err(Failure {
            code: 1,
            message: format!(
                "{origin}: the target was not reached: final error a {:.3e} m, largest of xi, eta, zeta, psi {:.3e} (tolerance {:.1e} m, {:.1e}); the report above says so too",
                e[0],
                e[1..].iter().fold(0.0f64, |m, x| m.max(x.abs())),
                plan.tolerance.a,
                plan.tolerance.elements
            ),
        })
    }
}

/// The CREATION_DATE of a written message: `--creation-date`, else
/// [`messages::creation_date_now`].
pub(crate) fn creation_date(arg: Option<&str>) -> Result<Epoch, Failure> {
    match arg {
        Some(text) => Epoch::parse(text).map_err(|e| Failure {
            code: 2,
            message: format!("--creation-date: {e}"),
        }),
        None => Ok(messages::creation_date_now()?),
    }
}

/// A propagation failure: its arguments under their option names (usage, 2), integration
/// failures 1, invalid model parameters 65.
fn propagation_failure(origin: &str, args: &PropagateArgs, e: ScenarioError) -> Failure {
    match e {
        ScenarioError::Argument {
            name: "duration_s", ..
        } => Failure {
            code: 2,
            message: format!(
                "--days: {} is out of range: must be > 0 and at most 36525 (100 years)",
                args.days
            ),
        },
        ScenarioError::Argument {
            name: "step_s",
            problem,
        } => Failure {
            code: 2,
            message: format!("--step-s: {problem}"),
        },
        ScenarioError::Core(e) => core_failure(origin, e),
        ScenarioError::Sim(e) => Failure {
            code: if matches!(
                e,
                SimError::InvalidParameter { .. } | SimError::DegreeTooHigh { .. }
            ) {
                65
            } else {
                1
            },
            message: format!("{origin}: propagation: {e}"),
        },
        other => {
            let mut f = Failure::from(other);
            f.message = format!("{origin}: {}", f.message);
            f
        }
    }
}

fn run_propagate(args: &PropagateArgs) -> Result<(), Failure> {
    let origin = args.scenario.display().to_string();
    if args.format == Format::Opm {
        return Err(Failure {
            code: 2,
            message: "propagate: --format opm is not available (table, json, csv or oem)".into(),
        });
    }
    let scenario = Scenario::from_path(&args.scenario)?;
    let traj = propagate::propagate(&scenario, args.days * 86_400.0, args.step_s)
        .map_err(|e| propagation_failure(&origin, args, e))?;
    let text = match args.format {
        Format::Table => drift_output::trajectory_table(&scenario, &traj),
        Format::Json => propagate::trajectory_json(&scenario, &traj) + "\n",
        Format::Csv => drift_output::trajectory_csv(&traj),
        Format::Oem | Format::Opm => {
            let created = creation_date(args.creation_date.as_deref())?;
            messages::trajectory_oem(&scenario, &traj, created)
                .map_err(|e| propagation_failure(&origin, args, e))?
        }
    };
    if let Some(dir) = &args.plot {
        plot::write_drift_figures(dir, &scenario, &traj)
            .map_err(|message| Failure { code: 73, message })?;
    }
    emit(args.output.as_deref(), &text)
}

fn run_validate(args: &ValidateArgs) -> Result<(), Failure> {
    let mu = nsel_core::MU_EARTH;
    let report = linear_map_accuracy(
        &table1_chief(),
        &table1_deputy(),
        args.orbits,
        // At most MAX_SAMPLES by the parser above.
        args.samples as usize,
        mu,
    )
    .map_err(|e| core_failure("validate", e))?;
    let text = match args.format {
        Format::Json => report::validation_json(&report) + "\n",
        Format::Table => output::validation_table(&report, args.orbits),
        Format::Csv | Format::Opm | Format::Oem => {
            return Err(Failure {
                code: 2,
                message: "validate: only --format table or json is available".into(),
            });
        }
    };
    emit(args.output.as_deref(), &text)
}

pub(crate) fn emit(path: Option<&Path>, text: &str) -> Result<(), Failure> {
    match path {
        None => {
            use std::io::Write;
            match std::io::stdout().lock().write_all(text.as_bytes()) {
                // A closed pipe (`nsel plan | head`) is the reader's choice, not a failure.
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Failure {
                    code: 74,
                    message: format!("stdout: {e}"),
                }),
                _ => Ok(()),
            }
        }
        Some(p) => std::fs::write(p, text).map_err(|e| Failure {
            code: 73,
            message: format!("{}: cannot write: {e}", p.display()),
        }),
    }
}
