//! The structured back end of the impulse SOCP (Eq 92) against Clarabel: random orbits and
//! element changes, the paper's three examples, infeasibility, warm starts, degenerate and trivial
//! problems.
mod common;

use common::*;
use nalgebra::{DMatrix, DVector, Vector5};
use nsel::plan::clarabel_backend::{ClarabelOptions, solve_clarabel};
use nsel::plan::examples::paper_example;
use nsel::plan::{
    ImpulseProblem, ImpulseSolution, StructuredOptions, control_matrix, solve_structured,
};
use nsel::{ClassicalElements, Error, NonsingularElements, SolverStatus};
use proptest::prelude::*;

/// Clarabel as tight as it goes on these problems: it reaches about 1e-10 relative gap, and on a
/// few (e = 0 exactly, say) stops as "almost solved"; then the reference is its default solve.
const TIGHT: ClarabelOptions = ClarabelOptions {
    tol_gap: 1e-11,
    tol_feas: 1e-11,
    max_iter: 400,
    iterative_refinement: true,
};

fn reference(problem: &ImpulseProblem) -> ImpulseSolution {
    solve_clarabel(problem, &TIGHT)
        .or_else(|_| solve_clarabel(problem, &ClarabelOptions::default()))
        .unwrap()
}

/// Burn spacings of the property tests, deg: N = 4, 12, 36, 72, 360.
const SPACINGS_DEG: [f64; 5] = [90.0, 30.0, 10.0, 5.0, 1.0];

/// Random orbits, with e = 0 and i = 0 exactly among them.
fn orbit() -> impl Strategy<Value = ClassicalElements> {
    let e = prop_oneof![1 => Just(0.0), 4 => 0.0..0.7f64];
    let i = prop_oneof![1 => Just(0.0), 4 => 0.0..170.0 * DEG];
    let angle = || 0.0..std::f64::consts::TAU;
    (6.6e6..5.0e7f64, e, i, angle(), angle(), angle()).prop_map(|(a, e, i, raan, argp, f)| {
        ClassicalElements::new(a, e, i, raan, argp, f).unwrap()
    })
}

/// A random element change: da up to 1 km, the other four up to 1e-3.
fn change() -> impl Strategy<Value = Vector5<f64>> {
    let small = || -1e-3..1e-3f64;
    (-1e3..1e3f64, small(), small(), small(), small())
        .prop_map(|(a, xi, eta, zeta, psi)| Vector5::new(a, xi, eta, zeta, psi))
}

fn control(c: &ClassicalElements, spacing_deg: f64) -> DMatrix<f64> {
    control_matrix(&c.to_nonsingular().unwrap(), spacing_deg * DEG, MU).unwrap()
}

fn structured(problem: &ImpulseProblem) -> ImpulseSolution {
    solve_structured(problem, &StructuredOptions::default(), None).unwrap()
}

/// `||D (B dv - de)|| / ||D de||` with D the row equilibration, recomputed from the solution.
fn row_residual(b: &DMatrix<f64>, de: &Vector5<f64>, s: &ImpulseSolution) -> f64 {
    let dv = DVector::from_iterator(3 * s.dv.len(), s.dv.iter().flatten().copied());
    let scale = Vector5::from_fn(|i, _| 1.0 / b.row(i).amax().max(f64::MIN_POSITIVE));
    let r = (b * dv - de).component_mul(&scale);
    r.norm() / de.component_mul(&scale).norm()
}

/// The certificate and the constraint of a structured solution.
fn assert_certified(b: &DMatrix<f64>, de: &Vector5<f64>, s: &ImpulseSolution) {
    assert!(s.cost.is_finite() && s.lower_bound.is_finite());
    assert!(s.lower_bound <= s.cost * (1.0 + 1e-14), "{s:?}");
    assert!(s.relative_gap() <= 1e-10, "gap {}", s.relative_gap());
    let r = row_residual(b, de, s);
    assert!(r <= 1e-12, "residual {r}");
}

/// Relative cost difference of two solutions.
fn disagreement(a: &ImpulseSolution, b: &ImpulseSolution) -> f64 {
    (a.cost - b.cost).abs() / a.cost.max(b.cost)
}

proptest! {
    // Few cases: Clarabel on N = 360 takes a while in a debug build.
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Structured and Clarabel agree on random problems; the structured plan is certified to
    /// 1e-10 and meets `B dv = de` to 1e-12 in row-equilibrated terms.
    #[test]
    fn structured_matches_clarabel(c in orbit(), de in change(), k in 0..SPACINGS_DEG.len()) {
        let b = control(&c, SPACINGS_DEG[k]);
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        prop_assume!(problem.check_reachable().is_ok());
        let s = structured(&problem);
        assert_certified(&b, &de, &s);
        let reference = reference(&problem);
        // Clarabel's own certified gap (recomputed by `finish`) is occasionally above 1e-8.
        let tol = 1e-8f64.max(2.0 * reference.relative_gap());
        prop_assert!(
            disagreement(&s, &reference) <= tol,
            "{} vs {} (Clarabel gap {:.1e})",
            s.cost,
            reference.cost,
            reference.relative_gap()
        );
        // Each certificate bounds the other's cost.
        prop_assert!(s.lower_bound <= reference.cost * (1.0 + 1e-14));
        prop_assert!(reference.lower_bound <= s.cost * (1.0 + 1e-14));
    }

}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// More random problems, structured only (cheap): certified, and deterministic.
    #[test]
    fn structured_is_certified_and_deterministic(
        c in orbit(),
        de in change(),
        k in 0..SPACINGS_DEG.len(),
    ) {
        let b = control(&c, SPACINGS_DEG[k]);
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        prop_assume!(problem.check_reachable().is_ok());
        let s = structured(&problem);
        assert_certified(&b, &de, &s);
        prop_assert_eq!(&s, &structured(&problem));
    }
}

/// The first-orbit problem of the paper's example k: B at the initial elements, de to the target.
fn first_orbit(k: u32) -> (DMatrix<f64>, Vector5<f64>) {
    let spacing = paper_example(k).unwrap().burn_spacing;
    let (n0, de) = start_and_change(k);
    (control_matrix(&n0, spacing, MU).unwrap(), de)
}

/// Example k's start elements and the change of its first orbit.
fn start_and_change(k: u32) -> (NonsingularElements, Vector5<f64>) {
    let s = paper_example(k).unwrap();
    let n0 = s.initial.to_nonsingular().unwrap();
    (n0, s.target_elements().unwrap().error_from(&n0))
}

#[test]
fn paper_examples_match_clarabel() {
    for k in 1..=3 {
        let (b, de) = first_orbit(k);
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        let s = structured(&problem);
        assert_certified(&b, &de, &s);
        let reference = reference(&problem);
        let d = disagreement(&s, &reference);
        assert!(
            d <= 1e-9,
            "example {k}: {} vs {} ({d:.1e})",
            s.cost,
            reference.cost
        );
        println!(
            "example {k}: N = {}, cost {:.12} m/s, gap {:.1e}, {} iterations \
             (Clarabel {:.12}, gap {:.1e})",
            problem.burns(),
            s.cost,
            s.relative_gap(),
            s.iterations,
            reference.cost,
            reference.relative_gap()
        );
    }
}

#[test]
fn one_burn_cannot_change_all_five_elements() {
    let c = ClassicalElements::new(A_GEO, 0.1, 10.0 * DEG, 0.3, 0.4, 0.5).unwrap();
    let b = control(&c, 360.0);
    assert_eq!(b.ncols(), 3);
    let de = Vector5::new(100.0, 1e-4, -2e-4, 3e-4, -1e-4);
    let problem = ImpulseProblem::new(&b, &de).unwrap();
    let options = StructuredOptions::default();
    assert!(matches!(
        solve_structured(&problem, &options, None),
        Err(Error::Infeasible { .. })
    ));
    assert!(matches!(
        solve_clarabel(&problem, &TIGHT),
        Err(Error::Infeasible { .. })
    ));
}

/// Fewer than five independent directions (one burn, two burns, the same burn repeated) with a
/// reachable de: the dual is not unique, the plan still is certified.
#[test]
fn rank_deficient_but_reachable() {
    let c = ClassicalElements::new(7.0e6, 0.1, 0.5, 0.1, 0.2, 0.3).unwrap();
    let one = control(&c, 360.0);
    let repeated = DMatrix::from_fn(5, 30, |i, k| one[(i, k % 3)]);
    for b in [one.clone(), control(&c, 180.0), repeated] {
        let v = DVector::from_fn(b.ncols(), |k, _| ((7 * k + 3) % 11) as f64 / 11.0 - 0.5);
        let de = Vector5::from_column_slice((&b * v).as_slice());
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        let s = structured(&problem);
        assert_certified(&b, &de, &s);
        assert!(disagreement(&s, &reference(&problem)) <= 1e-9);
    }
}

#[test]
fn warm_start_gives_the_same_plan_in_fewer_iterations() {
    let options = StructuredOptions::default();
    for spacing_deg in [5.0, 1.0, 0.1] {
        let s = paper_example(3).unwrap();
        let n0 = s.initial.to_nonsingular().unwrap();
        let b = control_matrix(&n0, spacing_deg * DEG, MU).unwrap();
        let de = s.target_elements().unwrap().error_from(&n0);
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        let cold = structured(&problem);
        let warm = solve_structured(&problem, &options, Some(&cold.dual)).unwrap();
        assert_certified(&b, &de, &warm);
        assert!(disagreement(&cold, &warm) <= 1e-10);
        // A warm start from a neighbouring problem (the next orbit's is similar): 90% of de.
        let near = ImpulseProblem::new(&b, &(de * 0.9)).unwrap();
        let previous = structured(&near);
        let seeded = solve_structured(&problem, &options, Some(&previous.dual)).unwrap();
        assert!(disagreement(&cold, &seeded) <= 1e-10);
        println!(
            "N = {}: iterations cold {}, warm (same problem) {}, warm (neighbour) {}",
            problem.burns(),
            cold.iterations,
            warm.iterations,
            seeded.iterations
        );
        assert!(warm.iterations < cold.iterations);
    }
}

#[test]
fn bad_warm_starts_are_harmless_or_rejected() {
    let (b, de) = first_orbit(3);
    let problem = ImpulseProblem::new(&b, &de).unwrap();
    let cold = structured(&problem);
    let options = StructuredOptions::default();
    for dual in [[0.0; 5], [1e30, -1e30, 1e30, 0.0, 1.0], [-1.0; 5]] {
        let s = solve_structured(&problem, &options, Some(&dual)).unwrap();
        assert!(disagreement(&cold, &s) <= 1e-10, "{dual:?}");
    }
    assert!(matches!(
        solve_structured(&problem, &options, Some(&[f64::NAN, 0.0, 0.0, 0.0, 0.0])),
        Err(Error::NonFinite { .. })
    ));
}

/// A circular equatorial orbit with a pure change of a: every burn is equally good (an in-track
/// burn anywhere), so the optimal split is not unique; the cost and the certificate are.
#[test]
fn degenerate_optimum_is_certified() {
    let c = ClassicalElements::new(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    for spacing_deg in [90.0, 10.0, 1.0] {
        let b = control(&c, spacing_deg);
        let de = Vector5::new(500.0, 0.0, 0.0, 0.0, 0.0);
        let problem = ImpulseProblem::new(&b, &de).unwrap();
        let s = structured(&problem);
        assert_certified(&b, &de, &s);
        assert!(disagreement(&s, &reference(&problem)) <= 1e-9);
        assert_eq!(s, structured(&problem));
    }
}

#[test]
fn zero_change_needs_no_burn() {
    let (b, _) = first_orbit(2);
    let problem = ImpulseProblem::new(&b, &Vector5::zeros()).unwrap();
    let s = structured(&problem);
    assert_eq!(s.cost, 0.0);
    assert!(s.dv.iter().flatten().all(|&x| x == 0.0));
}

#[test]
fn iteration_caps_are_reported() {
    let (b, de) = first_orbit(3);
    let problem = ImpulseProblem::new(&b, &de).unwrap();
    let options = StructuredOptions {
        max_iter: 3,
        ..StructuredOptions::default()
    };
    assert!(matches!(
        solve_structured(&problem, &options, None),
        Err(Error::Solver {
            status: nsel::SolverStatus::MaxIterations
        })
    ));
}

/// Solves an M-row problem with both back ends and checks their agreement and certificates.
fn both_back_ends<const M: usize>(b: &DMatrix<f64>, de: &nalgebra::SVector<f64, M>) -> f64 {
    let problem = ImpulseProblem::<M>::new(b, de).unwrap();
    let s = solve_structured(&problem, &StructuredOptions::default(), None).unwrap();
    let c = solve_clarabel(&problem, &TIGHT)
        .or_else(|_| solve_clarabel(&problem, &ClarabelOptions::default()))
        .unwrap();
    for x in [&s, &c] {
        assert_eq!(x.dual.len(), M);
        assert!(
            x.relative_gap() <= 1e-9,
            "{M} rows: gap {}",
            x.relative_gap()
        );
        assert!(
            x.constraint_residual <= 1e-10,
            "{M} rows: {}",
            x.constraint_residual
        );
    }
    let d = disagreement(&s, &c);
    assert!(d <= 1e-8, "{M} rows: {} vs {} ({d:.1e})", s.cost, c.cost);
    // The runtime dispatch on the rows of B gives the same plan, bit for bit.
    let dispatched =
        nsel::plan::solve_impulses(b, de.as_slice(), nsel::plan::SolverKind::Structured).unwrap();
    assert_eq!(dispatched, s);
    // A warm start from its own dual gives the same plan.
    let warm = solve_structured(&problem, &StructuredOptions::default(), Some(&s.dual)).unwrap();
    assert!(disagreement(&s, &warm) <= 1e-10);
    s.cost
}

/// Six rows: Example 3's first orbit (N = 72) with a sixth linear row, a drift-like weighting of
/// the in-track burns (as the phase row of the mean longitude is); then three rows and one row
/// (a, xi, eta; a alone). Both back ends agree, and a row more never costs less.
#[test]
fn six_three_and_one_row_problems_match_clarabel() {
    let (b5, de5) = first_orbit(3);
    let n = b5.ncols() / 3;
    let sixth = |k: usize| {
        let (j, axis) = (k / 3, k % 3);
        let remaining = 1.0 - j as f64 / n as f64;
        match axis {
            1 => 3e-5 * remaining,
            0 => 1e-5 * (j as f64 * 0.37).cos(),
            _ => 0.0,
        }
    };
    let b6 = DMatrix::from_fn(6, 3 * n, |i, k| if i < 5 { b5[(i, k)] } else { sixth(k) });
    let five = both_back_ends::<5>(&b5, &de5);
    for dl in [1e-4, -3e-4] {
        let de6 = nalgebra::Vector6::new(de5[0], de5[1], de5[2], de5[3], de5[4], dl);
        let six = both_back_ends::<6>(&b6, &de6);
        assert!(six >= five * (1.0 - 1e-9), "{six} < {five}");
    }
    let b3 = b5.rows(0, 3).into_owned();
    let three = both_back_ends::<3>(&b3, &nalgebra::Vector3::new(de5[0], de5[1], de5[2]));
    let b1 = b5.rows(0, 1).into_owned();
    let one = both_back_ends::<1>(&b1, &nalgebra::Vector1::new(de5[0]));
    assert!(one <= three * (1.0 + 1e-9) && three <= five * (1.0 + 1e-9));
    // Rows the dispatch does not cover, and a de of the wrong length.
    let kind = nsel::plan::SolverKind::Structured;
    let seven = DMatrix::from_element(7, 3, 1.0);
    assert!(nsel::plan::solve_impulses(&seven, &[1.0; 7], kind).is_err());
    assert!(nsel::plan::solve_impulses(&b5, &[1.0; 6], kind).is_err());
}

/// The Newton end game (`StructuredOptions::polish`) against the interior-point method run to
/// the tolerance: the paper's first orbits at 5 and 1 deg spacing, and random orbits and changes
/// at 1 deg. Both are certified and agree to 1e-10 of the cost; the polish saves iterations on
/// Example 3 (18 to 13 at N = 72) and never costs any.
#[test]
fn newton_polish_agrees_with_the_interior_point_end_game() {
    let without = StructuredOptions {
        polish: false,
        ..StructuredOptions::default()
    };
    let mut cases: Vec<(DMatrix<f64>, Vector5<f64>, String)> = Vec::new();
    for k in 1..=3 {
        let (n0, de) = start_and_change(k);
        for spacing_deg in [5.0, 1.0] {
            let b = control_matrix(&n0, f64::to_radians(spacing_deg), MU).unwrap();
            cases.push((b, de, format!("example {k} at {spacing_deg} deg")));
        }
    }
    let (mut saved, mut polished_three) = (0, None);
    for (b, de, name) in &cases {
        let problem = ImpulseProblem::new(b, de).unwrap();
        let with = solve_structured(&problem, &StructuredOptions::default(), None).unwrap();
        let plain = solve_structured(&problem, &without, None).unwrap();
        assert_certified(b, de, &with);
        assert_certified(b, de, &plain);
        let d = (with.cost - plain.cost).abs() / plain.cost.max(1e-300);
        assert!(
            d <= 1e-10,
            "{name}: {} vs {} ({d:.1e})",
            with.cost,
            plain.cost
        );
        assert!(
            with.iterations <= plain.iterations,
            "{name}: {} iterations polished, {} not",
            with.iterations,
            plain.iterations
        );
        saved += plain.iterations - with.iterations;
        if name == "example 3 at 5 deg" {
            polished_three = Some((with.iterations, plain.iterations));
        }
        println!(
            "{name}: {} iterations polished, {} not; cost {:.12} vs {:.12}, gaps {:.1e} and {:.1e}",
            with.iterations,
            plain.iterations,
            with.cost,
            plain.cost,
            with.relative_gap(),
            plain.relative_gap()
        );
    }
    let (with, plain) = polished_three.unwrap();
    assert!(
        with < plain,
        "the polish ends Example 3's solve ({with} vs {plain})"
    );
    assert!(
        saved >= cases.len() as u32,
        "{saved} iterations saved in all"
    );
}

/// The number of burns with any non-zero component.
fn firing_burns(s: &ImpulseSolution) -> usize {
    s.dv.iter().filter(|d| d.iter().any(|&x| x != 0.0)).count()
}

/// The structured certificate evaluates the primal on its support (`finish_on_support`): the
/// burns that do not fire are exactly zero, not a round-off residue, at most M burns fire, and
/// the bound never exceeds the cost (at an optimum they agree to round-off) on Examples 1-3 over
/// the spacings, while Clarabel's interior point leaves a residue on nearly every slot.
#[test]
fn burns_off_the_support_are_exactly_zero() {
    for k in 1..=3 {
        let (n0, de) = start_and_change(k);
        for spacing_deg in SPACINGS_DEG {
            let b = control_matrix(&n0, f64::to_radians(spacing_deg), MU).unwrap();
            let problem = ImpulseProblem::new(&b, &de).unwrap();
            let solution = structured(&problem);
            assert_certified(&b, &de, &solution);
            let firing = firing_burns(&solution);
            let name = format!("example {k} at {spacing_deg} deg");
            assert!((1..=5).contains(&firing), "{name}: {firing} burns fire");
            assert!(solution.lower_bound <= solution.cost, "{name}");
            if spacing_deg == 5.0 {
                let dense = firing_burns(&reference(&problem));
                assert!(dense > 5, "{name}: Clarabel fires {dense} slots");
            }
        }
    }
}

/// A certificate is never made up: a non-finite dual handed to `certify` is an error, not a
/// bound equal to the cost (the bound is capped at the cost only for round-off).
#[test]
fn a_non_finite_dual_is_not_certified() {
    let (b, de) = first_orbit(3);
    let problem = ImpulseProblem::new(&b, &de).unwrap();
    let solution = structured(&problem);
    let mut dual = solution.dual.clone();
    dual[0] = f64::NAN;
    let certified = problem.certify(&solution.dv, &dual, SolverStatus::Solved, 0);
    assert!(
        matches!(certified, Err(Error::NonFiniteResult { .. })),
        "{certified:?}"
    );
    let again = problem
        .certify(&solution.dv, &solution.dual, SolverStatus::Solved, 0)
        .unwrap();
    assert!(again.lower_bound <= again.cost && again.relative_gap() <= 1e-10);
}
