//! Station keeping from Python: `station_keep` and the `StationKeepingReport` it returns. The same
//! Rust code as `nsel station-keep` (`nsel_scenario::station`), so `to_json()` is the command
//! line's JSON report byte for byte.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use nsel_scenario::station::{
    StationReport, StationScenario, station_json, station_opm, station_report,
};
use nsel_sim::stationkeeping::{Campaign, mean::Point};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{int_out, matrix_out, vec_out};
use crate::errors::{invalid_input, propagation_error, scenario_error};
use crate::planning::created;

/// The station-keeping scenario of `scenario`: TOML text if it is a string with a line break (a
/// path has none, a scenario always has several lines), else a file path.
fn read_scenario(scenario: &Bound<'_, PyAny>) -> PyResult<StationScenario> {
    let parsed = match scenario.extract::<String>() {
        Ok(text) if text.contains('\n') => {
            StationScenario::parse(&text, false, Path::new("<string>"))
        }
        _ => {
            let path: PathBuf = scenario.extract().map_err(|_| {
                invalid_input(format!(
                    "scenario must be a path or TOML text, got {}",
                    scenario.get_type()
                ))
            })?;
            StationScenario::from_path(&path)
        }
    };
    parsed.map_err(scenario_error)
}

/// The result of a station-keeping campaign: the summary of the command line's JSON report, the
/// maneuvers, and the flown trajectory sampled every `sample_step_s` (at most 10 minutes), segment
/// by segment (a segment starts at each cycle's start and after each maneuver).
#[pyclass(frozen, module = "nsel", name = "StationKeepingReport")]
pub(crate) struct PyStationKeepingReport {
    scenario: StationScenario,
    campaign: Campaign,
    report: StationReport,
}

impl PyStationKeepingReport {
    fn points<'py>(
        &self,
        py: Python<'py>,
        pick: impl Fn(&Point) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.campaign.points.iter().map(pick).collect())
    }
}

#[pymethods]
impl PyStationKeepingReport {
    /// Scenario name, or None.
    #[getter]
    fn name(&self) -> Option<String> {
        self.report.name.clone()
    }

    /// The slot's east longitude [deg].
    #[getter]
    fn longitude_deg(&self) -> f64 {
        self.report.longitude_deg
    }

    /// Half-width of the longitude box [deg].
    #[getter]
    fn longitude_box_deg(&self) -> f64 {
        self.report.longitude_box_deg
    }

    /// Half-width of the latitude box [deg].
    #[getter]
    fn latitude_box_deg(&self) -> f64 {
        self.report.latitude_box_deg
    }

    /// Start, ISO 8601 UTC.
    #[getter]
    fn start_utc(&self) -> String {
        self.report.start_utc.clone()
    }

    /// End, ISO 8601 UTC.
    #[getter]
    fn end_utc(&self) -> String {
        self.report.end_utc.clone()
    }

    /// Radius of the Sun-pointing eccentricity circle.
    #[getter]
    fn eccentricity_radius(&self) -> f64 {
        self.report.eccentricity_radius
    }

    /// Total |dv| [m/s].
    #[getter]
    fn dv_total(&self) -> f64 {
        self.report.dv_total_m_s
    }

    /// Total |dv| scaled to a year of 365.25 days [m/s].
    #[getter]
    fn dv_per_year(&self) -> f64 {
        self.report.dv_per_year_m_s
    }

    /// Out-of-plane (north-south) dv, the sum of |dv_n| [m/s].
    #[getter]
    fn dv_north_south(&self) -> f64 {
        self.report.dv_north_south_m_s
    }

    /// In-plane (east-west) dv, the sum of |(dv_r, dv_t)| [m/s].
    #[getter]
    fn dv_east_west(&self) -> f64 {
        self.report.dv_east_west_m_s
    }

    /// The part of the east-west dv above what the drift changes alone need: the eccentricity
    /// control [m/s].
    #[getter]
    fn dv_eccentricity(&self) -> f64 {
        self.report.dv_eccentricity_m_s
    }

    /// Propellant [kg], or None without the spacecraft's mass and Isp.
    #[getter]
    fn propellant_kg(&self) -> Option<f64> {
        self.report.propellant_kg
    }

    /// Largest |longitude - slot| of the flown trajectory [deg].
    #[getter]
    fn max_abs_longitude_offset_deg(&self) -> f64 {
        self.report.max_abs_longitude_offset_deg
    }

    /// Largest |latitude| of the flown trajectory [deg].
    #[getter]
    fn max_abs_latitude_deg(&self) -> f64 {
        self.report.max_abs_latitude_deg
    }

    /// Time outside the box [s].
    #[getter]
    fn time_outside_box_s(&self) -> f64 {
        self.report.time_outside_box_s
    }

    /// Number of cycles.
    #[getter]
    fn cycles(&self) -> usize {
        self.campaign.cycles.len()
    }

    /// Trajectory: time since the campaign's start [s], (n,).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let t0 = self.campaign.t_start;
        self.points(py, |p| p.t_tt_j2000_s - t0)
    }

    /// Trajectory: sub-satellite east longitude minus the slot's [deg], (n,).
    #[getter]
    fn longitude_offset_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.points(py, |p| p.longitude_offset.to_degrees())
    }

    /// Trajectory: geocentric latitude above the true equator [deg], (n,).
    #[getter]
    fn latitude_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.points(py, |p| p.latitude.to_degrees())
    }

    /// Trajectory: osculating eccentricity vector (e cos(raan + argp), e sin(raan + argp)) about
    /// the true equator and equinox of date, (n, 2).
    #[getter]
    fn e_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.campaign.points;
        matrix_out(py, p.len(), 2, |i, j| p[i].e_vector[j])
    }

    /// Trajectory: osculating inclination vector (sin i sin raan, -sin i cos raan) about the true
    /// equator and equinox of date, (n, 2).
    #[getter]
    fn i_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.campaign.points;
        matrix_out(py, p.len(), 2, |i, j| p[i].i_vector[j])
    }

    /// Maneuvers: the cycle of each, from 0, (m,).
    #[getter]
    fn maneuver_cycle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        int_out(py, self.campaign.maneuvers.iter().map(|m| m.cycle))
    }

    /// Maneuvers: epoch of each, time since the campaign's start [s], (m,).
    #[getter]
    fn maneuver_time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let t0 = self.campaign.t_start;
        let t = self.campaign.maneuvers.iter().map(|m| m.t_tt_j2000_s - t0);
        vec_out(py, t.collect())
    }

    /// Maneuvers: epoch of each, ISO 8601 UTC.
    #[getter]
    fn maneuver_epochs(&self) -> Vec<String> {
        self.report
            .maneuvers
            .iter()
            .map(|m| m.epoch_utc.clone())
            .collect()
    }

    /// Maneuvers: dv in the RTN frame of the pre-burn state [m/s], (m, 3).
    #[getter]
    fn maneuver_dv_rtn<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let m = &self.campaign.maneuvers;
        matrix_out(py, m.len(), 3, |i, j| m[i].dv_rtn[j])
    }

    /// Maneuvers: |dv| [m/s], (m,).
    #[getter]
    fn maneuver_dv<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let m = self.campaign.maneuvers.iter().map(|m| m.magnitude());
        vec_out(py, m.collect())
    }

    /// The JSON report of `nsel station-keep --format json` (without its final newline).
    fn to_json(&self) -> String {
        station_json(&self.report)
    }

    /// A CCSDS OPM of the starting state with every maneuver, as `nsel station-keep --format
    /// opm`.
    ///
    /// Parameters
    /// ----------
    /// creation_date : str, optional
    ///     CREATION_DATE with its time scale, e.g. "2027-01-01T00:00:00 UTC"; default now.
    ///
    /// Raises
    /// ------
    /// InvalidInputError
    ///     A bad creation date, or no spacecraft mass.
    #[pyo3(signature = (creation_date = None))]
    fn to_opm(&self, creation_date: Option<&str>) -> PyResult<String> {
        station_opm(&self.scenario, &self.campaign, created(creation_date)?)
            .map_err(propagation_error)
    }

    /// Draws the campaign with matplotlib: longitude offset with the box, latitude with the box,
    /// the inclination and eccentricity vectors, and dv per maneuver. Returns the figures
    /// ``(longitude, latitude, vectors, maneuvers)``; needs the optional ``plot`` extra.
    fn plot<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("nsel.plotting")?
            .getattr("plot_station_keeping")?
            .call1((slf,))
    }

    fn __repr__(&self) -> String {
        let r = &self.report;
        format!(
            "StationKeepingReport(longitude_deg={:?}, cycles={}, maneuvers={}, dv_total={:.4}, time_outside_box_s={:?})",
            r.longitude_deg,
            self.campaign.cycles.len(),
            r.maneuvers.len(),
            r.dv_total_m_s,
            r.time_outside_box_s
        )
    }
}

/// Runs a station-keeping campaign: the scenario's `[station]` table (see
/// docs/station-keeping.md) flown under the perturbed dynamics, as `nsel station-keep`.
///
/// Parameters
/// ----------
/// scenario : str or os.PathLike
///     A scenario file (TOML, or JSON if the name ends in .json), or the TOML text itself (a
///     string with a line break).
/// progress : callable, optional
///     Called after each cycle as ``progress(cycle, cycles, dv_so_far)``: the cycles done, their
///     number, and the dv so far [m/s]. An exception it raises stops the campaign and propagates.
///
/// Returns
/// -------
/// StationKeepingReport
///
/// Raises
/// ------
/// ScenarioNotFoundError, ScenarioReadError
///     The file does not exist or cannot be read.
/// ScenarioFileError
///     Bad content: syntax, an unknown or missing key, a value out of range.
/// InvalidInputError
///     Solar radiation pressure without the spacecraft's mass, area or Cr.
/// NselError
///     A cycle's plan or the integration failed.
#[pyfunction]
#[pyo3(signature = (scenario, progress = None))]
pub(crate) fn station_keep(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyStationKeepingReport> {
    let scenario = read_scenario(scenario)?;
    let mut raised: Option<PyErr> = None;
    let (scenario, run) = py.detach(|| {
        let run = scenario.run(&mut |c| {
            let step = Python::attach(|py| {
                py.check_signals()?;
                if let Some(f) = &progress {
                    f.call1(py, (c.index + 1, c.count, c.dv_so_far))?;
                }
                Ok::<(), PyErr>(())
            });
            match step {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    raised = Some(e);
                    ControlFlow::Break(())
                }
            }
        });
        (scenario, run)
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let campaign = run.map_err(propagation_error)?;
    let report = station_report(&scenario, &campaign).map_err(propagation_error)?;
    Ok(PyStationKeepingReport {
        scenario,
        campaign,
        report,
    })
}
