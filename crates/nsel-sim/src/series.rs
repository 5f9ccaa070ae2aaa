//! Trigonometric series in integer combinations of a few angles: the sine and cosine of each
//! argument `sum k_j theta_j` from tables of the multiples of each angle, by the angle-sum
//! formulas (a product of unit phasors), instead of one `sin_cos` per term. Exact to rounding.

/// (cos, sin) of the sum of the two angles whose (cos, sin) are `a` and `b`.
fn rotate(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

/// (cos k theta_j, sin k theta_j) for `N` angles and the multiples -K..=K (`W = 2K + 1`).
pub(crate) struct MultipleAngles<const N: usize, const W: usize> {
    table: [[(f64, f64); W]; N],
}

impl<const N: usize, const W: usize> MultipleAngles<N, W> {
    const K: usize = W / 2;

    /// Tables for the angles `theta` (rad).
    pub(crate) fn new(theta: &[f64; N]) -> Self {
        let mut table = [[(1.0, 0.0); W]; N];
        for (row, &a) in table.iter_mut().zip(theta.iter()) {
            let (s, c) = a.sin_cos();
            for k in 1..=Self::K {
                let up = rotate(row[Self::K + k - 1], (c, s));
                row[Self::K + k] = up;
                row[Self::K - k] = (up.0, -up.1);
            }
        }
        Self { table }
    }

    /// (cos, sin) of `sum k_j theta_j`.
    ///
    /// # Panics
    /// If some |k_j| exceeds K (a table bug, caught by the tests of every series).
    pub(crate) fn cos_sin(&self, k: &[i8; N]) -> (f64, f64) {
        let mut p = (1.0, 0.0);
        for (row, &kj) in self.table.iter().zip(k.iter()) {
            if kj != 0 {
                let idx = usize::try_from(Self::K as i64 + i64::from(kj))
                    .expect("multiplier within the table");
                p = rotate(p, row[idx]);
            }
        }
        p
    }
}
