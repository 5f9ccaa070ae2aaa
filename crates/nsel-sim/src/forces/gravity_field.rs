//! Normalised spherical-harmonic coefficients of the Earth's gravity field, embedded as data.

use crate::{Error, Result};

/// EIGEN-6S to degree and order 12, in the ICGEM format (`data/eigen-6s_deg12.gfc`, which names its
/// source and extraction).
const EIGEN_6S_DEG12: &str = include_str!("../../data/eigen-6s_deg12.gfc");

/// Largest degree held by the embedded field.
pub const MAX_DEGREE: usize = 12;

/// Fully normalised coefficients C_nm, S_nm (Montenbruck & Gill 2000, Eq 3.14 normalisation) with
/// the GM and reference radius of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct GravityField {
    /// GM of the model, m^3/s^2.
    pub gm: f64,
    /// Reference radius, m.
    pub radius: f64,
    /// `c[n][m]`, fully normalised.
    pub c: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1],
    /// `s[n][m]`, fully normalised.
    pub s: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1],
}

impl GravityField {
    /// EIGEN-6S (Foerste et al. 2011), tide-free, GM = 3.986004415e14 m^3/s^2,
    /// R = 6378136.46 m, static part at its epoch 2005-01-01, up to degree and order 12.
    ///
    /// # Errors
    /// [`Error::GravityField`] if the embedded file is malformed (a bug: tested).
    pub fn eigen_6s() -> Result<Self> {
        Self::parse_icgem(EIGEN_6S_DEG12)
    }

    /// Parses the header keys `earth_gravity_constant` and `radius` and the `gfc`/`gfct` rows
    /// (`key n m C S ...`) of an ICGEM file, keeping degrees up to [`MAX_DEGREE`].
    ///
    /// # Errors
    /// [`Error::GravityField`] naming the line of a malformed row or a missing header key.
    pub fn parse_icgem(text: &str) -> Result<Self> {
        let mut gm = None;
        let mut radius = None;
        let mut c = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        let mut s = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        let bad = |line: usize, reason| Error::GravityField { line, reason };
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let mut it = raw.split_whitespace();
            let key = it.next();
            let num = |tok: Option<&str>| -> Result<f64> {
                tok.and_then(|t| t.parse::<f64>().ok())
                    .ok_or_else(|| bad(line, "expected a number"))
            };
            match key {
                Some("earth_gravity_constant") => gm = Some(num(it.next())?),
                Some("radius") => radius = Some(num(it.next())?),
                Some("gfc") | Some("gfct") => {
                    let n = it.next().and_then(|t| t.parse::<usize>().ok());
                    let m = it.next().and_then(|t| t.parse::<usize>().ok());
                    let (Some(n), Some(m)) = (n, m) else {
                        return Err(bad(line, "expected the degree and order"));
                    };
                    if m > n {
                        return Err(bad(line, "order exceeds degree"));
                    }
                    let (cv, sv) = (num(it.next())?, num(it.next())?);
                    if n <= MAX_DEGREE {
                        c[n][m] = cv;
                        s[n][m] = sv;
                    }
                }
                _ => {}
            }
        }
        Ok(Self {
            gm: gm.ok_or_else(|| bad(0, "missing earth_gravity_constant"))?,
            radius: radius.ok_or_else(|| bad(0, "missing radius"))?,
            c,
            s,
        })
    }
}
