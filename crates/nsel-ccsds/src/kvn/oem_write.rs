//! The OEM writer: KVN, version 3.0 (CCSDS 502.0-B-3 sections 5 and 7), one `META_START` ...
//! `META_STOP` block per segment, keys in the order of Table 5-3, data lines in km and km/s.

use super::format::{comment, epoch_utc, line, number};
use super::opm_write::{check_comment, check_text};
use crate::error::{Error, Result};
use crate::oem::{OemOut, OemSegmentOut};
use std::fmt::Write;

fn invalid(field: impl Into<String>, problem: impl Into<String>) -> Error {
    Error::Write {
        message: "OEM",
        field: field.into(),
        problem: problem.into(),
    }
}

fn validate(oem: &OemOut) -> Result<()> {
    check_text("object_name", &oem.object_name, "OEM")?;
    check_text("object_id", &oem.object_id, "OEM")?;
    for (i, text) in oem.comments.iter().enumerate() {
        check_comment(&format!("comments[{i}]"), text, "OEM")?;
    }
    if oem.segments.is_empty() {
        return Err(invalid("segments", "an OEM needs at least one segment"));
    }
    let mut previous_stop = None;
    for (s, segment) in oem.segments.iter().enumerate() {
        for (i, text) in segment.comments.iter().enumerate() {
            check_comment(&format!("segments[{s}].comments[{i}]"), text, "OEM")?;
        }
        let (Some(first), Some(last)) = (segment.states.first(), segment.states.last()) else {
            return Err(invalid(
                format!("segments[{s}].states"),
                "a segment needs a state",
            ));
        };
        if previous_stop.is_some_and(|stop| first.epoch < stop) {
            return Err(invalid(
                format!("segments[{s}].states[0].epoch"),
                "segments must not overlap in time",
            ));
        }
        previous_stop = Some(last.epoch);
        for (i, state) in segment.states.iter().enumerate() {
            let field = format!("segments[{s}].states[{i}]");
            let finite = state
                .r_m
                .iter()
                .chain(&state.v_m_s)
                .chain(state.a_m_s2.iter().flatten())
                .all(|x| x.is_finite());
            if !finite {
                return Err(invalid(field, "must be finite"));
            }
            if i > 0 && state.epoch <= segment.states[i - 1].epoch {
                return Err(invalid(field, "epochs must increase within a segment"));
            }
        }
    }
    Ok(())
}

fn segment(out: &mut String, oem: &OemOut, segment: &OemSegmentOut) {
    let (Some(first), Some(last)) = (segment.states.first(), segment.states.last()) else {
        return;
    };
    out.push_str("\nMETA_START\n");
    line(out, "OBJECT_NAME", oem.object_name.trim(), None);
    line(out, "OBJECT_ID", oem.object_id.trim(), None);
    line(out, "CENTER_NAME", "EARTH", None);
    line(out, "REF_FRAME", "EME2000", None);
    line(out, "TIME_SYSTEM", "UTC", None);
    line(out, "START_TIME", &epoch_utc(first.epoch), None);
    line(out, "USEABLE_START_TIME", &epoch_utc(first.epoch), None);
    line(out, "USEABLE_STOP_TIME", &epoch_utc(last.epoch), None);
    line(out, "STOP_TIME", &epoch_utc(last.epoch), None);
    line(
        out,
        "INTERPOLATION",
        oem.interpolation.method.ccsds_name(),
        None,
    );
    line(
        out,
        "INTERPOLATION_DEGREE",
        &oem.interpolation.degree.to_string(),
        None,
    );
    out.push_str("META_STOP\n\n");
    for text in &segment.comments {
        comment(out, text);
    }
    for state in &segment.states {
        out.push_str(&epoch_utc(state.epoch));
        let values = state
            .r_m
            .iter()
            .chain(&state.v_m_s)
            .chain(state.a_m_s2.iter().flatten());
        for x in values {
            let _ = write!(out, " {}", number(x / 1e3));
        }
        out.push('\n');
    }
}

/// Writes the OEM as KVN, version 3.0: header (`ORIGINATOR = nsel`), then per segment the metadata
/// (`EARTH`, `EME2000`, `UTC`, start, useable and stop times from the first and last state, the
/// interpolation) and the lines `epoch x y z vx vy vz` in km and km/s (CCSDS 502.0-B-3 Table 5-3
/// and section 5.2.4).
///
/// # Errors
/// [`Error::Write`] naming the field: no segment, an empty segment, epochs not increasing within a
/// segment, overlapping segments, non-finite values, empty or multi-line names.
pub fn write_oem(oem: &OemOut) -> Result<String> {
    validate(oem)?;
    let mut out = String::new();
    line(&mut out, "CCSDS_OEM_VERS", "3.0", None);
    for text in &oem.comments {
        comment(&mut out, text);
    }
    line(
        &mut out,
        "CREATION_DATE",
        &epoch_utc(oem.creation_date),
        None,
    );
    line(&mut out, "ORIGINATOR", "nsel", None);
    for s in &oem.segments {
        segment(&mut out, oem, s);
    }
    Ok(out)
}
