//! B(l) over the whole orbit from [`SAMPLES`] evaluations of the GVE: `N(l) = w(l) B(l)` has
//! entries that are trigonometric polynomials of degree 2 in the true longitude, and
//! `w = p_slr / r` has degree 1 (Eq 7; see the module docs of [`super`]). So B and its first two
//! derivatives in l follow in closed form by the quotient rule, and the dual norm of any p needs
//! no further GVE evaluation.

use nalgebra::{Matrix5x3, Vector5};

use super::trig::{Harmonics, SAMPLES, TrigPoly};
use crate::NonsingularElements;
use crate::plan::control::control_block_unchecked;

/// B(l) of one orbit's frozen elements, as trigonometric polynomials.
#[derive(Debug, Clone)]
pub(super) struct ControlPoly {
    /// `N = w B` at the nodes of [`TrigPoly::nodes`].
    node_n: [Matrix5x3<f64>; SAMPLES],
    /// The entries of N, column-major.
    n: [TrigPoly; 15],
    /// `w = p_slr / r`.
    w: TrigPoly,
    /// `W = w^2`.
    w2: TrigPoly,
}

impl ControlPoly {
    /// The polynomials of `elements` (validated) and `mu` (valid).
    pub(super) fn new(elements: &NonsingularElements, mu: f64) -> Self {
        let slr = elements.semi_latus_rectum();
        let nodes = TrigPoly::nodes();
        let w_at: [f64; SAMPLES] = nodes.map(|l| slr / elements.radius_at(l));
        let node_n: [Matrix5x3<f64>; SAMPLES] =
            core::array::from_fn(|s| control_block_unchecked(elements, nodes[s], mu) * w_at[s]);
        Self {
            n: core::array::from_fn(|e| TrigPoly::from_samples(&node_n.map(|b| b[e]))),
            w: TrigPoly::from_samples(&w_at),
            w2: TrigPoly::from_samples(&w_at.map(|w| w * w)),
            node_n,
        }
    }

    /// `Q(l) = w^2 ||B^T p||^2` (degree 4) for the dual `p`.
    pub(super) fn dual_norm_numerator(&self, p: &Vector5<f64>) -> TrigPoly {
        TrigPoly::from_samples(&self.node_n.map(|n| (n.transpose() * p).norm_squared()))
    }

    /// `W(l) = w(l)^2` (degree 2).
    pub(super) fn weight(&self) -> &TrigPoly {
        &self.w2
    }

    /// `[B, B', B'']` at true longitude `l`.
    pub(super) fn derivatives(&self, l: f64) -> [Matrix5x3<f64>; 3] {
        let h = Harmonics::at(l);
        let [w, w1, w2, _] = self.w.derivatives_with(&h);
        let mut out = [Matrix5x3::zeros(); 3];
        for (e, poly) in self.n.iter().enumerate() {
            let [n, n1, n2, _] = poly.derivatives_with(&h);
            let b = n / w;
            let b1 = (n1 - b * w1) / w;
            out[0][e] = b;
            out[1][e] = b1;
            out[2][e] = (n2 - 2.0 * b1 * w1 - b * w2) / w;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MU_EARTH;
    use crate::plan::examples::paper_example;

    #[test]
    fn b_and_its_derivatives_match_the_gve_and_finite_differences() {
        let n = paper_example(3).unwrap().initial.to_nonsingular().unwrap();
        let poly = ControlPoly::new(&n, MU_EARTH);
        let h = 1e-4;
        for l in [0.3, 2.0, 4.1, 5.9] {
            let block = |x: f64| control_block_unchecked(&n, x, MU_EARTH);
            let [b, b1, b2] = poly.derivatives(l);
            let size = block(l).norm();
            assert!((b - block(l)).norm() <= 1e-13 * size, "{l}");
            let fd1 = (block(l + h) - block(l - h)) / (2.0 * h);
            assert!((b1 - fd1).norm() <= 1e-7 * size, "{l}");
            let fd2 = (block(l + h) - 2.0 * block(l) + block(l - h)) / (h * h);
            assert!((b2 - fd2).norm() <= 1e-5 * size, "{l}");
        }
    }
}
