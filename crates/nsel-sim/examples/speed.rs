//! Speed: the 14-day GEO case of issue 12 (19.2 E from 2027-01-01 UTC, full model: EIGEN-6S 8x8,
//! Sun, Moon, cannonball SRP with 3000 kg, 30 m^2, Cr 1.3), sampled every 10 minutes.
//!
//! `cargo run -p nsel-sim --release --example speed`

use std::time::Instant;

use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::propagator::{ForceSelection, Perturbed, Spacecraft};

const T0: f64 = 852_033_669.184;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let eo = EarthOrientation::default();
    let sel = ForceSelection {
        gravity: Some((8, 8)),
        sun: true,
        moon: true,
        srp: Some(Spacecraft {
            mass_kg: 3000.0,
            srp_area_m2: 30.0,
            cr: 1.3,
        }),
    };
    let p = Perturbed::from_selection(&sel, eo)?;
    let radius = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    let s0 = eo.earth_fixed_equatorial_state(T0, 19.2_f64.to_radians(), radius);
    // Runs: the first argument (default 10).
    let runs = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let mut best = f64::INFINITY;
    let mut n = 0;
    for _ in 0..runs {
        let start = Instant::now();
        let samples = p.sample(&s0, T0, 14.0 * 86_400.0, 600.0)?;
        best = best.min(start.elapsed().as_secs_f64());
        n = samples.len();
    }
    let last = p.sample(&s0, T0, 14.0 * 86_400.0, 600.0)?;
    let end = last[last.len() - 1].state;
    println!(
        "14 days, {n} samples every 600 s: best of {runs} runs {:.1} ms",
        best * 1e3
    );
    println!("final r (m): {:.3} {:.3} {:.3}", end.r.x, end.r.y, end.r.z);
    Ok(())
}
