//! The figures of `nsel station-keep --plot DIR`, the same as `StationKeepingReport.plot()` in
//! Python (python/nsel/plotting.py): the longitude offset and the latitude against time with the
//! box lines, the inclination and eccentricity vectors' components, and the dv of each maneuver.

use std::path::Path;

use nsel_scenario::station::StationScenario;
use nsel_sim::stationkeeping::Campaign;
use nsel_sim::stationkeeping::mean::Point;

use super::{Mark, Panel, figure, write_files};

/// Writes `longitude.svg`, `latitude.svg` (each with its box lines), `vectors.svg` (i_x, i_y in
/// deg, e_x, e_y) and `maneuvers.svg` (east-west |(dv_r, dv_t)| and north-south |dv_n| of each
/// maneuver, m/s) of `campaign` into `dir`, against days since the start.
pub fn write_station_figures(
    dir: &Path,
    scenario: &StationScenario,
    campaign: &Campaign,
) -> Result<(), String> {
    let name = scenario.scenario.name.as_deref().unwrap_or("scenario");
    let days = |t: f64| (t - campaign.t_start) / 86_400.0;
    let series = |label: &str, mark: Mark, y: &dyn Fn(&Point) -> f64| Panel {
        y_label: label.to_string(),
        points: campaign
            .points
            .iter()
            .map(|p| (days(p.t_tt_j2000_s), y(p)))
            .collect(),
        mark,
    };
    let s = &campaign.settings;
    let longitude = series(
        "longitude - slot (deg)",
        Mark::Boxed(s.longitude_box.to_degrees()),
        &|p| p.longitude_offset.to_degrees(),
    );
    let latitude = series(
        "latitude (deg)",
        Mark::Boxed(s.latitude_box.to_degrees()),
        &|p| p.latitude.to_degrees(),
    );
    let vectors = [
        series("i_x (deg)", Mark::Line, &|p| p.i_vector[0].to_degrees()),
        series("i_y (deg)", Mark::Line, &|p| p.i_vector[1].to_degrees()),
        series("e_x", Mark::Line, &|p| p.e_vector[0]),
        series("e_y", Mark::Line, &|p| p.e_vector[1]),
    ];
    let burns = |label: &str, dv: fn(&[f64; 3]) -> f64| Panel {
        y_label: label.to_string(),
        points: campaign
            .maneuvers
            .iter()
            .map(|m| (days(m.t_tt_j2000_s), dv(&m.dv_rtn)))
            .collect(),
        mark: Mark::Stem,
    };
    let maneuvers = [
        burns("dv east-west (m/s)", |d| d[0].hypot(d[1])),
        burns("dv north-south (m/s)", |d| d[2].abs()),
    ];
    let x = "time (days)";
    write_files(
        dir,
        &[
            (
                "longitude.svg",
                figure(
                    &format!("{name}: longitude offset and box"),
                    x,
                    &[longitude],
                ),
            ),
            (
                "latitude.svg",
                figure(&format!("{name}: latitude and box"), x, &[latitude]),
            ),
            (
                "vectors.svg",
                figure(
                    &format!("{name}: inclination and eccentricity vectors"),
                    x,
                    &vectors,
                ),
            ),
            (
                "maneuvers.svg",
                figure(&format!("{name}: dv per maneuver"), x, &maneuvers),
            ),
        ],
    )
}
