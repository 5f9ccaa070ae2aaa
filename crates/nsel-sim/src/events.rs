//! Root finding on the dense output: where a scalar event function of (t, y) crosses zero inside
//! one step. The integrator knows nothing of it.

use nalgebra::SVector;

use crate::integrator::DenseStep;

/// Time tolerance of the event search, in the units of t (1 us for seconds).
pub const TIME_TOLERANCE: f64 = 1e-6;

/// The time in [`ta`, `tb`] (inside `step`) where `g(t, y(t))` crosses zero, given
/// `ga = g(ta) <= 0 < gb = g(tb)` or the reverse. Illinois variant of regula falsi
/// (Dowell & Jarratt 1971, BIT 11, 168), stopped when the bracket is below [`TIME_TOLERANCE`] or g
/// vanishes.
pub fn find_crossing<const N: usize, G>(
    step: &DenseStep<N>,
    g: &G,
    (mut ta, mut ga): (f64, f64),
    (mut tb, mut gb): (f64, f64),
) -> f64
where
    G: Fn(f64, &SVector<f64, N>) -> f64,
{
    let mut side = 0i8;
    for _ in 0..200 {
        if (tb - ta).abs() <= TIME_TOLERANCE {
            break;
        }
        let t = (ta * gb - tb * ga) / (gb - ga);
        let t = if t > ta.min(tb) && t < ta.max(tb) {
            t
        } else {
            0.5 * (ta + tb)
        };
        let gt = g(t, &step.interpolate(t));
        if gt == 0.0 {
            return t;
        }
        if (gt > 0.0) == (gb > 0.0) {
            tb = t;
            gb = gt;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            ta = t;
            ga = gt;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    if ga.abs() < gb.abs() { ta } else { tb }
}
