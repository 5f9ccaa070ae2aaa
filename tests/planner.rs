//! The N-impulse planner: the paper's Examples 1-3, the control matrix against exact impulses, the
//! certificate, the units, and bad input.
#![allow(clippy::needless_range_loop)]
mod common;

use common::*;
use nalgebra::{DMatrix, Vector3, Vector5};
use nsel::plan::clarabel_backend::{ClarabelOptions, solve_clarabel};
use nsel::plan::examples::paper_example;
use nsel::plan::{
    ImpulseProblem, Plan, PlanConfig, TargetElements, burn_count, control_matrix, plan,
};
use nsel::{CartesianState, ClassicalElements, Error, FrameVector, HillFrame};

fn run_example(k: u32) -> Plan {
    run_paper_example(k, None, nsel::plan::Strategy::Feedback)
}

/// nsel's own figures (m/s), each below the paper's (5.376 cm/s, 15.70 m/s, 17.63 m/s).
const NSEL_TOTALS: [f64; 3] = [0.053_657_663_670, 15.451_260_835_751, 16.828_232_060_907];
const PAPER_TOTALS: [f64; 3] = [0.05376, 15.70, 17.63];

#[test]
fn paper_examples_beat_the_paper() {
    for k in 1..=3 {
        let p = run_example(k);
        let total = p.total_dv();
        let i = (k - 1) as usize;
        assert!(
            total <= PAPER_TOTALS[i],
            "example {k}: {total} > paper {}",
            PAPER_TOTALS[i]
        );
        assert!(
            (total - NSEL_TOTALS[i]).abs() <= 1e-8 * NSEL_TOTALS[i],
            "example {k}: {total:.12}"
        );
        for r in &p.revolutions {
            assert_eq!(r.status(), nsel::SolverStatus::Solved);
            assert!(
                r.solution.relative_gap() <= 1e-6,
                "example {k} rev {}: gap {}",
                r.revolution,
                r.solution.relative_gap()
            );
            assert!(r.lower_bound() <= r.cost() * (1.0 + 1e-12));
            assert!(r.solution.constraint_residual <= 1e-12);
        }
        assert_eq!(
            p.burns.len(),
            burn_count(paper_example(k).unwrap().burn_spacing).unwrap() * p.revolutions.len()
        );
    }
}

#[test]
fn examples_2_and_3_reach_the_target() {
    for k in [2, 3] {
        let p = run_example(k);
        let e = p.final_error().unwrap();
        assert!(e.a.abs() < 1e-3, "example {k}: da = {} m", e.a);
        assert!(e.e.abs() < 1e-12 && e.i.abs() < 1e-12, "example {k}: {e:?}");
        assert!(
            e.raan.abs() < 1e-12 && e.argp.abs() < 1e-12,
            "example {k}: {e:?}"
        );
        let ns = p.final_error_nonsingular();
        assert!(
            ns[1..].iter().all(|x| x.abs() < 1e-12),
            "example {k}: {ns:?}"
        );
        // The executed trajectory really is at the target: check the final Cartesian state itself.
        let fin = p.final_state.to_classical(MU).unwrap();
        let target = paper_example(k).unwrap().target;
        assert!((fin.a - target.a).abs() < 1e-3 && (fin.e - target.e).abs() < 1e-12);
    }
}

/// Example 1: a single cross-track burn at the descending node (lambda = 180 deg), where the speed
/// is lowest (apoapsis), costing 2 v_a sin(di/2), below the paper's periapsis figure 5.367 cm/s.
#[test]
fn example1_is_one_cross_track_burn_at_the_cheaper_node() {
    let p = run_example(1);
    let total = p.total_dv();
    let big: Vec<_> = p
        .burns
        .iter()
        .filter(|b| b.magnitude() > 1e-6 * total)
        .collect();
    assert_eq!(big.len(), 1, "{big:?}");
    let b = big[0];
    assert!((b.longitude.to_degrees() - 180.0).abs() < 1e-9);
    let dv = b.dv_local.to_array();
    assert!(dv[0].abs() < 1e-9 * total && dv[1].abs() < 1e-9 * total);
    let s = paper_example(1).unwrap();
    let e = s.initial.e;
    let v_apo = (MU / s.initial.a * (1.0 - e) / (1.0 + e)).sqrt();
    let v_peri = (MU / s.initial.a * (1.0 + e) / (1.0 - e)).sqrt();
    let di = s.target.i - s.initial.i;
    let analytic_apo = 2.0 * v_apo * (di / 2.0).sin();
    assert!(
        (total - analytic_apo).abs() < 1e-6 * analytic_apo,
        "{total} vs {analytic_apo}"
    );
    assert!(total < 2.0 * v_peri * (di / 2.0).sin());
}

#[test]
fn control_matrix_columns_match_exact_impulses() {
    for (name, c) in test_orbits() {
        let n0 = c.to_nonsingular().unwrap();
        let spacing = 30.0 * DEG;
        let b = control_matrix(&n0, spacing, MU).unwrap();
        let longitudes = nsel::plan::burn_longitudes(n0.lambda, spacing).unwrap();
        for (j, &lam) in longitudes.iter().enumerate() {
            let at = n0.with_lambda(lam);
            let s = CartesianState::from_nonsingular(&at, MU).unwrap();
            let frame = HillFrame::of(&s).unwrap();
            for axis in 0..3 {
                let h = 1e-3;
                let kick = |sign: f64| {
                    let mut dv = Vector3::zeros();
                    dv[axis] = sign * h;
                    s.with_impulse(frame.to_inertial(FrameVector::from_vector(dv)))
                        .to_nonsingular(MU)
                        .unwrap()
                };
                let (p, m) = (kick(1.0), kick(-1.0));
                let fd = [
                    p.a - m.a,
                    p.xi - m.xi,
                    p.eta - m.eta,
                    p.zeta - m.zeta,
                    p.psi - m.psi,
                ]
                .map(|x| x / (2.0 * h));
                for row in 0..5 {
                    let scale = b.row(row).amax();
                    let floor = 64.0 * f64::EPSILON * if row == 0 { n0.a } else { 1.0 } / h;
                    let got = b[(row, 3 * j + axis)];
                    assert!(
                        (got - fd[row]).abs() <= 1e-6 * scale + floor,
                        "{name}: B[{row},{}] {got:e} vs {:e}",
                        3 * j + axis,
                        fd[row]
                    );
                }
            }
        }
    }
}

/// The optimum does not depend on the units: expressing a in km (row 0 and de_a divided by 1000)
/// gives the same burns.
#[test]
fn solution_is_unit_independent() {
    let s = paper_example(3).unwrap();
    let n0 = s.initial.to_nonsingular().unwrap();
    let b = control_matrix(&n0, s.burn_spacing, MU).unwrap();
    let de = s.target_elements().unwrap().error_from(&n0);
    let opts = ClarabelOptions::default();
    let si = solve_clarabel(&ImpulseProblem::new(&b, &de).unwrap(), &opts).unwrap();
    let mut b_km = b.clone();
    b_km.row_mut(0).scale_mut(1e-3);
    let mut de_km = de;
    de_km[0] *= 1e-3;
    let skm = solve_clarabel(&ImpulseProblem::new(&b_km, &de_km).unwrap(), &opts).unwrap();
    assert!((si.cost - skm.cost).abs() <= 1e-12 * si.cost);
    // And in cm/s: B * 1e-2 per (cm/s) gives dv 100x larger numbers, cost 100x.
    let scm = solve_clarabel(&ImpulseProblem::new(&(&b * 1e-2), &de).unwrap(), &opts).unwrap();
    assert!((scm.cost - 100.0 * si.cost).abs() <= 1e-10 * scm.cost);
}

#[test]
fn unreachable_change_is_infeasible() {
    // One burn per orbit (spacing 360 deg) cannot change five elements.
    let c = ClassicalElements::new(A_GEO, 0.1, 10.0 * DEG, 0.3, 0.2, 0.0).unwrap();
    let n0 = c.to_nonsingular().unwrap();
    let b = control_matrix(&n0, 360.0 * DEG, MU).unwrap();
    assert_eq!(b.ncols(), 3);
    let de = Vector5::new(100.0, 1e-3, 1e-3, 1e-4, 1e-4);
    let err = solve_clarabel(
        &ImpulseProblem::new(&b, &de).unwrap(),
        &ClarabelOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::Infeasible { residual } if residual > 1e-3),
        "{err:?}"
    );
    // Through the planner as well.
    let init = CartesianState::from_classical(&c, MU).unwrap();
    let target =
        TargetElements::from_classical(A_GEO + 100.0, 0.11, 10.1 * DEG, 0.31, 0.2).unwrap();
    assert!(matches!(
        plan(&init, &target, &PlanConfig::new(360.0 * DEG, 1)),
        Err(Error::Infeasible { .. })
    ));
}

#[test]
fn zero_change_costs_nothing() {
    let c = ClassicalElements::new(A_GEO, 0.1, 10.0 * DEG, 0.3, 0.2, 0.0).unwrap();
    let b = control_matrix(&c.to_nonsingular().unwrap(), 30.0 * DEG, MU).unwrap();
    let sol = solve_clarabel(
        &ImpulseProblem::new(&b, &Vector5::zeros()).unwrap(),
        &ClarabelOptions::default(),
    )
    .unwrap();
    assert_eq!(sol.cost, 0.0);
    assert_eq!(sol.dv.len(), 12);
}

#[test]
fn bad_input_is_a_typed_error() {
    let s = paper_example(3).unwrap();
    let init = CartesianState::from_classical(&s.initial, MU).unwrap();
    let target = s.target_elements().unwrap();
    let run = |spacing_deg: f64, revs: usize| {
        plan(&init, &target, &PlanConfig::new(spacing_deg * DEG, revs))
    };
    for bad in [
        0.0,
        -5.0,
        7.0,
        361.0,
        720.0,
        f64::NAN,
        f64::INFINITY,
        1e-300,
    ] {
        assert!(
            matches!(run(bad, 1), Err(Error::BurnSpacing { .. })),
            "spacing {bad}"
        );
    }
    assert!(matches!(run(5.0, 0), Err(Error::Revolutions { .. })));
    assert!(matches!(run(0.001, 1), Err(Error::TooManyBurns { .. })));
    assert!(matches!(run(1.0, 1000), Err(Error::TooManyBurns { .. })));
    assert!(matches!(
        run(5.0, usize::MAX),
        Err(Error::TooManyBurns { .. })
    ));
    assert!(TargetElements::from_classical(A_GEO, 1.2, 0.0, 0.0, 0.0).is_err());
    assert!(TargetElements::from_classical(A_GEO, 0.1, std::f64::consts::PI, 0.0, 0.0).is_err());
    assert!(TargetElements::from_classical(-1.0, 0.1, 0.1, 0.0, 0.0).is_err());
    assert!(TargetElements::from_nonsingular(f64::NAN, 0.0, 0.0, 0.0, 0.0).is_err());
    let bad_init = CartesianState {
        r: [f64::NAN, 0.0, 0.0].into(),
        v: init.v,
    };
    assert!(plan(&bad_init, &target, &PlanConfig::new(5.0 * DEG, 1)).is_err());
    let mut cfg = PlanConfig::new(5.0 * DEG, 1);
    cfg.mu = -1.0;
    assert!(plan(&init, &target, &cfg).is_err());
    assert!(ImpulseProblem::new(&DMatrix::zeros(4, 6), &Vector5::zeros()).is_err());
    assert!(ImpulseProblem::new(&DMatrix::zeros(5, 7), &Vector5::zeros()).is_err());
    assert!(
        ImpulseProblem::new(&DMatrix::from_element(5, 6, f64::NAN), &Vector5::zeros()).is_err()
    );
}

/// The paper's examples and the one-orbit shooting results do not depend on the back end.
#[test]
fn examples_agree_across_solvers() {
    use nsel::plan::{SolverKind, Strategy};
    for k in 1..=3 {
        let s = paper_example(k).unwrap();
        let init = CartesianState::from_classical(&s.initial, MU).unwrap();
        let target = s.target_elements().unwrap();
        for (strategy, revs) in [(Strategy::Feedback, s.revolutions), (Strategy::Shooting, 1)] {
            let run = |kind| {
                let cfg = PlanConfig::new(s.burn_spacing, revs)
                    .with_strategy(strategy)
                    .with_solver(kind);
                plan(&init, &target, &cfg).unwrap()
            };
            let (a, b) = (run(SolverKind::Structured), run(SolverKind::Clarabel));
            let (ta, tb) = (a.total_dv(), b.total_dv());
            assert!(
                (ta - tb).abs() <= 1e-9 * tb,
                "example {k} {strategy:?}: {ta} vs {tb}"
            );
            for r in &a.revolutions {
                assert!(
                    r.solution.relative_gap() <= 1e-10,
                    "example {k} {strategy:?}: gap {}",
                    r.solution.relative_gap()
                );
            }
        }
    }
}
