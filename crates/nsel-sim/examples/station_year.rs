//! Speed of station keeping: the acceptance year at 19.2 E (`tests/stationkeeping.rs`, issue 14)
//! against the free drift of the same start over 365 days with the same force model (EIGEN-6S 8x8,
//! Sun, Moon, cannonball SRP with 3000 kg, 30 m^2, Cr 1.3), sampled every 10 minutes. The goal is
//! a campaign within 3x the free drift. Each run times both; the medians and their ratio are
//! printed.
//!
//! `cargo run -p nsel-sim --release --example station_year [RUNS]`

use core::ops::ControlFlow;
use std::time::Instant;

use nsel_sim::earth::EarthOrientation;
use nsel_sim::propagator::Perturbed;
use nsel_sim::stationkeeping::station_keep;

#[path = "common/station_case.rs"]
mod station_case;
use station_case::{A_GEO, T0};

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    if n % 2 == 1 {
        x[n / 2]
    } else {
        0.5 * (x[n / 2 - 1] + x[n / 2])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5)
        .max(1);
    let eo = EarthOrientation::default();
    let settings = station_case::settings(19.2);
    let initial = eo.earth_fixed_equatorial_state(T0, settings.longitude, A_GEO);
    let (mut t_campaign, mut t_free) = (Vec::new(), Vec::new());
    for run in 0..runs {
        let clock = Instant::now();
        let campaign = station_keep(
            &initial,
            T0,
            &station_case::selection(),
            eo,
            &settings,
            &mut |_| ControlFlow::Continue(()),
        )?;
        t_campaign.push(clock.elapsed().as_secs_f64());
        let clock = Instant::now();
        let p = Perturbed::from_selection(&station_case::selection(), eo)?;
        let free = p.sample(&initial, T0, 365.0 * 86_400.0, settings.sample_step_s)?;
        t_free.push(clock.elapsed().as_secs_f64());
        if run == 0 {
            println!(
                "19.2 E year: dv {:.3} m/s (N-S {:.3}, E-W {:.3}), max |lon| {:.4} deg, \
                 max |lat| {:.4} deg, outside {} s, {} maneuvers; free drift {} samples",
                campaign.dv_total(),
                campaign.dv_north_south(),
                campaign.dv_east_west(),
                campaign.max_abs_longitude_offset().to_degrees(),
                campaign.max_abs_latitude().to_degrees(),
                campaign.time_outside_box_s(),
                campaign.maneuvers.len(),
                free.len(),
            );
        }
    }
    let (c, f) = (median(t_campaign), median(t_free));
    println!(
        "median of {runs} runs: campaign {c:.2} s, free drift {f:.2} s, ratio {:.2}",
        c / f
    );
    Ok(())
}
