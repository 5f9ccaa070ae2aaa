//! The primer-vector check of a flown orbit (Lawden's necessary conditions for an optimal impulsive
//! transfer, e.g. Prussing, "Primer Vector Theory and Applications", 2010): on the exact
//! trajectory, with `S(l) = d e_final / d dv(l)` the sensitivity of the final elements (a, xi,
//! eta, zeta, psi) to an impulse at true longitude l (m/s, local frame, the later burns flown as
//! planned), the burns are optimal for the elements they reach only if one multiplier vector nu
//! makes the primer `P(l) = S(l)^T nu` equal the unit direction of every burn and
//! `|P(l)| <= 1` over the orbit.
//!
//! S is taken by central differences of the exact two-body flight (the plan's mu), an impulse of
//! [`PROBE`] inserted at each of [`SAMPLES`] + 1 longitudes of the orbit (both ends) or added to
//! each burn; nu is the least-squares fit of `S_j^T nu = u_j` over the active burns, in rows
//! equilibrated like B's. A fixed-point iteration from the linear plan can settle on a placement
//! that is not optimal: then the fit leaves a residual at the burns, or the primer exceeds 1
//! somewhere.

use alloc::vec::Vec;
use core::f64::consts::TAU;

use nalgebra::{DMatrix, DVector, Matrix5x3, Vector3, Vector5};

use crate::Result;
use crate::plan::flight::config::PlanConfig;
use crate::plan::flight::dynamics::TwoBody;
use crate::plan::flight::two_body::{Waypoint, fly};

/// Longitudes of the orbit at which the primer is evaluated (1 deg apart), besides the burns.
pub const SAMPLES: usize = 360;
/// The probing impulse of the central differences, m/s.
pub const PROBE: f64 = 1e-3;
/// Burns above this fraction of the cost are active (their direction is fitted).
const ACTIVE: f64 = 1e-6;
/// Singular values below this fraction of the largest are left out of the fit.
const RANK: f64 = 1e-12;

/// The primer-vector check of one flown orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PrimerCheck {
    /// `max |P(l)|` over the samples and the burns; at most 1 (to the fit) at an optimum.
    pub max_norm: f64,
    /// Where it is reached, true longitude (rad, unwrapped).
    pub at_longitude: f64,
    /// `max_j |P(l_j) - u_j|` over the active burns: how far the burns are from one primer.
    pub burn_residual: f64,
}

impl PrimerCheck {
    /// Whether the primer condition holds to `tol`: `max |P| <= 1 + tol` and a burn residual
    /// within `tol`.
    pub fn holds(&self, tol: f64) -> bool {
        self.max_norm <= 1.0 + tol && self.burn_residual <= tol
    }

    /// The check of burns `dv` (local frame, m/s) at `longitudes` flown from `start`.
    ///
    /// # Errors
    /// The errors of the flight (an orbit that escapes).
    pub(crate) fn of_orbit(
        start: &Waypoint,
        longitudes: &[f64],
        dv: &[[f64; 3]],
        config: &PlanConfig,
    ) -> Result<Self> {
        let dynamics = TwoBody { mu: config.mu };
        let mut scratch = Vec::with_capacity(longitudes.len() + 1);
        let mut reached = |longitudes: &[f64], dv: &[[f64; 3]]| -> Result<Vector5<f64>> {
            scratch.clear();
            let end = fly(
                start,
                0,
                longitudes,
                dv,
                &dynamics,
                config.mu,
                0.0,
                &mut scratch,
                true,
            )?;
            let n = end.state.to_nonsingular(config.mu)?;
            Ok(Vector5::new(n.a, n.xi, n.eta, n.zeta, n.psi))
        };
        // The sensitivity to an impulse added to burn `at` of (longitudes, dv).
        let mut sensitivity =
            |longitudes: &[f64], dv: &[[f64; 3]], at: usize| -> Result<Matrix5x3<f64>> {
                let mut s = Matrix5x3::zeros();
                let mut probe = dv.to_vec();
                for k in 0..3 {
                    probe[at][k] = dv[at][k] + PROBE;
                    let plus = reached(longitudes, &probe)?;
                    probe[at][k] = dv[at][k] - PROBE;
                    let minus = reached(longitudes, &probe)?;
                    probe[at][k] = dv[at][k];
                    s.set_column(k, &((plus - minus) / (2.0 * PROBE)));
                }
                Ok(s)
            };
        let cost: f64 = dv.iter().map(|d| Vector3::from(*d).norm()).sum();
        let mut burns = Vec::new();
        for (j, d) in dv.iter().enumerate() {
            let d = Vector3::from(*d);
            if d.norm() > ACTIVE * cost {
                burns.push((longitudes[j], sensitivity(longitudes, dv, j)?, d / d.norm()));
            }
        }
        let mut samples = Vec::with_capacity(SAMPLES + 1);
        for k in 0..=SAMPLES {
            let l = start.longitude + TAU * k as f64 / SAMPLES as f64;
            if longitudes.contains(&l) {
                continue;
            }
            let at = longitudes.partition_point(|&x| x < l);
            let mut ls = longitudes.to_vec();
            ls.insert(at, l);
            let mut ds = dv.to_vec();
            ds.insert(at, [0.0; 3]);
            samples.push((l, sensitivity(&ls, &ds, at)?));
        }
        // Rows equilibrated by the largest sensitivity of each element.
        let scale = Vector5::from_fn(|i, _| {
            let m = burns
                .iter()
                .map(|b| b.1.row(i).amax())
                .chain(samples.iter().map(|s| s.1.row(i).amax()))
                .fold(0.0, f64::max);
            if m > 0.0 { 1.0 / m } else { 0.0 }
        });
        let scaled = |s: &Matrix5x3<f64>| Matrix5x3::from_fn(|i, k| s[(i, k)] * scale[i]);
        let mut a = DMatrix::zeros(3 * burns.len(), 5);
        let mut u = DVector::zeros(3 * burns.len());
        for (j, (_, s, dir)) in burns.iter().enumerate() {
            a.view_mut((3 * j, 0), (3, 5))
                .copy_from(&scaled(s).transpose());
            u.rows_mut(3 * j, 3).copy_from(dir);
        }
        let nu = if burns.is_empty() {
            Vector5::zeros()
        } else {
            let svd = a.clone().svd(true, true);
            let top = svd.singular_values.amax();
            let x = svd
                .solve(&u, RANK * top)
                .unwrap_or_else(|_| DVector::zeros(5));
            Vector5::from_column_slice(x.as_slice())
        };
        let primer = |s: &Matrix5x3<f64>| scaled(s).transpose() * nu;
        let (mut max_norm, mut at_longitude, mut burn_residual) = (0.0, start.longitude, 0.0f64);
        for (l, s, dir) in &burns {
            let p = primer(s);
            burn_residual = burn_residual.max((p - dir).norm());
            if p.norm() > max_norm {
                (max_norm, at_longitude) = (p.norm(), *l);
            }
        }
        for (l, s) in &samples {
            let p = primer(s);
            if p.norm() > max_norm {
                (max_norm, at_longitude) = (p.norm(), *l);
            }
        }
        Ok(Self {
            max_norm,
            at_longitude,
            burn_residual,
        })
    }
}
