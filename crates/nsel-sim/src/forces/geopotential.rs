//! The non-central part of the geopotential, by the Cunningham V/W recursion.

use nalgebra::{Matrix3, Vector3};

use super::ForceModel;
use super::gravity_field::{GravityField, MAX_DEGREE};
use crate::earth::{EarthOrientation, InterpolatedOrientation};
use crate::interpolation::Evaluation;
use crate::{Error, Result};

/// Size of the V/W tables: degree up to `MAX_DEGREE + 1`.
const SIZE: usize = MAX_DEGREE + 2;

type Table = [[f64; SIZE]; SIZE];

/// Spherical-harmonic gravity to degree `n` and order `m`, without the central term (n = 0) and
/// without degree 1 (zero for a geocentric frame).
///
/// Evaluated in the Earth-fixed frame of an [`EarthOrientation`] and rotated back to EME2000; the
/// precession-nutation part of the rotation is interpolated ([`InterpolatedOrientation`]) unless
/// [`Geopotential::with_evaluation`] asks for [`Evaluation::Exact`].
/// The recursion is that of Cunningham (1970) as given in Montenbruck & Gill 2000, Eqs 3.29-3.31
/// (V and W), with the acceleration of Eq 3.33 and the potential of Eq 3.28; the normalised
/// coefficients are converted to conventional ones in the constructor (Eq 3.14). At degree <= 12
/// the un-normalised recursion is exact to rounding (its instability appears only beyond degree ~60).
/// The harmonics use the field's own GM and radius.
#[derive(Debug, Clone)]
pub struct Geopotential {
    degree: usize,
    order: usize,
    gm: f64,
    radius: f64,
    /// Un-normalised C_nm, S_nm; the central and degree-1 terms are zero.
    c: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1],
    s: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1],
    frame: InterpolatedOrientation,
}

/// The normalisation factor N_nm = sqrt((2 - delta_0m)(2n + 1)(n - m)!/(n + m)!) with
/// C_nm = N_nm Cbar_nm (Montenbruck & Gill Eq 3.14).
fn normalisation(n: usize, m: usize) -> f64 {
    let k = if m == 0 { 1.0 } else { 2.0 };
    // (n - m)!/(n + m)! as a product, to stay finite.
    let ratio: f64 = ((n - m + 1)..=(n + m)).map(|j| 1.0 / j as f64).product();
    (k * (2 * n + 1) as f64 * ratio).sqrt()
}

impl Geopotential {
    /// Builds the model from a field, truncated to `degree` x `order`.
    ///
    /// # Errors
    /// [`Error::DegreeTooHigh`] if `degree > MAX_DEGREE` or `order > degree`.
    pub fn new(
        field: &GravityField,
        degree: usize,
        order: usize,
        orientation: EarthOrientation,
    ) -> Result<Self> {
        if degree > MAX_DEGREE || order > degree {
            return Err(Error::DegreeTooHigh {
                degree,
                order,
                max: MAX_DEGREE,
            });
        }
        let mut c = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        let mut s = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        for n in 2..=degree {
            for m in 0..=n.min(order) {
                let k = normalisation(n, m);
                c[n][m] = k * field.c[n][m];
                s[n][m] = k * field.s[n][m];
            }
        }
        Ok(Self {
            degree,
            order,
            gm: field.gm,
            radius: field.radius,
            c,
            s,
            frame: InterpolatedOrientation::new(orientation, Evaluation::Interpolated),
        })
    }

    /// The same model with its Earth orientation evaluated as `evaluation` says.
    #[must_use]
    pub fn with_evaluation(mut self, evaluation: Evaluation) -> Self {
        self.frame = InterpolatedOrientation::new(*self.frame.orientation(), evaluation);
        self
    }

    /// The V_nm, W_nm of Montenbruck & Gill Eqs 3.29-3.31 for the Earth-fixed position `r` (m),
    /// to degree `n_max` and order `m_max`.
    fn vw(&self, r: &Vector3<f64>, n_max: usize, m_max: usize) -> (Table, Table) {
        let mut v = [[0.0; SIZE]; SIZE];
        let mut w = [[0.0; SIZE]; SIZE];
        let r2 = r.norm_squared();
        let rho = self.radius * self.radius / r2;
        let (x0, y0, z0) = (
            self.radius * r.x / r2,
            self.radius * r.y / r2,
            self.radius * r.z / r2,
        );
        v[0][0] = self.radius / r2.sqrt();
        for m in 0..=m_max {
            if m > 0 {
                // Eq 3.30: the sectorial terms.
                let f = (2 * m - 1) as f64;
                v[m][m] = f * (x0 * v[m - 1][m - 1] - y0 * w[m - 1][m - 1]);
                w[m][m] = f * (x0 * w[m - 1][m - 1] + y0 * v[m - 1][m - 1]);
            }
            // Eq 3.31: the recursion in degree.
            if m < n_max {
                let f = (2 * m + 1) as f64;
                v[m + 1][m] = f * z0 * v[m][m];
                w[m + 1][m] = f * z0 * w[m][m];
            }
            for n in (m + 2)..=n_max {
                let a = (2 * n - 1) as f64 / (n - m) as f64;
                let b = (n + m - 1) as f64 / (n - m) as f64;
                v[n][m] = a * z0 * v[n - 1][m] - b * rho * v[n - 2][m];
                w[n][m] = a * z0 * w[n - 1][m] - b * rho * w[n - 2][m];
            }
        }
        (v, w)
    }

    /// Non-central potential, m^2/s^2, at the Earth-fixed position `r_ef` (m)
    /// (Montenbruck & Gill Eq 3.28 without n = 0). Sign: positive potential, a = +grad U.
    pub fn potential_earth_fixed(&self, r_ef: &Vector3<f64>) -> f64 {
        let (v, w) = self.vw(r_ef, self.degree, self.order);
        let mut u = 0.0;
        for n in 2..=self.degree {
            for m in 0..=n.min(self.order) {
                u += self.c[n][m] * v[n][m] + self.s[n][m] * w[n][m];
            }
        }
        self.gm / self.radius * u
    }

    /// Non-central acceleration, m/s^2, in the Earth-fixed frame, at the Earth-fixed position
    /// `r_ef` (m) (Montenbruck & Gill Eq 3.33).
    pub fn acceleration_earth_fixed(&self, r_ef: &Vector3<f64>) -> Vector3<f64> {
        let (v, w) = self.vw(r_ef, self.degree + 1, self.order + 1);
        let (mut ax, mut ay, mut az) = (0.0, 0.0, 0.0);
        for n in 2..=self.degree {
            for m in 0..=n.min(self.order) {
                let (c, s) = (self.c[n][m], self.s[n][m]);
                if m == 0 {
                    ax -= c * v[n + 1][1];
                    ay -= c * w[n + 1][1];
                } else {
                    let fac = ((n - m + 1) * (n - m + 2)) as f64;
                    ax += 0.5
                        * ((-c * v[n + 1][m + 1] - s * w[n + 1][m + 1])
                            + fac * (c * v[n + 1][m - 1] + s * w[n + 1][m - 1]));
                    ay += 0.5
                        * ((-c * w[n + 1][m + 1] + s * v[n + 1][m + 1])
                            + fac * (-c * w[n + 1][m - 1] + s * v[n + 1][m - 1]));
                }
                az += (n - m + 1) as f64 * (-c * v[n + 1][m] - s * w[n + 1][m]);
            }
        }
        self.gm / (self.radius * self.radius) * Vector3::new(ax, ay, az)
    }

    /// The EME2000 -> Earth-fixed rotation this model uses at `t_tt_j2000_s`.
    pub fn rotation(&self, t_tt_j2000_s: f64) -> Matrix3<f64> {
        self.frame.eme2000_to_earth_fixed(t_tt_j2000_s)
    }
}

impl ForceModel for Geopotential {
    fn acceleration(&self, t_tt_j2000_s: f64, r: &Vector3<f64>, _v: &Vector3<f64>) -> Vector3<f64> {
        let rot = self.rotation(t_tt_j2000_s);
        rot.transpose() * self.acceleration_earth_fixed(&(rot * r))
    }
}
