//! The XML encoding of CCSDS 505.0-B-3 (NDM/XML) for the OPM: leaf elements to items.
//!
//! Leaf elements (`<X units="km">42164.1</X>`) become items whatever their parent, so the
//! structure (`header`, `body`, `segment`, `metadata`, `data`, `stateVector`, ...) is accepted as
//! the schema lays it out; the root must be `<opm>`, whose `version` attribute gives
//! `CCSDS_OPM_VERS`. `<USER_DEFINED parameter="P">` becomes `USER_DEFINED_P`. Entities are the
//! five predefined ones and character references; a DOCTYPE is rejected.

use crate::error::{Problem, Result};
use crate::items::{Item, Reporter};
use quick_xml::Reader;
use quick_xml::escape::resolve_predefined_entity;
use quick_xml::events::{BytesStart, Event};

/// An open element: its key, line, unit and text so far, and whether it has children.
struct Open {
    key: String,
    line: usize,
    unit: Option<String>,
    text: String,
    has_children: bool,
}

/// Line numbers from byte offsets.
struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    fn new(text: &str) -> Self {
        let starts = core::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Self { starts }
    }

    fn line(&self, offset: u64) -> usize {
        let offset = usize::try_from(offset).unwrap_or(usize::MAX);
        self.starts.partition_point(|&s| s <= offset).max(1)
    }
}

fn syntax(reason: impl Into<String>) -> Problem {
    Problem::Syntax {
        reason: reason.into(),
    }
}

/// The items of an XML OPM, and the last line.
pub(crate) fn opm_items(text: &str, rep: Reporter<'_>) -> Result<(Vec<Item>, usize)> {
    let lines = Lines::new(text);
    let last_line = lines.starts.len();
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Open> = Vec::new();
    let mut items = Vec::new();
    let mut seen_root = false;
    loop {
        let position = reader.buffer_position();
        let event = reader.read_event().map_err(|e| {
            let line = lines.line(reader.error_position());
            rep.error(line, "xml", syntax(e.to_string()))
        })?;
        // The event starts after the white space that trimming dropped.
        let skipped = text
            .get(usize::try_from(position).unwrap_or(usize::MAX)..)
            .map_or(0, |rest| rest.len() - rest.trim_start().len());
        let line = lines.line(position + skipped as u64);
        let key_of = |open: Option<&Open>| open.map_or("xml".to_string(), |o| o.key.clone());
        match event {
            Event::Start(ref start) | Event::Empty(ref start) if stack.is_empty() => {
                if seen_root || start.name().as_ref() != b"opm" {
                    return Err(rep.error(line, "opm", syntax("the root element must be <opm>")));
                }
                seen_root = true;
                let version = attribute(start, "version", rep, line)?
                    .ok_or_else(|| rep.error(line, "CCSDS_OPM_VERS", Problem::Missing))?;
                items.push(Item {
                    line,
                    key: "CCSDS_OPM_VERS".to_string(),
                    value: version,
                    unit: None,
                });
                if matches!(event, Event::Start(_)) {
                    stack.push(open(start, rep, line)?);
                }
            }
            Event::Start(start) => {
                if let Some(parent) = stack.last_mut() {
                    parent.has_children = true;
                }
                stack.push(open(&start, rep, line)?);
            }
            Event::Empty(start) => {
                if let Some(parent) = stack.last_mut() {
                    parent.has_children = true;
                }
                let leaf = open(&start, rep, line)?;
                items.push(Item {
                    line,
                    key: leaf.key,
                    value: String::new(),
                    unit: leaf.unit,
                });
            }
            Event::End(_) => {
                let done = stack
                    .pop()
                    .ok_or_else(|| rep.error(line, "xml", syntax("unmatched end tag")))?;
                if !done.has_children && !stack.is_empty() {
                    items.push(Item {
                        line: done.line,
                        key: done.key,
                        value: done.text.trim().to_string(),
                        unit: done.unit,
                    });
                } else if !done.text.trim().is_empty() {
                    return Err(rep.error(
                        done.line,
                        &done.key,
                        syntax("text beside child elements"),
                    ));
                }
            }
            Event::Text(t) => {
                let decoded = t
                    .decode()
                    .map_err(|e| rep.error(line, &key_of(stack.last()), syntax(e.to_string())))?;
                push_text(&mut stack, &decoded, rep, line)?;
            }
            Event::CData(t) => {
                let decoded = t
                    .decode()
                    .map_err(|e| rep.error(line, &key_of(stack.last()), syntax(e.to_string())))?;
                push_text(&mut stack, &decoded, rep, line)?;
            }
            Event::GeneralRef(r) => {
                let key = key_of(stack.last());
                let bad = || rep.error(line, &key, syntax("unknown entity reference"));
                let resolved = match r.resolve_char_ref().map_err(|_| bad())? {
                    Some(c) => c.to_string(),
                    None => {
                        let name = r.decode().map_err(|_| bad())?;
                        resolve_predefined_entity(&name)
                            .ok_or_else(bad)?
                            .to_string()
                    }
                };
                push_text(&mut stack, &resolved, rep, line)?;
            }
            Event::DocType(_) => {
                return Err(rep.error(line, "DOCTYPE", syntax("a DOCTYPE is not accepted")));
            }
            Event::Decl(_) | Event::PI(_) | Event::Comment(_) => {}
            Event::Eof => break,
        }
    }
    if let Some(open) = stack.last() {
        return Err(rep.error(last_line, &open.key, syntax("element not closed")));
    }
    if !seen_root {
        return Err(rep.error(last_line, "opm", syntax("no <opm> element")));
    }
    Ok((items, last_line))
}

fn push_text(stack: &mut [Open], text: &str, rep: Reporter<'_>, line: usize) -> Result<()> {
    match stack.last_mut() {
        Some(open) => {
            open.text.push_str(text);
            Ok(())
        }
        None => Err(rep.error(line, "xml", syntax("text outside the root element"))),
    }
}

fn open(start: &BytesStart<'_>, rep: Reporter<'_>, line: usize) -> Result<Open> {
    let name = String::from_utf8_lossy(start.name().as_ref()).into_owned();
    let key = if name == "USER_DEFINED" {
        let parameter = attribute(start, "parameter", rep, line)?
            .ok_or_else(|| rep.error(line, "USER_DEFINED", Problem::Missing))?;
        format!("USER_DEFINED_{parameter}")
    } else {
        name
    };
    Ok(Open {
        key,
        line,
        unit: attribute(start, "units", rep, line)?,
        text: String::new(),
        has_children: false,
    })
}

fn attribute(
    start: &BytesStart<'_>,
    name: &str,
    rep: Reporter<'_>,
    line: usize,
) -> Result<Option<String>> {
    let element = String::from_utf8_lossy(start.name().as_ref()).into_owned();
    let bad = |e: String| rep.error(line, &element, syntax(e));
    let Some(attr) = start
        .try_get_attribute(name)
        .map_err(|e| bad(e.to_string()))?
    else {
        return Ok(None);
    };
    let value = attr.unescape_value().map_err(|e| bad(e.to_string()))?;
    Ok(Some(value.trim().to_string()))
}
