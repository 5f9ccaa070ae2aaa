//! Entry points of the readers: text or bytes to messages, the encoding told by content, and files
//! read with a size limit.

use crate::error::{Error, Problem, Result};
use crate::items::Reporter;
use crate::kvn;
use crate::oem::Oem;
use crate::opm::Opm;
use crate::opm_read::build_opm;
use crate::xml;
use std::io::Read;
use std::path::Path;

/// The largest file the readers accept: 16 MiB.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Parses an OPM in KVN or XML, told apart by content (XML starts with `<` after white space).
///
/// # Arguments
/// * `text`: the message.
/// * `source_name`: the file or source, named in errors.
///
/// # Errors
/// [`Error::Message`] naming the line and keyword: a missing mandatory keyword, a bad number,
/// date or unit, an unsupported frame, time system or centre, an unknown or repeated keyword.
pub fn parse_opm(text: &str, source_name: Option<&str>) -> Result<Opm> {
    let rep = Reporter { source_name };
    let body = text.trim_start_matches(['\u{feff}', ' ', '\t', '\r', '\n']);
    let (items, last_line) = if body.starts_with('<') {
        xml::opm_items(text, rep)?
    } else {
        let (lines, last_line) = kvn::lex(text, rep)?;
        (kvn::items_only(lines, rep)?, last_line)
    };
    build_opm(&items, rep, last_line)
}

/// Parses an OEM in KVN.
///
/// # Errors
/// As [`parse_opm`]; also ephemeris lines that are malformed, out of order or outside the
/// segment's `START_TIME` .. `STOP_TIME`.
pub fn parse_oem(text: &str, source_name: Option<&str>) -> Result<Oem> {
    kvn::oem_read::parse(text, Reporter { source_name })
}

/// The bytes as UTF-8 text, or an error at the line of the first invalid byte.
pub fn utf8_text<'a>(bytes: &'a [u8], source_name: Option<&str>) -> Result<&'a str> {
    std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        Reporter { source_name }.error(
            line,
            "encoding",
            Problem::Syntax {
                reason: "the text is not UTF-8".to_string(),
            },
        )
    })
}

/// Reads a file of at most [`MAX_FILE_BYTES`], reading no more than the limit.
///
/// # Errors
/// [`Error::Io`] when it cannot be read, [`Error::TooLarge`] when it is over the limit.
pub fn read_limited(path: &Path) -> Result<Vec<u8>> {
    let io_error = |e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
        not_found: e.kind() == std::io::ErrorKind::NotFound,
    };
    let file = std::fs::File::open(path).map_err(io_error)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io_error)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(Error::TooLarge {
            path: path.to_path_buf(),
            limit_bytes: MAX_FILE_BYTES,
        });
    }
    Ok(bytes)
}

/// Reads an OPM file (KVN or XML); errors name the file.
///
/// # Errors
/// As [`read_limited`], [`utf8_text`] and [`parse_opm`].
pub fn read_opm_file(path: impl AsRef<Path>) -> Result<Opm> {
    let path = path.as_ref();
    let bytes = read_limited(path)?;
    let name = path.display().to_string();
    parse_opm(utf8_text(&bytes, Some(&name))?, Some(&name))
}

/// Reads an OEM file (KVN); errors name the file.
///
/// # Errors
/// As [`read_limited`], [`utf8_text`] and [`parse_oem`].
pub fn read_oem_file(path: impl AsRef<Path>) -> Result<Oem> {
    let path = path.as_ref();
    let bytes = read_limited(path)?;
    let name = path.display().to_string();
    parse_oem(utf8_text(&bytes, Some(&name))?, Some(&name))
}
