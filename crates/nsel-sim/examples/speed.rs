//! Speed: the 14-day GEO case of issue 12 (19.2 E from 2027-01-01 UTC, full model: EIGEN-6S 8x8,
//! Sun, Moon, cannonball SRP with 3000 kg, 30 m^2, Cr 1.3), sampled every 10 minutes.
//!
//! `cargo run -p nsel-sim --release --example speed [RUNS]`

use std::time::Instant;

use nsel_sim::earth::EarthOrientation;
use nsel_sim::propagator::Perturbed;

#[path = "common/reference_case.rs"]
mod reference_case;
use reference_case::T0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let eo = EarthOrientation::default();
    let p = Perturbed::from_selection(&reference_case::selection(), eo)?;
    let s0 = reference_case::initial_state(&eo);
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
