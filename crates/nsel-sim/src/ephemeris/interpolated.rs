//! An ephemeris on cached Chebyshev pieces of one day (see [`crate::interpolation`]).

use nalgebra::Vector3;

use super::Ephemeris;
use crate::interpolation::{Evaluation, Interpolant};

/// The position of the ephemeris `E`, evaluated as its [`Evaluation`] says: on Chebyshev pieces
/// fitted to `E` (the default of [`crate::forces::ThirdBody::sun`] and
/// [`crate::forces::ThirdBody::moon`]), or exactly.
#[derive(Debug, Clone)]
pub struct Interpolated<E> {
    exact: E,
    interpolant: Interpolant<3>,
}

impl<E: Ephemeris> Interpolated<E> {
    /// `exact` evaluated as `evaluation` says.
    pub fn new(exact: E, evaluation: Evaluation) -> Self {
        Self {
            exact,
            interpolant: Interpolant::new(evaluation),
        }
    }
}

impl<E: Ephemeris> Ephemeris for Interpolated<E> {
    fn position(&self, t_tt_j2000_s: f64) -> Vector3<f64> {
        let p = self.interpolant.eval(t_tt_j2000_s, |t| {
            let r = self.exact.position(t);
            [r.x, r.y, r.z]
        });
        Vector3::from(p)
    }
}
