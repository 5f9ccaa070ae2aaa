//! Table and CSV renderings of a plan, and the table of `nsel validate`.

use std::fmt::Write;

use nsel_core::Result;
use nsel_core::plan::{BurnLocations, Plan, burn_count};
use nsel_core::validation::AccuracyReport;
use nsel_scenario::Scenario;

/// Burns smaller than this fraction of the total are left out of the table (not of JSON or CSV).
const NEGLIGIBLE: f64 = 1e-6;

/// The readable table of a plan.
pub fn plan_table(scenario: &Scenario, plan: &Plan) -> Result<String> {
    let mut s = String::new();
    let config = &scenario.config;
    let n = burn_count(config.burn_spacing)?;
    let name = scenario.name.as_deref().unwrap_or("scenario");
    let _ = writeln!(
        s,
        "{name}: {} strategy, {} solver, {} dynamics, {n} burns per orbit ({:.4} deg apart), {} correction orbit(s)\n",
        config.strategy,
        config.solver.kind,
        scenario.dynamics.model.as_str(),
        config.burn_spacing.to_degrees(),
        plan.revolutions.len()
    );
    if let Some(line) = limits_line(&config.limits) {
        let _ = writeln!(s, "{line}\n");
    }
    let _ = writeln!(
        s,
        "{:>4}  {:>16}  {:>18}  {:>10}  {:>8}  {:>10}  {:>8}",
        "rev", "dv (m/s)", "lower bound (m/s)", "gap (m/s)", "status", "iterations", "solves"
    );
    for r in &plan.revolutions {
        let _ = writeln!(
            s,
            "{:>4}  {:>16.9}  {:>18.9}  {:>10.2e}  {:>8}  {:>10}  {:>8}",
            r.revolution,
            r.cost(),
            r.lower_bound(),
            r.solution.gap(),
            r.status().as_str(),
            r.solution.iterations,
            r.shooting_iterations
        );
        if r.burn_locations == BurnLocations::Free {
            let _ = write!(
                s,
                "      (free burn locations, certificate: {}",
                r.burn_locations.certificate()
            );
            if let Some(p) = r.primer {
                let _ = write!(
                    s,
                    "; primer vector: max |p| = {:.6} at {:.4} deg, burn residual {:.2e}",
                    p.max_norm,
                    p.at_longitude.to_degrees(),
                    p.burn_residual
                );
            }
            let _ = writeln!(s, ")");
        }
        if !r.solution.dropped.is_empty() {
            let _ = writeln!(
                s,
                "      (the burns of this orbit cannot move {}: left out, its change being within tolerance)",
                r.solution.dropped
            );
        }
    }
    let total = plan.total_dv();
    let _ = writeln!(
        s,
        "\ntotal dv: {total:.9} m/s (certified lower bound {:.9} m/s)\n",
        plan.total_lower_bound()
    );
    let propellant = scenario.spacecraft.propellant_kg(plan);
    if let Some(p) = &propellant {
        let _ = writeln!(
            s,
            "propellant: {:.6} kg (rocket equation, burn by burn)\n",
            p.iter().sum::<f64>()
        );
    }
    let threshold = NEGLIGIBLE * total;
    let shown: Vec<_> = plan
        .burns
        .iter()
        .filter(|b| b.magnitude() > threshold)
        .collect();
    let _ = write!(
        s,
        "{:>4}  {:>4}  {:>15}  {:>12}  {:>13}  {:>13}  {:>13}  {:>12}",
        "rev",
        "j",
        "longitude (deg)",
        "t (s)",
        "dv_r (m/s)",
        "dv_i (m/s)",
        "dv_c (m/s)",
        "|dv| (m/s)"
    );
    if propellant.is_some() {
        let _ = write!(s, "  {:>16}", "propellant (kg)");
    }
    let limited = !config.limits.is_none();
    let _ = writeln!(s, "{}", if limited { "  at cap" } else { "" });
    for (k, b) in plan.burns.iter().enumerate() {
        if b.magnitude() <= threshold {
            continue;
        }
        let [r, i, c] = b.dv_local.to_array();
        let _ = write!(
            s,
            "{:>4}  {:>4}  {:>15.3}  {:>12.3}  {:>13.6}  {:>13.6}  {:>13.6}  {:>12.6}",
            b.revolution,
            b.index,
            b.longitude.to_degrees(),
            b.t,
            r,
            i,
            c,
            b.magnitude()
        );
        if let Some(p) = &propellant {
            let _ = write!(s, "  {:>16.6}", p[k]);
        }
        let caps = config.limits.caps_reached(&[r, i, c]);
        let _ = writeln!(
            s,
            "{}",
            if caps.is_empty() {
                String::new()
            } else {
                format!("  {}", caps.join(","))
            }
        );
    }
    let hidden = plan.burns.len() - shown.len();
    if hidden > 0 {
        let _ = writeln!(
            s,
            "({hidden} of {} burns below {threshold:.1e} m/s not shown)",
            plan.burns.len()
        );
    }
    let e = plan.final_error()?;
    let _ = write!(
        s,
        "\nfinal error (achieved - target): a {:.3e} m, e {:.3e}, i {:.3e} deg, raan {:.3e} deg, argp {:.3e} deg",
        e.a,
        e.e,
        e.i.to_degrees(),
        e.raan.to_degrees(),
        e.argp.to_degrees()
    );
    if let Some(phase) = plan.final_phase_error()? {
        let _ = write!(s, ", lambda {:.3e} deg", phase.to_degrees());
    }
    s.push('\n');
    let tol = &plan.tolerance;
    if plan.converged() {
        let _ = writeln!(
            s,
            "target reached: every final error within tolerance (a {:.1e} m, other elements {:.1e})",
            tol.a, tol.elements
        );
    } else {
        let _ = writeln!(
            s,
            "TARGET NOT REACHED: final errors exceed the tolerance (a {:.1e} m, other elements {:.1e}); add revolutions or use shooting",
            tol.a, tol.elements
        );
    }
    Ok(s)
}

/// The active limits in one line, or None without limits.
fn limits_line(limits: &nsel_core::plan::Limits) -> Option<String> {
    if limits.is_none() {
        return None;
    }
    let mut parts = Vec::new();
    if let Some(u) = limits.max_dv_per_burn {
        parts.push(format!("max_dv_per_burn_m_s = {u}"));
    }
    if !limits.axes.is_all() {
        parts.push(format!("axes = {}", limits.axes.letters()));
    }
    for (k, u) in limits.axis_max.iter().enumerate() {
        if let Some(u) = u {
            parts.push(format!("axis_max_m_s.{} = {u}", ["r", "t", "n"][k]));
        }
    }
    if !limits.windows.is_always() {
        let w: Vec<String> = limits
            .windows
            .spans()
            .iter()
            .map(|w| format!("[{}, {}]", w[0].to_degrees(), w[1].to_degrees()))
            .collect();
        parts.push(format!("windows_deg = {}", w.join(", ")));
    }
    if !limits.time_windows.is_always() {
        let w: Vec<String> = limits
            .time_windows
            .spans()
            .iter()
            .map(|w| format!("[{}, {}]", w[0], w[1]))
            .collect();
        parts.push(format!(
            "windows_utc (s after the epoch) = {}",
            w.join(", ")
        ));
    }
    Some(format!("limits: {}", parts.join("; ")))
}

/// One CSV row per burn, with units in the header.
pub fn plan_csv(plan: &Plan) -> String {
    let mut s = String::from(
        "revolution,index,longitude (deg),t (s),dv_r (m/s),dv_i (m/s),dv_c (m/s),dv_x (m/s),dv_y (m/s),dv_z (m/s),magnitude (m/s)\n",
    );
    for b in &plan.burns {
        let [r, i, c] = b.dv_local.to_array();
        let [x, y, z] = b.dv_inertial.to_array();
        let _ = writeln!(
            s,
            "{},{},{},{},{r},{i},{c},{x},{y},{z},{}",
            b.revolution,
            b.index,
            b.longitude.to_degrees(),
            b.t,
            b.magnitude()
        );
    }
    s
}

/// The table of the Sec II.D validation.
pub fn validation_table(report: &AccuracyReport, orbits: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Linear map (Eq 35) and HCW (Eq 36) against exact relative motion, Table 1, {orbits} orbits\n"
    );
    let _ = writeln!(
        s,
        "{:<12}  {:>24}  {:>26}",
        "model", "max position error (m)", "max velocity error (m/s)"
    );
    for (name, m) in [
        ("linear map", &report.linear_map_max),
        ("HCW", &report.hcw_max),
    ] {
        let _ = writeln!(
            s,
            "{name:<12}  {:>24.4e}  {:>26.4e}",
            m.position_m, m.velocity_m_s
        );
    }
    let ratio = report.hcw_max.position_m / report.linear_map_max.position_m;
    let _ = writeln!(s, "\nHCW / linear map, position: {ratio:.0}x");
    s
}
