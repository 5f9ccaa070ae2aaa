//! Solar radiation pressure on a cannonball, with a conical Earth shadow.

use core::f64::consts::PI;

use nalgebra::Vector3;

use super::ForceModel;
use crate::constants::{AU, R_EARTH_SHADOW, R_SUN, SOLAR_PRESSURE_1AU};
use crate::ephemeris::{Ephemeris, Interpolated, SunLowPrecision};
use crate::interpolation::Evaluation;
use crate::{Error, Result};

/// The apparent radius of the Sun `a`, of the Earth `b` and their apparent separation `c` (rad),
/// seen from the satellite at `r` with the Sun at `s` (geocentric, m): Montenbruck & Gill Eq 3.85.
fn shadow_geometry(r: &Vector3<f64>, s: &Vector3<f64>) -> (f64, f64, f64) {
    let to_sun = s - r;
    let a = (R_SUN / to_sun.norm()).asin();
    let b = (R_EARTH_SHADOW / r.norm()).asin();
    let c = (-r.dot(&to_sun) / (r.norm() * to_sun.norm()))
        .clamp(-1.0, 1.0)
        .acos();
    (a, b, c)
}

/// Fraction of the Sun's disc seen from the satellite at `r` (m), with the Sun at `s` (m), both
/// geocentric: 1 in sunlight, 0 in the umbra, between in the penumbra (or an annular eclipse).
///
/// The conical model of Montenbruck & Gill 2000, Sec 3.4.2, Eqs 3.85-3.87: the apparent radii
/// a = asin(R_sun/|s - r|) of the Sun and b = asin(R_earth/|r|) of the Earth and their apparent
/// separation c; the occulted area of two overlapping discs is
/// A = a^2 acos(x/a) + b^2 acos((c - x)/b) - c y, with x = (c^2 + a^2 - b^2)/(2c), y = sqrt(a^2 - x^2),
/// and the fraction is 1 - A/(pi a^2).
pub fn shadow_fraction(r: &Vector3<f64>, s: &Vector3<f64>) -> f64 {
    let (a, b, c) = shadow_geometry(r, s);
    if c >= a + b {
        1.0
    } else if c <= b - a {
        0.0
    } else if c <= a - b {
        // The Earth's disc lies inside the Sun's (annular; not at GEO, kept for completeness).
        1.0 - (b * b) / (a * a)
    } else {
        let x = (c * c + a * a - b * b) / (2.0 * c);
        let y = (a * a - x * x).max(0.0).sqrt();
        let area = a * a * (x / a).clamp(-1.0, 1.0).acos()
            + b * b * ((c - x) / b).clamp(-1.0, 1.0).acos()
            - c * y;
        1.0 - area / (PI * a * a)
    }
}

/// Cannonball solar radiation pressure:
/// `a = nu P0 (AU/d)^2 Cr (A/m) (r - s)/d` with `d = |r - s|`, P0 = 4.56e-6 N/m^2 and the shadow
/// fraction nu (Montenbruck & Gill 2000, Eq 3.75 for a sphere, with Eq 3.69 for P0).
pub struct SolarRadiationPressure {
    /// Cr A / m, m^2/kg.
    cr_area_over_mass: f64,
    sun: Box<dyn Ephemeris>,
}

impl core::fmt::Debug for SolarRadiationPressure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SolarRadiationPressure")
            .field("cr_area_over_mass", &self.cr_area_over_mass)
            .finish_non_exhaustive()
    }
}

impl SolarRadiationPressure {
    /// A cannonball of mass `mass_kg`, cross-section `area_m2` and radiation-pressure coefficient
    /// `cr` (1 = absorbing, 2 = mirror), lit by the Montenbruck & Gill low-precision Sun
    /// (interpolated, [`crate::interpolation`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive mass, a negative area or `cr` outside [0, 2.5].
    pub fn new(mass_kg: f64, area_m2: f64, cr: f64) -> Result<Self> {
        let sun = Interpolated::new(SunLowPrecision, Evaluation::Interpolated);
        Self::with_ephemeris(mass_kg, area_m2, cr, Box::new(sun))
    }

    /// As [`SolarRadiationPressure::new`], with another Sun ephemeris.
    ///
    /// # Errors
    /// As [`SolarRadiationPressure::new`].
    pub fn with_ephemeris(
        mass_kg: f64,
        area_m2: f64,
        cr: f64,
        sun: Box<dyn Ephemeris>,
    ) -> Result<Self> {
        if !(mass_kg > 0.0 && mass_kg.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "mass_kg",
                value: mass_kg,
                reason: "must be positive and finite",
            });
        }
        if !(area_m2 >= 0.0 && area_m2.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "srp_area_m2",
                value: area_m2,
                reason: "must be non-negative and finite",
            });
        }
        if !(0.0..=2.5).contains(&cr) {
            return Err(Error::InvalidParameter {
                name: "cr",
                value: cr,
                reason: "must be within 0 to 2.5",
            });
        }
        Ok(Self {
            cr_area_over_mass: cr * area_m2 / mass_kg,
            sun,
        })
    }
}

impl ForceModel for SolarRadiationPressure {
    fn acceleration(&self, t_tt_j2000_s: f64, r: &Vector3<f64>, _v: &Vector3<f64>) -> Vector3<f64> {
        let s = self.sun.position(t_tt_j2000_s);
        let nu = shadow_fraction(r, &s);
        if nu == 0.0 {
            return Vector3::zeros();
        }
        let d = r - s;
        let dist = d.norm();
        nu * SOLAR_PRESSURE_1AU * (AU / dist).powi(2) * self.cr_area_over_mass * d / dist
    }

    /// Two: the outer edge of the penumbra, `c - (a + b)`, and the inner one, `c - |a - b|`
    /// (the umbra, or the annular phase), in the notation of [`shadow_fraction`].
    fn switching_functions(&self) -> usize {
        2
    }

    fn switching_function(&self, index: usize, t_tt_j2000_s: f64, r: &Vector3<f64>) -> f64 {
        let (a, b, c) = shadow_geometry(r, &self.sun.position(t_tt_j2000_s));
        if index == 0 {
            c - (a + b)
        } else {
            c - (a - b).abs()
        }
    }
}
