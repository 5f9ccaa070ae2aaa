//! The Python exceptions of nsel and the mapping of the Rust errors onto them.
//!
//! `create_exception!` gives one base class only, and `InvalidInputError` must be both an
//! `NselError` and a `ValueError` (a missing scenario file both an `NselError` and a
//! `FileNotFoundError`), so the classes are made with `type(name, bases, namespace)` once per
//! interpreter and kept in a [`PyOnceLock`].

use nsel_core::Error;
use nsel_scenario::ScenarioError;
use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// The exception classes, created once.
pub(crate) struct Exceptions {
    nsel: Py<PyType>,
    invalid_input: Py<PyType>,
    scenario_file: Py<PyType>,
    scenario_read: Py<PyType>,
    scenario_not_found: Py<PyType>,
    infeasible: Py<PyType>,
    solver: Py<PyType>,
    shooting: Py<PyType>,
}

static EXCEPTIONS: PyOnceLock<Exceptions> = PyOnceLock::new();

fn new_class(
    py: Python<'_>,
    name: &str,
    bases: &[&Bound<'_, PyType>],
    doc: &str,
) -> PyResult<Py<PyType>> {
    let namespace = PyDict::new(py);
    // The public path: tracebacks read `nsel.InvalidInputError`, and pickle finds it there.
    namespace.set_item("__module__", "nsel")?;
    namespace.set_item("__doc__", doc)?;
    let class = py
        .get_type::<PyType>()
        .call1((name, PyTuple::new(py, bases)?, namespace))?;
    Ok(class.cast_into::<PyType>()?.unbind())
}

impl Exceptions {
    fn create(py: Python<'_>) -> PyResult<Self> {
        let nsel = new_class(
            py,
            "NselError",
            &[&py.get_type::<PyException>()],
            "Base class of every error raised by nsel.",
        )?;
        let nsel_b = nsel.bind(py);
        let invalid_input = new_class(
            py,
            "InvalidInputError",
            &[nsel_b, &py.get_type::<PyValueError>()],
            "An argument is invalid: not finite, outside the domain of the element sets (a <= 0, \
             e >= 1, i >= pi), of the wrong shape, a burn spacing that does not divide 360 deg, \
             zero revolutions, an unknown strategy, or bad scenario file content.",
        )?;
        let scenario_file = new_class(
            py,
            "ScenarioFileError",
            &[invalid_input.bind(py)],
            "A scenario file whose content is invalid: bad TOML/JSON, an unknown or missing key, \
             or a value out of range. Attributes: `path` (str) and `key` (str or None).",
        )?;
        let scenario_read = new_class(
            py,
            "ScenarioReadError",
            &[nsel_b, &py.get_type::<PyOSError>()],
            "A scenario file that cannot be read (other than a missing one); the message names it.",
        )?;
        let scenario_not_found = new_class(
            py,
            "ScenarioNotFoundError",
            &[
                scenario_read.bind(py),
                &py.get_type::<PyFileNotFoundError>(),
            ],
            "A scenario file that does not exist (also a FileNotFoundError, with errno and filename set).",
        )?;
        let infeasible = new_class(
            py,
            "InfeasibleError",
            &[nsel_b],
            "The element change cannot be produced by the burns (it is outside the range of the \
             control matrix B, or asks for an element the burns cannot move), or its execution \
             left the elliptic regime. Attributes `residual` (float, or None): relative distance \
             of the change from the reachable set; `elements` (list of str): the elements the \
             burns cannot move.",
        )?;
        let solver = new_class(
            py,
            "SolverError",
            &[nsel_b],
            "The conic solver stopped without solving the problem. Attribute `status` (str), e.g. \
             'max_iterations'.",
        )?;
        let shooting = new_class(
            py,
            "ShootingError",
            &[solver.bind(py)],
            "The one-orbit shooting iteration did not reach the target within its iteration cap. \
             Attributes: `status` ('not_converged'), `iterations` (int), `residual_a_m` (float, m) \
             and `residual_max` (float, the largest error left in xi, eta, zeta, psi).",
        )?;
        Ok(Self {
            nsel,
            invalid_input,
            scenario_file,
            scenario_read,
            scenario_not_found,
            infeasible,
            solver,
            shooting,
        })
    }

    fn get(py: Python<'_>) -> PyResult<&'static Self> {
        EXCEPTIONS.get_or_try_init(py, || Self::create(py))
    }
}

/// Adds the exception classes to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let ex = Exceptions::get(py)?;
    for (name, class) in [
        ("NselError", &ex.nsel),
        ("InvalidInputError", &ex.invalid_input),
        ("ScenarioFileError", &ex.scenario_file),
        ("ScenarioReadError", &ex.scenario_read),
        ("ScenarioNotFoundError", &ex.scenario_not_found),
        ("InfeasibleError", &ex.infeasible),
        ("SolverError", &ex.solver),
        ("ShootingError", &ex.shooting),
    ] {
        m.add(name, class.bind(py))?;
    }
    Ok(())
}

/// Instantiates `pick(classes)` with `message`, lets `attrs` set attributes on the instance, and
/// returns it as a `PyErr`. Any failure on the way is returned instead (it cannot happen short of
/// running out of memory).
fn raise(
    pick: impl FnOnce(&Exceptions) -> &Py<PyType>,
    message: String,
    attrs: impl FnOnce(&Bound<'_, PyAny>) -> PyResult<()>,
) -> PyErr {
    Python::attach(|py| {
        let build = || -> PyResult<PyErr> {
            let exc = pick(Exceptions::get(py)?).bind(py).call1((message,))?;
            attrs(&exc)?;
            Ok(PyErr::from_value(exc))
        };
        build().unwrap_or_else(|e| e)
    })
}

/// An `InvalidInputError` with `message`.
pub(crate) fn invalid_input(message: impl Into<String>) -> PyErr {
    raise(|ex| &ex.invalid_input, message.into(), |_| Ok(()))
}

/// The bindings' newtype around [`nsel_core::Error`] (the orphan rule forbids `From<Error> for
/// PyErr` here), with an optional context such as the argument and row it came from.
#[derive(Debug)]
pub(crate) struct CoreError {
    error: Error,
    context: Option<String>,
}

impl CoreError {
    /// Prefixes the message with `context` (e.g. `coe[3]`).
    pub(crate) fn context(self, context: impl Into<String>) -> Self {
        Self {
            context: Some(context.into()),
            ..self
        }
    }
}

impl From<Error> for CoreError {
    fn from(error: Error) -> Self {
        Self {
            error,
            context: None,
        }
    }
}

impl From<CoreError> for PyErr {
    fn from(e: CoreError) -> PyErr {
        let message = match &e.context {
            Some(c) => format!("{c}: {}", e.error),
            None => e.error.to_string(),
        };
        let error = e.error;
        raise(
            |ex| match &error {
                Error::Infeasible { .. }
                | Error::Unreachable { .. }
                | Error::Escaped { .. }
                | Error::Limited { .. } => &ex.infeasible,
                Error::Solver { .. } | Error::SolverSetup { .. } => &ex.solver,
                Error::ShootingNotConverged { .. } => &ex.shooting,
                Error::NonFinite { .. }
                | Error::OutOfDomain { .. }
                | Error::NonFiniteResult { .. }
                | Error::DegenerateState { .. }
                | Error::Singular { .. }
                | Error::Dimension { .. }
                | Error::BurnSpacing { .. }
                | Error::Revolutions { .. }
                | Error::TooManyBurns { .. }
                | Error::SubSurface { .. }
                | Error::UnknownName { .. }
                | Error::Unsupported { .. } => &ex.invalid_input,
                // A variant added to the core later: still an nsel error.
                _ => &ex.nsel,
            },
            message,
            |exc| match &error {
                Error::Infeasible { residual } => {
                    exc.setattr("residual", *residual)?;
                    exc.setattr("elements", Vec::<&str>::new())
                }
                Error::Solver { status } => exc.setattr("status", status.as_str()),
                Error::Unreachable { elements } => {
                    exc.setattr("residual", None::<f64>)?;
                    exc.setattr("elements", elements.names().collect::<Vec<_>>())
                }
                Error::Escaped { .. } => {
                    exc.setattr("residual", None::<f64>)?;
                    exc.setattr("elements", Vec::<&str>::new())
                }
                Error::Limited {
                    limit,
                    cap_m_s,
                    min_feasible_cap_m_s,
                    ..
                } => {
                    exc.setattr("residual", None::<f64>)?;
                    exc.setattr("elements", Vec::<&str>::new())?;
                    exc.setattr("limit", *limit)?;
                    exc.setattr("cap_m_s", *cap_m_s)?;
                    exc.setattr("min_feasible_cap_m_s", *min_feasible_cap_m_s)
                }
                Error::ShootingNotConverged {
                    iterations,
                    residual_a_m,
                    residual_max,
                    ..
                } => {
                    exc.setattr("status", "not_converged")?;
                    exc.setattr("iterations", *iterations)?;
                    exc.setattr("residual_a_m", *residual_a_m)?;
                    exc.setattr("residual_max", *residual_max)
                }
                _ => Ok(()),
            },
        )
    }
}

/// Extension for `nsel_core::Result`: `.py()?` converts the error through [`CoreError`].
pub(crate) trait CoreResultExt<T> {
    /// The result with the error mapped to its Python exception.
    fn py(self) -> PyResult<T>;
    /// As [`CoreResultExt::py`], with the message prefixed by `context`.
    fn py_context(self, context: &str) -> PyResult<T>;
}

impl<T> CoreResultExt<T> for nsel_core::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| CoreError::from(e).into())
    }
    fn py_context(self, context: &str) -> PyResult<T> {
        self.map_err(|e| CoreError::from(e).context(context).into())
    }
}

/// The Python exception of a scenario-file error: `ScenarioNotFoundError` (a
/// `FileNotFoundError`) for a missing file, `ScenarioReadError` (an `OSError`) for an unreadable
/// one, `ScenarioFileError` (an `InvalidInputError`) for bad content.
pub(crate) fn scenario_error(e: ScenarioError) -> PyErr {
    let message = e.to_string();
    match e {
        // As Python's own open(): "[Errno 2] No such file or directory: 'PATH'".
        ScenarioError::Io {
            path,
            not_found: true,
            ..
        } => Python::attach(|py| {
            let build = || -> PyResult<PyErr> {
                let errno = py.import("errno")?.getattr("ENOENT")?;
                let strerror = py.import("os")?.call_method1("strerror", (&errno,))?;
                let class = Exceptions::get(py)?.scenario_not_found.bind(py);
                let exc = class.call1((errno, strerror, path.display().to_string()))?;
                Ok(PyErr::from_value(exc))
            };
            build().unwrap_or_else(|e| e)
        }),
        // The message names the file and carries the operating system's reason.
        ScenarioError::Io { .. } => raise(|ex| &ex.scenario_read, message, |_| Ok(())),
        ScenarioError::Syntax { path, .. } => raise(
            |ex| &ex.scenario_file,
            message,
            |exc| {
                exc.setattr("path", path.display().to_string())?;
                exc.setattr("key", None::<String>)
            },
        ),
        ScenarioError::Key { path, key, .. } | ScenarioError::Value { path, key, .. } => raise(
            |ex| &ex.scenario_file,
            message,
            |exc| {
                exc.setattr("path", path.display().to_string())?;
                exc.setattr("key", key)
            },
        ),
        // A variant added later: still bad scenario content.
        _ => raise(
            |ex| &ex.scenario_file,
            message,
            |exc| {
                exc.setattr("path", None::<String>)?;
                exc.setattr("key", None::<String>)
            },
        ),
    }
}

/// The Python exception of a propagation error: `InvalidInputError` for arguments, missing
/// spacecraft keys, invalid model parameters and states that are no bound orbit; `NselError` for
/// an integration failure.
pub(crate) fn propagation_error(e: ScenarioError) -> PyErr {
    use nsel_scenario::SimError;
    match e {
        ScenarioError::Core(e) => CoreError::from(e).into(),
        ScenarioError::Sim(SimError::Core { source }) => CoreError::from(source).into(),
        ScenarioError::Sim(ref s)
            if !matches!(
                s,
                SimError::InvalidParameter { .. } | SimError::DegreeTooHigh { .. }
            ) =>
        {
            raise(|ex| &ex.nsel, e.to_string(), |_| Ok(()))
        }
        other => invalid_input(other.to_string()),
    }
}
