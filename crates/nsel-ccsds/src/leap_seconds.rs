//! The UTC leap-second table, TAI - UTC since 1972, and the conversions that use it.
//!
//! Source: IERS Bulletin C and its history file `Leap_Second.dat` (IERS Earth Orientation Centre,
//! Paris Observatory). The last leap second was inserted at the end of 2016-12-31; none has been
//! announced since as of this table. Add a row when a new Bulletin C announces one.
//!
//! hifitime 4.3 carries the same table, but its TAI -> UTC split of an instant is off by one
//! second in the ~36 s before a leap second (TAI 2017-01-01T00:00:35.5 is shown as UTC
//! 23:59:58.5, not 23:59:59.5), and it has no 23:59:60. So UTC is converted here, and hifitime is
//! used only for the TAI calendar, which has no leaps.

use hifitime::{Duration, Epoch as HEpoch, TimeScale, Unit};

/// (year, month, TAI - UTC in s) from the first day of that month, 00:00:00 UTC.
const TABLE: [(i32, u8, i64); 28] = [
    (1972, 1, 10),
    (1972, 7, 11),
    (1973, 1, 12),
    (1974, 1, 13),
    (1975, 1, 14),
    (1976, 1, 15),
    (1977, 1, 16),
    (1978, 1, 17),
    (1979, 1, 18),
    (1980, 1, 19),
    (1981, 7, 20),
    (1982, 7, 21),
    (1983, 7, 22),
    (1985, 7, 23),
    (1988, 1, 24),
    (1990, 1, 25),
    (1991, 1, 26),
    (1992, 7, 27),
    (1993, 7, 28),
    (1994, 7, 29),
    (1996, 1, 30),
    (1997, 7, 31),
    (1999, 1, 32),
    (2006, 1, 33),
    (2009, 1, 34),
    (2012, 7, 35),
    (2015, 7, 36),
    (2017, 1, 37),
];

/// The calendar label read as a TAI date (no leap second offsets applied).
fn label(year: i32, month: u8, day: u8) -> HEpoch {
    HEpoch::from_gregorian_at_midnight(year, month, day, TimeScale::TAI)
}

/// TAI - UTC (s) on the UTC day `year-month-day`, or `None` before 1972.
pub(crate) fn tai_minus_utc_on(year: i32, month: u8, day: u8) -> Option<i64> {
    let key = (year, month, day);
    TABLE
        .iter()
        .rev()
        .find(|(y, m, _)| (*y, *m, 1) <= key)
        .map(|&(_, _, n)| n)
}

/// Whether the UTC day `year-month-day` ends with a leap second (23:59:60 exists).
pub(crate) fn ends_with_leap_second(year: i32, month: u8, day: u8) -> bool {
    let next = label(year, month, day) + Unit::Day;
    let (ny, nm, nd, ..) = next.to_gregorian(TimeScale::TAI);
    nd == 1 && TABLE.iter().any(|&(y, m, _)| (y, m) == (ny, nm))
}

/// The TAI instant of a UTC label (`second` may be 60 on a leap day; the caller checks that).
pub(crate) fn utc_to_tai(
    (year, month, day): (i32, u8, u8),
    (hour, minute, second): (u8, u8, u8),
    nanos: i128,
) -> Option<HEpoch> {
    let n = tai_minus_utc_on(year, month, day)?;
    let seconds = i128::from(hour) * 3600 + i128::from(minute) * 60 + i128::from(second);
    let offset_ns = (seconds + i128::from(n)) * 1_000_000_000 + nanos;
    Some(label(year, month, day) + Duration::from_total_nanoseconds(offset_ns))
}

/// TAI - UTC (s) in force at the TAI instant `tai` (inside a leap second, the value before it);
/// `None` before 1972.
pub(crate) fn tai_minus_utc_at(tai: HEpoch) -> Option<i64> {
    TABLE
        .iter()
        .map(|&(y, m, n)| (label(y, m, 1) + n * Unit::Second, n))
        .take_while(|(start, _)| *start <= tai)
        .last()
        .map(|(_, n)| n)
}

/// The UTC label of a TAI instant: (year, month, day, hour, minute, second, nanosecond), with
/// second 60 inside a leap second. `None` before 1972.
pub(crate) fn tai_to_utc(tai: HEpoch) -> Option<(i32, u8, u8, u8, u8, u8, u32)> {
    let starts = TABLE
        .iter()
        .map(|&(y, m, n)| (label(y, m, 1) + n * Unit::Second, n));
    let mut current = None;
    let mut next_start = None;
    for (start, n) in starts {
        if start <= tai {
            current = Some(n);
        } else {
            next_start = Some(start);
            break;
        }
    }
    let n = current?;
    let in_leap = next_start.is_some_and(|start| tai >= start - Unit::Second);
    let shown = tai - (n + i64::from(in_leap)) * Unit::Second;
    let (y, mo, d, h, mi, s, ns) = shown.to_gregorian(TimeScale::TAI);
    Some((y, mo, d, h, mi, if in_leap { 60 } else { s }, ns))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_agrees_with_hifitime_at_each_step() {
        for &(y, m, n) in &TABLE {
            let theirs =
                HEpoch::from_gregorian_utc_at_midnight(y, m, 1).to_time_scale(TimeScale::TAI);
            let ours = utc_to_tai((y, m, 1), (0, 0, 0), 0).unwrap();
            assert_eq!(ours, theirs, "{y}-{m:02}");
            assert_eq!(tai_minus_utc_on(y, m, 1), Some(n));
        }
    }

    #[test]
    fn leap_days() {
        assert!(ends_with_leap_second(2016, 12, 31));
        assert!(ends_with_leap_second(2015, 6, 30));
        assert!(!ends_with_leap_second(2015, 12, 31));
        assert!(!ends_with_leap_second(2016, 12, 30));
        assert_eq!(tai_minus_utc_on(1971, 12, 31), None);
    }

    #[test]
    fn hifitime_splits_utc_wrongly_before_a_leap_second() {
        // The behaviour worked around here; if hifitime fixes it, this test says so.
        let tai = utc_to_tai((2016, 12, 31), (23, 59, 59), 500_000_000).unwrap();
        assert_eq!(
            tai.to_gregorian(TimeScale::UTC),
            (2016, 12, 31, 23, 59, 58, 500_000_000)
        );
        assert_eq!(
            tai_to_utc(tai),
            Some((2016, 12, 31, 23, 59, 59, 500_000_000))
        );
    }
}
