//! The box strategy: the mean elements each cycle aims at, after Soop, "Handbook of Geostationary
//! Orbits" (1994), Ch. 6-7 (the classical, separate E-W and N-S strategies).
//!
//! A cycle runs from one maneuver day to the next (length `T`). Its maneuvers are planned over
//! the first orbit and end at `t_b`; the cycle ends at `t_end`.
//! * **Longitude** (Soop Sec 6.2): under the longitude acceleration `A` of the free drift
//!   (triaxiality, plus the luni-solar long-period terms: both are in the fitted parabola) the mean
//!   longitude is a parabola. A cycle that starts and ends at `L_s = A T^2 / 16` (offset from the
//!   slot, on the side `A` pushes to) with drift rate `-A T / 2` spans
//!   `[L_s - A T^2 / 8, L_s]`, centred on the slot. Each cycle re-aims at `L_s` at its end from
//!   the longitude it has (a dead-beat correction of the previous cycles' errors): the drift rate
//!   after the burns is `D = D_free + (L_s - L_end - S) / tau`, `tau = t_end - t_b`, with `L_end`
//!   the free drift's own mean longitude at `t_end` (its daily mean, which holds the luni-solar
//!   fortnightly terms that no parabola follows), `D_free` its fitted drift rate at `t_b` and `S`
//!   the change of mean longitude at `t_b` that the burns make ([`longitude_shift`] of a first
//!   plan; first estimated as burns acting half an orbit before `t_b`). The change of mean
//!   semi-major axis is `da = -(2 a / 3 n) (D - D_free)` (from `n = sqrt(mu / a^3)`), and `S` is
//!   the target's sixth element, so the flown burns make the shift the aim assumed.
//! * **Inclination** (Soop Sec 7.2): the mean inclination vector after the burns is the negative
//!   of half the free drift over the rest of the cycle, so that the luni-solar drift carries it
//!   across the origin and it ends where it started, mirrored.
//! * **Eccentricity** (Soop Sec 6.4, "sun-pointing perigee"): the mean eccentricity vector at
//!   mid-cycle points at the Sun (its right ascension about the true equator of date) with the
//!   radius `e_c`; the target after the burns is that vector minus half the free drift over the
//!   rest of the cycle. With `e_c` equal to the natural radius of solar pressure,
//!   [`natural_eccentricity_radius`], the free drift follows the Sun and the control costs little.
//!
//! The targets are mean elements. [`osculating_target`] turns them into the osculating elements
//! at the end of the planning orbit that the planner aims at: the free drift's osculating
//! elements there, plus the change of mean elements (the short-period terms of the controlled and
//! of the free trajectory agree to first order in the change). The mean longitude is the sixth
//! element, by the same rule: the free drift's osculating mean longitude at `t_b` plus `S`, given
//! to the planner as a virtual satellite on the target orbit
//! ([`TargetElements::with_mean_longitude`]) whose mean longitude at the plan's start (its t = 0,
//! the cycle's start, not `t_b`) is that value moved back along its own Kepler orbit. The plan is
//! then one six-row SOCP (nsel-core's phase control), shot on the flown orbit to the mean
//! longitude too, so the longitude the cycle starts its drift from is the planned one, not an
//! estimate. `S` is the shift of a first, five-element plan's burns (its phase is free): the
//! cheapest, since a shift forced elsewhere costs in-track dv (the half-orbit estimate as the
//! target costs 40% more E-W dv).

use nalgebra::Vector3;
use nsel_core::NonsingularElements;
use nsel_core::kepler::mean_longitude;
use nsel_core::plan::TargetElements;

use super::mean::{LongitudeFit, MeanElements, SIDEREAL_DAY_S};
use crate::constants::SOLAR_PRESSURE_1AU;
use crate::earth::EarthOrientation;
use crate::ephemeris::{Ephemeris, SunLowPrecision};
use crate::propagator::Spacecraft;
use crate::{Error, Result};

/// The Sun's mean motion in right ascension, rad/s (one tropical year, 365.2422 days).
pub const SUN_MEAN_MOTION: f64 = core::f64::consts::TAU / (365.2422 * 86_400.0);

/// The radius of the eccentricity circle that solar pressure alone drives a geostationary
/// orbit around (Soop 1994, Eq 6.4.3): `e_n = 3 P Cr (A/m) / (2 n a Omega_s)`, with
/// P the solar pressure at 1 AU, `n a` the orbital speed (m/s) and `Omega_s` the Sun's mean motion.
/// About 0.011 Cr A/m (A/m in m^2/kg): 1.45e-4 for 30 m^2, 3000 kg and Cr 1.3.
///
/// Units: `a` in m, `n` in rad/s; dimensionless result.
pub fn natural_eccentricity_radius(spacecraft: &Spacecraft, a: f64, n: f64) -> f64 {
    let f = SOLAR_PRESSURE_1AU * spacecraft.cr * spacecraft.srp_area_m2 / spacecraft.mass_kg;
    1.5 * f / (n * a * SUN_MEAN_MOTION)
}

/// The mean elements a cycle aims at after its burns (the box strategy's decision).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanTarget {
    /// Change of the mean semi-major axis from the free drift's at `t_b`, m.
    pub da: f64,
    /// Mean drift rate after the burns, rad/s.
    pub drift_rate: f64,
    /// Change of the mean longitude at `t_b` from the free drift's, rad: the `S` of the
    /// dead-beat aim, planned as the sixth element.
    pub longitude_shift: f64,
    /// Mean eccentricity vector after the burns (true of date).
    pub e_vector: [f64; 2],
    /// Mean inclination vector after the burns (true of date).
    pub i_vector: [f64; 2],
}

/// What the free-drift prediction of a cycle says about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeDrift {
    /// The fitted longitude parabola.
    pub longitude: LongitudeFit,
    /// Mean elements at the end of the planning orbit, `t_b`.
    pub at_burns: MeanElements,
    /// Mean elements at the cycle's end, `t_end`.
    pub at_end: MeanElements,
    /// Osculating EME2000 elements of the free drift at `t_b` (the planning orbit's end).
    pub osculating: NonsingularElements,
}

/// The box strategy's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxStrategy {
    /// Radius of the Sun-pointing eccentricity circle.
    pub eccentricity_radius: f64,
    /// Cycle length, s (the `T` of the longitude parabola).
    pub cycle_s: f64,
}

impl BoxStrategy {
    /// The mean target of a cycle ending at `t_end` (TT s since J2000).
    /// `orientation` gives the true equator and equinox of the Sun's right ascension. `shift` is
    /// the change of mean longitude at `t_b` that the burns make (rad; [`longitude_shift`] of a
    /// first plan), or `None` for the estimate of burns acting half an orbit before `t_b`.
    pub fn target(
        &self,
        free: &FreeDrift,
        t_end: f64,
        mu: f64,
        orientation: &EarthOrientation,
        shift: Option<f64>,
    ) -> MeanTarget {
        let fit = &free.longitude;
        let t_b = free.at_burns.t_tt_j2000_s;
        let tau = t_end - t_b;
        let acc = fit.acceleration;
        let entry = acc * self.cycle_s * self.cycle_s / 16.0;
        // The free drift's own mean longitude at the cycle's end (not the parabola's: the
        // luni-solar fortnightly terms do not follow it).
        let (l_end, d_free) = (free.at_end.longitude_offset, fit.rate_at(t_b));
        let (drift_rate, longitude_shift) = match shift {
            Some(shift) => (d_free + (entry - l_end - shift) / tau, shift),
            None => {
                let change = (entry - l_end) / (tau + 0.5 * SIDEREAL_DAY_S);
                (d_free + change, change * 0.5 * SIDEREAL_DAY_S)
            }
        };
        let a = free.at_burns.a;
        let n = (mu / (a * a * a)).sqrt();
        let da = -(2.0 * a / (3.0 * n)) * (drift_rate - d_free);
        let t_mid = 0.5 * (t_b + t_end);
        let sun = sun_right_ascension(t_mid, orientation);
        let half_drift =
            |end: [f64; 2], start: [f64; 2]| [0.5 * (end[0] - start[0]), 0.5 * (end[1] - start[1])];
        let de = half_drift(free.at_end.e_vector, free.at_burns.e_vector);
        let di = half_drift(free.at_end.i_vector, free.at_burns.i_vector);
        MeanTarget {
            da,
            drift_rate,
            longitude_shift,
            e_vector: [
                self.eccentricity_radius * sun.cos() - de[0],
                self.eccentricity_radius * sun.sin() - de[1],
            ],
            i_vector: [-di[0], -di[1]],
        }
    }
}

/// The change of mean longitude at `t_b` (TT s since J2000) that burns make, rad: each in-track
/// burn `dv_t` changes the drift rate by `-3 dv_t / a` (from `da = 2 a dv_t / v` and
/// `dn/da = -3 n / (2 a)`) from its time `t_j` on, and each radial burn moves the mean longitude
/// by `-2 dv_r / v` (Soop 1994, Sec 6.1). `burns` holds (t_j, dv_rtn).
pub fn longitude_shift(burns: &[(f64, [f64; 3])], t_b: f64, a: f64, v: f64) -> f64 {
    burns
        .iter()
        .map(|(t, dv)| -3.0 * dv[1] * (t_b - t) / a - 2.0 * dv[0] / v)
        .sum()
}

/// The Sun's right ascension about the true equator and equinox of date at `t` (TT s since
/// J2000), rad.
pub fn sun_right_ascension(t: f64, orientation: &EarthOrientation) -> f64 {
    let (to_true, _) = orientation.precession_nutation(t);
    let s = to_true * SunLowPrecision.position(t);
    s.y.atan2(s.x)
}

/// The osculating EME2000 target at the end of the planning orbit for the mean target `target`:
/// the free drift's osculating elements there plus the change of mean elements, the true-of-date
/// changes of the e and i vectors rotated to EME2000, and as phase the free drift's osculating
/// mean longitude at `t_b` plus `target.longitude_shift`, given as the target's mean longitude at
/// the plan's start `t_start` (TT s since J2000) on its own Kepler orbit (`mu`, m^3/s^2; see the
/// module's documentation).
///
/// # Errors
/// [`Error::Core`] if the elements leave their domain.
pub fn osculating_target(
    free: &FreeDrift,
    target: &MeanTarget,
    orientation: &EarthOrientation,
    t_start: f64,
    mu: f64,
) -> Result<TargetElements> {
    let osc = &free.osculating;
    let (to_true, _) = orientation.precession_nutation(free.at_burns.t_tt_j2000_s);
    let to_eme = to_true.transpose();
    let mean = &free.at_burns;
    let de = to_eme
        * Vector3::new(
            target.e_vector[0] - mean.e_vector[0],
            target.e_vector[1] - mean.e_vector[1],
            0.0,
        );
    let di = to_eme
        * Vector3::new(
            target.i_vector[0] - mean.i_vector[0],
            target.i_vector[1] - mean.i_vector[1],
            0.0,
        );
    // Unit angular momentum of the free drift, (sin i sin raan, -sin i cos raan, cos i), moved by
    // the change of inclination vector.
    let cos_half = osc.cos_half_inclination();
    let s = 2.0 * cos_half;
    let w = Vector3::new(osc.zeta * s, -osc.psi * s, 2.0 * cos_half * cos_half - 1.0) + di;
    let w = w / w.norm();
    let cos_half = (0.5 * (1.0 + w.z)).sqrt();
    if cos_half.is_nan() || cos_half <= 0.0 {
        return Err(Error::InvalidParameter {
            name: "inclination",
            value: w.z,
            reason: "the target orbit must be prograde",
        });
    }
    let elements = TargetElements::from_nonsingular(
        osc.a + target.da,
        osc.xi + de.y,
        osc.eta + de.x,
        w.x / (2.0 * cos_half),
        -w.y / (2.0 * cos_half),
    )?;
    // The plan's t = 0 is `t_start`: the virtual satellite's mean longitude there is the one at
    // `t_b` moved back along its own orbit.
    let at_burns = mean_longitude(osc)? + target.longitude_shift;
    let back = elements.elements().mean_motion(mu) * (free.at_burns.t_tt_j2000_s - t_start);
    Ok(elements.with_mean_longitude(at_burns - back)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_natural_radius_is_soops_rule_of_thumb() {
        let sc = Spacecraft {
            mass_kg: 3000.0,
            srp_area_m2: 30.0,
            cr: 1.3,
        };
        let a = 42_164_170.0;
        let n = (crate::constants::MU_EARTH / (a * a * a)).sqrt();
        let e = natural_eccentricity_radius(&sc, a, n);
        // Soop: about 0.011 Cr A/m.
        assert!((e / (0.011 * 1.3 * 0.01) - 1.0).abs() < 0.05, "{e}");
    }

    #[test]
    fn an_unchanged_mean_gives_the_free_osculating_elements() {
        let osc = NonsingularElements::new(42_166e3, 1e-4, -2e-4, 3e-4, 1e-4, 0.0).unwrap();
        let mean = MeanElements {
            t_tt_j2000_s: 8.5e8,
            a: 42_165e3,
            e_vector: [-2e-4, 1e-4],
            i_vector: [1e-3, -2e-3],
            longitude_offset: 0.0,
        };
        let fit = LongitudeFit {
            t_ref: 8.5e8,
            offset: 0.0,
            rate: 0.0,
            acceleration: 0.0,
        };
        let free = FreeDrift {
            longitude: fit,
            at_burns: mean,
            at_end: mean,
            osculating: osc,
        };
        let same = MeanTarget {
            da: 0.0,
            drift_rate: 0.0,
            longitude_shift: 0.0,
            e_vector: mean.e_vector,
            i_vector: mean.i_vector,
        };
        let (t_start, mu) = (mean.t_tt_j2000_s - 86_000.0, crate::constants::MU_EARTH);
        let t = osculating_target(&free, &same, &EarthOrientation::default(), t_start, mu).unwrap();
        let e = t.elements();
        // The virtual satellite is where the free drift is at t_b.
        let phase = t.mean_longitude_at(86_000.0, mu).unwrap();
        assert!(
            (phase - mean_longitude(&osc).unwrap()).abs() < 1e-12,
            "{phase}"
        );
        for (x, y) in [
            (e.a, osc.a),
            (e.xi * 1e8, osc.xi * 1e8),
            (e.eta * 1e8, osc.eta * 1e8),
            (e.zeta * 1e8, osc.zeta * 1e8),
            (e.psi * 1e8, osc.psi * 1e8),
        ] {
            assert!((x - y).abs() < 1e-6, "{x} {y}");
        }
    }
}
