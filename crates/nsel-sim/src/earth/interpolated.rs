//! The EME2000 -> Earth-fixed rotation with precession-nutation on cached Chebyshev pieces.

use nalgebra::Matrix3;

use super::{EarthOrientation, TrueOfDate, rotations};
use crate::interpolation::{Evaluation, Interpolant};
use crate::wrap_pi;

/// [`EarthOrientation::eme2000_to_earth_fixed`] as `R3(ERA) M(t)`, with the Earth rotation angle
/// exact (it is cheap and turns once a day) and the nine entries of the EME2000 -> CIRS matrix
/// `M` ([`EarthOrientation::eme2000_to_cirs`]) evaluated as the [`Evaluation`] says: on one-day
/// Chebyshev pieces (see [`crate::interpolation`]), or, when exact, the rotation of
/// [`EarthOrientation::eme2000_to_earth_fixed`] itself. [`TrueOfDate`] likewise, on pieces of its
/// own.
#[derive(Debug, Clone)]
pub struct InterpolatedOrientation {
    orientation: EarthOrientation,
    interpolant: Interpolant<9>,
    true_of_date: Interpolant<10>,
}

impl InterpolatedOrientation {
    /// `orientation` evaluated as `evaluation` says.
    pub fn new(orientation: EarthOrientation, evaluation: Evaluation) -> Self {
        Self {
            orientation,
            interpolant: Interpolant::new(evaluation),
            true_of_date: Interpolant::new(evaluation),
        }
    }

    /// The settings it evaluates.
    pub fn orientation(&self) -> &EarthOrientation {
        &self.orientation
    }

    /// The rotation from EME2000 to the Earth-fixed frame at `t_tt_j2000_s` (s of TT since J2000).
    pub fn eme2000_to_earth_fixed(&self, t_tt_j2000_s: f64) -> Matrix3<f64> {
        if self.interpolant.evaluation() == Evaluation::Exact {
            return self.orientation.eme2000_to_earth_fixed(t_tt_j2000_s);
        }
        let m = self.interpolant.eval(t_tt_j2000_s, |t| {
            let m = self.orientation.eme2000_to_cirs(t);
            core::array::from_fn(|i| m[i])
        });
        rotations::r3(self.orientation.earth_rotation_angle(t_tt_j2000_s))
            * Matrix3::from_column_slice(&m)
    }
}

/// [`EarthOrientation::precession_nutation`] with the nine entries of the matrix and the
/// equation of the origins `GAST - ERA` (IERS 2010 Eq 5.31: precession and nutation only, slow)
/// on the cached pieces, and the Earth rotation angle exact; exact when the evaluation is.
impl TrueOfDate for InterpolatedOrientation {
    fn precession_nutation(&self, t_tt_j2000_s: f64) -> (Matrix3<f64>, f64) {
        if self.true_of_date.evaluation() == Evaluation::Exact {
            return self.orientation.precession_nutation(t_tt_j2000_s);
        }
        let c = self.true_of_date.eval(t_tt_j2000_s, |t| {
            let (m, gast) = self.orientation.precession_nutation(t);
            let origins = wrap_pi(gast - self.orientation.earth_rotation_angle(t));
            core::array::from_fn(|i| if i < 9 { m[i] } else { origins })
        });
        (
            Matrix3::from_column_slice(&c[..9]),
            self.orientation.earth_rotation_angle(t_tt_j2000_s) + c[9],
        )
    }
}
