//! The Moon of Meeus, "Astronomical Algorithms", 2nd ed. (1998), Chapter 47.

use nalgebra::Vector3;

use super::Ephemeris;
use super::meeus_table::{LATITUDE, LONGITUDE_DISTANCE};
use crate::earth::precession::{frame_bias, fukushima_williams};
use crate::earth::rotations::{r1, r3};
use crate::series::MultipleAngles;
use crate::time::centuries_tt;

/// Polynomial in `t` with coefficients in degrees, lowest first; rad.
fn poly_deg(c: &[f64], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * t + k).to_radians()
}

/// The geocentric Moon of Meeus Chapter 47 (an abridgement of ELP-2000/82 with 60 terms in
/// longitude and distance, 60 in latitude, and the additive terms A1, A2, A3):
/// mean elements by Eqs 47.1-47.5, the Sun's eccentricity factor E (Eq 47.6) on the terms in M,
/// and lambda = L' + sum_l, beta = sum_b, Delta = 385000.56 km + sum_r.
///
/// The series is referred to the mean ecliptic and equinox of date; the IAU 2006
/// Fukushima-Williams angles take it to the GCRS (the ecliptic of date is
/// `R3(-psi_bar) R1(phi_bar) R3(gamma_bar)` of the GCRS, IERS 2010 Sec 5.6.4) and the frame bias
/// to EME2000. Meeus quotes 10 arcsec in longitude and 4 arcsec in latitude; the DE421 test finds
/// at most 6.6 arcsec and 7.6 km (over 2027, and in 2000 and 2010).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MoonMeeus;

impl Ephemeris for MoonMeeus {
    fn position(&self, t_tt_j2000_s: f64) -> Vector3<f64> {
        let t = centuries_tt(t_tt_j2000_s);
        // Eqs 47.1-47.5.
        let lp = poly_deg(
            &[
                218.316_447_7,
                481_267.881_234_21,
                -0.001_578_6,
                1.0 / 538_841.0,
                -1.0 / 65_194_000.0,
            ],
            t,
        );
        let d = poly_deg(
            &[
                297.850_192_1,
                445_267.111_403_4,
                -0.001_881_9,
                1.0 / 545_868.0,
                -1.0 / 113_065_000.0,
            ],
            t,
        );
        let m = poly_deg(
            &[
                357.529_109_2,
                35_999.050_290_9,
                -0.000_153_6,
                1.0 / 24_490_000.0,
            ],
            t,
        );
        let mp = poly_deg(
            &[
                134.963_396_4,
                477_198.867_505_5,
                0.008_741_4,
                1.0 / 69_699.0,
                -1.0 / 14_712_000.0,
            ],
            t,
        );
        let f = poly_deg(
            &[
                93.272_095_0,
                483_202.017_523_3,
                -0.003_653_9,
                -1.0 / 3_526_000.0,
                1.0 / 863_310_000.0,
            ],
            t,
        );
        let a1 = poly_deg(&[119.75, 131.849], t);
        let a2 = poly_deg(&[53.09, 479_264.290], t);
        let a3 = poly_deg(&[313.45, 481_266.484], t);
        // Eq 47.6.
        let e = 1.0 - 0.002_516 * t - 0.000_007_4 * t * t;
        // Multipliers up to 4 in Tables 47.A and 47.B: angles -4..=4.
        let angles = MultipleAngles::<4, 9>::new(&[d, m, mp, f]);
        let ecc = [1.0, e, e * e];
        let (mut sl, mut sr, mut sb) = (0.0, 0.0, 0.0);
        for (k, c) in LONGITUDE_DISTANCE.iter() {
            let (co, s) = angles.cos_sin(k);
            let w = ecc[usize::from(k[1].unsigned_abs())];
            sl += w * c[0] * s;
            sr += w * c[1] * co;
        }
        for (k, c) in LATITUDE.iter() {
            let (_, s) = angles.cos_sin(k);
            sb += ecc[usize::from(k[1].unsigned_abs())] * c[0] * s;
        }
        // The additive terms (Meeus p. 338).
        sl += 3958.0 * a1.sin() + 1962.0 * (lp - f).sin() + 318.0 * a2.sin();
        sb += -2235.0 * lp.sin()
            + 382.0 * a3.sin()
            + 175.0 * (a1 - f).sin()
            + 175.0 * (a1 + f).sin()
            + 127.0 * (lp - mp).sin()
            - 115.0 * (lp + mp).sin();
        let lon = lp + (sl * 1e-6).to_radians();
        let lat = (sb * 1e-6).to_radians();
        let dist = (385_000.56 + sr * 1e-3) * 1e3;
        let (slon, clon) = lon.sin_cos();
        let (slat, clat) = lat.sin_cos();
        let ecliptic_of_date = dist * Vector3::new(clat * clon, clat * slon, slat);
        let (gamma, phi, psi) = fukushima_williams(t);
        let gcrs_to_ecliptic = r3(-psi) * r1(phi) * r3(gamma);
        frame_bias() * (gcrs_to_ecliptic.transpose() * ecliptic_of_date)
    }
}
