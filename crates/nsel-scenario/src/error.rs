use std::fmt;
use std::path::PathBuf;

/// What is wrong with a scenario. Every variant names the file (or `<string>`), and where it
/// applies the key and the problem.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file does not exist or cannot be read.
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
        /// Whether the file is missing (as opposed to unreadable).
        not_found: bool,
    },
    /// The text is not valid TOML / JSON, or a key is unknown or of the wrong type.
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the key and the position).
        message: String,
    },
    /// A required key is absent, or keys that exclude each other are both given.
    Key {
        /// The file.
        path: PathBuf,
        /// The key, as `table.key`.
        key: String,
        /// The problem.
        problem: String,
    },
    /// An output that needs scenario keys the scenario does not have (a usage problem: the CLI's
    /// exit code 2).
    Needs {
        /// What was asked for ("an OPM", ...).
        output: &'static str,
        /// The keys it needs, as `table.key`.
        keys: String,
        /// How to add them.
        hint: String,
    },
    /// A call argument outside its range (`duration_s`, `step_s` of a propagation): a usage
    /// problem, the CLI's exit code 2.
    Argument {
        /// The argument.
        name: &'static str,
        /// The problem.
        problem: String,
    },
    /// The perturbed propagation failed (nsel-sim).
    Sim(nsel_sim::Error),
    /// A CCSDS message could not be written (a value the standard does not allow).
    Message(nsel_ccsds::Error),
    /// The planner or the element conversions failed.
    Core(nsel_core::Error),
    /// A value outside the domain (negative a, e >= 1, a spacing that does not divide 360 deg ...).
    Value {
        /// The file.
        path: PathBuf,
        /// The key, as `table.key`.
        key: String,
        /// The problem.
        problem: String,
    },
}

impl ScenarioError {
    /// Whether the error is a missing or unreadable file (the CLI's exit code 66).
    pub fn is_missing_file(&self) -> bool {
        matches!(self, Self::Io { .. })
    }

    /// Whether the error is a missing key for an output or an argument out of range (the CLI's
    /// exit code 2, usage).
    pub fn is_usage(&self) -> bool {
        matches!(self, Self::Needs { .. } | Self::Argument { .. })
    }
}

impl From<nsel_ccsds::Error> for ScenarioError {
    fn from(e: nsel_ccsds::Error) -> Self {
        Self::Message(e)
    }
}

impl From<nsel_sim::Error> for ScenarioError {
    fn from(e: nsel_sim::Error) -> Self {
        Self::Sim(e)
    }
}

impl From<nsel_core::Error> for ScenarioError {
    fn from(e: nsel_core::Error) -> Self {
        Self::Core(e)
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, message, .. } => {
                write!(f, "{}: cannot read the file: {message}", path.display())
            }
            Self::Syntax { path, message } => {
                // Parser messages span lines; keep the report on one line.
                let one_line = message.split_whitespace().collect::<Vec<_>>().join(" ");
                write!(f, "{}: {one_line}", path.display())
            }
            Self::Key { path, key, problem } | Self::Value { path, key, problem } => {
                write!(f, "{}: {key}: {problem}", path.display())
            }
            Self::Needs { output, keys, hint } => {
                write!(f, "{output} needs {keys}: {hint}")
            }
            Self::Argument { name, problem } => write!(f, "{name}: {problem}"),
            Self::Sim(e) => write!(f, "propagation: {e}"),
            Self::Message(e) => write!(f, "{e}"),
            Self::Core(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Message(e) => Some(e),
            Self::Core(e) => Some(e),
            Self::Sim(e) => Some(e),
            _ => None,
        }
    }
}
