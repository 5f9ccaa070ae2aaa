//! Items (from KVN or XML) to an [`Opm`]: the keywords of CCSDS 502.0-B-3 Tables 3-1 to 3-3, in
//! any order, with their units checked. Liberal in what it accepts (comments, `USER_DEFINED_*`,
//! Keplerian and covariance blocks, maneuvers without `MAN_DELTA_MASS`), strict in what it rejects.

use crate::error::{Problem, Result};
use crate::items::{Item, Reporter};
use crate::opm::{Maneuver, ManeuverFrame, Metadata, Opm, Spacecraft};
use crate::time::TimeSystem;
use std::collections::HashMap;

const HEADER: [&str; 5] = [
    "CCSDS_OPM_VERS",
    "CREATION_DATE",
    "ORIGINATOR",
    "MESSAGE_ID",
    "CLASSIFICATION",
];
const METADATA: [&str; 6] = [
    "OBJECT_NAME",
    "OBJECT_ID",
    "CENTER_NAME",
    "REF_FRAME",
    "REF_FRAME_EPOCH",
    "TIME_SYSTEM",
];
const STATE: [&str; 7] = ["EPOCH", "X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"];
const KEPLER: [(&str, Option<&str>); 8] = [
    ("SEMI_MAJOR_AXIS", Some("km")),
    ("ECCENTRICITY", None),
    ("INCLINATION", Some("deg")),
    ("RA_OF_ASC_NODE", Some("deg")),
    ("ARG_OF_PERICENTER", Some("deg")),
    ("TRUE_ANOMALY", Some("deg")),
    ("MEAN_ANOMALY", Some("deg")),
    ("GM", Some("km**3/s**2")),
];
const SPACECRAFT: [(&str, Option<&str>); 5] = [
    ("MASS", Some("kg")),
    ("SOLAR_RAD_AREA", Some("m**2")),
    ("SOLAR_RAD_COEFF", None),
    ("DRAG_AREA", Some("m**2")),
    ("DRAG_COEFF", None),
];
const MANEUVER: [&str; 7] = [
    "MAN_EPOCH_IGNITION",
    "MAN_DURATION",
    "MAN_DELTA_MASS",
    "MAN_REF_FRAME",
    "MAN_DV_1",
    "MAN_DV_2",
    "MAN_DV_3",
];
const COVARIANCE_AXES: [&str; 6] = ["X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"];

/// Whether `key` is one of the 21 covariance terms `CX_X` ... `CZ_DOT_Z_DOT` (Table 3-3).
fn is_covariance_term(key: &str) -> bool {
    COVARIANCE_AXES.iter().enumerate().any(|(i, a)| {
        COVARIANCE_AXES[..=i]
            .iter()
            .any(|b| key.strip_prefix('C') == Some(&format!("{a}_{b}")))
    })
}

fn unit_of(table: &[(&str, Option<&'static str>)], key: &str) -> Option<Option<&'static str>> {
    table.iter().find(|(k, _)| *k == key).map(|(_, u)| *u)
}

/// The maneuver items of one block, keyed by keyword.
type Block<'a> = HashMap<&'a str, &'a Item>;

/// Builds the OPM. `last_line` is reported for a keyword missing from an absent block.
pub(crate) fn build_opm(items: &[Item], rep: Reporter<'_>, last_line: usize) -> Result<Opm> {
    let mut singles: HashMap<&str, &Item> = HashMap::new();
    let mut blocks: Vec<Block<'_>> = Vec::new();
    let mut user_defined = Vec::new();
    let mut header_comments = Vec::new();
    let mut comments = Vec::new();
    let mut in_header = true;
    let mut first_keyword = true;
    for item in items {
        let key = item.key.as_str();
        if first_keyword && key != "COMMENT" {
            if key != "CCSDS_OPM_VERS" {
                return Err(rep.error(item.line, "CCSDS_OPM_VERS", Problem::Missing));
            }
            first_keyword = false;
        }
        if key == "COMMENT" {
            if in_header {
                header_comments.push(item.value.clone());
            } else {
                comments.push(item.value.clone());
            }
            continue;
        }
        // Header comments come right after CCSDS_OPM_VERS (Table 3-1); later ones open a block.
        in_header &= key == "CCSDS_OPM_VERS";
        if let Some(name) = key.strip_prefix("USER_DEFINED_") {
            user_defined.push((name.to_string(), item.value.clone()));
        } else if key == "MAN_EPOCH_IGNITION" {
            blocks.push(HashMap::from([(key, item)]));
        } else if MANEUVER.contains(&key) {
            let block = blocks
                .last_mut()
                .ok_or_else(|| rep.error(item.line, "MAN_EPOCH_IGNITION", Problem::Missing))?;
            if block.insert(key, item).is_some() {
                return Err(rep.at(item, Problem::Duplicate));
            }
        } else if HEADER.contains(&key)
            || METADATA.contains(&key)
            || STATE.contains(&key)
            || unit_of(&KEPLER, key).is_some()
            || unit_of(&SPACECRAFT, key).is_some()
            || key == "COV_REF_FRAME"
            || is_covariance_term(key)
        {
            if singles.insert(key, item).is_some() {
                return Err(rep.at(item, Problem::Duplicate));
            }
        } else {
            return Err(rep.at(item, Problem::UnknownKeyword));
        }
    }
    let reader = Singles {
        map: singles,
        rep,
        last_line,
    };
    reader.build(blocks, header_comments, comments, user_defined)
}

struct Singles<'a> {
    map: HashMap<&'a str, &'a Item>,
    rep: Reporter<'a>,
    last_line: usize,
}

impl Singles<'_> {
    /// The line where a block starts (its first keyword present), or the last line.
    fn block_line(&self, keys: &[&str]) -> usize {
        keys.iter()
            .filter_map(|k| self.map.get(k).map(|i| i.line))
            .min()
            .unwrap_or(self.last_line)
    }

    fn required(&self, key: &str, block: &[&str]) -> Result<&Item> {
        self.map.get(key).copied().ok_or_else(|| {
            self.rep
                .error(self.block_line(block), key, Problem::Missing)
        })
    }

    fn number(&self, key: &str, unit: Option<&str>) -> Result<Option<f64>> {
        self.map
            .get(key)
            .map(|item| self.rep.number(item, unit))
            .transpose()
    }

    fn positive(&self, key: &str, unit: Option<&str>) -> Result<Option<f64>> {
        let value = self.number(key, unit)?;
        if let (Some(x), Some(item)) = (value, self.map.get(key)) {
            if x <= 0.0 {
                return Err(self.rep.at(item, positive_problem(item)));
            }
        }
        Ok(value)
    }

    fn build(
        &self,
        blocks: Vec<Block<'_>>,
        header_comments: Vec<String>,
        comments: Vec<String>,
        user_defined: Vec<(String, String)>,
    ) -> Result<Opm> {
        let rep = self.rep;
        let header = rep.header(
            self.required("CCSDS_OPM_VERS", &HEADER)?,
            self.required("CREATION_DATE", &HEADER)?,
            self.required("ORIGINATOR", &HEADER)?,
            self.map.get("MESSAGE_ID").copied(),
            header_comments,
        )?;
        let time_system = rep.time_system(self.required("TIME_SYSTEM", &METADATA)?)?;
        let center = self.required("CENTER_NAME", &METADATA)?;
        if !center.value.eq_ignore_ascii_case("EARTH") {
            return Err(rep.at(
                center,
                Problem::BadValue {
                    text: center.value.clone(),
                    reason: "nsel plans orbits about the EARTH".to_string(),
                },
            ));
        }
        let metadata = Metadata {
            object_name: rep.text(self.required("OBJECT_NAME", &METADATA)?)?,
            object_id: rep.text(self.required("OBJECT_ID", &METADATA)?)?,
            center_name: center.value.clone(),
            frame: rep.frame(self.required("REF_FRAME", &METADATA)?)?,
            time_system,
        };
        let epoch = rep.epoch(self.required("EPOCH", &STATE)?, time_system)?;
        let mut state = [0.0; 6];
        for (value, key) in state.iter_mut().zip(&STATE[1..]) {
            let unit = if key.ends_with("_DOT") { "km/s" } else { "km" };
            *value = rep.si_number(self.required(key, &STATE)?, Some(unit), 1e3)?;
        }
        for (key, unit) in KEPLER {
            self.number(key, unit)?;
        }
        let gm_m3_s2 = match (self.positive("GM", Some("km**3/s**2"))?, self.map.get("GM")) {
            (Some(_), Some(item)) => Some(rep.si_number(item, None, 1e9)?),
            _ => None,
        };
        let spacecraft = Spacecraft {
            mass_kg: self.positive("MASS", Some("kg"))?,
            srp_area_m2: self.non_negative("SOLAR_RAD_AREA", Some("m**2"))?,
            srp_coeff: self.non_negative("SOLAR_RAD_COEFF", None)?,
            drag_area_m2: self.non_negative("DRAG_AREA", Some("m**2"))?,
            drag_coeff: self.non_negative("DRAG_COEFF", None)?,
        };
        for (key, item) in &self.map {
            if is_covariance_term(key) {
                rep.number(item, None)?;
            }
        }
        let maneuvers = blocks
            .iter()
            .map(|block| maneuver(block, rep, time_system))
            .collect::<Result<Vec<_>>>()?;
        Ok(Opm {
            header,
            metadata,
            epoch,
            r_m: [state[0], state[1], state[2]],
            v_m_s: [state[3], state[4], state[5]],
            gm_m3_s2,
            spacecraft: (spacecraft != Spacecraft::default()).then_some(spacecraft),
            maneuvers,
            user_defined,
            comments,
        })
    }

    fn non_negative(&self, key: &str, unit: Option<&str>) -> Result<Option<f64>> {
        let value = self.number(key, unit)?;
        if let (Some(x), Some(item)) = (value, self.map.get(key)) {
            if x < 0.0 {
                return Err(self.rep.at(
                    item,
                    Problem::BadValue {
                        text: item.value.clone(),
                        reason: "must not be negative".to_string(),
                    },
                ));
            }
        }
        Ok(value)
    }
}

fn positive_problem(item: &Item) -> Problem {
    Problem::BadValue {
        text: item.value.clone(),
        reason: "must be positive".to_string(),
    }
}

/// One maneuver block; a keyword missing from it is reported at its `MAN_EPOCH_IGNITION` line.
fn maneuver(block: &Block<'_>, rep: Reporter<'_>, system: TimeSystem) -> Result<Maneuver> {
    let start = block["MAN_EPOCH_IGNITION"];
    let required = |key: &str| {
        block
            .get(key)
            .copied()
            .ok_or_else(|| rep.error(start.line, key, Problem::Missing))
    };
    let duration = required("MAN_DURATION")?;
    let duration_s = rep.number(duration, Some("s"))?;
    if duration_s < 0.0 {
        return Err(rep.at(
            duration,
            Problem::BadValue {
                text: duration.value.clone(),
                reason: "a duration must not be negative".to_string(),
            },
        ));
    }
    let delta_mass_kg = match block.get("MAN_DELTA_MASS") {
        Some(item) => {
            let dm = rep.number(item, Some("kg"))?;
            if dm > 0.0 {
                return Err(rep.at(
                    item,
                    Problem::BadValue {
                        text: item.value.clone(),
                        reason: "MAN_DELTA_MASS is a mass loss and must not be positive"
                            .to_string(),
                    },
                ));
            }
            Some(dm)
        }
        None => None,
    };
    let frame_item = required("MAN_REF_FRAME")?;
    let frame = match frame_item.value.as_str() {
        "RTN" | "RSW" | "RIC" => ManeuverFrame::Rtn,
        other => match crate::frames::Frame::from_ccsds_name(other) {
            Ok(inertial) => ManeuverFrame::Inertial(inertial),
            Err(_) => {
                return Err(rep.at(
                    frame_item,
                    Problem::BadValue {
                        text: other.to_string(),
                        reason: "nsel reads maneuvers in RTN (RSW, RIC), EME2000, GCRF or ICRF"
                            .to_string(),
                    },
                ));
            }
        },
    };
    let mut dv_m_s = [0.0; 3];
    for (dv, key) in dv_m_s.iter_mut().zip(["MAN_DV_1", "MAN_DV_2", "MAN_DV_3"]) {
        *dv = rep.si_number(required(key)?, Some("km/s"), 1e3)?;
    }
    Ok(Maneuver {
        epoch: rep.epoch(start, system)?,
        duration_s,
        delta_mass_kg,
        frame,
        dv_m_s,
    })
}
