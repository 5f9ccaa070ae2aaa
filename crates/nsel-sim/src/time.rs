//! The time arguments of the Earth-orientation and ephemeris series.
//!
//! Input time is `t_tt_j2000_s`: SI seconds of TT since J2000.0 (JD 2451545.0 TT).

/// Seconds in a day.
pub const SECONDS_PER_DAY: f64 = 86_400.0;

/// Days in a Julian century.
pub const DAYS_PER_CENTURY: f64 = 36_525.0;

/// TT - TAI, s (exact by definition; IERS 2010 Sec 10.1).
pub const TT_MINUS_TAI_S: f64 = 32.184;

/// Julian centuries of TT since J2000.0, the argument `t` of IERS 2010 Eqs 5.39-5.40 and of the
/// nutation series (Sec 5.7). TDB is taken equal to TT.
pub fn centuries_tt(t_tt_j2000_s: f64) -> f64 {
    t_tt_j2000_s / (SECONDS_PER_DAY * DAYS_PER_CENTURY)
}

/// UT1 days since J2000.0 (JD 2451545.0 UT1), the argument `Tu` of the Earth rotation angle
/// (IERS 2010 Eq 5.15).
///
/// UT1 = UTC + (UT1-UTC) and UTC = TT - 32.184 s - (TAI-UTC).
///
/// Units: `t_tt_j2000_s`, `ut1_minus_utc_s` and `tai_minus_utc_s` in s; returns days.
pub fn ut1_days(t_tt_j2000_s: f64, ut1_minus_utc_s: f64, tai_minus_utc_s: f64) -> f64 {
    (t_tt_j2000_s - TT_MINUS_TAI_S - tai_minus_utc_s + ut1_minus_utc_s) / SECONDS_PER_DAY
}
