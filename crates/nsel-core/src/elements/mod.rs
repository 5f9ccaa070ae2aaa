//! The three state representations and the exact conversions between them.
//!
//! * [`ClassicalElements`] (a, e, i, raan, argp, f): the analyst's set, singular at e = 0 and i = 0.
//! * [`NonsingularElements`] (a, xi, eta, zeta, psi, lambda) of Eq (1): valid at e = 0 and i = 0.
//! * [`CartesianState`] (r, v) in the inertial frame.
//!
//! Nonsingular <-> Cartesian goes through the equinoctial frame and never through classical angles,
//! so it is exact at e = 0 and i = 0. Classical elements are derived from the nonsingular set with a
//! documented convention where they are undefined.
//!
//! **Precision near i = 180 deg.** The set stores sin(i/2) in (zeta, psi) and recovers
//! cos(i/2) = sqrt(1 - zeta^2 - psi^2), which cancels catastrophically as i -> pi: a rounding error of
//! one ulp in zeta or psi becomes a relative error of about eps / cos^2(i/2) in cos(i/2), and the
//! orbit-plane error of a round trip grows like eps / cos^2(i/2). Measured (test
//! `retrograde_precision_loss`): position round trips stay below 1e-14 relative up to i = 170 deg,
//! about 1e-12 at i = 179.9 deg and 1e-10 at i = 179.999 deg; i = 180 deg itself is rejected.

mod cartesian;
mod classical;
mod nonsingular;

pub use cartesian::CartesianState;
pub use classical::ClassicalElements;
pub(crate) use classical::validate_shape;
pub use nonsingular::NonsingularElements;
pub(crate) use nonsingular::{OrbitPoint, validate_mu};
