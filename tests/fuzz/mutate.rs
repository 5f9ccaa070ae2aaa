//! Structure-aware mutation of valid text messages (scenarios, OPM, OEM): line edits and values
//! swapped for hostile numbers, dates and strings. Random bytes almost never parse; mutations of a
//! valid file reach the validation behind the parser.

use crate::bytes::Bytes;

/// Hostile value texts, in the syntax of both TOML and KVN where they differ only in quoting.
const VALUES: [&str; 24] = [
    "nan",
    "inf",
    "-inf",
    "1e999",
    "-1e999",
    "1e308",
    "5e-324",
    "0",
    "-0.0",
    "18446744073709551616",
    "9223372036854775807",
    "-9223372036854775808",
    "0x7fffffff",
    "1_000",
    "\"\"",
    "\"structured\"",
    "\"clarabel\"",
    "\"shooting\"",
    "[1.0, 2.0]",
    "2027-13-01T00:00:00",
    "2027-366T24:00:60.5",
    "9999-12-31T23:59:59.999999999999",
    "UTC",
    "TDB",
];

/// Lines worth inserting anywhere.
const LINES: [&str; 14] = [
    "[plan]",
    "[change]",
    "[target]",
    "[initial]",
    "revolutions = 2",
    "strategy = \"shooting\"",
    "solver = \"clarabel\"",
    "min_radius_km = 0.0",
    "di_deg = 90.0",
    "META_START",
    "META_STOP",
    "COMMENT x",
    "MAN_EPOCH_IGNITION = 2027-01-01T00:00:00",
    "USER_DEFINED_X = 1",
];

/// Applies 1 to 8 edits chosen by `b` to `seed`.
pub fn mutate(seed: &str, b: &mut Bytes) -> String {
    let mut lines: Vec<String> = seed.lines().map(str::to_owned).collect();
    for _ in 0..=b.below(8) {
        if lines.is_empty() {
            lines.push(String::new());
        }
        let at = b.below(256) % lines.len();
        match b.below(7) {
            0 => lines[at] = with_value(&lines[at], &value(b)),
            1 => {
                lines.remove(at);
            }
            2 => {
                let copy = lines[at].clone();
                lines.insert(at, copy);
            }
            3 => lines.insert(at, LINES[b.below(LINES.len())].to_owned()),
            4 => {
                let cut = floor_char_boundary(&lines[at], b.below(64));
                lines[at].truncate(cut);
            }
            5 => {
                let other = b.below(256) % lines.len();
                lines.swap(at, other);
            }
            _ => {
                let c = char::from_u32(u32::from(b.byte()) | u32::from(b.byte()) << 8)
                    .unwrap_or('\u{fffd}');
                let pos = floor_char_boundary(&lines[at], b.below(64));
                lines[at].insert(pos, c);
            }
        }
    }
    lines.join("\n")
}

/// A hostile value, or a number drawn from the fuzzer bytes in one of Rust's float formats.
fn value(b: &mut Bytes) -> String {
    match b.below(4) {
        0 => VALUES[b.below(VALUES.len())].to_owned(),
        1 => format!("{:e}", b.any_float()),
        2 => format!("{:?}", b.any_float()),
        _ => format!("{}", b.u64() as i64),
    }
}

/// The line with the text after its `=` (or its whole text, when it has none) replaced.
fn with_value(line: &str, value: &str) -> String {
    match line.split_once('=') {
        Some((key, _)) => format!("{key}= {value}"),
        None => value.to_owned(),
    }
}

/// The largest char boundary of `s` at or below `i`.
fn floor_char_boundary(s: &str, i: usize) -> usize {
    (0..=i.min(s.len()))
        .rev()
        .find(|&k| s.is_char_boundary(k))
        .unwrap_or(0)
}
