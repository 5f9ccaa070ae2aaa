//! Piecewise Chebyshev interpolation of the slowly varying parts of the model: the Sun's and the
//! Moon's geocentric positions and the precession-nutation matrix.
//!
//! Their series cost most of a propagation (the Meeus Moon and IAU 2000B nutation evaluate about
//! 200 trigonometric terms at every force call) although they change on time scales of days.
//! Here each is fitted, once, on pieces of [`PIECE_S`] (one day, on a fixed grid from J2000) by
//! the Chebyshev interpolant through [`NODES`] Chebyshev points of the first kind (Press et al.,
//! "Numerical Recipes", 3rd ed., Sec 5.8, Eqs 5.8.7-5.8.8), and evaluated by Clenshaw's recurrence
//! (Eq 5.8.11). A piece is built the first time a time inside it is asked for, and cached.
//!
//! With 12 nodes on a day the truncation error of a term of period P is about
//! (pi day / P)^12 / (2^11 12!) of its amplitude: under 1e-12 of it for the 5.6-day nutation term
//! and the Moon's 7-day harmonics, 0.1 um on the Moon's position and 1e-17 rad on the frame
//! (`tests/interpolation.rs` measures both against the series). The cache is behind a
//! [`RwLock`], so the models stay `Send + Sync`; every piece depends only on its index, so the
//! results do not depend on the order in which threads fill it.

use std::collections::BTreeMap;
use std::sync::{PoisonError, RwLock};

/// Length of a piece, s (one day).
pub const PIECE_S: f64 = 86_400.0;

/// Chebyshev nodes (and coefficients) per piece and channel.
pub const NODES: usize = 12;

/// How the slowly varying terms are evaluated.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Evaluation {
    /// Chebyshev pieces fitted to the series (the default: fast, sub-millimetre at GEO).
    #[default]
    Interpolated,
    /// The series at every call (the reference).
    Exact,
}

/// The Chebyshev coefficients of the `C` channels of one piece.
type Piece<const C: usize> = [[f64; NODES]; C];

/// A `C`-channel function of time (s of TT since J2000) evaluated exactly or on cached Chebyshev
/// pieces, as its [`Evaluation`] says. The function itself is handed to [`Interpolant::eval`].
pub struct Interpolant<const C: usize> {
    evaluation: Evaluation,
    pieces: RwLock<BTreeMap<i64, Box<Piece<C>>>>,
}

impl<const C: usize> core::fmt::Debug for Interpolant<C> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Interpolant")
            .field("evaluation", &self.evaluation)
            .finish_non_exhaustive()
    }
}

/// A clone starts with an empty cache (the pieces are rebuilt identically on demand).
impl<const C: usize> Clone for Interpolant<C> {
    fn clone(&self) -> Self {
        Self::new(self.evaluation)
    }
}

impl<const C: usize> Interpolant<C> {
    /// An empty interpolant.
    pub fn new(evaluation: Evaluation) -> Self {
        Self {
            evaluation,
            pieces: RwLock::new(BTreeMap::new()),
        }
    }

    /// How this interpolant evaluates.
    pub fn evaluation(&self) -> Evaluation {
        self.evaluation
    }

    /// `f(t)`, or its interpolant at `t` (s of TT since J2000). `f` must be the same function at
    /// every call. Non-finite times go to `f` directly.
    pub fn eval(&self, t: f64, f: impl Fn(f64) -> [f64; C]) -> [f64; C] {
        if self.evaluation == Evaluation::Exact || !t.is_finite() {
            return f(t);
        }
        let k = (t / PIECE_S).floor();
        // -1 <= x <= 1 within the piece [k, k + 1) PIECE_S.
        let x = 2.0 * (t / PIECE_S - k) - 1.0;
        // Out-of-range times saturate the index; they are far from any ephemeris' validity.
        let key = k as i64;
        if let Some(piece) = self
            .pieces
            .read()
            .unwrap_or_else(PoisonError::into_inner)
            .get(&key)
        {
            return clenshaw(piece, x);
        }
        let piece = Box::new(fit(k * PIECE_S, &f));
        let value = clenshaw(&piece, x);
        self.pieces
            .write()
            .unwrap_or_else(PoisonError::into_inner)
            .entry(key)
            .or_insert(piece);
        value
    }
}

/// The Chebyshev coefficients of `f` on `[t0, t0 + PIECE_S]` (Numerical Recipes Eq 5.8.7):
/// c_j = (2/N) sum_k f(t_k) cos(pi j (k + 1/2)/N), at the nodes x_k = cos(pi (k + 1/2)/N).
fn fit<const C: usize>(t0: f64, f: &impl Fn(f64) -> [f64; C]) -> Piece<C> {
    let n = NODES as f64;
    let values: Vec<[f64; C]> = (0..NODES)
        .map(|k| {
            let x = (core::f64::consts::PI * (k as f64 + 0.5) / n).cos();
            f(t0 + 0.5 * (x + 1.0) * PIECE_S)
        })
        .collect();
    let mut piece = [[0.0; NODES]; C];
    for (k, v) in values.iter().enumerate() {
        let w: [f64; NODES] = core::array::from_fn(|j| {
            (core::f64::consts::PI * j as f64 * (k as f64 + 0.5) / n).cos() * 2.0 / n
        });
        for (channel, value) in piece.iter_mut().zip(v.iter()) {
            for (cj, wj) in channel.iter_mut().zip(w.iter()) {
                *cj += wj * value;
            }
        }
    }
    piece
}

/// Clenshaw's recurrence for sum_j c_j T_j(x) - c_0/2 (Numerical Recipes Eq 5.8.11), per channel.
fn clenshaw<const C: usize>(piece: &Piece<C>, x: f64) -> [f64; C] {
    let mut out = [0.0; C];
    for (o, c) in out.iter_mut().zip(piece.iter()) {
        let (mut b1, mut b2) = (0.0, 0.0);
        for &cj in c[1..].iter().rev() {
            let b0 = 2.0 * x * b1 - b2 + cj;
            b2 = b1;
            b1 = b0;
        }
        *o = x * b1 - b2 + 0.5 * c[0];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_polynomial_and_a_sinusoid() {
        let exact = |t: f64| {
            let d = t / PIECE_S;
            [
                1.0 + d * (2.0 - 0.5 * d * d),
                (core::f64::consts::TAU * d / 7.0).sin(),
            ]
        };
        let it = Interpolant::<2>::new(Evaluation::Interpolated);
        for i in 0..500 {
            let t = -3.0 * PIECE_S + f64::from(i) * 0.017 * PIECE_S;
            let (a, b) = (it.eval(t, exact), exact(t));
            assert!((a[0] - b[0]).abs() < 1e-12, "{t}: {a:?} {b:?}");
            assert!((a[1] - b[1]).abs() < 1e-11, "{t}: {a:?} {b:?}");
        }
        let ex = Interpolant::<2>::new(Evaluation::Exact);
        assert_eq!(ex.eval(1234.5, exact), exact(1234.5));
        assert!(it.eval(f64::NAN, exact)[0].is_nan());
    }
}
