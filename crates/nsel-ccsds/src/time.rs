//! Epochs: parsing, SI-second arithmetic in TAI, and formatting with leap seconds.
//!
//! An [`Epoch`] is an instant held in TAI (a `hifitime::Epoch` in the TAI scale). All arithmetic
//! is done there, so a difference or a sum is always in SI seconds of elapsed time. UTC is only met
//! at the edges, when text is read or written.
//!
//! hifitime 4.3 is used for the calendar and the leap-second table, with two behaviours worked
//! around here (both guarded by tests):
//! - it subtracts two UTC epochs in the UTC count, so `2017-01-01T00:00:00 UTC` minus
//!   `2016-12-31T23:59:59 UTC` is 1 s, where 2 SI seconds elapsed;
//! - it maps `23:59:60` onto `23:59:59` (same TAI instant) when parsing or building a UTC epoch, and
//!   formats an instant inside a leap second as `23:59:59.xxx`.
//!
//! The text forms are those of CCSDS 502.0-B-3 section 7.5.10 (and 301.0-B-4 ASCII time code A/B):
//! `YYYY-MM-DDThh:mm:ss[.d...][Z]` and `YYYY-DDDThh:mm:ss[.d...][Z]`.

use crate::error::{Error, Result};
use crate::leap_seconds;
use core::fmt;
use core::str::FromStr;
use hifitime::{Duration, TimeScale, Unit};

/// The time systems nsel reads and writes (CCSDS 502.0-B-3 Annex B, SANA time systems).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum TimeSystem {
    /// Coordinated Universal Time (with leap seconds).
    Utc,
    /// International Atomic Time.
    Tai,
    /// Terrestrial Time (TAI + 32.184 s).
    Tt,
    /// Barycentric Dynamical Time.
    Tdb,
    /// GPS time (TAI - 19 s); `GPS` in CCSDS messages, `GPST` as an epoch suffix.
    Gpst,
}

impl TimeSystem {
    /// The CCSDS `TIME_SYSTEM` value: `UTC`, `TAI`, `TT`, `TDB`, `GPS`.
    pub fn ccsds_name(self) -> &'static str {
        match self {
            Self::Utc => "UTC",
            Self::Tai => "TAI",
            Self::Tt => "TT",
            Self::Tdb => "TDB",
            Self::Gpst => "GPS",
        }
    }

    /// The suffix of an ISO epoch string: `UTC`, `TAI`, `TT`, `TDB`, `GPST`.
    pub fn suffix(self) -> &'static str {
        match self {
            Self::Gpst => "GPST",
            other => other.ccsds_name(),
        }
    }

    /// Reads a CCSDS `TIME_SYSTEM` value or an epoch suffix (`GPS` and `GPST` are both GPS time).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "UTC" => Self::Utc,
            "TAI" => Self::Tai,
            "TT" => Self::Tt,
            "TDB" => Self::Tdb,
            "GPS" | "GPST" => Self::Gpst,
            _ => return None,
        })
    }

    fn scale(self) -> TimeScale {
        match self {
            Self::Utc => TimeScale::UTC,
            Self::Tai => TimeScale::TAI,
            Self::Tt => TimeScale::TT,
            Self::Tdb => TimeScale::TDB,
            Self::Gpst => TimeScale::GPST,
        }
    }
}

/// An instant, held in TAI. Differences and sums are in SI seconds.
#[derive(Clone, Copy, PartialEq, PartialOrd)]
pub struct Epoch {
    tai: hifitime::Epoch,
}

/// The calendar fields of a time string, before a time system gives them meaning.
struct Fields {
    year: i32,
    month: u8,
    day: u8,
    hour: u8,
    minute: u8,
    second: u8,
    /// The fraction of the second, in nanoseconds (may be 1e9 after rounding).
    nanos: i128,
}

const SUFFIX_HELP: &str = "a time-scale suffix is required: UTC, TAI, TT, TDB or GPST \
                           (e.g. `2027-01-01T00:00:00 UTC`)";

impl Epoch {
    /// Parses an ISO 8601 epoch with a mandatory time-scale suffix, such as
    /// `2027-01-01T00:00:00 UTC` or `2027-001T00:00:00.5 TAI`. `23:59:60` is accepted on a day that
    /// ends with a leap second.
    ///
    /// # Errors
    /// [`Error::Epoch`] when the suffix is missing or unknown, or the date or time is invalid.
    pub fn parse(text: &str) -> Result<Self> {
        let epoch_error = |reason: String| Error::Epoch {
            text: text.to_string(),
            reason,
        };
        let trimmed = text.trim();
        let (date, suffix) = trimmed
            .rsplit_once(char::is_whitespace)
            .ok_or_else(|| epoch_error(SUFFIX_HELP.to_string()))?;
        let system = TimeSystem::from_name(suffix.trim())
            .ok_or_else(|| epoch_error(format!("unknown time scale `{suffix}`; {SUFFIX_HELP}")))?;
        Self::parse_in(date.trim(), system)
    }

    /// Parses a CCSDS epoch without suffix (`YYYY-MM-DDThh:mm:ss[.d...][Z]` or the day-of-year
    /// form `YYYY-DDDThh:mm:ss[.d...][Z]`, CCSDS 502.0-B-3 section 7.5.10) in the given time system.
    ///
    /// # Errors
    /// [`Error::Epoch`] when the text is not of that form or names no real instant.
    pub fn parse_in(text: &str, system: TimeSystem) -> Result<Self> {
        let fields = parse_fields(text).map_err(|reason| Error::Epoch {
            text: text.to_string(),
            reason,
        })?;
        Self::from_fields(&fields, system).map_err(|reason| Error::Epoch {
            text: text.to_string(),
            reason,
        })
    }

    fn from_fields(f: &Fields, system: TimeSystem) -> core::result::Result<Self, String> {
        let leap = f.second == 60;
        if leap && (system != TimeSystem::Utc || f.hour != 23 || f.minute != 59) {
            return Err(
                "second 60 exists only at 23:59:60 UTC on a day ending with a leap second"
                    .to_string(),
            );
        }
        // Validates the calendar date and time (hifitime's calendar; leaps are handled below).
        let whole_second = if leap { 59 } else { f.second };
        let as_written = hifitime::Epoch::maybe_from_gregorian(
            f.year,
            f.month,
            f.day,
            f.hour,
            f.minute,
            whole_second,
            0,
            system.scale(),
        )
        .map_err(|e| format!("not a calendar date and time ({e})"))?;
        let tai = if system == TimeSystem::Utc {
            if leap && !leap_seconds::ends_with_leap_second(f.year, f.month, f.day) {
                return Err(format!(
                    "{:04}-{:02}-{:02} does not end with a leap second, so 23:59:60 does not exist",
                    f.year, f.month, f.day
                ));
            }
            leap_seconds::utc_to_tai(
                (f.year, f.month, f.day),
                (f.hour, f.minute, f.second),
                f.nanos,
            )
            .ok_or("UTC before 1972 (without whole leap seconds) is not supported")?
        } else {
            as_written.to_time_scale(TimeScale::TAI) + Duration::from_total_nanoseconds(f.nanos)
        };
        Ok(Self { tai })
    }

    /// Wraps a hifitime epoch (in any scale; it is converted to TAI).
    pub fn from_hifitime(epoch: hifitime::Epoch) -> Self {
        Self {
            tai: epoch.to_time_scale(TimeScale::TAI),
        }
    }

    /// The instant as a hifitime epoch in TAI.
    pub fn to_hifitime(self) -> hifitime::Epoch {
        self.tai
    }

    /// The UTC instant of a Unix time (seconds since 1970-01-01T00:00:00 UTC, leap seconds not
    /// counted, as `SystemTime` and `SOURCE_DATE_EPOCH` give it), through the UTC calendar.
    ///
    /// # Errors
    /// [`Error::Epoch`] for a time before 1972 (UTC with leap seconds) or past year 9999.
    pub fn from_unix_seconds(seconds: i64) -> Result<Self> {
        let (days, secs) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
        let (year, month, day) = civil_from_days(days);
        Self::parse_in(
            &format!(
                "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}",
                secs / 3600,
                secs / 60 % 60,
                secs % 60
            ),
            TimeSystem::Utc,
        )
    }

    /// The epoch `dt_s` SI seconds later (earlier when negative), counted in TAI so that leap
    /// seconds are elapsed time. Beyond hifitime's range (about +-32768 centuries) it saturates.
    ///
    /// Units: `dt_s` in s (rounded to the nanosecond).
    ///
    /// # Errors
    /// [`Error::Duration`] when `dt_s` is not finite.
    pub fn add_seconds(self, dt_s: f64) -> Result<Self> {
        if !dt_s.is_finite() {
            return Err(Error::Duration { seconds: dt_s });
        }
        Ok(Self {
            tai: self.tai + dt_s * Unit::Second,
        })
    }

    /// The SI seconds elapsed from `earlier` to `self` (negative if `earlier` is later).
    pub fn seconds_since(self, earlier: Self) -> f64 {
        (self.tai - earlier.tai).to_seconds()
    }

    /// TAI - UTC at this instant, s, from the leap-second table (IERS Bulletin C): 37 s since
    /// 2017-01-01. Before 1972, where UTC had no whole leap seconds, the first value of the table
    /// (10 s); inside a leap second, the value before it. For epochs after the table's last entry
    /// this is the last known value: future leap seconds are not announced yet.
    pub fn tai_minus_utc_s(self) -> f64 {
        leap_seconds::tai_minus_utc_at(self.tai).unwrap_or(10) as f64
    }

    /// ISO 8601 in UTC without suffix, with nanoseconds: `2027-01-01T00:00:00.000000000`. An
    /// instant inside a leap second is written `23:59:60.xxx`. This is the form of CCSDS messages.
    pub fn format_utc(self) -> String {
        self.format(TimeSystem::Utc, 9)
    }

    /// ISO 8601 in the given time system without suffix, with `frac_digits` (at most 9) digits
    /// after the seconds' point, rounded to the nearest.
    pub fn format(self, system: TimeSystem, frac_digits: u32) -> String {
        let digits = frac_digits.min(9);
        let quantum = Duration::from_total_nanoseconds(10_i128.pow(9 - digits));
        let (y, mo, d, h, mi, s, ns) = if system == TimeSystem::Utc {
            // TAI - UTC is a whole number of seconds (since 1972), so rounding in TAI is exact.
            let tai = self.tai.round(quantum);
            leap_seconds::tai_to_utc(tai).unwrap_or_else(|| tai.to_gregorian(TimeScale::UTC))
        } else {
            let there = self.tai.to_time_scale(system.scale()).round(quantum);
            there.to_gregorian(system.scale())
        };
        let mut out = format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}");
        if digits > 0 {
            let frac = ns / 10_u32.pow(9 - digits);
            out.push_str(&format!(".{frac:0width$}", width = digits as usize));
        }
        out
    }
}

/// Splits `YYYY-MM-DDThh:mm:ss[.d...][Z]` or `YYYY-DDDThh:mm:ss[.d...][Z]` into fields.
/// The proleptic Gregorian date of a day count from 1970-01-01 (H. Hinnant, "chrono-Compatible
/// Low-Level Date Algorithms", `civil_from_days`).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

fn parse_fields(text: &str) -> core::result::Result<Fields, String> {
    let form = "expected YYYY-MM-DDThh:mm:ss[.fff] or YYYY-DDDThh:mm:ss[.fff]";
    let body = text.strip_suffix('Z').unwrap_or(text);
    let (date, time) = body.split_once('T').ok_or(form)?;
    let date_parts: Vec<&str> = date.split('-').collect();
    let year = digits_value(date_parts[0], 4).ok_or(form)?;
    let (month, day) = match date_parts.as_slice() {
        [_, month, day] => (
            digits_value(month, 2).ok_or(form)?,
            digits_value(day, 2).ok_or(form)?,
        ),
        [_, doy] => month_day_of_year(year, digits_value(doy, 3).ok_or(form)?)
            .ok_or_else(|| format!("day of year {doy} does not exist in {year}"))?,
        _ => return Err(form.to_string()),
    };
    let (hms, frac) = match time.split_once('.') {
        Some((hms, frac)) => (hms, Some(frac)),
        None => (time, None),
    };
    let hms_parts: Vec<&str> = hms.split(':').collect();
    let [hour, minute, second] = hms_parts.as_slice() else {
        return Err(form.to_string());
    };
    let hour = digits_value(hour, 2).ok_or(form)?;
    let minute = digits_value(minute, 2).ok_or(form)?;
    let second = digits_value(second, 2).ok_or(form)?;
    if hour > 23 || minute > 59 || second > 60 {
        return Err("hour, minute or second out of range".to_string());
    }
    let nanos = match frac {
        Some(frac) => fraction_nanos(frac).ok_or(form)?,
        None => 0,
    };
    Ok(Fields {
        year: i32::try_from(year).map_err(|_| form)?,
        month: u8::try_from(month).map_err(|_| form)?,
        day: u8::try_from(day).map_err(|_| form)?,
        hour: u8::try_from(hour).map_err(|_| form)?,
        minute: u8::try_from(minute).map_err(|_| form)?,
        second: u8::try_from(second).map_err(|_| form)?,
        nanos,
    })
}

/// The value of exactly `width` ASCII digits.
fn digits_value(text: &str, width: usize) -> Option<u32> {
    (text.len() == width && text.bytes().all(|b| b.is_ascii_digit()))
        .then(|| text.parse().ok())
        .flatten()
}

/// A decimal fraction (digits after the point) in nanoseconds, rounded to the nearest.
fn fraction_nanos(frac: &str) -> Option<i128> {
    if frac.is_empty() || !frac.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let mut nanos: i128 = 0;
    for (i, b) in frac.bytes().take(9).enumerate() {
        nanos += i128::from(b - b'0') * 10_i128.pow(8 - i as u32);
    }
    if frac.as_bytes().get(9).is_some_and(|&b| b >= b'5') {
        nanos += 1;
    }
    Some(nanos)
}

/// Month and day of a day of year (1-based), in the proleptic Gregorian calendar.
fn month_day_of_year(year: u32, doy: u32) -> Option<(u32, u32)> {
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let lengths = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    let mut rest = doy.checked_sub(1)?;
    for (month, len) in (1..).zip(lengths) {
        if rest < len {
            return Some((month, rest + 1));
        }
        rest -= len;
    }
    None
}

impl fmt::Display for Epoch {
    /// The UTC form with nanoseconds and the suffix: `2027-01-01T00:00:00.000000000 UTC`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} UTC", self.format_utc())
    }
}

impl fmt::Debug for Epoch {
    /// `Epoch(2027-01-01T00:00:37.000000000 TAI)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Epoch({} TAI)", self.format(TimeSystem::Tai, 9))
    }
}

impl FromStr for Epoch {
    type Err = Error;

    /// As [`Epoch::parse`]: the time-scale suffix is mandatory.
    fn from_str(s: &str) -> Result<Self> {
        Self::parse(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn utc(text: &str) -> Epoch {
        Epoch::parse_in(text, TimeSystem::Utc).unwrap()
    }

    #[test]
    fn unix_seconds_are_utc_calendar_seconds() {
        assert_eq!(
            Epoch::from_unix_seconds(1_483_228_800).unwrap(),
            utc("2017-01-01T00:00:00")
        );
        assert_eq!(
            Epoch::from_unix_seconds(1_798_761_599).unwrap(),
            utc("2026-12-31T23:59:59")
        );
        assert!(Epoch::from_unix_seconds(-86_400 * 365 * 10).is_err());
    }

    #[test]
    fn tai_minus_utc_follows_the_leap_second_table() {
        assert_eq!(utc("2027-01-01T00:00:00").tai_minus_utc_s(), 37.0);
        assert_eq!(utc("2016-07-01T12:00:00").tai_minus_utc_s(), 36.0);
        assert_eq!(utc("2016-12-31T23:59:59").tai_minus_utc_s(), 36.0);
        assert_eq!(utc("2016-12-31T23:59:60.5").tai_minus_utc_s(), 36.0);
        assert_eq!(utc("2017-01-01T00:00:00").tai_minus_utc_s(), 37.0);
        assert_eq!(utc("1972-01-01T00:00:00").tai_minus_utc_s(), 10.0);
    }

    #[test]
    fn missing_suffix_is_an_error() {
        let err = Epoch::parse("2027-01-01T00:00:00").unwrap_err();
        assert!(matches!(err, Error::Epoch { ref reason, .. } if reason.contains("suffix")));
        assert!(Epoch::parse("2027-01-01T00:00:00 UT1").is_err());
    }

    #[test]
    fn suffixes_give_the_scale_offsets() {
        let u = Epoch::parse("2027-01-01T00:00:00 UTC").unwrap();
        let tai = Epoch::parse("2027-01-01T00:00:37 TAI").unwrap();
        let tt = Epoch::parse("2027-01-01T00:01:09.184 TT").unwrap();
        let gps = Epoch::parse("2027-01-01T00:00:18 GPST").unwrap();
        assert_eq!(u, tai);
        assert_eq!(u, tt);
        assert_eq!(u, gps);
        let tdb = Epoch::parse("2027-01-01T00:01:09.184 TDB").unwrap();
        assert!(tdb.seconds_since(u).abs() < 2e-3, "TDB - TT is below 2 ms");
    }

    #[test]
    fn day_of_year_form() {
        assert_eq!(utc("2027-032T12:00:00"), utc("2027-02-01T12:00:00"));
        assert_eq!(utc("2024-366T00:00:00.250"), utc("2024-12-31T00:00:00.25"));
        assert!(Epoch::parse_in("2027-366T00:00:00", TimeSystem::Utc).is_err());
        assert!(Epoch::parse_in("2027-000T00:00:00", TimeSystem::Utc).is_err());
    }

    #[test]
    fn bad_dates_are_rejected() {
        for text in [
            "2027-02-30T00:00:00",
            "2027-13-01T00:00:00",
            "2027-01-01 00:00:00",
            "2027-01-01T24:00:00",
            "27-01-01T00:00:00",
            "2027-01-01T00:00:00.",
            "2027-01-01T00:00:0x",
        ] {
            assert!(Epoch::parse_in(text, TimeSystem::Utc).is_err(), "{text}");
        }
    }

    #[test]
    fn hifitime_utc_subtraction_across_a_leap_second_is_wrong() {
        // The behaviour this module works around; if hifitime fixes it this test tells us.
        let a = hifitime::Epoch::from_gregorian_utc_hms(2016, 12, 31, 23, 59, 59);
        let b = hifitime::Epoch::from_gregorian_utc_hms(2017, 1, 1, 0, 0, 0);
        assert_eq!((b - a).to_seconds(), 1.0);
        let leap = hifitime::Epoch::from_gregorian_utc(2016, 12, 31, 23, 59, 60, 0);
        assert_eq!(leap, a, "hifitime collapses 23:59:60 onto 23:59:59");
    }

    #[test]
    fn elapsed_seconds_count_the_leap_second() {
        let a = utc("2016-12-31T23:59:59");
        let b = utc("2017-01-01T00:00:00");
        assert_eq!(b.seconds_since(a), 2.0);
        assert_eq!(a.add_seconds(2.0).unwrap(), b);
        assert_eq!(
            a.add_seconds(2.0).unwrap().format_utc(),
            "2017-01-01T00:00:00.000000000"
        );
        assert_eq!(
            a.add_seconds(1.0).unwrap().format(TimeSystem::Utc, 3),
            "2016-12-31T23:59:60.000"
        );
    }

    #[test]
    fn leap_second_parses_and_formats() {
        let leap = Epoch::parse("2016-12-31T23:59:60 UTC").unwrap();
        let before = utc("2016-12-31T23:59:59");
        assert_eq!(leap.seconds_since(before), 1.0);
        assert_eq!(utc("2017-01-01T00:00:00").seconds_since(leap), 1.0);
        let inside = utc("2016-12-31T23:59:60.5");
        assert_eq!(inside.seconds_since(before), 1.5);
        assert_eq!(inside.format(TimeSystem::Utc, 3), "2016-12-31T23:59:60.500");
        assert_eq!(
            before.add_seconds(0.5).unwrap().format(TimeSystem::Utc, 3),
            "2016-12-31T23:59:59.500"
        );
        assert_eq!(inside.format(TimeSystem::Tai, 1), "2017-01-01T00:00:36.5");
        // The 2015-06-30 leap second, in day-of-year form.
        assert!(Epoch::parse_in("2015-181T23:59:60.999", TimeSystem::Utc).is_ok());
    }

    #[test]
    fn second_60_is_rejected_without_a_leap_second() {
        for text in [
            "2015-12-31T23:59:60",
            "2027-01-01T23:59:60",
            "2016-12-31T23:58:60",
        ] {
            let err = Epoch::parse_in(text, TimeSystem::Utc).unwrap_err();
            assert!(matches!(err, Error::Epoch { .. }), "{text}");
        }
        assert!(Epoch::parse_in("2016-12-31T23:59:60", TimeSystem::Tai).is_err());
    }

    #[test]
    fn extreme_durations_do_not_panic() {
        let e = utc("2027-01-01T00:00:00");
        for dt in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
            assert!(matches!(e.add_seconds(dt), Err(Error::Duration { .. })));
        }
        for dt in [1e300, -1e300, 1e12] {
            let later = e.add_seconds(dt).unwrap();
            let _ = later.format_utc();
            let _ = later.format(TimeSystem::Tdb, 3);
            let _ = later.seconds_since(e);
        }
        assert_eq!(e.add_seconds(1e-9).unwrap().seconds_since(e), 1e-9);
    }

    #[test]
    fn formatting_rounds_and_round_trips() {
        let e = utc("2027-01-01T00:00:00.123456789");
        assert_eq!(e.format(TimeSystem::Utc, 3), "2027-01-01T00:00:00.123");
        assert_eq!(e.format(TimeSystem::Utc, 0), "2027-01-01T00:00:00");
        assert_eq!(
            utc("2027-01-01T23:59:59.9996").format(TimeSystem::Utc, 3),
            "2027-01-02T00:00:00.000"
        );
        assert_eq!(utc(&e.format_utc()), e);
        assert_eq!(e.to_string().parse::<Epoch>().unwrap(), e);
        assert_eq!(utc("2027-01-01T00:00:00Z"), utc("2027-01-01T00:00:00"));
        assert_eq!(Epoch::from_hifitime(e.to_hifitime()), e);
        assert_eq!(format!("{e:?}"), "Epoch(2027-01-01T00:00:37.123456789 TAI)");
    }
}
