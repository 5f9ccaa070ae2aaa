//! Earth rotation angle and Greenwich sidereal time.

use crate::constants::ARCSEC;
use core::f64::consts::TAU;

/// Earth rotation angle, rad in [0, 2 pi), at `ut1_days` days of UT1 since J2000.0
/// (IERS 2010 Eq 5.15: ERA = 2 pi (0.7790572732640 + 1.00273781191135448 Tu)).
/// The integer part of `Tu` is split off to keep the fraction of a turn exact.
pub fn earth_rotation_angle(ut1_days: f64) -> f64 {
    let frac = ut1_days.rem_euclid(1.0);
    let turns = frac + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * ut1_days;
    (TAU * turns).rem_euclid(TAU)
}

/// Greenwich mean sidereal time, rad, consistent with IAU 2006 precession
/// (IERS 2010 Eq 5.32; Capitaine et al. 2005):
/// GMST = ERA + 0.014506" + 4612.156534" t + 1.3915817" t^2 - 0.00000044" t^3
/// - 0.000029956" t^4 - 0.0000000368" t^5, with `t` in Julian centuries of TT.
pub fn gmst06(ut1_days: f64, t: f64) -> f64 {
    let c = [
        0.014_506,
        4_612.156_534,
        1.391_581_7,
        -0.000_000_44,
        -0.000_029_956,
        -0.000_000_036_8,
    ];
    let p = c.iter().rev().fold(0.0, |acc, &k| acc * t + k) * ARCSEC;
    (earth_rotation_angle(ut1_days) + p).rem_euclid(TAU)
}

/// Equation of the equinoxes, rad: Delta psi cos(eps_A) plus the two largest complementary terms,
/// 2640.96 uas sin(Omega) + 63.52 uas sin(2 Omega) (IERS 2010 Eq 5.33 and Table 5.2e; the terms
/// left out sum to under 30 uas, 5 mm at GEO). `omega` is the Moon's mean node, rad.
pub fn equation_of_equinoxes(dpsi: f64, eps_a: f64, omega: f64) -> f64 {
    dpsi * eps_a.cos() + (2_640.96e-6 * omega.sin() + 63.52e-6 * (2.0 * omega).sin()) * ARCSEC
}
