//! The Orbit Ephemeris Message (CCSDS 502.0-B-3 section 5) as read, and what nsel writes.
//! Values are SI; frames and time systems are those of the segment.

use crate::frames::Frame;
use crate::opm::Header;
use crate::time::{Epoch, TimeSystem};

/// `INTERPOLATION` methods (CCSDS 502.0-B-3 Table 5-3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum InterpolationMethod {
    /// `HERMITE`: positions and velocities.
    Hermite,
    /// `LAGRANGE`: positions.
    Lagrange,
    /// `LINEAR`.
    Linear,
}

impl InterpolationMethod {
    /// The CCSDS keyword value.
    pub fn ccsds_name(self) -> &'static str {
        match self {
            Self::Hermite => "HERMITE",
            Self::Lagrange => "LAGRANGE",
            Self::Linear => "LINEAR",
        }
    }

    /// Reads a CCSDS keyword value.
    pub fn from_ccsds_name(name: &str) -> Option<Self> {
        Some(match name {
            "HERMITE" => Self::Hermite,
            "LAGRANGE" => Self::Lagrange,
            "LINEAR" => Self::Linear,
            _ => return None,
        })
    }
}

/// The interpolation a reader should use between the states of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Interpolation {
    /// `INTERPOLATION`.
    pub method: InterpolationMethod,
    /// `INTERPOLATION_DEGREE`.
    pub degree: u32,
}

/// One ephemeris line: epoch, position and velocity (and acceleration when given), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OemState {
    /// The epoch.
    pub epoch: Epoch,
    /// Position (m).
    pub r_m: [f64; 3],
    /// Velocity (m/s).
    pub v_m_s: [f64; 3],
    /// Acceleration (m/s^2), when the line has nine values.
    pub a_m_s2: Option<[f64; 3]>,
}

/// The metadata of one OEM segment (CCSDS 502.0-B-3 Table 5-3).
#[derive(Debug, Clone, PartialEq)]
pub struct OemMetadata {
    /// `OBJECT_NAME`.
    pub object_name: String,
    /// `OBJECT_ID`.
    pub object_id: String,
    /// `CENTER_NAME` (`EARTH`).
    pub center_name: String,
    /// `REF_FRAME`.
    pub frame: Frame,
    /// `TIME_SYSTEM`.
    pub time_system: TimeSystem,
    /// `START_TIME`.
    pub start_time: Epoch,
    /// `USEABLE_START_TIME`, when given.
    pub useable_start_time: Option<Epoch>,
    /// `USEABLE_STOP_TIME`, when given.
    pub useable_stop_time: Option<Epoch>,
    /// `STOP_TIME`.
    pub stop_time: Epoch,
    /// `INTERPOLATION` and `INTERPOLATION_DEGREE`, when given.
    pub interpolation: Option<Interpolation>,
}

/// One OEM segment: metadata, then the ephemeris lines (covariance blocks are read and dropped).
#[derive(Debug, Clone, PartialEq)]
pub struct OemSegment {
    /// The metadata.
    pub metadata: OemMetadata,
    /// The `COMMENT` lines of the data section.
    pub comments: Vec<String>,
    /// The states, in time order.
    pub states: Vec<OemState>,
}

/// An OEM as read.
#[derive(Debug, Clone, PartialEq)]
pub struct Oem {
    /// The header (`version` is `CCSDS_OEM_VERS`).
    pub header: Header,
    /// The segments, in order.
    pub segments: Vec<OemSegment>,
}

/// One segment to write: states in EME2000, strictly increasing in time.
#[derive(Debug, Clone, PartialEq)]
pub struct OemSegmentOut {
    /// `COMMENT` lines at the start of the segment's data.
    pub comments: Vec<String>,
    /// The states (epoch, position m, velocity m/s; an acceleration is written when given).
    pub states: Vec<OemState>,
}

/// What nsel writes as an OEM: one object, EME2000, UTC, one segment per coast arc.
#[derive(Debug, Clone, PartialEq)]
pub struct OemOut {
    /// `OBJECT_NAME`.
    pub object_name: String,
    /// `OBJECT_ID`.
    pub object_id: String,
    /// `CREATION_DATE` (the caller's, so that output is reproducible).
    pub creation_date: Epoch,
    /// `COMMENT` lines of the header.
    pub comments: Vec<String>,
    /// `INTERPOLATION` and `INTERPOLATION_DEGREE` of every segment.
    pub interpolation: Interpolation,
    /// The segments, in time order; one may start at the epoch where the previous one stops (the
    /// states before and after a burn).
    pub segments: Vec<OemSegmentOut>,
}
