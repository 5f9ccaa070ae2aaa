//! Keyword-value items, the common form of KVN lines and XML leaf elements, and the checked reading
//! of their values (numbers with units, epochs, frames). Every error names the line and keyword.

use crate::error::{Error, Problem};
use crate::frames::Frame;
use crate::time::{Epoch, TimeSystem};

/// One keyword with its value, as read from either encoding.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Item {
    /// 1-based line of the keyword.
    pub line: usize,
    /// The keyword (`X`, `MAN_DV_1`, `COMMENT`, `USER_DEFINED_NAME`, ...).
    pub key: String,
    /// The value, trimmed, without its unit.
    pub value: String,
    /// The unit in brackets (KVN) or the `units` attribute (XML), when given.
    pub unit: Option<String>,
}

/// Builds the errors of one source with its name.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Reporter<'a> {
    /// The file or source name, when known.
    pub source_name: Option<&'a str>,
}

impl Reporter<'_> {
    /// An error at `line`, keyword `keyword`.
    pub fn error(&self, line: usize, keyword: &str, problem: Problem) -> Error {
        Error::Message {
            source_name: self.source_name.map(str::to_string),
            line,
            keyword: keyword.to_string(),
            problem,
        }
    }

    /// The item's error.
    /// The message header (CCSDS 502.0-B-3 Tables 3-1 and 5-1) from its items: the version (1.0,
    /// 2.0 and 3.0 are read), CREATION_DATE (UTC), ORIGINATOR and the optional MESSAGE_ID.
    pub fn header(
        &self,
        version: &Item,
        creation_date: &Item,
        originator: &Item,
        message_id: Option<&Item>,
        comments: Vec<String>,
    ) -> Result<crate::opm::Header, Error> {
        if !["1.0", "2.0", "3.0"].contains(&version.value.as_str()) {
            return Err(self.at(
                version,
                Problem::BadValue {
                    text: version.value.clone(),
                    reason: "versions 1.0, 2.0 and 3.0 are read".to_string(),
                },
            ));
        }
        Ok(crate::opm::Header {
            version: version.value.clone(),
            creation_date: self.epoch(creation_date, TimeSystem::Utc)?,
            originator: self.text(originator)?,
            message_id: message_id.map(|i| i.value.clone()),
            comments,
        })
    }

    pub fn at(&self, item: &Item, problem: Problem) -> Error {
        self.error(item.line, &item.key, problem)
    }

    /// The value as a finite number, after checking the unit against the standard's (`expected`,
    /// or no check for `None`). Units compare case-insensitively, with `^` read as `**`.
    pub fn number(&self, item: &Item, expected: Option<&str>) -> Result<f64, Error> {
        if let (Some(found), Some(expected)) = (&item.unit, expected) {
            let normal = found.trim().to_ascii_lowercase().replace('^', "**");
            if normal != expected {
                return Err(self.at(
                    item,
                    Problem::BadUnit {
                        found: found.clone(),
                        expected: expected.to_string(),
                    },
                ));
            }
        }
        parse_number(&item.value).ok_or_else(|| {
            self.at(
                item,
                Problem::BadNumber {
                    text: item.value.clone(),
                },
            )
        })
    }

    /// As [`Reporter::number`], converted to SI by `factor` (1e3 for km): a value whose SI form
    /// overflows (`X = 1e308` km) is out of range.
    pub fn si_number(
        &self,
        item: &Item,
        expected: Option<&str>,
        factor: f64,
    ) -> Result<f64, Error> {
        let x = self.number(item, expected)? * factor;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.at(item, overflow(&item.value)))
        }
    }

    /// The value as an epoch in `system`.
    pub fn epoch(&self, item: &Item, system: TimeSystem) -> Result<Epoch, Error> {
        Epoch::parse_in(&item.value, system).map_err(|e| {
            let reason = match e {
                Error::Epoch { reason, .. } => reason,
                other => other.to_string(),
            };
            self.at(
                item,
                Problem::BadDate {
                    text: item.value.clone(),
                    reason,
                },
            )
        })
    }

    /// The value as an inertial frame.
    pub fn frame(&self, item: &Item) -> Result<Frame, Error> {
        Frame::from_ccsds_name(&item.value).map_err(|_| {
            self.at(
                item,
                Problem::UnsupportedFrame {
                    frame: item.value.clone(),
                },
            )
        })
    }

    /// The value as a time system.
    pub fn time_system(&self, item: &Item) -> Result<TimeSystem, Error> {
        TimeSystem::from_name(&item.value).ok_or_else(|| {
            self.at(
                item,
                Problem::BadValue {
                    text: item.value.clone(),
                    reason: "nsel reads the time systems UTC, TAI, TT, TDB and GPS".to_string(),
                },
            )
        })
    }

    /// The value as a non-empty text; a trailing `[...]` the KVN lexer took for a unit is put back.
    pub fn text(&self, item: &Item) -> Result<String, Error> {
        if item.value.is_empty() {
            return Err(self.at(
                item,
                Problem::BadValue {
                    text: String::new(),
                    reason: "the value is empty".to_string(),
                },
            ));
        }
        Ok(match &item.unit {
            Some(unit) => format!("{} [{unit}]", item.value),
            None => item.value.clone(),
        })
    }
}

/// A finite decimal number in the forms of CCSDS 502.0-B-3 section 7.5.5 (`[+-]d.d[(e|E)[+-]d]`).
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let ok_chars = !text.is_empty()
        && text
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'))
        && text.bytes().any(|b| b.is_ascii_digit());
    if !ok_chars {
        return None;
    }
    text.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// The problem of a number too large to hold in SI units.
pub(crate) fn overflow(text: &str) -> Problem {
    Problem::BadValue {
        text: text.to_string(),
        reason: "too large: it overflows when converted to SI units".to_string(),
    }
}

/// Splits a trailing `[unit]` off a KVN value.
pub(crate) fn split_unit(value: &str) -> (String, Option<String>) {
    let value = value.trim();
    if let Some(body) = value.strip_suffix(']') {
        if let Some((number, unit)) = body.rsplit_once('[') {
            return (number.trim_end().to_string(), Some(unit.trim().to_string()));
        }
    }
    (value.to_string(), None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(parse_number("42164.137"), Some(42164.137));
        assert_eq!(parse_number("-1.5E-03"), Some(-1.5e-3));
        assert_eq!(parse_number("+7"), Some(7.0));
        for bad in [
            "", "inf", "NaN", "1.0.1", "1e999", "0x10", "1_0", "e", "-", "1,5",
        ] {
            assert_eq!(parse_number(bad), None, "{bad}");
        }
    }

    #[test]
    fn units() {
        assert_eq!(
            split_unit("1.0 [km]"),
            ("1.0".to_string(), Some("km".to_string()))
        );
        assert_eq!(split_unit(" 3 "), ("3".to_string(), None));
        let r = Reporter {
            source_name: Some("a.opm"),
        };
        let item = |unit: &str| Item {
            line: 4,
            key: "X".to_string(),
            value: "1.0".to_string(),
            unit: Some(unit.to_string()),
        };
        assert_eq!(r.number(&item("KM"), Some("km")).unwrap(), 1.0);
        assert_eq!(r.number(&item("m^2"), Some("m**2")).unwrap(), 1.0);
        let err = r.number(&item("m"), Some("km")).unwrap_err();
        assert_eq!(
            err.to_string(),
            "a.opm: line 4: X: unit `[m]` where the standard asks for `[km]`"
        );
    }
}
