//! The Keyword = Value Notation of CCSDS 502.0-B-3 section 7: lines to items, and the writers.

mod format;
pub(crate) mod oem_read;
pub(crate) mod oem_write;
pub(crate) mod opm_write;

use crate::error::{Problem, Result};
use crate::items::{Item, Reporter, split_unit};

/// One non-blank KVN line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Line {
    /// `KEY = value [unit]` or `COMMENT text`.
    Item(Item),
    /// Anything else: a block marker (`META_START`) or an ephemeris data line.
    Bare {
        /// 1-based line number.
        line: usize,
        /// The trimmed text.
        text: String,
    },
}

/// Splits a KVN text into lines (section 7.4: blank lines ignored, `COMMENT` lines kept, keywords
/// upper case). Returns the lines and the number of the last line.
pub(crate) fn lex(text: &str, rep: Reporter<'_>) -> Result<(Vec<Line>, usize)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = Vec::new();
    let mut last = 1;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        last = line;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(rest) = trimmed.strip_prefix("COMMENT") {
            if rest.is_empty() || rest.starts_with(char::is_whitespace) {
                lines.push(Line::Item(Item {
                    line,
                    key: "COMMENT".to_string(),
                    value: rest.trim().to_string(),
                    unit: None,
                }));
                continue;
            }
        }
        match trimmed.split_once('=') {
            Some((key, value)) => {
                let key = key.trim();
                let well_formed = !key.is_empty()
                    && key
                        .bytes()
                        .all(|b| b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_');
                if !well_formed {
                    return Err(rep.error(
                        line,
                        key,
                        Problem::Syntax {
                            reason: "a keyword is upper-case letters, digits and `_`".to_string(),
                        },
                    ));
                }
                let (value, unit) = split_unit(value);
                lines.push(Line::Item(Item {
                    line,
                    key: key.to_string(),
                    value,
                    unit,
                }));
            }
            None => lines.push(Line::Bare {
                line,
                text: trimmed.to_string(),
            }),
        }
    }
    Ok((lines, last))
}

/// The items of a message that has no bare lines (the OPM).
pub(crate) fn items_only(lines: Vec<Line>, rep: Reporter<'_>) -> Result<Vec<Item>> {
    lines
        .into_iter()
        .map(|line| match line {
            Line::Item(item) => Ok(item),
            Line::Bare { line, text } => Err(rep.error(
                line,
                text.split_whitespace().next().unwrap_or_default(),
                Problem::Syntax {
                    reason: "expected `KEYWORD = value` or `COMMENT text`".to_string(),
                },
            )),
        })
        .collect()
}
