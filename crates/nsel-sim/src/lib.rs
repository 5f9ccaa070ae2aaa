//! # nsel-sim
//!
//! The perturbed GEO environment of nsel: the forces that pull a geostationary satellite off its
//! Keplerian orbit, the Earth orientation they need, and an adaptive DOP853 integrator with dense
//! output and exact stops at a time or at a true longitude.
//!
//! Units are SI everywhere (m, m/s, s, rad); a quantity in any other unit carries it in its name.
//! The inertial frame is EME2000 (the mean equator and equinox of J2000).
//!
//! ## Time
//! Epochs are handled outside this crate. Every function takes the time as `t_tt_j2000_s`, seconds of
//! Terrestrial Time since J2000.0 (2000-01-01T12:00:00 TT). TDB is taken equal to TT (they differ by
//! less than 2 ms, which moves the Moon by 2 m). Earth rotation needs UT1: it is built from TT with
//! two plain offsets, `UT1 - UTC` and `TAI - UTC`, in seconds, held by [`earth::EarthOrientation`].
//!
//! * [`earth`]: EME2000 to Earth-fixed (frame bias, IAU 2006 precession, IAU 2000B nutation, GAST);
//!   the sub-satellite point.
//! * [`ephemeris`]: analytic Sun (Montenbruck & Gill 2000, Sec 3.3.2) and Moon (Meeus 1998,
//!   Ch. 47) positions.
//! * [`forces`]: the [`forces::ForceModel`] trait; geopotential, third bodies, solar pressure (its
//!   shadow edges are switching functions that the propagator steps onto exactly).
//! * [`integrator`]: DOP853 with dense output, generic over the ODE.
//! * [`interpolation`]: the slowly varying terms (Sun, Moon, precession-nutation) on cached
//!   one-day Chebyshev pieces, the default of the force models; [`interpolation::Evaluation::Exact`]
//!   keeps the series at every call as the reference.
//! * [`events`]: root finding on the dense output.
//! * [`propagator`]: the [`propagator::Perturbed`] propagator (central attraction added last).
//! * [`stationkeeping`]: a campaign of station-keeping cycles in a longitude/latitude box.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod constants;
pub mod earth;
pub mod ephemeris;
pub mod error;
pub mod events;
pub mod forces;
pub mod integrator;
pub mod interpolation;
pub mod propagator;
pub(crate) mod series;
pub mod stationkeeping;
pub mod time;

pub use error::{Error, Result};
pub use nalgebra;
pub use nsel_core;

/// `x` wrapped to (-pi, pi].
pub(crate) fn wrap_pi(x: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let y = (x + PI).rem_euclid(TAU) - PI;
    if y == -PI { PI } else { y }
}
