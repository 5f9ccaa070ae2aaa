//! Sets of rows of the control matrix B, that is, of controlled elements (a, xi, eta, zeta, psi,
//! and lambda, the mean longitude, for the six-row problem).

use core::fmt;

/// The most rows B can have: the five elements of Eq 90 and the mean longitude.
pub const MAX_ROWS: usize = 6;

/// Names of the controlled elements, in the row order of B (Eq 90, then the phase row).
pub const ELEMENT_NAMES: [&str; MAX_ROWS] = ["a", "xi", "eta", "zeta", "psi", "lambda"];

/// A set of rows of B (controlled elements), as a bit mask. Displays as the element names joined
/// by ", " (`"zeta, psi"`), or `"none"` when empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RowSet(u8);

impl RowSet {
    /// The empty set.
    pub const EMPTY: Self = Self(0);

    /// The set with row `i` added (rows beyond the element count are ignored).
    pub fn with(self, i: usize) -> Self {
        if i < ELEMENT_NAMES.len() {
            Self(self.0 | 1 << i)
        } else {
            self
        }
    }

    /// Whether row `i` is in the set.
    pub fn contains(self, i: usize) -> bool {
        i < ELEMENT_NAMES.len() && self.0 & (1 << i) != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The rows in the set, in increasing order.
    pub fn iter(self) -> impl Iterator<Item = usize> {
        (0..ELEMENT_NAMES.len()).filter(move |&i| self.contains(i))
    }

    /// The element names of the rows in the set, in row order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        self.iter().map(|i| ELEMENT_NAMES[i])
    }
}

impl fmt::Display for RowSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            return f.write_str("none");
        }
        for (k, name) in self.names().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            f.write_str(name)?;
        }
        Ok(())
    }
}
