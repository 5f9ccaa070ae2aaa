//! SVG figures in the manner of the paper's: the burn sequence per axis against longitude
//! (Figs 4, 6, 8) and the classical element errors against time (Figs 5, 7, 9); and, for a free
//! drift, the sub-satellite point and the eccentricity and inclination vectors against time.

use std::fmt::Write;
use std::path::Path;

use nsel_core::plan::{ElementErrors, Plan};
use nsel_scenario::Scenario;
use nsel_scenario::propagate::{Trajectory, TrajectorySample};

mod station;

pub use station::write_station_figures;

const WIDTH: f64 = 900.0;
const PANEL_HEIGHT: f64 = 170.0;
const LEFT: f64 = 100.0;
const RIGHT: f64 = 24.0;
const TOP: f64 = 48.0;
const GAP: f64 = 34.0;
const BOTTOM: f64 = 56.0;
const COLORS: [&str; 5] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];

/// How a panel's data is drawn.
#[derive(Clone, Copy, PartialEq)]
enum Mark {
    /// Vertical lines from zero: impulses.
    Stem,
    /// A polyline: a time history.
    Line,
    /// A polyline with dashed box lines at +- the half-width, which the y range includes.
    Boxed(f64),
}

struct Panel {
    y_label: String,
    points: Vec<(f64, f64)>,
    mark: Mark,
}

/// Writes each (file name, SVG) into `dir` (created if needed).
fn write_files(dir: &Path, files: &[(&str, String)]) -> Result<(), String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: cannot create the plot directory: {e}", dir.display()))?;
    for (file, svg) in files {
        let path = dir.join(file);
        std::fs::write(&path, svg).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    Ok(())
}

/// Writes `burns.svg` and `errors.svg` into `dir` (created if needed).
pub fn write_figures(dir: &Path, scenario: &Scenario, plan: &Plan) -> Result<(), String> {
    let name = scenario.name.as_deref().unwrap_or("scenario");
    write_files(
        dir,
        &[
            ("burns.svg", burns_figure(name, plan)),
            ("errors.svg", errors_figure(name, scenario, plan)?),
        ],
    )
}

/// Writes `longitude.svg` (sub-satellite longitude and latitude) and `vectors.svg` (the
/// eccentricity and inclination vectors) of a free drift into `dir`, against time in days.
pub fn write_drift_figures(
    dir: &Path,
    scenario: &Scenario,
    traj: &Trajectory,
) -> Result<(), String> {
    let name = scenario.name.as_deref().unwrap_or("scenario");
    let days = |s: &TrajectorySample| s.t_s / 86_400.0;
    let series = |label: &str, y: &dyn Fn(&TrajectorySample) -> f64| Panel {
        y_label: label.to_string(),
        points: traj.samples.iter().map(|s| (days(s), y(s))).collect(),
        mark: Mark::Line,
    };
    let lon = traj.unwrapped_longitude_deg();
    let longitude = Panel {
        y_label: "longitude (deg E, unwrapped)".into(),
        points: traj
            .samples
            .iter()
            .zip(&lon)
            .map(|(s, l)| (days(s), *l))
            .collect(),
        mark: Mark::Line,
    };
    let sub_satellite = [longitude, series("latitude (deg)", &|s| s.latitude_deg)];
    // e vector (e cos(varpi), e sin(varpi)) = (eta, xi); i vector (i sin(raan), -i cos(raan)).
    let vectors = [
        series("e_x = e cos(raan+argp)", &|s| s.nonsingular.eta),
        series("e_y = e sin(raan+argp)", &|s| s.nonsingular.xi),
        series("i_x = i sin(raan) (deg)", &|s| {
            (s.classical.i * s.classical.raan.sin()).to_degrees()
        }),
        series("i_y = -i cos(raan) (deg)", &|s| {
            -(s.classical.i * s.classical.raan.cos()).to_degrees()
        }),
    ];
    let model = traj.model.as_str();
    write_files(
        dir,
        &[
            (
                "longitude.svg",
                figure(
                    &format!("{name}: sub-satellite point, free drift ({model})"),
                    "time (days)",
                    &sub_satellite,
                ),
            ),
            (
                "vectors.svg",
                figure(
                    &format!("{name}: eccentricity and inclination vectors, EME2000 ({model})"),
                    "time (days)",
                    &vectors,
                ),
            ),
        ],
    )
}

fn burns_figure(name: &str, plan: &Plan) -> String {
    let start = plan
        .burns
        .first()
        .map_or(0.0, |b| b.longitude - scenario_spacing(plan));
    let axis = |k: usize, label: &str| Panel {
        y_label: format!("{label} (m/s)"),
        points: plan
            .burns
            .iter()
            .map(|b| ((b.longitude - start).to_degrees(), b.dv_local.to_array()[k]))
            .collect(),
        mark: Mark::Stem,
    };
    let panels = [
        axis(0, "dv radial"),
        axis(1, "dv in-track"),
        axis(2, "dv cross-track"),
    ];
    figure(
        &format!("{name}: burn sequence"),
        "true longitude since start (deg)",
        &panels,
    )
}

/// Longitude step between the first two burns (the first burn is one step after the start).
fn scenario_spacing(plan: &Plan) -> f64 {
    match plan.burns.as_slice() {
        [a, b, ..] if b.revolution == a.revolution => b.longitude - a.longitude,
        _ => std::f64::consts::TAU,
    }
}

fn errors_figure(name: &str, scenario: &Scenario, plan: &Plan) -> Result<String, String> {
    let target = plan.target.to_classical().map_err(|e| e.to_string())?;
    // The flown trajectory, through the model it was flown in.
    let history = nsel_scenario::flown::history(scenario, plan).map_err(|e| e.to_string())?;
    let errors: Vec<(f64, ElementErrors)> = history
        .iter()
        .map(|h| (h.t / 3600.0, ElementErrors::between(&h.classical, &target)))
        .collect();
    let series = |label: &str, pick: fn(&ElementErrors) -> f64| Panel {
        y_label: label.to_string(),
        points: errors.iter().map(|(t, e)| (*t, pick(e))).collect(),
        mark: Mark::Line,
    };
    let mut panels = vec![
        series("a error (m)", |e| e.a),
        series("e error", |e| e.e),
        series("i error (deg)", |e| e.i.to_degrees()),
        series("raan error (deg)", |e| e.raan.to_degrees()),
        series("argp error (deg)", |e| e.argp.to_degrees()),
    ];
    // With a phase target, the mean-longitude error against the virtual target along the flight.
    if plan.target.mean_longitude().is_some() {
        let points = history
            .iter()
            .filter_map(|h| {
                let phase = plan
                    .target
                    .phase_error(&h.nonsingular, h.t, plan.mu)
                    .ok()??;
                Some((h.t / 3600.0, phase.to_degrees()))
            })
            .collect();
        panels.push(Panel {
            y_label: "lambda error (deg)".to_string(),
            points,
            mark: Mark::Line,
        });
    }
    Ok(figure(
        &format!("{name}: classical element errors (achieved - target)"),
        "time (h)",
        &panels,
    ))
}

/// "Nice" tick positions (1, 2, 5 x 10^k) covering [lo, hi].
fn ticks(lo: f64, hi: f64) -> (Vec<f64>, f64) {
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = mag
        * match raw / mag {
            x if x < 1.5 => 1.0,
            x if x < 3.0 => 2.0,
            x if x < 7.0 => 5.0,
            _ => 10.0,
        };
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    ((first..=last).map(|k| k as f64 * step).collect(), step)
}

fn label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if (1e-3..1e5).contains(&step) {
        let decimals = (-step.log10().floor()).max(0.0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.1e}")
    }
}

/// Data range padded by 5%, never empty; stems always include zero.
fn range(values: impl Iterator<Item = f64>, include_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        lo.abs().max(1e-12) * 0.5
    };
    (lo - pad, hi + pad)
}

fn figure(title: &str, x_label: &str, panels: &[Panel]) -> String {
    let height = TOP + panels.len() as f64 * (PANEL_HEIGHT + GAP) - GAP + BOTTOM;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="26" text-anchor="middle" font-size="15">{}</text>"#,
        WIDTH / 2.0,
        escape(title)
    );
    let (x_lo, x_hi) = range(
        panels.iter().flat_map(|p| p.points.iter().map(|q| q.0)),
        false,
    );
    for (k, panel) in panels.iter().enumerate() {
        let top = TOP + k as f64 * (PANEL_HEIGHT + GAP);
        draw_panel(
            &mut s,
            panel,
            top,
            (x_lo, x_hi),
            COLORS[k % COLORS.len()],
            k + 1 == panels.len(),
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        LEFT + (WIDTH - LEFT - RIGHT) / 2.0,
        height - 12.0,
        escape(x_label)
    );
    s.push_str("</svg>\n");
    s
}

fn draw_panel(
    s: &mut String,
    panel: &Panel,
    top: f64,
    (x_lo, x_hi): (f64, f64),
    color: &str,
    last: bool,
) {
    let w = WIDTH - LEFT - RIGHT;
    let guides: &[f64] = match panel.mark {
        Mark::Boxed(h) => &[-h, h],
        _ => &[],
    };
    let (y_lo, y_hi) = range(
        panel
            .points
            .iter()
            .map(|p| p.1)
            .chain(guides.iter().copied()),
        panel.mark == Mark::Stem,
    );
    let px = |x: f64| LEFT + (x - x_lo) / (x_hi - x_lo) * w;
    let py = |y: f64| top + PANEL_HEIGHT - (y - y_lo) / (y_hi - y_lo) * PANEL_HEIGHT;
    let _ = writeln!(
        s,
        r##"<rect x="{LEFT}" y="{top}" width="{w}" height="{PANEL_HEIGHT}" fill="none" stroke="#444"/>"##
    );
    let (yt, ys) = ticks(y_lo, y_hi);
    for y in yt {
        let (yy, right, text_x) = (py(y), LEFT + w, LEFT - 6.0);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" x2="{right}" y1="{yy:.2}" y2="{yy:.2}" stroke="#ddd"/><text x="{text_x}" y="{:.2}" text-anchor="end">{}</text>"##,
            yy + 4.0,
            label(y, ys)
        );
    }
    let (xt, xs) = ticks(x_lo, x_hi);
    for x in xt {
        let _ = writeln!(
            s,
            r##"<line x1="{0:.2}" x2="{0:.2}" y1="{top}" y2="{1}" stroke="#eee"/>"##,
            px(x),
            top + PANEL_HEIGHT
        );
        if last {
            let _ = writeln!(
                s,
                r#"<text x="{:.2}" y="{}" text-anchor="middle">{}</text>"#,
                px(x),
                top + PANEL_HEIGHT + 16.0,
                label(x, xs)
            );
        }
    }
    let _ = writeln!(
        s,
        r#"<text transform="translate(16 {:.2}) rotate(-90)" text-anchor="middle">{}</text>"#,
        top + PANEL_HEIGHT / 2.0,
        escape(&panel.y_label)
    );
    match panel.mark {
        Mark::Stem => {
            let zero = py(0.0);
            let _ = writeln!(
                s,
                r##"<line x1="{LEFT}" x2="{}" y1="{zero:.2}" y2="{zero:.2}" stroke="#888"/>"##,
                LEFT + w
            );
            for &(x, y) in &panel.points {
                let _ = writeln!(
                    s,
                    r#"<line x1="{0:.2}" x2="{0:.2}" y1="{zero:.2}" y2="{1:.2}" stroke="{color}" stroke-width="1.5"/><circle cx="{0:.2}" cy="{1:.2}" r="2" fill="{color}"/>"#,
                    px(x),
                    py(y)
                );
            }
        }
        Mark::Line | Mark::Boxed(_) => {
            for &g in guides {
                let _ = writeln!(
                    s,
                    r##"<line x1="{LEFT}" x2="{}" y1="{1:.2}" y2="{1:.2}" stroke="#000" stroke-dasharray="6 4"/>"##,
                    LEFT + w,
                    py(g)
                );
            }
            let pts: Vec<String> = panel
                .points
                .iter()
                .map(|&(x, y)| format!("{:.2},{:.2}", px(x), py(y)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="1.5"/>"#,
                pts.join(" ")
            );
        }
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
