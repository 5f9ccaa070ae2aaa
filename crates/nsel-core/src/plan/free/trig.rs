//! Real trigonometric polynomials of degree [`DEGREE`] in the true longitude: their coefficients
//! from equally spaced samples, their values and derivatives, rigorous bounds on their
//! derivatives over the whole circle, and tabulated harmonics for scans of the orbit.

use alloc::vec::Vec;
use core::f64::consts::TAU;

use crate::math::{cos, sin};

/// The degree of `w^2 ||B^T p||^2` and of `w^2` (see the module docs of [`super`]).
pub(super) const DEGREE: usize = 4;
/// Samples that determine a polynomial of [`DEGREE`]: 2 DEGREE + 1.
pub(super) const SAMPLES: usize = 2 * DEGREE + 1;

/// `F(l) = a0 + sum_{j=1}^{DEGREE} (a_j cos(j l) + b_j sin(j l))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TrigPoly {
    a0: f64,
    a: [f64; DEGREE],
    b: [f64; DEGREE],
}

/// `cos(j l)` and `sin(j l)`, j = 1..DEGREE, at one longitude l.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Harmonics {
    c: [f64; DEGREE],
    s: [f64; DEGREE],
}

impl Harmonics {
    /// The harmonics of `l`.
    pub(super) fn at(l: f64) -> Self {
        Self::from_first(cos(l), sin(l))
    }

    /// The harmonics from `cos l` and `sin l`, by the angle-addition recurrence.
    fn from_first(c1: f64, s1: f64) -> Self {
        let (mut c, mut s) = ([c1; DEGREE], [s1; DEGREE]);
        for j in 1..DEGREE {
            c[j] = c[j - 1] * c1 - s[j - 1] * s1;
            s[j] = s[j - 1] * c1 + c[j - 1] * s1;
        }
        Self { c, s }
    }
}

/// Points of a [`Lattice`] per exact evaluation of `sin` and `cos`: between two, the first
/// harmonic is rotated by the step. That adds a few ulps per point, far below the certificate's
/// rounding allowance (1e-13 of the coefficients), and saves the libm call at most points.
const RESYNC: usize = 8;

/// The longitudes `lo + step (k + offset)`, k = 0..count, `step = 2 pi / count`, with their
/// harmonics: the points (offset 0) or the cell midpoints (offset 1/2) of a scan of the orbit,
/// tabulated once and evaluated for many polynomials (each exchange round has its own dual).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Lattice {
    lo: f64,
    step: f64,
    offset: f64,
    harmonics: Vec<Harmonics>,
}

impl Lattice {
    /// The lattice of `count >= 1` points from `lo`, shifted by `offset` steps. The harmonics are
    /// those of `lo` reduced to one turn, so that a large unwrapped `lo` loses no accuracy.
    pub(super) fn new(lo: f64, count: usize, offset: f64) -> Self {
        let step = TAU / count as f64;
        let base = crate::math::wrap_two_pi(lo);
        let (rc, rs) = (cos(step), sin(step));
        let (mut c1, mut s1) = (1.0, 0.0);
        let harmonics = (0..count)
            .map(|k| {
                if k % RESYNC == 0 {
                    let l = base + step * (k as f64 + offset);
                    (c1, s1) = (cos(l), sin(l));
                } else {
                    (c1, s1) = (c1 * rc - s1 * rs, s1 * rc + c1 * rs);
                }
                Harmonics::from_first(c1, s1)
            })
            .collect();
        Self {
            lo,
            step,
            offset,
            harmonics,
        }
    }

    /// Number of points.
    pub(super) fn len(&self) -> usize {
        self.harmonics.len()
    }

    /// The spacing of the points, rad.
    pub(super) fn step(&self) -> f64 {
        self.step
    }

    /// The k-th longitude.
    pub(super) fn longitude(&self, k: usize) -> f64 {
        self.lo + self.step * (k as f64 + self.offset)
    }

    /// The harmonics of the k-th longitude.
    pub(super) fn harmonics(&self, k: usize) -> &Harmonics {
        &self.harmonics[k]
    }
}

impl TrigPoly {
    /// The sample points `l_s = 2 pi s / SAMPLES`, s = 0..SAMPLES.
    pub(super) fn nodes() -> [f64; SAMPLES] {
        core::array::from_fn(|s| TAU * s as f64 / SAMPLES as f64)
    }

    /// The polynomial through `values[s] = F(l_s)` at [`TrigPoly::nodes`] (the discrete Fourier
    /// transform, exact for degree <= DEGREE up to round-off).
    pub(super) fn from_samples(values: &[f64; SAMPLES]) -> Self {
        let n = SAMPLES as f64;
        let mut p = Self {
            a0: values.iter().sum::<f64>() / n,
            a: [0.0; DEGREE],
            b: [0.0; DEGREE],
        };
        for (&l, &f) in Self::nodes().iter().zip(values) {
            let h = Harmonics::at(l);
            for j in 0..DEGREE {
                p.a[j] += 2.0 * f * h.c[j] / n;
                p.b[j] += 2.0 * f * h.s[j] / n;
            }
        }
        p
    }

    /// `self - k other`.
    pub(super) fn minus_scaled(&self, k: f64, other: &Self) -> Self {
        Self {
            a0: self.a0 - k * other.a0,
            a: core::array::from_fn(|j| self.a[j] - k * other.a[j]),
            b: core::array::from_fn(|j| self.b[j] - k * other.b[j]),
        }
    }

    /// `sum_j j^k (|a_j| + |b_j|)` (plus `|a0|` for k = 0): a bound on `|F^(k)|` over the circle,
    /// since each harmonic's k-th derivative is at most `j^k sqrt(a_j^2 + b_j^2)`.
    pub(super) fn derivative_bound(&self, k: i32) -> f64 {
        let harmonics: f64 = (0..DEGREE)
            .map(|j| {
                (0..k).fold(1.0, |x, _| x * (j + 1) as f64) * (self.a[j].abs() + self.b[j].abs())
            })
            .sum();
        if k == 0 {
            harmonics + self.a0.abs()
        } else {
            harmonics
        }
    }

    /// `[F, F', F'', F''']` at `l`.
    pub(super) fn derivatives(&self, l: f64) -> [f64; 4] {
        self.derivatives_with(&Harmonics::at(l))
    }

    /// `[F, F', F'', F''']` at the longitude whose harmonics are `h`.
    pub(super) fn derivatives_with(&self, h: &Harmonics) -> [f64; 4] {
        let mut out = [self.a0, 0.0, 0.0, 0.0];
        for j in 0..DEGREE {
            let k = (j + 1) as f64;
            let (even, odd) = (
                self.a[j] * h.c[j] + self.b[j] * h.s[j],
                self.b[j] * h.c[j] - self.a[j] * h.s[j],
            );
            out[0] += even;
            out[1] += k * odd;
            out[2] -= k * k * even;
            out[3] -= k * k * k * odd;
        }
        out
    }

    /// `F` at the longitude whose harmonics are `h`.
    pub(super) fn value_with(&self, h: &Harmonics) -> f64 {
        (0..DEGREE).fold(self.a0, |f, j| f + self.a[j] * h.c[j] + self.b[j] * h.s[j])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_recover_a_polynomial_and_its_derivatives() {
        let exact = |l: f64| 0.3 + 2.0 * cos(l) - sin(3.0 * l) + 0.25 * cos(4.0 * l);
        let values = TrigPoly::nodes().map(exact);
        let p = TrigPoly::from_samples(&values);
        for l in [0.1, 1.7, -2.5, 40.0] {
            let d = p.derivatives(l);
            assert!((d[0] - exact(l)).abs() < 1e-14);
            assert!((p.value_with(&Harmonics::at(l)) - exact(l)).abs() < 1e-14);
            let d1 = -2.0 * sin(l) - 3.0 * cos(3.0 * l) - sin(4.0 * l);
            assert!((d[1] - d1).abs() < 1e-13);
            let d3 = 2.0 * sin(l) + 27.0 * cos(3.0 * l) + 16.0 * sin(4.0 * l);
            assert!((d[3] - d3).abs() < 1e-12);
        }
        assert!((p.derivative_bound(0) - 3.55).abs() < 1e-13);
        assert!((p.derivative_bound(4) - (2.0 + 81.0 + 64.0)).abs() < 1e-11);
    }

    #[test]
    fn lattice_harmonics_match_direct_evaluation() {
        for (lo, offset) in [
            (0.0, 0.0),
            (1.5, 0.5),
            (-3.0, 0.0),
            (6.0 + 100.0 * TAU, 0.5),
        ] {
            let lattice = Lattice::new(lo, 577, offset);
            let base = crate::math::wrap_two_pi(lo);
            for k in 0..lattice.len() {
                let l = base + lattice.step() * (k as f64 + offset);
                let (tab, direct) = (lattice.harmonics(k), Harmonics::at(l));
                for j in 0..DEGREE {
                    assert!((tab.c[j] - direct.c[j]).abs() < 2e-14, "{lo} {k} {j}");
                    assert!((tab.s[j] - direct.s[j]).abs() < 2e-14, "{lo} {k} {j}");
                }
            }
        }
    }
}
