//! The Orbit Parameter Message (CCSDS 502.0-B-3 section 3) as read, independent of its encoding.
//! Values are SI; the frame and the time system are those of the message.

use crate::frames::{Frame, rtn_to_inertial};
use crate::time::{Epoch, TimeSystem};

/// The OPM header (CCSDS 502.0-B-3 section 3.2.2, Table 3-1).
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// `CCSDS_OPM_VERS` (`1.0`, `2.0` or `3.0`).
    pub version: String,
    /// `CREATION_DATE` (UTC, as the standard asks).
    pub creation_date: Epoch,
    /// `ORIGINATOR`.
    pub originator: String,
    /// `MESSAGE_ID` (version 3), when given.
    pub message_id: Option<String>,
    /// The header's `COMMENT` lines.
    pub comments: Vec<String>,
}

/// The OPM metadata (CCSDS 502.0-B-3 section 3.2.3, Table 3-2).
#[derive(Debug, Clone, PartialEq)]
pub struct Metadata {
    /// `OBJECT_NAME`.
    pub object_name: String,
    /// `OBJECT_ID` (international designator, recommended `YYYY-NNNP{PP}`).
    pub object_id: String,
    /// `CENTER_NAME`: always `EARTH` for the messages nsel reads.
    pub center_name: String,
    /// `REF_FRAME`, as written.
    pub frame: Frame,
    /// `TIME_SYSTEM` of every epoch in the message.
    pub time_system: TimeSystem,
}

/// Spacecraft parameters (CCSDS 502.0-B-3 section 3.2.4.4, Table 3-3), SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Spacecraft {
    /// `MASS` (kg).
    pub mass_kg: Option<f64>,
    /// `SOLAR_RAD_AREA` (m^2).
    pub srp_area_m2: Option<f64>,
    /// `SOLAR_RAD_COEFF` (dimensionless C_R).
    pub srp_coeff: Option<f64>,
    /// `DRAG_AREA` (m^2).
    pub drag_area_m2: Option<f64>,
    /// `DRAG_COEFF` (dimensionless C_D).
    pub drag_coeff: Option<f64>,
}

/// The frame of a maneuver's dv (`MAN_REF_FRAME`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ManeuverFrame {
    /// Radial, transverse, normal of the pre-burn state at ignition (`RTN`; `RSW`, `RIC` are read
    /// as synonyms). See [`crate::rtn_basis`].
    Rtn,
    /// An inertial frame.
    Inertial(Frame),
}

impl ManeuverFrame {
    /// The `MAN_REF_FRAME` value: `RTN`, or the inertial frame's name.
    pub fn ccsds_name(self) -> &'static str {
        match self {
            Self::Rtn => "RTN",
            Self::Inertial(f) => f.ccsds_name(),
        }
    }
}

/// One maneuver block (CCSDS 502.0-B-3 section 3.2.4.7, Table 3-3), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maneuver {
    /// `MAN_EPOCH_IGNITION`.
    pub epoch: Epoch,
    /// `MAN_DURATION` (s; 0 for an impulse).
    pub duration_s: f64,
    /// `MAN_DELTA_MASS` (kg, negative), when given: many operators leave it out.
    pub delta_mass_kg: Option<f64>,
    /// `MAN_REF_FRAME`.
    pub frame: ManeuverFrame,
    /// `MAN_DV_1..3` (m/s) in `frame`.
    pub dv_m_s: [f64; 3],
}

impl Maneuver {
    /// The dv in EME2000 (m/s). For an RTN maneuver the basis is that of the pre-burn state
    /// `r_eme2000`, `v_eme2000` at ignition (any units), which the caller propagates to the epoch.
    ///
    /// # Returns
    /// `None` for an RTN maneuver when r is zero or parallel to v.
    pub fn dv_eme2000(&self, r_eme2000: [f64; 3], v_eme2000: [f64; 3]) -> Option<[f64; 3]> {
        match self.frame {
            ManeuverFrame::Rtn => rtn_to_inertial(r_eme2000, v_eme2000, self.dv_m_s),
            ManeuverFrame::Inertial(frame) => Some(frame.vector_to_eme2000(self.dv_m_s)),
        }
    }
}

/// An OPM as read (CCSDS 502.0-B-3 section 3). Keplerian elements and the covariance are checked
/// and dropped: the state vector governs.
#[derive(Debug, Clone, PartialEq)]
pub struct Opm {
    /// The header.
    pub header: Header,
    /// The metadata.
    pub metadata: Metadata,
    /// `EPOCH` of the state vector.
    pub epoch: Epoch,
    /// Position (m) in `metadata.frame`.
    pub r_m: [f64; 3],
    /// Velocity (m/s) in `metadata.frame`.
    pub v_m_s: [f64; 3],
    /// `GM` (m^3/s^2; km^3/s^2 in the message), when given.
    pub gm_m3_s2: Option<f64>,
    /// Spacecraft parameters, when any is given.
    pub spacecraft: Option<Spacecraft>,
    /// The maneuver blocks, in the message's order.
    pub maneuvers: Vec<Maneuver>,
    /// `USER_DEFINED_x = value` as `(x, value)`.
    pub user_defined: Vec<(String, String)>,
    /// The `COMMENT` lines after the header.
    pub comments: Vec<String>,
}

impl Opm {
    /// The state (m, m/s) rotated to EME2000 (by the frame bias for GCRF and ICRF).
    pub fn state_eme2000(&self) -> ([f64; 3], [f64; 3]) {
        let frame = self.metadata.frame;
        (
            frame.vector_to_eme2000(self.r_m),
            frame.vector_to_eme2000(self.v_m_s),
        )
    }
}
