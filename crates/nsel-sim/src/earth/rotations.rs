//! Elementary frame rotations (passive: they rotate the axes, not the vector), as in
//! IERS 2010 Sec 5.3 and Montenbruck & Gill 2000, Eq A.1.

use nalgebra::Matrix3;

/// R1(a): rotation of the axes by `a` (rad) about x.
pub fn r1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// R2(a): rotation of the axes by `a` (rad) about y.
pub fn r2(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// R3(a): rotation of the axes by `a` (rad) about z.
pub fn r3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}
