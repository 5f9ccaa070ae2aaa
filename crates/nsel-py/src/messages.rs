//! CCSDS messages from Python: `read_opm` and the `Opm` it returns. A plan's own messages are
//! `Plan.to_opm()` and `Plan.to_oem()` (in `planning`).

use std::path::PathBuf;

use nsel_ccsds::{Opm, TimeSystem};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{matrix_out, vec_out};
use crate::errors::invalid_input;

/// An OPM as read by `read_opm`: the state in EME2000 (GCRF and ICRF rotated by the IERS frame
/// bias), its epoch, GM, spacecraft parameters and maneuver blocks, in SI units.
#[pyclass(frozen, module = "nsel", name = "Opm")]
pub(crate) struct PyOpm {
    opm: Opm,
}

#[pymethods]
impl PyOpm {
    /// The state's epoch, ISO 8601 in UTC to the nanosecond.
    #[getter]
    fn epoch(&self) -> String {
        self.opm.epoch.format(TimeSystem::Utc, 9)
    }

    /// The message's TIME_SYSTEM ("UTC", "TAI", "TT", "TDB" or "GPS").
    #[getter]
    fn time_system(&self) -> &'static str {
        self.opm.metadata.time_system.ccsds_name()
    }

    /// The message's REF_FRAME as read ("EME2000", "GCRF" or "ICRF"); `r` and `v` are EME2000.
    #[getter]
    fn frame(&self) -> &'static str {
        self.opm.metadata.frame.ccsds_name()
    }

    /// OBJECT_NAME.
    #[getter]
    fn object_name(&self) -> String {
        self.opm.metadata.object_name.clone()
    }

    /// OBJECT_ID.
    #[getter]
    fn object_id(&self) -> String {
        self.opm.metadata.object_id.clone()
    }

    /// Position in EME2000 [m], (3,).
    #[getter]
    fn r<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.opm.state_eme2000().0.to_vec())
    }

    /// Velocity in EME2000 [m/s], (3,).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.opm.state_eme2000().1.to_vec())
    }

    /// GM [m^3/s^2], or None when the message has none.
    #[getter]
    fn mu(&self) -> Option<f64> {
        self.opm.gm_m3_s2
    }

    /// MASS [kg], or None.
    #[getter]
    fn mass_kg(&self) -> Option<f64> {
        self.opm.spacecraft.as_ref().and_then(|s| s.mass_kg)
    }

    /// SOLAR_RAD_AREA [m^2], or None.
    #[getter]
    fn srp_area_m2(&self) -> Option<f64> {
        self.opm.spacecraft.as_ref().and_then(|s| s.srp_area_m2)
    }

    /// SOLAR_RAD_COEFF, or None.
    #[getter]
    fn srp_coeff(&self) -> Option<f64> {
        self.opm.spacecraft.as_ref().and_then(|s| s.srp_coeff)
    }

    /// Each maneuver's MAN_EPOCH_IGNITION, ISO 8601 UTC.
    #[getter]
    fn maneuver_epochs(&self) -> Vec<String> {
        let m = &self.opm.maneuvers;
        m.iter()
            .map(|m| m.epoch.format(TimeSystem::Utc, 9))
            .collect()
    }

    /// Each maneuver's MAN_REF_FRAME ("RTN", or an inertial frame's name).
    #[getter]
    fn maneuver_frames(&self) -> Vec<&'static str> {
        let m = &self.opm.maneuvers;
        m.iter().map(|m| m.frame.ccsds_name()).collect()
    }

    /// Each maneuver's MAN_DV_1..3 in its own frame [m/s], (n, 3).
    #[getter]
    fn maneuver_dv<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let m = &self.opm.maneuvers;
        matrix_out(py, m.len(), 3, |i, j| m[i].dv_m_s[j])
    }

    /// Each maneuver's MAN_DURATION [s], (n,).
    #[getter]
    fn maneuver_duration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(
            py,
            self.opm.maneuvers.iter().map(|m| m.duration_s).collect(),
        )
    }

    /// Each maneuver's MAN_DELTA_MASS [kg] (negative), None where the block has none.
    #[getter]
    fn maneuver_delta_mass(&self) -> Vec<Option<f64>> {
        self.opm.maneuvers.iter().map(|m| m.delta_mass_kg).collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Opm(object_name={:?}, epoch='{}', frame='{}', maneuvers={})",
            self.opm.metadata.object_name,
            self.epoch(),
            self.frame(),
            self.opm.maneuvers.len()
        )
    }
}

/// Reads a CCSDS OPM (502.0-B-3), KVN or XML (told apart by content), of at most 16 MiB.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
///
/// Returns
/// -------
/// Opm
///
/// Raises
/// ------
/// FileNotFoundError, OSError
///     The file is missing or unreadable.
/// InvalidInputError
///     A missing mandatory keyword, a bad number or date, an unsupported frame: the message names
///     the file, the line and the keyword.
#[pyfunction]
pub(crate) fn read_opm(py: Python<'_>, path: PathBuf) -> PyResult<PyOpm> {
    match py.detach(|| nsel_ccsds::read_opm_file(&path)) {
        Ok(opm) => Ok(PyOpm { opm }),
        Err(nsel_ccsds::Error::Io {
            message,
            not_found: true,
            ..
        }) => Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
            "{}: {message}",
            path.display()
        ))),
        Err(e @ nsel_ccsds::Error::Io { .. }) => {
            Err(pyo3::exceptions::PyOSError::new_err(e.to_string()))
        }
        Err(e) => Err(invalid_input(e.to_string())),
    }
}
