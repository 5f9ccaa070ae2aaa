//! The OPM writer: KVN, version 3.0 (CCSDS 502.0-B-3 sections 3 and 7), keys in the standard's
//! order (Tables 3-1 to 3-3), EME2000, UTC, km and km/s.

use super::format::{comment, epoch_utc, line, number};
use crate::error::{Error, Result};
use crate::time::Epoch;

/// An impulsive burn to write as an OPM maneuver block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BurnOut {
    /// `MAN_EPOCH_IGNITION` (written in UTC).
    pub epoch: Epoch,
    /// `MAN_DELTA_MASS` (kg): negative, from the rocket equation ([`crate::burn_delta_mass_kg`]).
    pub delta_mass_kg: f64,
    /// `MAN_DV_1..3` (m/s, written in km/s) in the RTN frame of the pre-burn state
    /// ([`crate::rtn_basis`]).
    pub dv_rtn_m_s: [f64; 3],
}

/// What nsel writes as an OPM: a state in EME2000 (SI), spacecraft parameters and impulsive burns.
/// [`write_opm`] checks it against the standard, so a written message is always valid.
#[derive(Debug, Clone, PartialEq)]
pub struct OpmOut {
    /// `OBJECT_NAME`.
    pub object_name: String,
    /// `OBJECT_ID`.
    pub object_id: String,
    /// `CREATION_DATE` (the caller's, so that output is reproducible).
    pub creation_date: Epoch,
    /// `COMMENT` lines of the header (e.g. the burns left out).
    pub comments: Vec<String>,
    /// `EPOCH` of the state.
    pub epoch: Epoch,
    /// Position (m) in EME2000.
    pub r_m: [f64; 3],
    /// Velocity (m/s) in EME2000.
    pub v_m_s: [f64; 3],
    /// `MASS` (kg): required when there are maneuvers.
    pub mass_kg: Option<f64>,
    /// `SOLAR_RAD_AREA` (m^2), when known.
    pub srp_area_m2: Option<f64>,
    /// `SOLAR_RAD_COEFF`, when known.
    pub srp_coeff: Option<f64>,
    /// One maneuver block per burn.
    pub maneuvers: Vec<BurnOut>,
}

fn invalid(field: impl Into<String>, problem: impl Into<String>) -> Error {
    Error::Write {
        message: "OPM",
        field: field.into(),
        problem: problem.into(),
    }
}

/// A single-line text value: not empty, no line break.
pub(crate) fn check_text(field: &str, value: &str, message: &'static str) -> Result<()> {
    let problem = if value.trim().is_empty() {
        "must not be empty"
    } else if value.contains(['\n', '\r']) {
        "must be one line"
    } else {
        return Ok(());
    };
    Err(Error::Write {
        message,
        field: field.to_string(),
        problem: problem.to_string(),
    })
}

pub(crate) fn check_comment(field: &str, value: &str, message: &'static str) -> Result<()> {
    if value.contains(['\n', '\r']) {
        return Err(Error::Write {
            message,
            field: field.to_string(),
            problem: "must be one line".to_string(),
        });
    }
    Ok(())
}

fn check_finite(field: &str, values: &[f64]) -> Result<()> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(invalid(field, "must be finite"))
    }
}

fn validate(opm: &OpmOut) -> Result<()> {
    check_text("object_name", &opm.object_name, "OPM")?;
    check_text("object_id", &opm.object_id, "OPM")?;
    for (i, text) in opm.comments.iter().enumerate() {
        check_comment(&format!("comments[{i}]"), text, "OPM")?;
    }
    check_finite("r_m", &opm.r_m)?;
    check_finite("v_m_s", &opm.v_m_s)?;
    if let Some(mass) = opm.mass_kg {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(invalid("mass_kg", "must be positive and finite"));
        }
    }
    for (field, value) in [
        ("srp_area_m2", opm.srp_area_m2),
        ("srp_coeff", opm.srp_coeff),
    ] {
        if value.is_some_and(|x| !(x.is_finite() && x >= 0.0)) {
            return Err(invalid(field, "must be finite and not negative"));
        }
    }
    if opm.maneuvers.is_empty() {
        return Ok(());
    }
    let mass = opm.mass_kg.ok_or_else(|| {
        invalid(
            "mass_kg",
            "MASS is required when maneuvers are present (CCSDS 502.0-B-3 Table 3-3)",
        )
    })?;
    let mut remaining = mass;
    for (i, burn) in opm.maneuvers.iter().enumerate() {
        check_finite(&format!("maneuvers[{i}].dv_rtn_m_s"), &burn.dv_rtn_m_s)?;
        if !(burn.delta_mass_kg.is_finite() && burn.delta_mass_kg < 0.0) {
            return Err(invalid(
                format!("maneuvers[{i}].delta_mass_kg"),
                "MAN_DELTA_MASS must be negative and finite",
            ));
        }
        remaining += burn.delta_mass_kg;
        if remaining <= 0.0 {
            return Err(invalid(
                format!("maneuvers[{i}].delta_mass_kg"),
                "the burns use more than the spacecraft's mass",
            ));
        }
    }
    Ok(())
}

/// Writes the OPM as KVN, version 3.0: header (`ORIGINATOR = nsel`), metadata (`EARTH`, `EME2000`,
/// `UTC`), state vector (km, km/s), spacecraft parameters, and one maneuver block per burn with
/// `MAN_DURATION = 0` and `MAN_REF_FRAME = RTN` (CCSDS 502.0-B-3 Tables 3-1 to 3-3, in order).
///
/// # Errors
/// [`Error::Write`] naming the field: empty or multi-line names, non-finite numbers, maneuvers
/// without `mass_kg`, a `delta_mass_kg` that is not negative, or burns using more than the mass.
pub fn write_opm(opm: &OpmOut) -> Result<String> {
    validate(opm)?;
    let mut out = String::new();
    line(&mut out, "CCSDS_OPM_VERS", "3.0", None);
    for text in &opm.comments {
        comment(&mut out, text);
    }
    line(
        &mut out,
        "CREATION_DATE",
        &epoch_utc(opm.creation_date),
        None,
    );
    line(&mut out, "ORIGINATOR", "nsel", None);
    out.push('\n');
    line(&mut out, "OBJECT_NAME", opm.object_name.trim(), None);
    line(&mut out, "OBJECT_ID", opm.object_id.trim(), None);
    line(&mut out, "CENTER_NAME", "EARTH", None);
    line(&mut out, "REF_FRAME", "EME2000", None);
    line(&mut out, "TIME_SYSTEM", "UTC", None);
    out.push('\n');
    line(&mut out, "EPOCH", &epoch_utc(opm.epoch), None);
    for (key, x) in ["X", "Y", "Z"].iter().zip(opm.r_m) {
        line(&mut out, key, &number(x / 1e3), Some("km"));
    }
    for (key, v) in ["X_DOT", "Y_DOT", "Z_DOT"].iter().zip(opm.v_m_s) {
        line(&mut out, key, &number(v / 1e3), Some("km/s"));
    }
    let spacecraft = [
        ("MASS", opm.mass_kg, Some("kg")),
        ("SOLAR_RAD_AREA", opm.srp_area_m2, Some("m**2")),
        ("SOLAR_RAD_COEFF", opm.srp_coeff, None),
    ];
    if spacecraft.iter().any(|(_, value, _)| value.is_some()) {
        out.push('\n');
    }
    for (key, value, unit) in spacecraft {
        if let Some(value) = value {
            line(&mut out, key, &number(value), unit);
        }
    }
    for burn in &opm.maneuvers {
        out.push('\n');
        line(&mut out, "MAN_EPOCH_IGNITION", &epoch_utc(burn.epoch), None);
        line(&mut out, "MAN_DURATION", "0.0", Some("s"));
        line(
            &mut out,
            "MAN_DELTA_MASS",
            &number(burn.delta_mass_kg),
            Some("kg"),
        );
        line(&mut out, "MAN_REF_FRAME", "RTN", None);
        for (key, dv) in ["MAN_DV_1", "MAN_DV_2", "MAN_DV_3"]
            .iter()
            .zip(burn.dv_rtn_m_s)
        {
            line(&mut out, key, &number(dv / 1e3), Some("km/s"));
        }
    }
    Ok(out)
}
