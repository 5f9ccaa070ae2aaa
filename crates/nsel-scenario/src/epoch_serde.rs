//! Serde for an [`Epoch`] (which has none of its own), as its TAI calendar form to the
//! nanosecond: exact, since epochs are held in TAI at nanosecond resolution.

use nsel_ccsds::{Epoch, TimeSystem};
use serde::{Deserialize, Deserializer, Serializer};

/// Serializes an optional epoch as `"YYYY-MM-DDThh:mm:ss.fffffffff TAI"`.
pub(crate) fn serialize<S: Serializer>(epoch: &Option<Epoch>, s: S) -> Result<S::Ok, S::Error> {
    match epoch {
        Some(e) => s.serialize_some(&format!("{} TAI", e.format(TimeSystem::Tai, 9))),
        None => s.serialize_none(),
    }
}

/// Reads what [`serialize`] wrote.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Epoch>, D::Error> {
    Option::<String>::deserialize(d)?
        .map(|text| Epoch::parse(&text).map_err(serde::de::Error::custom))
        .transpose()
}
