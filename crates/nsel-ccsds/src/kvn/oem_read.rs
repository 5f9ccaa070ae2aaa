//! The OEM reader for KVN (CCSDS 502.0-B-3 section 5): header, then segments of
//! `META_START` ... `META_STOP` and ephemeris lines; covariance blocks are skipped.

use super::{Line, lex};
use crate::error::{Problem, Result};
use crate::items::{Item, Reporter, overflow, parse_number};
use crate::oem::{Interpolation, InterpolationMethod, Oem, OemMetadata, OemSegment, OemState};
use crate::time::{Epoch, TimeSystem};
use std::collections::HashMap;

const HEADER: [&str; 5] = [
    "CCSDS_OEM_VERS",
    "CREATION_DATE",
    "ORIGINATOR",
    "MESSAGE_ID",
    "CLASSIFICATION",
];
const METADATA: [&str; 12] = [
    "OBJECT_NAME",
    "OBJECT_ID",
    "CENTER_NAME",
    "REF_FRAME",
    "REF_FRAME_EPOCH",
    "TIME_SYSTEM",
    "START_TIME",
    "USEABLE_START_TIME",
    "USEABLE_STOP_TIME",
    "STOP_TIME",
    "INTERPOLATION",
    "INTERPOLATION_DEGREE",
];
/// The keyword named in errors about an ephemeris data line.
const DATA_LINE: &str = "ephemeris data line";

/// Keywords of one block, each once.
struct Block<'a> {
    map: HashMap<&'a str, &'a Item>,
    start_line: usize,
    rep: Reporter<'a>,
}

impl<'a> Block<'a> {
    fn new(start_line: usize, rep: Reporter<'a>) -> Self {
        Self {
            map: HashMap::new(),
            start_line,
            rep,
        }
    }

    fn insert(&mut self, item: &'a Item, allowed: &[&str]) -> Result<()> {
        if !allowed.contains(&item.key.as_str()) {
            return Err(self.rep.at(item, Problem::UnknownKeyword));
        }
        if self.map.insert(item.key.as_str(), item).is_some() {
            return Err(self.rep.at(item, Problem::Duplicate));
        }
        Ok(())
    }

    fn required(&self, key: &str) -> Result<&'a Item> {
        self.map
            .get(key)
            .copied()
            .ok_or_else(|| self.rep.error(self.start_line, key, Problem::Missing))
    }

    fn epoch(&self, key: &str, system: TimeSystem) -> Result<Option<Epoch>> {
        self.map
            .get(key)
            .map(|item| self.rep.epoch(item, system))
            .transpose()
    }
}

fn syntax(reason: &str) -> Problem {
    Problem::Syntax {
        reason: reason.to_string(),
    }
}

/// Parses an OEM in KVN.
pub(crate) fn parse(text: &str, rep: Reporter<'_>) -> Result<Oem> {
    let (lines, last_line) = lex(text, rep)?;
    let mut rest = lines.iter().peekable();
    let mut header = Block::new(1, rep);
    let mut header_comments = Vec::new();
    let mut first = true;
    while let Some(line) = rest.next_if(|l| !matches!(l, Line::Bare { .. })) {
        let Line::Item(item) = line else { continue };
        if item.key == "COMMENT" {
            header_comments.push(item.value.clone());
            continue;
        }
        if first && item.key != "CCSDS_OEM_VERS" {
            return Err(rep.error(item.line, "CCSDS_OEM_VERS", Problem::Missing));
        }
        first = false;
        header.insert(item, &HEADER)?;
    }
    let header = rep.header(
        header.required("CCSDS_OEM_VERS")?,
        header.required("CREATION_DATE")?,
        header.required("ORIGINATOR")?,
        header.map.get("MESSAGE_ID").copied(),
        header_comments,
    )?;
    let mut segments = Vec::new();
    while let Some(line) = rest.next() {
        match line {
            Line::Bare { line, text } if text == "META_START" => {
                segments.push(segment(*line, &mut rest, rep, last_line)?);
            }
            Line::Bare { line, text } => {
                let word = text.split_whitespace().next().unwrap_or_default();
                return Err(rep.error(*line, word, syntax("expected META_START")));
            }
            Line::Item(item) => return Err(rep.at(item, syntax("expected META_START"))),
        }
    }
    if segments.is_empty() {
        return Err(rep.error(last_line, "META_START", Problem::Missing));
    }
    Ok(Oem { header, segments })
}

type Lines<'a, 'b> = core::iter::Peekable<core::slice::Iter<'b, Line>>;

fn segment(
    meta_line: usize,
    rest: &mut Lines<'_, '_>,
    rep: Reporter<'_>,
    last_line: usize,
) -> Result<OemSegment> {
    let mut meta = Block::new(meta_line, rep);
    let mut closed = false;
    for line in rest.by_ref() {
        match line {
            Line::Item(item) if item.key == "COMMENT" => {}
            Line::Item(item) => meta.insert(item, &METADATA)?,
            Line::Bare { text, .. } if text == "META_STOP" => {
                closed = true;
                break;
            }
            Line::Bare { line, text } => {
                let word = text.split_whitespace().next().unwrap_or_default();
                return Err(rep.error(
                    *line,
                    word,
                    syntax("expected `KEYWORD = value` or META_STOP"),
                ));
            }
        }
    }
    if !closed {
        return Err(rep.error(last_line, "META_STOP", Problem::Missing));
    }
    let metadata = metadata(&meta)?;
    let system = metadata.time_system;
    let mut comments = Vec::new();
    let mut states: Vec<OemState> = Vec::new();
    while let Some(line) =
        rest.next_if(|l| !matches!(l, Line::Bare { text, .. } if text == "META_START"))
    {
        match line {
            Line::Item(item) if item.key == "COMMENT" => comments.push(item.value.clone()),
            Line::Item(item) => return Err(rep.at(item, Problem::UnknownKeyword)),
            Line::Bare { text, .. } if text == "COVARIANCE_START" => {
                skip_covariance(rest, rep, last_line)?
            }
            Line::Bare { line, text } => {
                let state = data_line(*line, text, system, rep)?;
                let outside = state.epoch < metadata.start_time || state.epoch > metadata.stop_time;
                let out_of_order = states.last().is_some_and(|s| state.epoch < s.epoch);
                if outside || out_of_order {
                    let reason = if outside {
                        "epoch outside START_TIME .. STOP_TIME"
                    } else {
                        "epochs must not decrease"
                    };
                    return Err(rep.error(*line, DATA_LINE, syntax(reason)));
                }
                states.push(state);
            }
        }
    }
    Ok(OemSegment {
        metadata,
        comments,
        states,
    })
}

fn metadata(meta: &Block<'_>) -> Result<OemMetadata> {
    let rep = meta.rep;
    let time_system = rep.time_system(meta.required("TIME_SYSTEM")?)?;
    let center = meta.required("CENTER_NAME")?;
    if !center.value.eq_ignore_ascii_case("EARTH") {
        return Err(rep.at(
            center,
            Problem::BadValue {
                text: center.value.clone(),
                reason: "nsel plans orbits about the EARTH".to_string(),
            },
        ));
    }
    let interpolation = match meta.map.get("INTERPOLATION") {
        Some(item) => {
            let method = InterpolationMethod::from_ccsds_name(&item.value).ok_or_else(|| {
                rep.at(
                    item,
                    Problem::BadValue {
                        text: item.value.clone(),
                        reason: "HERMITE, LAGRANGE or LINEAR".to_string(),
                    },
                )
            })?;
            let degree_item = meta.required("INTERPOLATION_DEGREE")?;
            let degree = degree_item.value.parse::<u32>().map_err(|_| {
                rep.at(
                    degree_item,
                    Problem::BadNumber {
                        text: degree_item.value.clone(),
                    },
                )
            })?;
            Some(Interpolation { method, degree })
        }
        None => None,
    };
    let start_time = rep.epoch(meta.required("START_TIME")?, time_system)?;
    let stop_time = rep.epoch(meta.required("STOP_TIME")?, time_system)?;
    if stop_time < start_time {
        let item = meta.required("STOP_TIME")?;
        return Err(rep.at(item, syntax("STOP_TIME is before START_TIME")));
    }
    Ok(OemMetadata {
        object_name: rep.text(meta.required("OBJECT_NAME")?)?,
        object_id: rep.text(meta.required("OBJECT_ID")?)?,
        center_name: center.value.clone(),
        frame: rep.frame(meta.required("REF_FRAME")?)?,
        time_system,
        start_time,
        useable_start_time: meta.epoch("USEABLE_START_TIME", time_system)?,
        useable_stop_time: meta.epoch("USEABLE_STOP_TIME", time_system)?,
        stop_time,
        interpolation,
    })
}

fn skip_covariance(rest: &mut Lines<'_, '_>, rep: Reporter<'_>, last_line: usize) -> Result<()> {
    for line in rest.by_ref() {
        if matches!(line, Line::Bare { text, .. } if text == "COVARIANCE_STOP") {
            return Ok(());
        }
    }
    Err(rep.error(last_line, "COVARIANCE_STOP", Problem::Missing))
}

/// `epoch x y z vx vy vz [ax ay az]` in km, km/s, km/s^2 (section 5.2.4).
fn data_line(line: usize, text: &str, system: TimeSystem, rep: Reporter<'_>) -> Result<OemState> {
    let fields: Vec<&str> = text.split_whitespace().collect();
    if fields.len() != 7 && fields.len() != 10 {
        return Err(rep.error(
            line,
            DATA_LINE,
            syntax("expected an epoch and 6 or 9 numbers"),
        ));
    }
    let epoch = Epoch::parse_in(fields[0], system).map_err(|e| {
        let reason = match e {
            crate::Error::Epoch { reason, .. } => reason,
            other => other.to_string(),
        };
        rep.error(
            line,
            DATA_LINE,
            Problem::BadDate {
                text: fields[0].to_string(),
                reason,
            },
        )
    })?;
    let mut values = [0.0; 9];
    for (value, text) in values.iter_mut().zip(&fields[1..]) {
        let problem = match parse_number(text).map(|x| 1e3 * x) {
            Some(x) if x.is_finite() => {
                *value = x;
                continue;
            }
            Some(_) => overflow(text),
            None => Problem::BadNumber {
                text: text.to_string(),
            },
        };
        return Err(rep.error(line, DATA_LINE, problem));
    }
    Ok(OemState {
        epoch,
        r_m: [values[0], values[1], values[2]],
        v_m_s: [values[3], values[4], values[5]],
        a_m_s2: (fields.len() == 10).then_some([values[6], values[7], values[8]]),
    })
}
