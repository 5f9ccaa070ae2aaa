//! IAU 2000B nutation in longitude and obliquity.

use super::nutation_table::TERMS;
use crate::constants::ARCSEC;
use crate::series::MultipleAngles;

/// 0.1 microarcsecond, rad.
const UNIT: f64 = ARCSEC * 1e-7;

/// Fixed offsets in lieu of the planetary terms (Luzum 2001 values, McCarthy & Luzum 2003 Sec 4):
/// -0.135 mas in longitude and +0.388 mas in obliquity, rad.
const DPSI_PLANETARY: f64 = -0.135e-3 * ARCSEC;
const DEPS_PLANETARY: f64 = 0.388e-3 * ARCSEC;

/// The five Delaunay arguments (l, l', F, D, Omega), rad, as linear functions of `t` in Julian
/// centuries of TT (Simon et al. 1994, the linear parts used by IAU 2000B; McCarthy & Luzum 2003
/// Eq 2; IERS 2010 Eq 5.43 truncated to first order in t).
pub fn delaunay_arguments(t: f64) -> [f64; 5] {
    let turn = 1_296_000.0;
    let arg = |c0: f64, c1: f64| ((c0 + c1 * t) % turn) * ARCSEC;
    [
        arg(485_868.249_036, 1_717_915_923.217_8),
        arg(1_287_104.793_05, 129_596_581.048_1),
        arg(335_779.526_232, 1_739_527_262.847_8),
        arg(1_072_260.703_69, 1_602_961_601.209),
        arg(450_160.398_036, -6_962_890.543_1),
    ]
}

/// Nutation (Delta psi, Delta epsilon), rad, of the IAU 2000B model (McCarthy & Luzum 2003,
/// Eq 1 with the 77 terms of their Table 1 and the planetary offsets), at `t` Julian centuries of TT
/// since J2000. Accurate to 1 mas against IAU 2000A from 1995 to 2050; 1 mas is 0.2 m at GEO.
///
/// The sine and cosine of each term's argument come from tables of the multiples k = -4..4 of the
/// five fundamental arguments (5 sin/cos instead of 77), exact to rounding.
pub fn nutation_iau2000b(t: f64) -> (f64, f64) {
    // Multipliers up to 4 in the table: angles -4..=4.
    let angles = MultipleAngles::<5, 9>::new(&delaunay_arguments(t));
    let (mut dpsi, mut deps) = (0.0, 0.0);
    // Smallest terms first, for rounding.
    for (m, c) in TERMS.iter().rev() {
        let (co, s) = angles.cos_sin(m);
        dpsi += (c[0] + c[1] * t) * s + c[2] * co;
        deps += (c[3] + c[4] * t) * co + c[5] * s;
    }
    (dpsi * UNIT + DPSI_PLANETARY, deps * UNIT + DEPS_PLANETARY)
}
