//! `g(l)^2 = ||B(l)^T p||^2` over the orbit as the ratio `Q(l) / W(l)` of two trigonometric
//! polynomials, its local maxima (scan, then safeguarded Newton), and the rigorous bound of its
//! maximum over the continuum (see the module docs of [`super`]).

use alloc::vec::Vec;

use nalgebra::Vector5;

use super::control_poly::ControlPoly;
use super::trig::{Harmonics, Lattice, TrigPoly};

/// Newton steps on `q' = 0` per maximum (each halves the bracket at worst).
const NEWTON_STEPS: usize = 100;
/// Relative allowance for the round-off of the coefficients and of their evaluation, times
/// `sum |coefficients|` of the polynomial being bounded.
const ROUNDING: f64 = 1e-13;
/// Cells of the certificate are not split below this half-width (rad); such a cell is unresolved.
const MIN_HALF_WIDTH: f64 = 1e-9;
/// Most cells examined by one certificate.
const MAX_CELLS: usize = 1_000_000;

/// The scan of one orbit `[lo, lo + 2 pi)` in equal cells: the points and the cell midpoints
/// with their harmonics, and `W = w^2` at the points, tabulated once for every dual of an
/// exchange.
#[derive(Debug, Clone)]
pub(super) struct Scan {
    points: Lattice,
    midpoints: Lattice,
    weight: Vec<f64>,
}

impl Scan {
    /// The scan of `cells >= 1` cells from `lo` for the orbit of `control`.
    pub(super) fn new(control: &ControlPoly, lo: f64, cells: usize) -> Self {
        let points = Lattice::new(lo, cells, 0.0);
        let weight = (0..cells)
            .map(|k| control.weight().value_with(points.harmonics(k)))
            .collect();
        Self {
            midpoints: Lattice::new(lo, cells, 0.5),
            points,
            weight,
        }
    }

    /// The first longitude of the scan, the start of the orbit.
    pub(super) fn start(&self) -> f64 {
        self.points.longitude(0)
    }
}

/// `q(l) = g(l)^2 = Q(l) / W(l)` for one dual p (caller's units) at frozen elements.
#[derive(Debug, Clone, Copy)]
pub(super) struct DualNorm {
    /// `Q = w^2 ||B^T p||^2`, degree 4.
    q: TrigPoly,
    /// `W = w^2`, `w = p_slr / r(l)` (degree 2, held with degree 4).
    w: TrigPoly,
}

/// The outcome of a certificate at a level c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Certificate {
    /// `g <= c` everywhere on the orbit.
    Holds,
    /// `g(l) > c` at this longitude.
    Violated(f64),
    /// A cell around this longitude could not be bounded below c (c is too tight).
    Unresolved(f64),
}

impl DualNorm {
    /// The dual norm of `p` on the orbit of `control`.
    pub(super) fn new(control: &ControlPoly, p: &Vector5<f64>) -> Self {
        Self {
            q: control.dual_norm_numerator(p),
            w: *control.weight(),
        }
    }

    /// `g(l)^2`.
    pub(super) fn value(&self, l: f64) -> f64 {
        let h = Harmonics::at(l);
        self.q.value_with(&h) / self.w.value_with(&h)
    }

    /// `(q', q'')` at `l`.
    fn slope_curvature(&self, l: f64) -> (f64, f64) {
        let h = Harmonics::at(l);
        let [q, q1, q2, _] = self.q.derivatives_with(&h);
        let [w, w1, w2, _] = self.w.derivatives_with(&h);
        let num = q1 * w - q * w1;
        let slope = num / (w * w);
        let curvature = (q2 * w - q * w2) / (w * w) - 2.0 * w1 * num / (w * w * w);
        (slope, curvature)
    }

    /// The local maxima of g over the orbit of `scan`: each peak of the scan refined by
    /// Newton's method on `q' = 0`, safeguarded by bisection within the peak's two cells.
    /// Returns `(l, g(l))`, in increasing l.
    pub(super) fn maxima(&self, scan: &Scan) -> Vec<(f64, f64)> {
        let points = &scan.points;
        let (cells, step) = (points.len(), points.step());
        let values: Vec<f64> = (0..cells)
            .map(|k| self.q.value_with(points.harmonics(k)) / scan.weight[k])
            .collect();
        let mut out = Vec::new();
        for k in 0..cells {
            let (before, after) = (values[(k + cells - 1) % cells], values[(k + 1) % cells]);
            // Ties go to the first point of a plateau.
            if values[k] <= before || values[k] < after {
                continue;
            }
            let centre = points.longitude(k);
            let l = self.refine(centre - step, centre, centre + step);
            let g2 = self.value(l).max(values[k]);
            out.push((l, crate::math::sqrt(g2)));
        }
        out
    }

    /// The maximiser of q in `[lo, hi]` around `x`, by Newton's method on q' kept inside a
    /// bracket (bisection when a step leaves it or q'' >= 0); `x` if no better point is found.
    fn refine(&self, mut lo: f64, x0: f64, mut hi: f64) -> f64 {
        let (mut x, best) = (x0, self.value(x0));
        let positive_at = |s: f64| self.slope_curvature(s).0 > 0.0;
        if !positive_at(lo) || positive_at(hi) {
            return x0;
        }
        for _ in 0..NEWTON_STEPS {
            let (slope, curvature) = self.slope_curvature(x);
            if slope > 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            let newton = x - slope / curvature;
            let next = if curvature < 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if next == x || hi - lo <= 4.0 * f64::EPSILON * (1.0 + x.abs()) {
                break;
            }
            x = next;
        }
        if self.value(x) >= best { x } else { x0 }
    }

    /// Whether `g <= c` over the whole orbit of `scan`, checked rigorously on its cells, each
    /// split as needed (see the module docs of [`super`]).
    pub(super) fn certify(&self, c: f64, scan: &Scan) -> Certificate {
        let f = self.q.minus_scaled(c * c, &self.w);
        let fourth = f.derivative_bound(4);
        let rounding = ROUNDING * (self.q.derivative_bound(0) + c * c * self.w.derivative_bound(0));
        let midpoints = &scan.midpoints;
        let half = 0.5 * midpoints.step();
        // The bound of F_c on the cell |l - m| <= h from its derivatives d at m. The half-width
        // is widened by a few ulps of m: the cells' ends are rounded.
        let exceeds = |d: &[f64; 4], m: f64, h: f64| {
            let h = h + 4.0 * f64::EPSILON * (1.0 + m.abs());
            cubic_max(d, h) + fourth * h * h * h * h / 24.0 + rounding > 0.0
        };
        let mut examined = 0;
        let mut stack: Vec<(f64, f64)> = Vec::new();
        for k in 0..midpoints.len() {
            let m = midpoints.longitude(k);
            let d = f.derivatives_with(midpoints.harmonics(k));
            if d[0] > rounding {
                return Certificate::Violated(m);
            }
            examined += 1;
            if !exceeds(&d, m, half) {
                continue;
            }
            // Only the cells next to a maximum of g near c come here: split them until each
            // part is bounded.
            stack.push((m, half));
            while let Some((m, h)) = stack.pop() {
                if h < MIN_HALF_WIDTH || examined >= MAX_CELLS {
                    return Certificate::Unresolved(m);
                }
                let h = 0.5 * h;
                for part in [m - h, m + h] {
                    examined += 1;
                    let d = f.derivatives(part);
                    if d[0] > rounding {
                        return Certificate::Violated(part);
                    }
                    if exceeds(&d, part, h) {
                        stack.push((part, h));
                    }
                }
            }
        }
        Certificate::Holds
    }
}

/// The largest value over `|t| <= h` of the cubic Taylor polynomial
/// `d0 + d1 t + d2 t^2 / 2 + d3 t^3 / 6`: at an end or at a root of its derivative.
fn cubic_max(d: &[f64; 4], h: f64) -> f64 {
    let taylor = |t: f64| d[0] + t * (d[1] + t * (d[2] / 2.0 + t * d[3] / 6.0));
    let mut best = taylor(-h).max(taylor(h));
    // d1 + d2 t + d3 t^2 / 2 = 0.
    let (qa, qb, qc) = (0.5 * d[3], d[2], d[1]);
    let mut consider = |t: f64| {
        if t.is_finite() && t.abs() <= h {
            best = best.max(taylor(t));
        }
    };
    if qa == 0.0 {
        if qb != 0.0 {
            consider(-qc / qb);
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let root = crate::math::sqrt(disc);
            let q = -0.5 * (qb + if qb >= 0.0 { root } else { -root });
            if q != 0.0 {
                consider(q / qa);
                consider(qc / q);
            } else {
                consider(0.0);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use core::f64::consts::TAU;

    use super::*;
    use crate::plan::control::control_block_unchecked;
    use crate::plan::examples::paper_example;
    use crate::{ClassicalElements, MU_EARTH, NonsingularElements};

    fn example3() -> NonsingularElements {
        paper_example(3).unwrap().initial.to_nonsingular().unwrap()
    }

    #[test]
    fn the_polynomial_ratio_is_the_dual_norm() {
        let n = example3();
        let p = Vector5::new(3e-4, 2e3, -1e3, 5e3, 4e2);
        let norm = DualNorm::new(&ControlPoly::new(&n, MU_EARTH), &p);
        for l in [0.123, 1.0, 2.9, 4.4, 6.1] {
            let direct = (control_block_unchecked(&n, l, MU_EARTH).transpose() * p).norm_squared();
            assert!((norm.value(l) - direct).abs() <= 1e-13 * direct, "{l}");
        }
    }

    #[test]
    fn maxima_are_stationary_and_the_certificate_bounds_a_dense_scan() {
        let n = ClassicalElements::new(42_164e3, 0.3, 0.2, 0.4, 0.5, 0.0)
            .unwrap()
            .to_nonsingular()
            .unwrap();
        let p = Vector5::new(1e-4, 3e3, 1e3, -2e3, 6e3);
        let control = ControlPoly::new(&n, MU_EARTH);
        let norm = DualNorm::new(&control, &p);
        let scan = Scan::new(&control, 0.0, 72);
        let maxima = norm.maxima(&scan);
        assert!(!maxima.is_empty());
        let top = maxima.iter().map(|m| m.1).fold(0.0, f64::max);
        for &(l, g) in &maxima {
            let (slope, _) = norm.slope_curvature(l);
            assert!(slope.abs() <= 1e-9 * g * g, "{l} {slope}");
        }
        // 10^6 points never exceed the refined maximum, and the certificate holds just above it
        // and fails just below.
        let dense = (0..1_000_000)
            .map(|k| norm.value(TAU * k as f64 / 1e6))
            .fold(0.0, f64::max)
            .sqrt();
        assert!(dense <= top * (1.0 + 1e-15), "{dense} {top}");
        assert!(dense >= top * (1.0 - 1e-10));
        assert_eq!(norm.certify(top * (1.0 + 1e-11), &scan), Certificate::Holds);
        assert!(matches!(
            norm.certify(top * (1.0 - 1e-9), &scan),
            Certificate::Violated(_)
        ));
    }

    #[test]
    fn cubic_max_finds_interior_peaks() {
        // -(t - 0.1)^2 = -0.01 + 0.2 t - t^2: peak 0 at t = 0.1.
        assert!(cubic_max(&[-0.01, 0.2, -2.0, 0.0], 1.0).abs() < 1e-15);
        assert!((cubic_max(&[0.0, 1.0, 0.0, 0.0], 0.5) - 0.5).abs() < 1e-15);
    }
}
