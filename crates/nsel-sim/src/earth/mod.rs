//! Earth orientation: EME2000 to the Earth-fixed frame, and the sub-satellite point.
//!
//! The chain is, for a vector `r` in EME2000,
//! `r_ef = R3(GAST) N P B^T r`, where
//! * `B` is the frame bias GCRS -> EME2000 (IERS 2010 Eq 5.21), so `B^T` takes EME2000 to the GCRS;
//! * `N P` (with the bias folded in) is the IAU 2006 Fukushima-Williams bias-precession matrix with
//!   IAU 2000B nutation added to psi and epsilon (IERS 2010 Eqs 5.39-5.40), GCRS -> true of date;
//! * `GAST = GMST06 + equation of the equinoxes` (IERS 2010 Eqs 5.15, 5.32, 5.33), with UT1 from TT
//!   through the two offsets of [`EarthOrientation`].
//!
//! [`InterpolatedOrientation`] evaluates the slowly varying part (precession and nutation) on
//! cached one-day Chebyshev pieces and the Earth rotation angle exactly; the geopotential uses it.
//!
//! Neglected: polar motion (x_p, y_p, up to about 0.5 arcsec, IERS 2010 Eq 5.3). It tilts the
//! Earth-fixed axes by less than 2.5e-6 rad, which moves the sub-satellite point by less than 1e-4
//! deg. Its effect on the orbit through the geopotential is measured in `tests/polar_motion.rs`:
//! 2 mm after 14 days at GEO for a pole offset of (0.2", 0.4"). Also neglected: the TIO locator
//! s' (under 0.1 mas per century) and the IAU 2000A terms beyond 2000B (1 mas, 0.2 m at GEO).

mod interpolated;
mod nutation_table;

pub use interpolated::InterpolatedOrientation;

pub mod nutation;
pub mod precession;
pub mod rotations;
pub mod sidereal;

use nalgebra::{Matrix3, Vector3};
use nsel_core::CartesianState;

use crate::time::{centuries_tt, ut1_days};
use crate::{Error, Result};

/// Nominal mean angular velocity of the Earth, rad/s (IERS 2010 Table 1.1: 7.292115e-5).
pub const EARTH_ROTATION_RATE: f64 = 7.292_115e-5;

/// TAI - UTC in force since 2017-01-01 (IERS Bulletin C), s. There is no leap second announced up
/// to the date of this crate; pass the right value for other epochs.
pub const TAI_MINUS_UTC_2017_S: f64 = 37.0;

/// Earth-orientation settings: the two time offsets that give UT1 from TT.
///
/// UT1 = UTC + `ut1_minus_utc_s`, UTC = TT - 32.184 s - `tai_minus_utc_s`.
/// The default is UT1 = UTC and TAI - UTC = 37 s (valid from 2017-01-01).
/// One second of UT1 error turns the Earth-fixed frame by 7.3e-5 rad, 3 km at GEO.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthOrientation {
    ut1_minus_utc_s: f64,
    tai_minus_utc_s: f64,
}

impl Default for EarthOrientation {
    fn default() -> Self {
        Self {
            ut1_minus_utc_s: 0.0,
            tai_minus_utc_s: TAI_MINUS_UTC_2017_S,
        }
    }
}

/// The matrix from EME2000 to the true equator and equinox of date and the Greenwich apparent
/// sidereal time, as [`EarthOrientation::precession_nutation`] gives them: from the series at each
/// call ([`EarthOrientation`]) or on cached pieces ([`InterpolatedOrientation`]).
pub trait TrueOfDate {
    /// The matrix `N P B^T` (EME2000 to true of date) and GAST (rad) at `t_tt_j2000_s` (s of TT
    /// since J2000).
    fn precession_nutation(&self, t_tt_j2000_s: f64) -> (Matrix3<f64>, f64);
}

impl TrueOfDate for EarthOrientation {
    fn precession_nutation(&self, t_tt_j2000_s: f64) -> (Matrix3<f64>, f64) {
        EarthOrientation::precession_nutation(self, t_tt_j2000_s)
    }
}

/// Geocentric sub-satellite point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubSatellitePoint {
    /// East longitude in (-pi, pi], rad.
    pub longitude: f64,
    /// Geocentric latitude in [-pi/2, pi/2], rad (the angle of r above the Earth-fixed equator).
    pub latitude: f64,
}

impl EarthOrientation {
    /// Builds the settings from UT1 - UTC (|value| < 0.9 s by the definition of UTC) and TAI - UTC
    /// (0 to 100 s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside those ranges or for non-finite values.
    pub fn new(ut1_minus_utc_s: f64, tai_minus_utc_s: f64) -> Result<Self> {
        if !ut1_minus_utc_s.is_finite() || ut1_minus_utc_s.abs() >= 0.9 {
            return Err(Error::InvalidParameter {
                name: "ut1_minus_utc_s",
                value: ut1_minus_utc_s,
                reason: "|UT1 - UTC| must be below 0.9 s",
            });
        }
        if !(0.0..=100.0).contains(&tai_minus_utc_s) {
            return Err(Error::InvalidParameter {
                name: "tai_minus_utc_s",
                value: tai_minus_utc_s,
                reason: "TAI - UTC must be within 0 to 100 s",
            });
        }
        Ok(Self {
            ut1_minus_utc_s,
            tai_minus_utc_s,
        })
    }

    /// UT1 days since J2000.0 at `t_tt_j2000_s` (s of TT since J2000).
    pub fn ut1_days(&self, t_tt_j2000_s: f64) -> f64 {
        ut1_days(t_tt_j2000_s, self.ut1_minus_utc_s, self.tai_minus_utc_s)
    }

    /// The matrix from EME2000 to the true equator and equinox of date, `N P B^T`
    /// (IERS 2010 Eqs 5.21, 5.39, 5.40), and the Greenwich apparent sidereal time (rad).
    pub fn precession_nutation(&self, t_tt_j2000_s: f64) -> (Matrix3<f64>, f64) {
        let t = centuries_tt(t_tt_j2000_s);
        let (gamma, phi, psi) = precession::fukushima_williams(t);
        let eps_a = precession::mean_obliquity(t);
        let (dpsi, deps) = nutation::nutation_iau2000b(t);
        let npb = precession::fukushima_williams_matrix(gamma, phi, psi + dpsi, eps_a + deps);
        let omega = nutation::delaunay_arguments(t)[4];
        let gast = sidereal::gmst06(self.ut1_days(t_tt_j2000_s), t)
            + sidereal::equation_of_equinoxes(dpsi, eps_a, omega);
        (npb * precession::frame_bias().transpose(), gast)
    }

    /// The Earth rotation angle (rad, IERS 2010 Eq 5.15) at `t_tt_j2000_s` (s of TT since J2000).
    pub fn earth_rotation_angle(&self, t_tt_j2000_s: f64) -> f64 {
        sidereal::earth_rotation_angle(self.ut1_days(t_tt_j2000_s))
    }

    /// The rotation from EME2000 to the Celestial Intermediate Reference System,
    /// `R3(GAST - ERA) N P B^T` (IERS 2010 Eq 5.31 with `GAST - ERA` = minus the equation of the
    /// origins), so that [`EarthOrientation::eme2000_to_earth_fixed`] is `R3(ERA)` times it. It holds
    /// precession and nutation only, and varies over days, not hours.
    pub fn eme2000_to_cirs(&self, t_tt_j2000_s: f64) -> Matrix3<f64> {
        let (npb, gast) = self.precession_nutation(t_tt_j2000_s);
        rotations::r3(gast - self.earth_rotation_angle(t_tt_j2000_s)) * npb
    }

    /// The rotation from EME2000 to the Earth-fixed frame (pseudo-ITRF: polar motion neglected),
    /// `R3(GAST) N P B^T`, at `t_tt_j2000_s` (s of TT since J2000).
    pub fn eme2000_to_earth_fixed(&self, t_tt_j2000_s: f64) -> Matrix3<f64> {
        let (npb, gast) = self.precession_nutation(t_tt_j2000_s);
        rotations::r3(gast) * npb
    }

    /// Geocentric sub-satellite longitude and latitude of the EME2000 position `r` (m) at
    /// `t_tt_j2000_s`.
    pub fn sub_satellite_point(&self, t_tt_j2000_s: f64, r: &Vector3<f64>) -> SubSatellitePoint {
        let ef = self.eme2000_to_earth_fixed(t_tt_j2000_s) * r;
        SubSatellitePoint {
            longitude: ef.y.atan2(ef.x),
            latitude: ef.z.atan2(ef.x.hypot(ef.y)),
        }
    }

    /// The EME2000 state of a point fixed above the Earth-fixed equator at east `longitude` (rad)
    /// and `radius` (m) at `t_tt_j2000_s`: `r = M^T r_ef`, `v = M^T (omega z x r_ef)`, with
    /// M = [`EarthOrientation::eme2000_to_earth_fixed`] and omega = [`EARTH_ROTATION_RATE`]
    /// (the rates of precession and nutation, below 1e-11 rad/s, are left out).
    pub fn earth_fixed_equatorial_state(
        &self,
        t_tt_j2000_s: f64,
        longitude: f64,
        radius: f64,
    ) -> CartesianState {
        let m = self.eme2000_to_earth_fixed(t_tt_j2000_s).transpose();
        let r_ef = radius * Vector3::new(longitude.cos(), longitude.sin(), 0.0);
        let v_ef = EARTH_ROTATION_RATE * Vector3::new(-r_ef.y, r_ef.x, 0.0);
        CartesianState {
            r: m * r_ef,
            v: m * v_ef,
        }
    }
}
