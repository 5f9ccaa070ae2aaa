//! Planning time on the paper's Example 3 orbit, swept over the number of burns per orbit N:
//! building B, the single-orbit solve with each back end (and the structured solver's warm start),
//! the full 3-revolution feedback with exact execution (structured solver), the one-orbit plan of
//! Example 3 at N = 72, and feedback over 100, 400 and 1600 revolutions at N = 12 (the time should
//! grow linearly in the revolutions), and the free-location first orbit of Example 3 (the exchange
//! method from the N = 72 grid) against the N = 72 grid solve, in one group.
//! Run with `cargo bench -p nsel --bench planning`.

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, Vector5};
use nsel::plan::examples::paper_example;
use nsel::plan::{
    FreeOptions, ImpulseProblem, PlanConfig, SolverKind, SolverOptions, StructuredOptions,
    control_matrix, plan, solve_free, solve_impulses, solve_structured,
};
use nsel::{CartesianState, MU_EARTH, NonsingularElements};

/// Burns per orbit and their spacing in degrees.
const SWEEP: [(usize, f64); 5] = [(12, 30.0), (36, 10.0), (72, 5.0), (360, 1.0), (3600, 0.1)];

/// Example 3's first orbit: the start elements and the commanded change.
fn first_orbit() -> (NonsingularElements, Vector5<f64>) {
    let s = paper_example(3).unwrap();
    let n0 = s.initial.to_nonsingular().unwrap();
    (n0, s.target_elements().unwrap().error_from(&n0))
}

fn first_orbit_matrix(spacing_deg: f64) -> (DMatrix<f64>, Vector5<f64>) {
    let (n0, de) = first_orbit();
    (
        control_matrix(&n0, spacing_deg * PI / 180.0, MU_EARTH).unwrap(),
        de,
    )
}

fn bench_control_matrix(c: &mut Criterion) {
    let mut g = c.benchmark_group("control_matrix");
    let (n0, _) = first_orbit();
    for (n, spacing) in SWEEP {
        g.bench_with_input(BenchmarkId::from_parameter(n), &spacing, |b, &s| {
            b.iter(|| control_matrix(black_box(&n0), s * PI / 180.0, MU_EARTH).unwrap())
        });
    }
    g.finish();
}

/// The single-orbit solve from B and de, equilibration and certificate included (what
/// `solve_impulses` costs), for each back end.
fn bench_solve(c: &mut Criterion) {
    for kind in [SolverKind::Structured, SolverKind::Clarabel] {
        let mut g = c.benchmark_group(format!("solve_{}", kind.as_str()));
        if kind == SolverKind::Clarabel {
            g.sample_size(10);
        }
        for (n, spacing) in SWEEP {
            let (b, de) = first_orbit_matrix(spacing);
            g.bench_with_input(
                BenchmarkId::from_parameter(n),
                &(b, de),
                |bench, (b, de)| {
                    bench.iter(|| {
                        solve_impulses(black_box(b), black_box(de.as_slice()), kind).unwrap()
                    })
                },
            );
        }
        g.finish();
    }
}

/// The structured solve warm-started from the dual of the same problem (as in a shooting
/// iteration), against `solve_structured` cold on the same prepared problem.
fn bench_warm_start(c: &mut Criterion) {
    let mut g = c.benchmark_group("structured_warm_start");
    let options = StructuredOptions::default();
    for (n, spacing) in SWEEP {
        let (b, de) = first_orbit_matrix(spacing);
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        let dual = solve_structured(&problem, &options, None).unwrap().dual;
        g.bench_with_input(BenchmarkId::new("cold", n), &problem, |bench, p| {
            bench.iter(|| solve_structured(black_box(p), &options, None).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("warm", n), &problem, |bench, p| {
            bench.iter(|| solve_structured(black_box(p), &options, Some(&dual)).unwrap())
        });
    }
    g.finish();
}

fn bench_feedback(c: &mut Criterion) {
    let mut g = c.benchmark_group("feedback_3_revolutions");
    g.sample_size(10);
    let s = paper_example(3).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU_EARTH).unwrap();
    let target = s.target_elements().unwrap();
    for (n, spacing) in SWEEP {
        let cfg = PlanConfig::new(spacing * PI / 180.0, 3);
        g.bench_with_input(BenchmarkId::from_parameter(n), &cfg, |b, cfg| {
            b.iter(|| plan(black_box(&init), &target, cfg).unwrap())
        });
    }
    g.finish();
}

/// One correction orbit of Example 3 at N = 72 (5 deg), feedback with exact execution: the plan a
/// Monte Carlo or fleet run repeats.
fn bench_plan_one_orbit(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan_one_orbit");
    let s = paper_example(3).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU_EARTH).unwrap();
    let target = s.target_elements().unwrap();
    let cfg = PlanConfig::new(5.0 * PI / 180.0, 1);
    g.bench_function(BenchmarkId::from_parameter(72), |b| {
        b.iter(|| plan(black_box(&init), &target, &cfg).unwrap())
    });
    g.finish();
}

/// Feedback at N = 12 (30 deg) over many revolutions: the time per revolution should stay flat.
fn bench_revolutions(c: &mut Criterion) {
    let mut g = c.benchmark_group("revolutions");
    g.sample_size(10);
    let s = paper_example(3).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU_EARTH).unwrap();
    let target = s.target_elements().unwrap();
    for revolutions in [100, 400, 1600] {
        let cfg = PlanConfig::new(30.0 * PI / 180.0, revolutions);
        g.bench_with_input(BenchmarkId::from_parameter(revolutions), &cfg, |b, cfg| {
            b.iter(|| plan(black_box(&init), &target, cfg).unwrap())
        });
    }
    g.finish();
}

/// Example 3's first orbit with free burn locations (exchange from the N = 72 grid, certified over
/// the continuum) against the N = 72 grid solve alone (`solve_impulses`, as in `solve_structured`).
fn bench_free(c: &mut Criterion) {
    let mut g = c.benchmark_group("free_first_orbit");
    let (n0, de) = first_orbit();
    let (b, _) = first_orbit_matrix(5.0);
    g.bench_function("grid_72", |bench| {
        bench.iter(|| {
            solve_impulses(
                black_box(&b),
                black_box(de.as_slice()),
                SolverKind::Structured,
            )
            .unwrap()
        })
    });
    let options = FreeOptions::new(5.0 * PI / 180.0);
    let solver = SolverOptions::default();
    g.bench_function("free", |bench| {
        bench.iter(|| {
            solve_free(
                black_box(&n0),
                black_box(&de),
                &Vector5::zeros(),
                MU_EARTH,
                &options,
                &solver,
                None,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_free,
    bench_control_matrix,
    bench_solve,
    bench_warm_start,
    bench_feedback,
    bench_plan_one_orbit,
    bench_revolutions
);
criterion_main!(benches);
