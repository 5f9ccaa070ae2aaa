//! The shadow edges as switching functions: in the March 2027 eclipse season a GEO coast ends steps
//! exactly on the four edges (penumbra in, umbra in, umbra out, penumbra out), and that keeps the
//! default tolerances accurate through the eclipse.

use nalgebra::Vector3;
use nsel_sim::constants::MU_EARTH;
use nsel_sim::earth::{EARTH_ROTATION_RATE, EarthOrientation};
use nsel_sim::ephemeris::{Ephemeris, SunLowPrecision};
use nsel_sim::forces::{ForceModel, SolarRadiationPressure, shadow_fraction};
use nsel_sim::integrator::Settings;
use nsel_sim::propagator::{NoHandler, Perturbed, StepHandler, StepInterpolator};

/// 2027-03-20T12:00:00 UTC, TT seconds since J2000 (the equinox is on 2027-03-20).
const T0: f64 = 852_033_669.184 + 78.5 * 86_400.0;

/// A high area-to-mass ratio (Cr A/m = 0.05 m^2/kg) so that the shadow matters.
fn srp() -> SolarRadiationPressure {
    SolarRadiationPressure::new(1000.0, 38.46, 1.3).unwrap()
}

/// The same force without its switching functions.
struct Blind(SolarRadiationPressure);

impl ForceModel for Blind {
    fn acceleration(&self, t: f64, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        self.0.acceleration(t, r, v)
    }
}

struct Ends(Vec<(f64, Vector3<f64>)>);

impl StepHandler for Ends {
    fn handle_step(&mut self, step: &StepInterpolator<'_>) {
        self.0.push((step.t_end(), step.state_at(step.t_end()).r));
    }
}

fn start() -> nsel_core::CartesianState {
    let eo = EarthOrientation::default();
    let radius = (MU_EARTH / EARTH_ROTATION_RATE.powi(2)).cbrt();
    eo.earth_fixed_equatorial_state(T0, 19.2_f64.to_radians(), radius)
}

#[test]
fn steps_end_exactly_on_the_four_shadow_edges() {
    let eo = EarthOrientation::default();
    let p = Perturbed::new(MU_EARTH, Settings::default(), eo)
        .unwrap()
        .with_force(srp());
    let mut ends = Ends(Vec::new());
    p.coast(&start(), T0, 86_400.0, &mut ends).unwrap();
    let edges: Vec<f64> = ends
        .0
        .iter()
        .filter(|(t, r)| {
            let f = srp();
            (0..2).any(|k| f.switching_function(k, *t, r).abs() < 1e-9)
        })
        .map(|(t, _)| *t)
        .collect();
    assert_eq!(edges.len(), 4, "{edges:?}");
    // In the umbra between the 2nd and 3rd edge; lit outside the 1st and 4th.
    let sun = |t: f64| SunLowPrecision.position(t);
    let mid = 0.5 * (edges[1] + edges[2]);
    let r_at = |t: f64| {
        ends.0
            .iter()
            .find(|(te, _)| *te >= t)
            .map(|(_, r)| *r)
            .unwrap()
    };
    assert_eq!(shadow_fraction(&r_at(mid), &sun(mid)), 0.0);
    let umbra_min = (edges[2] - edges[1]) / 60.0;
    let penumbra_min = (edges[1] - edges[0]) / 60.0;
    println!("umbra {umbra_min:.1} min, penumbra (entry) {penumbra_min:.1} min");
    assert!(umbra_min > 30.0 && umbra_min < 72.0);
    assert!(penumbra_min > 1.0 && penumbra_min < 5.0);
}

#[test]
fn stepping_onto_the_edges_keeps_the_default_tolerances_accurate() {
    let eo = EarthOrientation::default();
    let tight = Settings {
        rtol: 1e-13,
        atol: 1e-7,
        ..Settings::default()
    };
    let reference = Perturbed::new(MU_EARTH, tight, eo)
        .unwrap()
        .with_force(srp());
    let with_events = Perturbed::new(MU_EARTH, Settings::default(), eo)
        .unwrap()
        .with_force(srp());
    let blind = Perturbed::new(MU_EARTH, Settings::default(), eo)
        .unwrap()
        .with_force(Blind(srp()));
    let s0 = start();
    let dt = 86_400.0;
    let r = reference.coast(&s0, T0, dt, &mut NoHandler).unwrap();
    let a = with_events.coast(&s0, T0, dt, &mut NoHandler).unwrap();
    let b = blind.coast(&s0, T0, dt, &mut NoHandler).unwrap();
    let (ea, eb) = ((a.r - r.r).norm(), (b.r - r.r).norm());
    println!("after the eclipse: {ea:.2e} m with the edges as events, {eb:.2e} m without");
    // As accurate as outside an eclipse (about 1 cm after a day at the default tolerances);
    // stepping blindly over the kinks of the shadow function costs metres.
    assert!(ea < 2e-2, "{ea}");
    assert!(eb > 10.0 * ea, "{eb} vs {ea}");
}
