//! A year of free drift at GEO (19.2 E, from 2027-01-01T00:00:00 UTC) with the full model:
//! EIGEN-6S 8x8, Sun, Moon and solar pressure (3000 kg, 30 m^2, Cr 1.3). Prints the
//! inclination-vector drift over the year and the longitude drift of the first 30 days.
//!
//! `cargo run -p nsel-sim --release --example inclination_drift`

use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::propagator::{ForceSelection, Perturbed, Spacecraft};

const T0: f64 = 852_033_669.184; // 2027-01-01T00:00:00 UTC as TT seconds since J2000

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
    let days = 365.25;
    let start = std::time::Instant::now();
    let samples = p.sample(&s0, T0, days * 86_400.0, 86_400.0)?;
    let elapsed = start.elapsed();
    let ivec = |k: usize| -> Result<(f64, f64), nsel_core::Error> {
        let c = samples[k].state.to_classical(MU_EARTH)?;
        Ok((
            c.i.to_degrees() * c.raan.cos(),
            c.i.to_degrees() * c.raan.sin(),
        ))
    };
    println!("day   i (deg)   ix (deg)   iy (deg)");
    for k in (0..samples.len()).step_by(30) {
        let (x, y) = ivec(k)?;
        println!("{:4}  {:.4}    {:+.4}    {:+.4}", k, x.hypot(y), x, y);
    }
    let (x0, y0) = ivec(0)?;
    let (x1, y1) = ivec(samples.len() - 1)?;
    let years = (samples[samples.len() - 1].t_tt_j2000_s - T0) / (365.25 * 86_400.0);
    println!(
        "inclination-vector drift over {years:.3} yr: {:.3} deg/yr (from ({x0:+.4}, {y0:+.4}) to ({x1:+.4}, {y1:+.4}) deg)",
        (x1 - x0).hypot(y1 - y0) / years
    );
    println!("propagation of {days} days: {:.3} s", elapsed.as_secs_f64());
    Ok(())
}
