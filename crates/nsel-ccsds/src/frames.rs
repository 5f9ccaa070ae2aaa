//! Inertial reference frames: EME2000 (nsel's frame), GCRF and ICRF, and the frame bias between
//! them; and the RTN basis of a state, in which maneuvers are given.

use crate::error::{Error, Result};

/// The reference frames nsel reads. EME2000 is nsel's inertial frame; the other two are rotated to
/// it by the constant frame bias ([`frame_bias`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Frame {
    /// Earth Mean Equator and Equinox of J2000 (CCSDS `EME2000`).
    Eme2000,
    /// Geocentric Celestial Reference Frame (CCSDS `GCRF`).
    Gcrf,
    /// International Celestial Reference Frame (CCSDS `ICRF`). Centred at the Earth (the message's
    /// `CENTER_NAME`) its axes are those of the GCRF.
    Icrf,
}

impl Frame {
    /// Reads a CCSDS `REF_FRAME` value (SANA orbit-centre reference frames).
    ///
    /// `J2000`, which some tools write for EME2000 (Orekit reads it so), is read as EME2000.
    ///
    /// # Errors
    /// [`Error::UnsupportedFrame`] naming the frame for anything but `EME2000`, `J2000`, `GCRF`,
    /// `ICRF` (ITRF*, TOD, MOD, TEME, ... need Earth orientation, which nsel does not model yet).
    pub fn from_ccsds_name(name: &str) -> Result<Self> {
        match name {
            "EME2000" | "J2000" => Ok(Self::Eme2000),
            "GCRF" => Ok(Self::Gcrf),
            "ICRF" => Ok(Self::Icrf),
            _ => Err(Error::UnsupportedFrame {
                frame: name.to_string(),
            }),
        }
    }

    /// The CCSDS `REF_FRAME` value.
    pub fn ccsds_name(self) -> &'static str {
        match self {
            Self::Eme2000 => "EME2000",
            Self::Gcrf => "GCRF",
            Self::Icrf => "ICRF",
        }
    }

    /// The rotation matrix taking a vector in this frame to EME2000 (`x_eme2000 = M x`).
    pub fn to_eme2000(self) -> [[f64; 3]; 3] {
        match self {
            Self::Eme2000 => IDENTITY,
            Self::Gcrf | Self::Icrf => frame_bias(),
        }
    }

    /// A vector of this frame expressed in EME2000.
    pub fn vector_to_eme2000(self, x: [f64; 3]) -> [f64; 3] {
        mat_vec(&self.to_eme2000(), x)
    }
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Milliarcseconds to radians.
const MAS: f64 = core::f64::consts::PI / (180.0 * 3600.0 * 1000.0);

/// Frame-bias offsets of IERS Conventions (2010), IERS Technical Note 36, chapter 5 (Eq 5.21, the
/// values SOFA/ERFA use):
/// the ICRS right ascension of the J2000 mean equinox `dα0` and the celestial pole offsets `ξ0`,
/// `η0` at J2000.0.
pub const FRAME_BIAS_DALPHA0_MAS: f64 = -14.6;
/// `ξ0` of IERS Conventions (2010) Eq 5.21, in mas.
pub const FRAME_BIAS_XI0_MAS: f64 = -16.6170;
/// `η0` of IERS Conventions (2010) Eq 5.21, in mas.
pub const FRAME_BIAS_ETA0_MAS: f64 = -6.8192;

/// The frame-bias matrix B: `x_EME2000 = B x_GCRS` (IERS Conventions 2010, Eqs 5.22-5.24:
/// `B = R1(-η0) R2(ξ0) R3(dα0)`, whose second-order expansion the test checks). It is constant: a
/// rotation of about 23 mas (1.1e-7 rad, 4.7 m at the GEO radius). The test
/// `frame_bias_matches_the_second_order_form_of_eq_5_24` holds it to the second-order matrix
/// (as SOFA's `iauBp00` and NOVAS's `frame_tie` build it).
pub fn frame_bias() -> [[f64; 3]; 3] {
    let da = FRAME_BIAS_DALPHA0_MAS * MAS;
    let xi = FRAME_BIAS_XI0_MAS * MAS;
    let eta = FRAME_BIAS_ETA0_MAS * MAS;
    mat_mul(&mat_mul(&rot1(-eta), &rot2(xi)), &rot3(da))
}

/// Elementary rotation about x (IERS Conventions 2010, section 5.1 sign convention).
fn rot1(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]
}

/// Elementary rotation about y.
fn rot2(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]
}

/// Elementary rotation about z.
fn rot3(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

pub(crate) fn mat_vec(m: &[[f64; 3]; 3], x: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * x[0] + m[i][1] * x[1] + m[i][2] * x[2])
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (n > 0.0 && n.is_finite()).then(|| a.map(|x| x / n))
}

/// The RTN basis of a state (CCSDS 502.0-B-3 Annex A, `RTN`): R along r, N along r x v, T = N x R.
/// This is the frame of the pre-burn state at ignition in which OPM maneuvers are given.
///
/// # Arguments
/// * `r`, `v`: position and velocity in an inertial frame (any units).
///
/// # Returns
/// The rows `[R, T, N]`, unit vectors in that inertial frame, or `None` when r is zero or r and v
/// are parallel (no orbit plane).
pub fn rtn_basis(r: [f64; 3], v: [f64; 3]) -> Option<[[f64; 3]; 3]> {
    let radial = unit(r)?;
    let normal = unit(cross(r, v))?;
    let transverse = cross(normal, radial);
    Some([radial, transverse, normal])
}

/// An RTN vector (a burn's dv) expressed in the inertial frame of `r`, `v`:
/// `dv = dv_R R + dv_T T + dv_N N` with the basis of [`rtn_basis`].
///
/// Units: `dv_rtn` in any unit; the result is in the same unit.
pub fn rtn_to_inertial(r: [f64; 3], v: [f64; 3], dv_rtn: [f64; 3]) -> Option<[f64; 3]> {
    let [rr, t, n] = rtn_basis(r, v)?;
    Some([0, 1, 2].map(|i| dv_rtn[0] * rr[i] + dv_rtn[1] * t[i] + dv_rtn[2] * n[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn frame_bias_is_a_rotation() {
        let b = frame_bias();
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| b[i][k] * b[j][k]).sum();
                assert!(
                    close(dot, f64::from(u8::from(i == j)), 1e-15),
                    "B B^T at {i},{j}"
                );
            }
        }
        let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
            - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
            + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
        assert!(close(det, 1.0, 1e-15));
    }

    #[test]
    fn frame_bias_matches_the_second_order_form_of_eq_5_24() {
        let (da, xi, eta) = (-14.6 * MAS, -16.6170 * MAS, -6.8192 * MAS);
        let expected = [
            [1.0 - 0.5 * (da * da + xi * xi), da, -xi],
            [-da - eta * xi, 1.0 - 0.5 * (da * da + eta * eta), -eta],
            [
                xi - eta * da,
                eta + xi * da,
                1.0 - 0.5 * (eta * eta + xi * xi),
            ],
        ];
        let b = frame_bias();
        for i in 0..3 {
            for j in 0..3 {
                // Third-order terms are ~1e-21; the diagonal is near 1, where an ulp is 1.1e-16.
                let tol = if i == j { 2.3e-16 } else { 1e-20 };
                assert!(close(b[i][j], expected[i][j], tol), "{i},{j}");
            }
        }
    }

    #[test]
    fn frame_bias_is_23_mas_or_4_7_m_at_geo() {
        let b = frame_bias();
        let trace = b[0][0] + b[1][1] + b[2][2];
        let angle_mas = ((trace - 1.0) / 2.0).clamp(-1.0, 1.0).acos() / MAS;
        // acos near 1 loses digits; the exact magnitude is sqrt(da^2 + xi^2 + eta^2) = 23.15 mas.
        assert!(close(angle_mas, 23.15, 0.2), "{angle_mas}");
        let r = [42_164_137.0, 0.0, 0.0];
        let moved = Frame::Gcrf.vector_to_eme2000(r);
        let d = ((moved[0] - r[0]).powi(2) + (moved[1] - r[1]).powi(2) + (moved[2] - r[2]).powi(2))
            .sqrt();
        // Along x only dα0 and ξ0 act: 42164 km * 22.1 mas = 4.5 m; the largest offset is 4.7 m.
        assert!((4.0..4.8).contains(&d), "{d}");
        assert_eq!(Frame::Eme2000.vector_to_eme2000(r), r);
    }

    #[test]
    fn frames_by_name() {
        assert_eq!(Frame::from_ccsds_name("GCRF").unwrap(), Frame::Gcrf);
        assert_eq!(Frame::from_ccsds_name("ICRF").unwrap().ccsds_name(), "ICRF");
        assert_eq!(Frame::from_ccsds_name("J2000").unwrap(), Frame::Eme2000);
        for name in ["ITRF2000", "ITRF-93", "TOD", "TEME", "MOD", "eme2000"] {
            let err = Frame::from_ccsds_name(name).unwrap_err();
            assert_eq!(
                err,
                Error::UnsupportedFrame {
                    frame: name.to_string()
                }
            );
            assert!(err.to_string().contains(name));
        }
    }

    #[test]
    fn rtn_basis_of_an_inclined_orbit() {
        let r = [7000.0, 1000.0, 500.0];
        let v = [-1.0, 7.0, 2.0];
        let [rr, t, n] = rtn_basis(r, v).unwrap();
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        for (a, b) in [(rr, t), (t, n), (n, rr)] {
            assert!(close(dot(a, b), 0.0, 1e-15));
        }
        assert!(close(dot(rr, r), dot(r, r).sqrt(), 1e-9));
        assert!(dot(t, v) > 0.0, "T points along the motion");
        assert!(close(dot(n, v), 0.0, 1e-15) && close(dot(n, r), 0.0, 1e-12));
        assert_eq!(
            cross(rr, t).map(|x| (x * 1e12).round()),
            n.map(|x| (x * 1e12).round())
        );
    }

    #[test]
    fn rtn_to_inertial_on_a_circular_equatorial_orbit() {
        let r = [42_164_137.0, 0.0, 0.0];
        let v = [0.0, 3074.66, 0.0];
        assert_eq!(
            rtn_to_inertial(r, v, [0.0, 1.5, 0.0]).unwrap(),
            [0.0, 1.5, 0.0]
        );
        assert_eq!(
            rtn_to_inertial(r, v, [2.0, 0.0, 0.0]).unwrap(),
            [2.0, 0.0, 0.0]
        );
        assert_eq!(
            rtn_to_inertial(r, v, [0.0, 0.0, 0.5]).unwrap(),
            [0.0, 0.0, 0.5]
        );
        assert!(rtn_basis(r, [1.0, 0.0, 0.0]).is_none());
        assert!(rtn_basis([0.0; 3], v).is_none());
    }
}
