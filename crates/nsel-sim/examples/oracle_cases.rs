//! The cases of the Orekit comparison (`oracle/orekit_compare.py` runs this and compares): a GEO
//! satellite at 19.2 E from 2027-01-01T00:00:00 UTC, 3000 kg, 30 m^2, Cr 1.3, with each force
//! term added in turn. Prints the initial EME2000 state, then the position at 1, 14 and 30 days of
//! every case, one line each: `case days x y z` (m), after its initial perturbing acceleration,
//! `case accel ax ay az` (m/s^2).
//!
//! `cargo run -p nsel-sim --release --example oracle_cases`

use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::propagator::{ForceSelection, NoHandler, Perturbed, Spacecraft};

const T0: f64 = 852_033_669.184;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let eo = EarthOrientation::default();
    let radius = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    let s0 = eo.earth_fixed_equatorial_state(T0, 19.2_f64.to_radians(), radius);
    println!(
        "init {:.6} {:.6} {:.6} {:.9} {:.9} {:.9}",
        s0.r.x, s0.r.y, s0.r.z, s0.v.x, s0.v.y, s0.v.z
    );
    let sc = Spacecraft {
        mass_kg: 3000.0,
        srp_area_m2: 30.0,
        cr: 1.3,
    };
    let none = ForceSelection {
        gravity: None,
        sun: false,
        moon: false,
        srp: None,
    };
    let cases = [
        ("two-body", none),
        (
            "gravity8x8",
            ForceSelection {
                gravity: Some((8, 8)),
                ..none
            },
        ),
        (
            "gravity4x4",
            ForceSelection {
                gravity: Some((4, 4)),
                ..none
            },
        ),
        ("sun", ForceSelection { sun: true, ..none }),
        ("moon", ForceSelection { moon: true, ..none }),
        (
            "srp",
            ForceSelection {
                srp: Some(sc),
                ..none
            },
        ),
        (
            "full",
            ForceSelection {
                gravity: Some((8, 8)),
                sun: true,
                moon: true,
                srp: Some(sc),
            },
        ),
    ];
    for (name, sel) in cases {
        let p = Perturbed::from_selection(&sel, eo)?;
        let a = p.acceleration(T0, &s0.r, &s0.v) + MU_EARTH / s0.r.norm().powi(3) * s0.r;
        println!("{name} accel {:.6e} {:.6e} {:.6e}", a.x, a.y, a.z);
        let mut state = s0;
        let mut t = T0;
        let mut done = 0.0;
        for days in [1.0, 14.0, 30.0] {
            state = p.coast(&state, t, (days - done) * 86_400.0, &mut NoHandler)?;
            t += (days - done) * 86_400.0;
            done = days;
            println!(
                "{name} {days} {:.6} {:.6} {:.6}",
                state.r.x, state.r.y, state.r.z
            );
        }
    }
    Ok(())
}
