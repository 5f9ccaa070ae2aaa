//! The one error type of nsel-ccsds.

use std::path::PathBuf;

/// Result alias used throughout nsel-ccsds.
pub type Result<T> = core::result::Result<T, Error>;

/// What is wrong with one keyword of a message (the `problem` of [`Error::Message`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Problem {
    /// A mandatory keyword is absent. The line is where its block starts (or the last line).
    #[error("mandatory keyword is missing")]
    Missing,
    /// The value is not a number (or not finite).
    #[error("`{text}` is not a finite number")]
    BadNumber {
        /// The value as written.
        text: String,
    },
    /// The value is not a valid epoch.
    #[error("`{text}` is not a valid epoch: {reason}")]
    BadDate {
        /// The value as written.
        text: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A reference frame nsel does not support (only EME2000, GCRF and ICRF are).
    #[error("unsupported reference frame `{frame}` (nsel accepts EME2000, GCRF, ICRF)")]
    UnsupportedFrame {
        /// The frame as written.
        frame: String,
    },
    /// A value outside the keyword's domain (unknown time system, centre, ...).
    #[error("unsupported value `{text}`: {reason}")]
    BadValue {
        /// The value as written.
        text: String,
        /// What is accepted.
        reason: String,
    },
    /// A unit in brackets that is not the standard's unit for the keyword.
    #[error("unit `[{found}]` where the standard asks for `[{expected}]`")]
    BadUnit {
        /// The unit as written.
        found: String,
        /// The standard's unit.
        expected: String,
    },
    /// A keyword this message type does not define.
    #[error("unknown keyword")]
    UnknownKeyword,
    /// A keyword given twice where the standard allows it once.
    #[error("keyword given twice")]
    Duplicate,
    /// A line or element that is not of the encoding's form.
    #[error("syntax error: {reason}")]
    Syntax {
        /// What was expected.
        reason: String,
    },
}

/// Every error of nsel-ccsds.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A message (OPM or OEM, KVN or XML) is rejected at one keyword.
    #[error("{}line {line}: {keyword}: {problem}", source_prefix(.source_name))]
    Message {
        /// The file or source the text came from, when known.
        source_name: Option<String>,
        /// The 1-based line number.
        line: usize,
        /// The keyword (or XML element) at fault.
        keyword: String,
        /// What is wrong.
        problem: Problem,
    },
    /// An epoch string outside a message (a scenario's `epoch`) is invalid.
    #[error("`{text}` is not a valid epoch: {reason}")]
    Epoch {
        /// The text as given.
        text: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A duration that is not a finite number of seconds.
    #[error("a duration of {seconds} s is not finite")]
    Duration {
        /// The duration given.
        seconds: f64,
    },
    /// A reference frame other than EME2000, GCRF or ICRF.
    #[error("unsupported reference frame `{frame}` (nsel accepts EME2000, GCRF, ICRF)")]
    UnsupportedFrame {
        /// The frame as given.
        frame: String,
    },
    /// A message to be written would break the standard.
    #[error("cannot write the {message}: {field}: {problem}")]
    Write {
        /// `OPM` or `OEM`.
        message: &'static str,
        /// The field at fault (`mass_kg`, `maneuvers[2].delta_mass_kg`, ...).
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// A file cannot be read.
    #[error("{}: cannot read the file: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
        /// Whether the file is missing (as opposed to unreadable).
        not_found: bool,
    },
    /// A file is larger than the readers accept.
    #[error("{}: larger than the {limit_bytes}-byte limit", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit in bytes.
        limit_bytes: u64,
    },
}

fn source_prefix(source_name: &Option<String>) -> String {
    source_name
        .as_ref()
        .map(|s| format!("{s}: "))
        .unwrap_or_default()
}

impl Error {
    /// Whether the error is a missing or unreadable file (as opposed to bad content).
    pub fn is_io(&self) -> bool {
        matches!(self, Self::Io { .. })
    }
}
