//! Target 3: `solve_impulses(B, de, solver)` on arbitrary B (5 x 3N, N 1..=40) and de, finite and
//! not, with both back ends.

use nalgebra::{DMatrix, Vector5};
use nsel::plan::{SolverKind, control_matrix, solve_impulses};
use nsel::{ClassicalElements, Error, MU_EARTH};

use crate::budget::{CI_TIME, Counter};
use crate::bytes::Bytes;
use crate::common::invariants::check_solution;

/// A B: raw floats, the physical B of a random orbit with some entries overwritten, or rows of
/// very different scales with exact zeros.
fn matrix(b: &mut Bytes, n: usize) -> DMatrix<f64> {
    match b.below(3) {
        0 => DMatrix::from_fn(5, 3 * n, |_, _| b.any_float()),
        1 => {
            let c = ClassicalElements {
                a: b.range(6.6e6, 1e8),
                e: b.range(0.0, 0.9),
                i: b.range(0.0, std::f64::consts::PI),
                raan: b.range(-7.0, 7.0),
                argp: b.range(-7.0, 7.0),
                f: b.range(-7.0, 7.0),
            };
            let spacing = std::f64::consts::TAU / n as f64;
            let mut m = match c.to_nonsingular() {
                Ok(e) => control_matrix(&e, spacing, MU_EARTH).expect("B of a valid orbit"),
                Err(_) => DMatrix::zeros(5, 3 * n),
            };
            for _ in 0..b.below(4) {
                let (i, j) = (b.below(5), b.below(256) % (3 * n));
                m[(i, j)] = b.any_float();
            }
            m
        }
        _ => {
            let scales: [f64; 5] = std::array::from_fn(|_| 10f64.powi(b.below(41) as i32 - 20));
            DMatrix::from_fn(5, 3 * n, |i, _| match b.below(4) {
                0 => 0.0,
                _ => scales[i] * b.range(-1.0, 1.0),
            })
        }
    }
}

/// Arbitrary B and de: an Ok solution meets B dv = de on its kept rows with lower bound <= cost;
/// an error is one of the kinds `solve_impulses` documents.
#[test]
fn solve_impulses_arbitrary() {
    static COUNT: Counter = Counter::new("solve_impulses_arbitrary");
    bolero::check!()
        .with_test_time(CI_TIME)
        .for_each(|input: &[u8]| {
            COUNT.run(|| {
                let mut b = Bytes::new(input);
                let n = 1 + b.below(40);
                let solver = [SolverKind::Structured, SolverKind::Clarabel][b.below(2)];
                let m = matrix(&mut b, n);
                let de = Vector5::from_fn(|_, _| match b.below(3) {
                    0 => 0.0,
                    _ => b.any_float(),
                });
                match solve_impulses(&m, de.as_slice(), solver) {
                    Ok(sol) => {
                        if let Err(broken) = check_solution(&m, &de, &Vector5::zeros(), &sol) {
                            panic!("{solver}: {broken}\nB = {m:?}\nde = {de:?}");
                        }
                    }
                    Err(e) => assert!(
                        matches!(
                            e,
                            Error::NonFinite { .. }
                                | Error::NonFiniteResult { .. }
                                | Error::Unreachable { .. }
                                | Error::Infeasible { .. }
                                | Error::Solver { .. }
                                | Error::SolverSetup { .. }
                        ) && !e.to_string().is_empty(),
                        "{solver}: {e:?}"
                    ),
                }
            })
        });
    COUNT.report();
}
