//! Value formatting for the KVN writers: numbers that read back to the same f64, epochs in UTC
//! with milliseconds or better, aligned `KEY = value [unit]` lines.

use crate::time::Epoch;
use std::fmt::Write;

/// The shortest decimal that reads back to exactly `x` (CCSDS 502.0-B-3 section 7.5.5 forms):
/// fixed notation for 1e-4 <= |x| < 1e15, else `d.dddE+nn`.
pub(crate) fn number(x: f64) -> String {
    if x == 0.0 {
        return "0.0".to_string();
    }
    let magnitude = x.abs();
    if (1e-4..1e15).contains(&magnitude) {
        let fixed = format!("{x}");
        if fixed.contains('.') {
            fixed
        } else {
            fixed + ".0"
        }
    } else {
        let sci = format!("{x:e}");
        let (mantissa, exponent) = sci.split_once('e').unwrap_or((&sci, "0"));
        let exponent: i32 = exponent.parse().unwrap_or(0);
        let mantissa = if mantissa.contains('.') {
            mantissa.to_string()
        } else {
            format!("{mantissa}.0")
        };
        format!("{mantissa}E{exponent:+03}")
    }
}

/// The epoch in UTC without suffix, with at least milliseconds and as many more digits (up to
/// nanoseconds) as it needs: `2027-01-01T00:00:00.000`, `2027-01-01T00:00:00.123456789`.
pub(crate) fn epoch_utc(epoch: Epoch) -> String {
    let full = epoch.format_utc();
    let keep = full.trim_end_matches('0').len().max(full.len() - 6);
    full[..keep].to_string()
}

/// Appends `KEY = value` (and ` [unit]`), keys aligned.
pub(crate) fn line(out: &mut String, key: &str, value: &str, unit: Option<&str>) {
    let _ = write!(out, "{key:<20} = {value}");
    if let Some(unit) = unit {
        let _ = write!(out, " [{unit}]");
    }
    out.push('\n');
}

/// Appends a `COMMENT` line.
pub(crate) fn comment(out: &mut String, text: &str) {
    if text.is_empty() {
        out.push_str("COMMENT\n");
    } else {
        let _ = writeln!(out, "COMMENT {text}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::TimeSystem;

    #[test]
    fn numbers_read_back_exactly() {
        for x in [
            42164.137,
            -0.0012,
            1e-9,
            3.0746599e3,
            1.0 / 3.0,
            6.02e23,
            -7.0,
            1e-300,
        ] {
            let text = number(x);
            assert_eq!(text.parse::<f64>().unwrap(), x, "{text}");
            assert!(crate::items::parse_number(&text).is_some(), "{text}");
        }
        assert_eq!(number(1e-9), "1.0E-09");
        assert_eq!(number(-7.0), "-7.0");
        assert_eq!(number(0.0015), "0.0015");
    }

    #[test]
    fn epochs_keep_milliseconds_at_least() {
        let e = |t: &str| Epoch::parse_in(t, TimeSystem::Utc).unwrap();
        assert_eq!(
            epoch_utc(e("2027-01-01T00:00:00")),
            "2027-01-01T00:00:00.000"
        );
        assert_eq!(
            epoch_utc(e("2027-01-01T00:00:00.12345")),
            "2027-01-01T00:00:00.12345"
        );
        assert_eq!(
            epoch_utc(e("2016-12-31T23:59:60.5")),
            "2016-12-31T23:59:60.500"
        );
    }
}
