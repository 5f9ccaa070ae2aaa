//! Frame bias and IAU 2006 precession (Fukushima-Williams angles).

use nalgebra::Matrix3;

use super::rotations::{r1, r2, r3};
use crate::constants::ARCSEC;

/// Horner evaluation of a polynomial in `t` with coefficients in arcsec, lowest first; rad.
fn poly_arcsec(c: &[f64; 6], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * t + k) * ARCSEC
}

/// Mean obliquity of the ecliptic epsilon_A, rad, at `t` Julian centuries of TT
/// (IAU 2006; IERS 2010 Eq 5.40; Capitaine et al. 2003, A&A 412, 567, Eq 39).
pub fn mean_obliquity(t: f64) -> f64 {
    poly_arcsec(
        &[
            84_381.406,
            -46.836_769,
            -0.000_183_1,
            0.002_003_40,
            -0.000_000_576,
            -0.000_000_043_4,
        ],
        t,
    )
}

/// The Fukushima-Williams bias-precession angles (gamma_bar, phi_bar, psi_bar), rad, at `t` Julian
/// centuries of TT, referred to the GCRS (IAU 2006; IERS 2010 Eq 5.40 and Sec 5.6.4; Capitaine
/// et al. 2003, Table 3 / Hilton et al. 2006).
pub fn fukushima_williams(t: f64) -> (f64, f64, f64) {
    let gamma = poly_arcsec(
        &[
            -0.052_928,
            10.556_378,
            0.493_204_4,
            -0.000_312_38,
            -0.000_002_788,
            0.000_000_026_0,
        ],
        t,
    );
    let phi = poly_arcsec(
        &[
            84_381.412_819,
            -46.811_016,
            0.051_126_8,
            0.000_532_89,
            -0.000_000_440,
            -0.000_000_017_6,
        ],
        t,
    );
    let psi = poly_arcsec(
        &[
            -0.041_775,
            5_038.481_484,
            1.558_417_5,
            -0.000_185_22,
            -0.000_026_452,
            -0.000_000_014_8,
        ],
        t,
    );
    (gamma, phi, psi)
}

/// Matrix of the four Fukushima-Williams angles: R1(-eps) R3(-psi) R1(phi) R3(gamma)
/// (IERS 2010 Eq 5.39 with the nutation added to psi and eps, Eq 5.40).
pub fn fukushima_williams_matrix(gamma: f64, phi: f64, psi: f64, eps: f64) -> Matrix3<f64> {
    r1(-eps) * r3(-psi) * r1(phi) * r3(gamma)
}

/// The frame bias B from the GCRS to EME2000 (the J2000 mean equator and equinox):
/// `B = R1(-eta0) R2(xi0) R3(dalpha0)` with xi0 = -16.617 mas, eta0 = -6.8192 mas and
/// dalpha0 = -14.6 mas (IERS 2010 Eqs 5.21 and 5.22).
pub fn frame_bias() -> Matrix3<f64> {
    let xi0 = -0.016_617 * ARCSEC;
    let eta0 = -0.006_819_2 * ARCSEC;
    let da0 = -0.014_6 * ARCSEC;
    r1(-eta0) * r2(xi0) * r3(da0)
}
