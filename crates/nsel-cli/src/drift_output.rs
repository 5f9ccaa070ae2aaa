//! Table and CSV renderings of a free drift (`nsel propagate`).

use std::fmt::Write;

use nsel_scenario::Scenario;
use nsel_scenario::propagate::Trajectory;

/// Rows the table shows at most (every Nth sample, and the last).
const TABLE_ROWS: usize = 48;

/// The readable summary and sampled rows of a free drift.
pub fn trajectory_table(scenario: &Scenario, traj: &Trajectory) -> String {
    let mut s = String::new();
    let name = scenario.name.as_deref().unwrap_or("scenario");
    let (Some(first), Some(last)) = (traj.samples.first(), traj.samples.last()) else {
        return s;
    };
    let lon = traj.unwrapped_longitude_deg();
    let days = (last.t_s - first.t_s) / 86_400.0;
    let _ = writeln!(
        s,
        "{name}: free drift, {} model, {} samples over {days:.6} days\n",
        traj.model.as_str(),
        traj.samples.len()
    );
    for (label, sample) in [("start", first), ("end  ", last)] {
        let _ = writeln!(
            s,
            "{label} {} UTC: longitude {:.6} deg E, latitude {:.6} deg, a {:.3} km, e {:.3e}, i {:.6} deg",
            sample.epoch.format_utc(),
            sample.longitude_deg,
            sample.latitude_deg,
            sample.classical.a * 1e-3,
            sample.classical.e,
            sample.classical.i.to_degrees()
        );
    }
    let _ = writeln!(
        s,
        "longitude drift {:.6} deg (mean rate {:.6e} deg/day), inclination change {:.6e} deg\n",
        lon[lon.len() - 1] - lon[0],
        traj.mean_longitude_drift_deg_day(),
        (last.classical.i - first.classical.i).to_degrees()
    );
    let _ = writeln!(
        s,
        "{:>10}  {:<23}  {:>15}  {:>14}  {:>14}  {:>11}  {:>11}",
        "t (day)", "epoch (UTC)", "longitude (deg)", "latitude (deg)", "a (km)", "e", "i (deg)"
    );
    let every = traj.samples.len().div_ceil(TABLE_ROWS).max(1);
    let n = traj.samples.len();
    for (k, p) in traj.samples.iter().enumerate() {
        if k % every != 0 && k + 1 != n {
            continue;
        }
        let _ = writeln!(
            s,
            "{:>10.4}  {:<23}  {:>15.6}  {:>14.6}  {:>14.4}  {:>11.4e}  {:>11.6}",
            p.t_s / 86_400.0,
            p.epoch.format(nsel_scenario::TimeSystem::Utc, 3),
            p.longitude_deg,
            p.latitude_deg,
            p.classical.a * 1e-3,
            p.classical.e,
            p.classical.i.to_degrees()
        );
    }
    if every > 1 {
        let _ = writeln!(
            s,
            "(every {every}th of {n} samples shown, and the last; --format csv or json has all)"
        );
    }
    s
}

/// One CSV row per sample, with units in the header.
pub fn trajectory_csv(traj: &Trajectory) -> String {
    let mut s = String::from(
        "t (s),epoch (UTC),x (m),y (m),z (m),vx (m/s),vy (m/s),vz (m/s),longitude (deg),latitude (deg),a (m),e,i (deg),raan (deg),argp (deg),f (deg),xi,eta,zeta,psi,lambda (deg)\n",
    );
    for p in &traj.samples {
        let (r, v, c, n) = (&p.state.r, &p.state.v, &p.classical, &p.nonsingular);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            p.t_s,
            p.epoch.format(nsel_scenario::TimeSystem::Utc, 3),
            r.x,
            r.y,
            r.z,
            v.x,
            v.y,
            v.z,
            p.longitude_deg,
            p.latitude_deg,
            c.a,
            c.e,
            c.i.to_degrees(),
            c.raan.to_degrees(),
            c.argp.to_degrees(),
            c.f.to_degrees(),
            n.xi,
            n.eta,
            n.zeta,
            n.psi,
            n.lambda.to_degrees()
        );
    }
    s
}
