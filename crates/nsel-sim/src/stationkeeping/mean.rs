//! Mean elements: the osculating quantities of a perturbed trajectory, averaged over one orbit
//! (a sidereal day at GEO) to remove the short-period terms, and the longitude parabola fitted to
//! a free drift.
//!
//! Each sample of a trajectory is turned into a [`Point`]: the sub-satellite longitude (offset
//! from the slot) and latitude in the Earth-fixed frame, and the osculating semi-major axis,
//! eccentricity vector and inclination vector, the last two about the true equator and equinox of
//! date (not EME2000: at 2027 the two equators differ by about 0.1 deg, as much as the box).
//! The mean of a quantity at `t` is its average over the window `[t - P/2, t + P/2]` with
//! `P` = [`SIDEREAL_DAY_S`] (trapezoidal rule on the samples, the window's ends interpolated),
//! which removes the first-order short-period terms of the geopotential and the diurnal terms of
//! the Sun and Moon (Soop, "Handbook of Geostationary Orbits", 1994, Sec 3.1, defines the mean
//! elements of station keeping the same way, as daily means).

use nalgebra::{SMatrix, SVector, Vector3};

use crate::earth::{TrueOfDate, rotations};
use crate::propagator::Sample;
use crate::{Error, Result, wrap_pi};

/// The sidereal day, s (IERS 2010 Table 1.1 rotation rate: 2 pi / 7.292115e-5 rad/s).
pub const SIDEREAL_DAY_S: f64 = core::f64::consts::TAU / crate::earth::EARTH_ROTATION_RATE;

/// One sample of a trajectory as station keeping sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Time, s of TT since J2000.
    pub t_tt_j2000_s: f64,
    /// Sub-satellite (geocentric, Earth-fixed) east longitude minus the slot's, wrapped to
    /// (-pi, pi], rad.
    pub longitude_offset: f64,
    /// Geocentric latitude above the Earth-fixed (true) equator, rad.
    pub latitude: f64,
    /// Osculating semi-major axis, m (vis-viva).
    pub a: f64,
    /// Osculating eccentricity (Laplace) vector, x and y about the true equator and equinox of
    /// date: (e cos(raan + argp), e sin(raan + argp)).
    pub e_vector: [f64; 2],
    /// Osculating inclination vector about the true equator and equinox of date: the x and y
    /// components of the unit angular momentum, (sin i sin raan, -sin i cos raan).
    pub i_vector: [f64; 2],
}

impl Point {
    /// The point of the EME2000 state `sample` for the slot at east longitude `slot` (rad), with
    /// the true equator and equinox of date and GAST from `orientation` (an
    /// [`crate::earth::EarthOrientation`], or an [`crate::earth::InterpolatedOrientation`] for
    /// many points).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a state that is not a bound orbit.
    pub fn new(sample: &Sample, slot: f64, mu: f64, orientation: &impl TrueOfDate) -> Result<Self> {
        let t = sample.t_tt_j2000_s;
        let (r, v) = (sample.state.r, sample.state.v);
        let (to_true, gast) = orientation.precession_nutation(t);
        let r_tod = to_true * r;
        let ef = rotations::r3(gast) * r_tod;
        let inv_a = 2.0 / r.norm() - v.norm_squared() / mu;
        if !(inv_a > 0.0 && inv_a.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "state",
                value: inv_a,
                reason: "the orbit must be bound (1/a > 0)",
            });
        }
        let h = r.cross(&v);
        let e: Vector3<f64> = to_true * (v.cross(&h) / mu - r / r.norm());
        let w: Vector3<f64> = to_true * (h / h.norm());
        Ok(Self {
            t_tt_j2000_s: t,
            longitude_offset: wrap_pi(ef.y.atan2(ef.x) - slot),
            latitude: ef.z.atan2(ef.x.hypot(ef.y)),
            a: 1.0 / inv_a,
            e_vector: [e.x, e.y],
            i_vector: [w.x, w.y],
        })
    }
}

/// Mean (orbit-averaged) values at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanElements {
    /// Centre of the averaging window, s of TT since J2000.
    pub t_tt_j2000_s: f64,
    /// Mean semi-major axis, m.
    pub a: f64,
    /// Mean eccentricity vector (true equator and equinox of date).
    pub e_vector: [f64; 2],
    /// Mean inclination vector (true equator and equinox of date).
    pub i_vector: [f64; 2],
    /// Mean longitude offset from the slot, rad.
    pub longitude_offset: f64,
}

/// The mean elements at `t` (s of TT since J2000): the average of `points` (in time order, equally
/// spaced or not) over `[t - P/2, t + P/2]`, P = [`SIDEREAL_DAY_S`].
///
/// # Errors
/// [`Error::InvalidParameter`] if the points do not cover the window.
pub fn mean_elements(points: &[Point], t: f64) -> Result<MeanElements> {
    let (lo, hi) = (t - 0.5 * SIDEREAL_DAY_S, t + 0.5 * SIDEREAL_DAY_S);
    let covered = points.first().is_some_and(|p| p.t_tt_j2000_s <= lo + 1e-6)
        && points.last().is_some_and(|p| p.t_tt_j2000_s >= hi - 1e-6);
    if !covered {
        return Err(Error::InvalidParameter {
            name: "t",
            value: t,
            reason: "the trajectory must cover a sidereal day centred on the time",
        });
    }
    let values = |p: &Point| {
        SVector::<f64, 6>::new(
            p.a,
            p.e_vector[0],
            p.e_vector[1],
            p.i_vector[0],
            p.i_vector[1],
            p.longitude_offset,
        )
    };
    let mut sum = SVector::<f64, 6>::zeros();
    for pair in points.windows(2) {
        let (p0, p1) = (&pair[0], &pair[1]);
        let (t0, t1) = (p0.t_tt_j2000_s, p1.t_tt_j2000_s);
        let (a, b) = (t0.max(lo), t1.min(hi));
        if b <= a || t1 <= t0 {
            continue;
        }
        let (y0, y1) = (values(p0), values(p1));
        let at = |s: f64| y0 + (y1 - y0) * ((s - t0) / (t1 - t0));
        sum += (at(a) + at(b)) * (0.5 * (b - a));
    }
    let m = sum / (hi - lo);
    Ok(MeanElements {
        t_tt_j2000_s: t,
        a: m[0],
        e_vector: [m[1], m[2]],
        i_vector: [m[3], m[4]],
        longitude_offset: m[5],
    })
}

/// The mean longitude motion of a free drift: `L(t) = c0 + c1 s + c2 s^2` with `s = t - t_ref`,
/// fitted by least squares to the sub-satellite longitude together with the daily terms
/// (cos and sin of `w s` and `2 w s`, `w = 2 pi / P`) that the eccentricity and the
/// inclination put on it (Soop 1994, Sec 3.4: the longitude is a parabola plus a daily
/// oscillation of amplitude 2e).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudeFit {
    /// The time origin, s of TT since J2000.
    pub t_ref: f64,
    /// Mean longitude offset at `t_ref`, rad.
    pub offset: f64,
    /// Mean drift rate at `t_ref`, rad/s.
    pub rate: f64,
    /// Longitude acceleration, rad/s^2.
    pub acceleration: f64,
}

impl LongitudeFit {
    /// Fits `points` (at least two days of them).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for fewer than two days or a singular fit.
    pub fn new(points: &[Point]) -> Result<Self> {
        let span = match (points.first(), points.last()) {
            (Some(a), Some(b)) => b.t_tt_j2000_s - a.t_tt_j2000_s,
            _ => 0.0,
        };
        if span.is_nan() || span < 2.0 * SIDEREAL_DAY_S {
            return Err(Error::InvalidParameter {
                name: "points",
                value: span,
                reason: "a longitude fit needs at least two days of trajectory",
            });
        }
        let t_ref = points[0].t_tt_j2000_s;
        let w = core::f64::consts::TAU / SIDEREAL_DAY_S;
        // Time in days keeps the normal equations well scaled.
        let mut normal = SMatrix::<f64, 7, 7>::zeros();
        let mut rhs = SVector::<f64, 7>::zeros();
        for p in points {
            let s = p.t_tt_j2000_s - t_ref;
            let d = s / 86_400.0;
            let (s1, c1) = (w * s).sin_cos();
            let (s2, c2) = (2.0 * w * s).sin_cos();
            let row = SVector::<f64, 7>::from([1.0, d, d * d, c1, s1, c2, s2]);
            normal += row * row.transpose();
            rhs += row * p.longitude_offset;
        }
        let c = normal
            .cholesky()
            .ok_or(Error::InvalidParameter {
                name: "points",
                value: span,
                reason: "the longitude fit is singular",
            })?
            .solve(&rhs);
        Ok(Self {
            t_ref,
            offset: c[0],
            rate: c[1] / 86_400.0,
            acceleration: 2.0 * c[2] / (86_400.0 * 86_400.0),
        })
    }

    /// Mean longitude offset at `t` (s of TT since J2000), rad.
    pub fn offset_at(&self, t: f64) -> f64 {
        let s = t - self.t_ref;
        self.offset + self.rate * s + 0.5 * self.acceleration * s * s
    }

    /// Mean drift rate at `t`, rad/s.
    pub fn rate_at(&self, t: f64) -> f64 {
        self.rate + self.acceleration * (t - self.t_ref)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(t: f64, a: f64, lon: f64) -> Point {
        Point {
            t_tt_j2000_s: t,
            longitude_offset: lon,
            latitude: 0.0,
            a,
            e_vector: [1e-4 * (t / 1e6).cos(), 0.0],
            i_vector: [0.0, 2e-4],
        }
    }

    #[test]
    fn a_daily_oscillation_averages_out_and_a_trend_stays() {
        let w = core::f64::consts::TAU / SIDEREAL_DAY_S;
        let pts: Vec<Point> = (0..=600)
            .map(|k| {
                let t = 600.0 * f64::from(k);
                point(t, 42_164e3 + 300.0 * (w * t + 0.3).sin() + 1e-3 * t, 0.0)
            })
            .collect();
        let t = 2.0 * 86_400.0;
        let m = mean_elements(&pts, t).unwrap();
        // The trapezoid on 10-minute samples leaves under 1e-3 of the amplitude.
        assert!((m.a - (42_164e3 + 1e-3 * t)).abs() < 0.3, "{}", m.a);
        assert!((m.i_vector[1] - 2e-4).abs() < 1e-15);
        assert!(mean_elements(&pts, 100.0).is_err());
    }

    #[test]
    fn the_fit_recovers_a_parabola_under_a_daily_term() {
        let w = core::f64::consts::TAU / SIDEREAL_DAY_S;
        let (l0, rate, acc) = (1e-4, -2e-9, 3e-14);
        let pts: Vec<Point> = (0..2000)
            .map(|k| {
                let t = 600.0 * f64::from(k);
                let lon = l0 + rate * t + 0.5 * acc * t * t + 3e-4 * (w * t + 1.0).sin();
                point(t, 42_164e3, lon)
            })
            .collect();
        let fit = LongitudeFit::new(&pts).unwrap();
        assert!((fit.offset - l0).abs() < 1e-9);
        assert!((fit.rate - rate).abs() < 1e-14);
        assert!((fit.acceleration - acc).abs() < 1e-18);
        assert!(LongitudeFit::new(&pts[..100]).is_err());
    }
}
