//! The second-order cone (t, v), `||v|| <= t`: Nesterov-Todd scaling, the Jordan algebra and the
//! step to the cone boundary.

use nalgebra::{Vector3, Vector4};

use super::kkt::{Packed, PackedMatrix};
use super::working_set::Member;
use crate::math::sqrt;
use crate::{Error, Result, SolverStatus};

/// Nesterov-Todd scaling of a cone pair (x, s): `W = eta^(1/2) H(w)` with `W s = W^-1 x`, where
/// `H(w)` is the hyperbolic rotation taking e = (1, 0) to w (`det w = 1`, `H(w)^2 = 2 w w^T - J`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Scaling {
    /// `eta^(1/2)`.
    pub(super) root_eta: f64,
    /// `eta = (det x / det s)^(1/2)`.
    pub(super) eta: f64,
    /// The scaling point w, `det w = 1`.
    pub(super) w: Vector4<f64>,
    /// `1 / (1 + w_t)`.
    pub(super) rotation: f64,
    /// `det lambda = (det x det s)^(1/2)`.
    pub(super) det_lambda: f64,
}

impl Scaling {
    /// The scaling of (x, s) given `det x`, `det s`; a numerical error unless both are interior.
    pub(super) fn new(x: &Vector4<f64>, det_x: f64, s: &Vector4<f64>, det_s: f64) -> Result<Self> {
        if !(det_x > 0.0 && det_s > 0.0 && x[0] > 0.0 && s[0] > 0.0) {
            return Err(Error::Solver {
                status: SolverStatus::NumericalError,
            });
        }
        let (root_x, root_s) = (sqrt(det_x), sqrt(det_s));
        let xb = x * (1.0 / root_x);
        let sb = s * (1.0 / root_s);
        let gamma = sqrt(0.5 * (1.0 + xb.dot(&sb)));
        let w = (xb + reflect(&sb)) * (0.5 / gamma);
        let eta = root_x / root_s;
        Ok(Self {
            root_eta: sqrt(eta),
            eta,
            w,
            rotation: 1.0 / (1.0 + w[0]),
            det_lambda: root_x * root_s,
        })
    }

    /// The identity scaling (a placeholder before the first iteration).
    pub(super) fn identity() -> Self {
        Self {
            root_eta: 1.0,
            eta: 1.0,
            w: Vector4::new(1.0, 0.0, 0.0, 0.0),
            rotation: 0.5,
            det_lambda: 1.0,
        }
    }

    /// `W z = eta^(1/2) H(w) z`, where
    /// `H(w) z = (w_t z_t + w_v . z_v, z_v + (z_t + w_v . z_v / (1 + w_t)) w_v)`.
    pub(super) fn apply(&self, z: &Vector4<f64>) -> Vector4<f64> {
        let (wv, zv) = (tail(&self.w), tail(z));
        let d = wv.dot(&zv);
        let v = (zv + wv * (z[0] + d * self.rotation)) * self.root_eta;
        Vector4::new((self.w[0] * z[0] + d) * self.root_eta, v.x, v.y, v.z)
    }

    /// `W^2 z = eta (2 w (w . z) - J z)`.
    pub(super) fn apply_square(&self, z: &Vector4<f64>) -> Vector4<f64> {
        (self.w * (2.0 * self.w.dot(z)) - reflect(z)) * self.eta
    }

    /// Adds the member's term of the normal matrix, `block (W^2)_vv block^T` with
    /// `(W^2)_vv = eta (I + 2 w_v w_v^T)`.
    pub(super) fn add_normal_term<const M: usize>(&self, m: &Member<M>, normal: &mut PackedMatrix) {
        let eta = self.eta;
        let g = m.block * tail(&self.w);
        for ((n, &gram), &(i, k)) in normal.iter_mut().zip(&m.gram).zip(Packed::<M>::pairs()) {
            *n += eta * (gram + 2.0 * g[i] * g[k]);
        }
    }
}

/// The cone point (t, v).
pub(super) fn lift(t: f64, v: &Vector3<f64>) -> Vector4<f64> {
    Vector4::new(t, v.x, v.y, v.z)
}

/// The vector part v of a cone point (t, v).
pub(super) fn tail(z: &Vector4<f64>) -> Vector3<f64> {
    Vector3::new(z[1], z[2], z[3])
}

/// `J z = (t, -v)`.
pub(super) fn reflect(z: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(z[0], -z[1], -z[2], -z[3])
}

/// `det z = t^2 - ||v||^2`, factored against cancellation.
pub(super) fn det(z: &Vector4<f64>) -> f64 {
    let n = tail(z).norm();
    (z[0] - n) * (z[0] + n)
}

/// Jordan product `a o b = (a . b, a_t b_v + b_t a_v)`.
pub(super) fn jordan(a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
    let v = tail(b) * a[0] + tail(a) * b[0];
    Vector4::new(a.dot(b), v.x, v.y, v.z)
}

/// The u with `l o u = r` (l in the cone interior, `det_l = det l`).
pub(super) fn jordan_solve(l: &Vector4<f64>, det_l: f64, r: &Vector4<f64>) -> Vector4<f64> {
    let (lv, rv) = (tail(l), tail(r));
    let u0 = (l[0] * r[0] - lv.dot(&rv)) / det_l;
    let uv = (rv - lv * u0) * (1.0 / l[0]);
    Vector4::new(u0, uv.x, uv.y, uv.z)
}

/// Largest a >= 0 with z + a dz in the cone (z in its interior, `det_z = det z`); infinite if
/// every a is. The smallest positive root of `det(z + a dz) = det z + 2 b a + det(dz) a^2`,
/// `b = z^T J dz`, written without cancellation.
pub(super) fn cone_step(z: &Vector4<f64>, dz: &Vector4<f64>, det_z: f64) -> f64 {
    let b = z[0] * dz[0] - tail(z).dot(&tail(dz));
    let q = dz[0] * dz[0] - tail(dz).norm_squared();
    let disc = b * b - q * det_z;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    let root = sqrt(disc);
    if b < 0.0 {
        det_z / (root - b)
    } else if q < 0.0 {
        (b + root) / -q
    } else {
        f64::INFINITY
    }
}
