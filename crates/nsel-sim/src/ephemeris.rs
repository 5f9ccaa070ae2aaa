//! Analytic Sun and Moon positions, no data file at run time.
//!
//! The low-precision series of Montenbruck & Gill, "Satellite Orbits" (2000), Sec 3.3.2:
//! the Sun to about 0.1-1 arcmin (Eqs 3.43-3.47), the Moon to a few arcmin and 500 km in distance
//! (Eqs 3.48-3.49). Both are in the ecliptic and equinox of J2000 and are rotated into EME2000
//! by the J2000 obliquity (Eq 3.45). Time is TT (as TDB), Julian centuries since J2000.
//!
//! The longer lunar series of Meeus (1998), Chapter 47, is [`MoonMeeus`]: within 7 arcsec and
//! 8 km of DE421, 25 times closer than the Montenbruck & Gill Moon (3 arcmin, 340 km). It is the
//! Moon of [`crate::forces::ThirdBody::moon`].
//!
//! [`Interpolated`] evaluates any of them on cached one-day Chebyshev pieces (the default of the
//! force models; 0.1 um from the series, `tests/interpolation.rs`).

mod interpolated;
mod meeus;
mod meeus_table;

pub use interpolated::Interpolated;
pub use meeus::MoonMeeus;

use nalgebra::Vector3;

use crate::constants::{ARCSEC, OBLIQUITY_J2000};
use crate::earth::rotations::r1;
use crate::time::centuries_tt;

/// A source of a body's geocentric position in EME2000.
pub trait Ephemeris: Send + Sync {
    /// Geocentric EME2000 position, m, at `t_tt_j2000_s` (s of TT since J2000).
    fn position(&self, t_tt_j2000_s: f64) -> Vector3<f64>;
}

/// Ecliptic spherical (longitude, latitude in rad, distance in m) to EME2000 Cartesian:
/// `r = R1(-eps) (r cos b cos l, r cos b sin l, r sin b)` (Montenbruck & Gill Eq 3.45).
fn ecliptic_to_eme2000(lon: f64, lat: f64, dist: f64) -> Vector3<f64> {
    let (sl, cl) = lon.sin_cos();
    let (sb, cb) = lat.sin_cos();
    r1(-OBLIQUITY_J2000) * Vector3::new(dist * cb * cl, dist * cb * sl, dist * sb)
}

/// The Sun of Montenbruck & Gill Eqs 3.46-3.47: mean anomaly
/// M = 357.5256 deg + 35999.049 deg T, longitude
/// lambda = Omega + omega + M + 6892" sin M + 72" sin 2M with Omega + omega = 282.9400 deg, and
/// r = (149.619 - 2.499 cos M - 0.021 cos 2M) 1e6 km.
///
/// Montenbruck & Gill hold Omega + omega fixed, which lets the longitude drift by the motion of the
/// perihelion in the J2000 ecliptic, 11.6 arcsec a year (5 arcmin by 2027 against DE421). Here it
/// moves at the rate 0.32327364 deg per century of the Earth-Moon barycentre's longitude of
/// perihelion (Standish, JPL "Keplerian Elements for Approximate Positions of the Major Planets",
/// Table 1, 1800-2050), which keeps the Sun within 30 arcsec of DE421 over 2000-2045.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SunLowPrecision;

impl Ephemeris for SunLowPrecision {
    fn position(&self, t_tt_j2000_s: f64) -> Vector3<f64> {
        let t = centuries_tt(t_tt_j2000_s);
        let m = (357.5256 + 35_999.049 * t).to_radians();
        let lon = (282.9400 + 0.323_273_64 * t).to_radians()
            + m
            + (6892.0 * m.sin() + 72.0 * (2.0 * m).sin()) * ARCSEC;
        let dist = (149.619 - 2.499 * m.cos() - 0.021 * (2.0 * m).cos()) * 1e9;
        ecliptic_to_eme2000(lon, 0.0, dist)
    }
}

/// The Moon of Montenbruck & Gill Eqs 3.48-3.49: the mean longitude L0 and the four fundamental
/// arguments l (Moon's mean anomaly), l' (Sun's), F (argument of latitude) and D (elongation), with
/// the 14 largest longitude terms, 8 latitude terms and 9 distance terms of Brown's theory.
/// L0 includes -1.3972 deg T, which refers the longitude to the equinox of J2000.
/// Accuracy a few arcmin in longitude and about 500 km in distance (Sec 3.3.2).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MoonLowPrecision;

impl Ephemeris for MoonLowPrecision {
    fn position(&self, t_tt_j2000_s: f64) -> Vector3<f64> {
        let t = centuries_tt(t_tt_j2000_s);
        let deg = |c0: f64, c1: f64| (c0 + c1 * t).to_radians();
        let l0 = deg(218.316_17, 481_267.880_88 - 1.3972);
        let l = deg(134.962_92, 477_198.867_53);
        let lp = deg(357.525_43, 35_999.049_44);
        let f = deg(93.272_83, 483_202.018_73);
        let d = deg(297.850_27, 445_267.111_35);
        let s = f64::sin;
        let c = f64::cos;
        let dlon = 22_640.0 * s(l) + 769.0 * s(2.0 * l) - 4_586.0 * s(l - 2.0 * d)
            + 2_370.0 * s(2.0 * d)
            - 668.0 * s(lp)
            - 412.0 * s(2.0 * f)
            - 212.0 * s(2.0 * l - 2.0 * d)
            - 206.0 * s(l + lp - 2.0 * d)
            + 192.0 * s(l + 2.0 * d)
            - 165.0 * s(lp - 2.0 * d)
            + 148.0 * s(l - lp)
            - 125.0 * s(d)
            - 110.0 * s(l + lp)
            - 55.0 * s(2.0 * f - 2.0 * d);
        let lon = l0 + dlon * ARCSEC;
        let lat = (18_520.0 * s(f + lon - l0 + (412.0 * s(2.0 * f) + 541.0 * s(lp)) * ARCSEC)
            - 526.0 * s(f - 2.0 * d)
            + 44.0 * s(l + f - 2.0 * d)
            - 31.0 * s(-l + f - 2.0 * d)
            - 25.0 * s(-2.0 * l + f)
            - 23.0 * s(lp + f - 2.0 * d)
            + 21.0 * s(-l + f)
            + 11.0 * s(-lp + f - 2.0 * d))
            * ARCSEC;
        let dist_km = 385_000.0
            - 20_905.0 * c(l)
            - 3_699.0 * c(2.0 * d - l)
            - 2_956.0 * c(2.0 * d)
            - 570.0 * c(2.0 * l)
            + 246.0 * c(2.0 * l - 2.0 * d)
            - 205.0 * c(lp - 2.0 * d)
            - 171.0 * c(l + 2.0 * d)
            - 152.0 * c(l + lp - 2.0 * d);
        ecliptic_to_eme2000(lon, lat, dist_km * 1e3)
    }
}
