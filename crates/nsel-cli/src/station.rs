//! `nsel station-keep`: a station-keeping campaign from a scenario with a `[station]` table.

use std::ops::ControlFlow;
use std::path::PathBuf;

use nsel_scenario::station::{
    StationScenario, station_csv, station_json, station_oem, station_opm, station_report,
    station_table,
};

use crate::{Failure, Format, creation_date, emit};

#[derive(clap::Args, Debug)]
pub struct StationArgs {
    /// Scenario file with a `[station]` table (TOML, or JSON with a .json extension); see
    /// docs/station-keeping.md.
    scenario: PathBuf,
    /// Output format: table, json, csv (one row per maneuver) or opm (every maneuver).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the output to FILE instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Also write the flown trajectory as a CCSDS OEM (a segment from each cycle's start and
    /// from each maneuver) to FILE.
    #[arg(long, value_name = "FILE")]
    oem: Option<PathBuf>,
    /// Also draw the campaign as SVG into DIR: longitude.svg and latitude.svg (with the box
    /// lines), vectors.svg (inclination and eccentricity vectors), maneuvers.svg (dv per maneuver).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// No progress bar on stderr (it is off anyway when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
    /// CREATION_DATE of the OPM and OEM, e.g. "2027-01-01T00:00:00 UTC" (default:
    /// SOURCE_DATE_EPOCH when set, else now).
    #[arg(long, value_name = "EPOCH")]
    creation_date: Option<String>,
}

pub fn run_station(args: &StationArgs) -> Result<(), Failure> {
    if args.format == Format::Oem {
        return Err(Failure {
            code: 2,
            message: "station-keep: the OEM is written with --oem FILE (--format is table, json, csv or opm)".into(),
        });
    }
    let origin = args.scenario.display().to_string();
    let scenario = StationScenario::from_path(&args.scenario)?;
    let bar = crate::progress::bar(
        0,
        args.quiet,
        "{bar:40} cycle {pos} of {len}, {msg}, {eta} left",
    );
    let campaign = scenario
        .run(&mut |c| {
            bar.set_length(c.count as u64);
            bar.set_position(c.index as u64 + 1);
            bar.set_message(format!("dv so far {:.3} m/s", c.dv_so_far));
            ControlFlow::Continue(())
        })
        .map_err(|e| {
            let mut f = Failure::from(e);
            if f.code == 65 {
                // A planning or integration failure is not bad data.
                f.code = 1;
            }
            f.message = format!("{origin}: {}", f.message);
            f
        })?;
    bar.finish_and_clear();
    let report = station_report(&scenario, &campaign)?;
    let text = match args.format {
        Format::Table => station_table(&report),
        Format::Json => station_json(&report) + "\n",
        Format::Csv => station_csv(&report),
        Format::Opm | Format::Oem => station_opm(
            &scenario,
            &campaign,
            creation_date(args.creation_date.as_deref())?,
        )?,
    };
    if let Some(path) = &args.oem {
        let oem = station_oem(
            &scenario,
            &campaign,
            creation_date(args.creation_date.as_deref())?,
        )?;
        emit(Some(path), &oem)?;
    }
    if let Some(dir) = &args.plot {
        crate::plot::write_station_figures(dir, &scenario, &campaign)
            .map_err(|message| Failure { code: 73, message })?;
    }
    emit(args.output.as_deref(), &text)
}
