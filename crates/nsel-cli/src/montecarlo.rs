//! `nsel montecarlo`: a dispersed Monte Carlo of a scenario on a local pool of threads. Each run
//! is deterministic in (seed, run), so the output does not depend on `--workers`.

use std::fmt::Write as _;
use std::path::PathBuf;

use nsel_scenario::{MonteCarloRuns, Scenario, monte_carlo_json};

use crate::{Failure, Format, emit};

/// Most runs of one Monte Carlo.
const MAX_RUNS: u64 = 100_000_000;

#[derive(clap::Args, Debug)]
pub(crate) struct MonteCarloArgs {
    /// Scenario file (TOML, or JSON with a .json extension) with an `[errors]` table.
    scenario: PathBuf,
    /// Number of runs (1 to 10^8).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=MAX_RUNS))]
    runs: u64,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    workers: Option<u64>,
    /// Override the scenario's `[errors] seed`.
    #[arg(long)]
    seed: Option<u64>,
    /// Output format: table or json (the summary), csv (one row per run).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the output to FILE instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

pub(crate) fn run(args: &MonteCarloArgs) -> Result<(), Failure> {
    if matches!(args.format, Format::Opm | Format::Oem) {
        return Err(Failure {
            code: 2,
            message: "montecarlo: only --format table, json or csv is available".into(),
        });
    }
    let scenario = Scenario::from_path(&args.scenario)?;
    let seed = args.seed.unwrap_or(scenario.errors.seed);
    let workers = args.workers.map_or_else(
        || std::thread::available_parallelism().map_or(1, usize::from),
        |w| w as usize,
    );
    let bar = crate::progress::bar(
        args.runs,
        args.quiet,
        "{bar:40} {pos}/{len} runs, {per_sec}, {eta} left",
    );
    let runs = scenario.monte_carlo(seed, args.runs as usize, workers, &|done| {
        bar.set_position(done as u64);
    });
    bar.finish_and_clear();
    let text = match args.format {
        Format::Json => monte_carlo_json(&scenario, seed, &runs) + "\n",
        Format::Csv => csv(&runs),
        _ => table(&scenario, seed, &runs),
    };
    emit(args.output.as_deref(), &text)?;
    if runs.failures() > 0 {
        let first = runs.error.iter().find(|e| !e.is_empty());
        eprintln!(
            "nsel: {} of {} runs failed (first: {}); they are counted in the report",
            runs.failures(),
            runs.len(),
            first.map_or("", String::as_str)
        );
    }
    Ok(())
}

fn table(scenario: &Scenario, seed: u64, runs: &MonteCarloRuns) -> String {
    let mut out = String::new();
    let converged = runs.converged.iter().filter(|&&c| c).count();
    let _ = writeln!(
        out,
        "Monte Carlo of {}: {} runs, seed {seed}, {} failed, {converged} converged",
        scenario.name.as_deref().unwrap_or("the scenario"),
        runs.len(),
        runs.failures(),
    );
    let _ = writeln!(
        out,
        "{:<16} {:>14} {:>14} {:>14} {:>14}",
        "quantity", "mean", "sigma", "p99 |x|", "worst |x|"
    );
    for s in runs.summary() {
        let _ = writeln!(
            out,
            "{:<16} {:>14.6e} {:>14.6e} {:>14.6e} {:>14.6e}",
            s.name, s.mean, s.sigma, s.p99, s.worst
        );
    }
    out
}

fn csv(runs: &MonteCarloRuns) -> String {
    let mut out = format!("run,{},converged,error\n", runs.names().join(","));
    for k in 0..runs.len() {
        let _ = write!(out, "{},{:e}", runs.start + k as u64, runs.total_dv[k]);
        for x in &runs.final_error[k * runs.columns..(k + 1) * runs.columns] {
            let _ = write!(out, ",{x:e}");
        }
        let error = runs.error[k].replace('"', "\"\"");
        let _ = writeln!(out, ",{},\"{error}\"", runs.converged[k]);
    }
    out
}
