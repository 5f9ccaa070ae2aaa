//! Inputs the fuzz targets found defects with (issue 17), minimised, as plain tests.

use std::path::Path;

use nalgebra::{DMatrix, Vector5};
use nsel::plan::{SolverKind, solve_impulses};
use nsel_scenario::{Scenario, ScenarioError};

use crate::common::invariants::check_solution;

/// `scenario_mutations`: valid elements whose Cartesian state overflows (a = 1.7e308 m, apoapsis
/// radius 2.6e308 m) passed validation, and `Scenario::initial_state` then failed on a scenario
/// documented as valid. The scenario is now refused at `initial`.
#[test]
fn scenario_whose_state_overflows_is_refused() {
    let text = "[initial]\na_km = 1.7e305\ne = 0.5\ni_deg = 0\nraan_deg = 0\nargp_deg = 0\n\
                f_deg = 180\n[change]\n[plan]\nburn_spacing_deg = 90\nrevolutions = 1\n";
    match Scenario::parse(text, false, Path::new("overflow.toml")) {
        Err(ScenarioError::Value { key, problem, .. }) => {
            assert_eq!(key, "initial");
            assert!(problem.contains("Cartesian state"), "{problem}");
        }
        other => panic!("{other:?}"),
    }
    // The same orbit at an ordinary size is accepted.
    let ordinary = text.replace("1.7e305", "42164");
    assert!(Scenario::parse(&ordinary, false, Path::new("ok.toml")).is_ok());
}

/// `solve_impulses_arbitrary` (release run, 2.6e5 executions in): two burns half an orbit apart
/// (the physical B of an eccentric orbit, columns per burn as printed), a unit change in a and
/// round-off in zeta and psi. Clarabel returns lower bound 1.29379898117e-5 above its cost
/// 1.29379897954e-5 m/s (1.3e-9 relative): the certificate is not a bound on that plan. The
/// structured solver fails on the same problem with `NumericalError`.
#[test]
fn two_opposite_burns_solve_with_a_valid_certificate() {
    #[rustfmt::skip]
    let b = DMatrix::from_column_slice(5, 6, &[
        -20596.441283369582, -0.00021682282640293827, 0.000395641345766199, 0.0, 0.0,
        75815.49323411318, 0.0008501859370618087, 0.00032616361450819143, 0.0, 0.0,
        0.0, -0.0001281584992427522, -1.2297225128997488e-5, 0.00023492964488380915, 0.0002393311915456815,
        20596.44128336958, 0.00021682282640293833, -0.00039564134576619895, 0.0, 0.0,
        93507.45131220538, -0.0007435241594557202, -0.0005207916891162814, 0.0, 0.0,
        0.0, 0.00010391043383047179, 9.970544330772296e-6, -0.00019048008102276402, -0.00019404883866164607,
    ]);
    let de = Vector5::new(
        -1.0,
        0.0,
        0.0,
        2.2301752818748355e-18,
        -4.2396368808113034e-26,
    );
    assert_both_certified(&b, &de);
}

/// Both back ends solve `B dv = de` with a solution that meets [`check_solution`].
fn assert_both_certified(b: &DMatrix<f64>, de: &Vector5<f64>) {
    let broken: Vec<String> = [SolverKind::Structured, SolverKind::Clarabel]
        .into_iter()
        .filter_map(|solver| {
            let outcome = solve_impulses(b, de.as_slice(), solver).map_err(|e| format!("{e:?}"));
            outcome
                .and_then(|sol| check_solution(b, de, &Vector5::zeros(), &sol))
                .err()
                .map(|e| format!("{solver}: {e}"))
        })
        .collect();
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

/// `solve_impulses_arbitrary` (debug run), the same defect at a larger size: two burns half an
/// orbit apart, a change in xi with round-off in a and psi. Clarabel's lower bound
/// 8.05493057520 exceeds its cost 8.05493043484 m/s (1.7e-8 relative).
#[test]
fn two_opposite_burns_change_xi_with_a_valid_certificate() {
    #[rustfmt::skip]
    let b = DMatrix::from_column_slice(5, 6, &[
        -4785.634835537556, 9.901802480207312e-5, 7.331831828401688e-5, 0.0, 0.0,
        3828.849164346127, 2.2875138399994197e-5, -0.00028967577814982315, 0.0, 0.0,
        0.0, -0.00017958554432746514, -0.00020521296475610871, 0.00026783292601210133, -0.00035323515693850264,
        4785.634835537554, -9.901802480207311e-5, -7.331831828401688e-5, 0.0, 0.0,
        47756.14818407291, -0.00015655921464138351, 0.00019068883439929768, 0.0, 0.0,
        0.0, 1.4398270955114043e-5, 1.6452949379227066e-5, -2.1473504751537373e-5, 2.832062858689102e-5,
    ]);
    let de = Vector5::new(
        -1.508640553802252e-20,
        -0.0007085221135057509,
        0.0,
        0.0,
        6.905751856975257e-12,
    );
    assert_both_certified(&b, &de);
}

/// `solve_impulses_arbitrary`, second instance of the same defect, minimised: one burn (an
/// orbit's B with one entry overwritten) and a change in a alone, which lies 5.1e-10 (relative)
/// outside the range of B, inside the 1e-8 that `check_reachable` accepts. Clarabel's lower bound
/// 1.23529233761e-2 exceeds its cost 1.23529233755e-2 m/s (4.8e-11 relative); the structured
/// solver fails with `NumericalError`. Suspected cause of both instances: the primal is projected
/// onto the range of B, but the dual's component along the unreachable direction still adds to
/// `p . de`, so the bound is not one on the projected problem.
#[test]
fn one_burn_solves_with_a_valid_certificate() {
    #[rustfmt::skip]
    let b = DMatrix::from_column_slice(5, 3, &[
        -93823.80102886302, 4.5114143180302516e-5, 0.0002863476815391762, 0.0, 0.0,
        82427.63016348805, 0.0005213438880336254, -0.00041616544899067317, 0.0, 0.0,
        0.0, 1643762.3393721879, 0.00031806700907368235, 0.0002929721449736176, 0.00019708285457767827,
    ]);
    let de = Vector5::new(377.6401225477457, 0.0, 0.0, 0.0, 0.0);
    assert_both_certified(&b, &de);
}

/// `solve_impulses_arbitrary` (release run after the fixes above): two opposite burns of an
/// ill-conditioned B and a change of 1e35. Clarabel's bound p . de' came out 2.6e-10 above the
/// cost of its (round-off infeasible) burns; the bound is now that of the change the burns make,
/// `p . B'v`, which Cauchy-Schwarz keeps at or below their cost.
#[test]
fn ill_conditioned_huge_change_keeps_bound_below_cost() {
    #[rustfmt::skip]
    let b = DMatrix::from_column_slice(5, 6, &[
        1068.1746647777545, 0.00023382578720037832, -5.239573545390002e-5, 0.0, 0.0,
        12155.865945152023, -8.424445410240576e-5, -0.0004722557545888883, 0.0, 0.0,
        0.0, -1.7189547609011969e-6, -1.3730732791370031e-6, -2.5709103676961785e-5, -9.506420954485174e-5,
        -1068.1746647777545, -0.00023382578720037832, 5.2395735453899985e-5, -4.132086248137057e-14, 0.0,
        10441.111588490523, 0.00012871294514378863, 0.0004622912450258702, 0.0, 0.0,
        0.0, 2.001260446476718e-6, 1.598574497801408e-6, 2.993133587535414e-5, 0.00011067670119366315,
    ]);
    let de = Vector5::new(
        -8.085446497425437e34,
        8.96071317140013e35,
        -698461.4422544837,
        2.220446049250313e-16,
        0.0,
    );
    for solver in [SolverKind::Structured, SolverKind::Clarabel] {
        if let Ok(sol) = solve_impulses(&b, de.as_slice(), solver) {
            if let Err(e) = check_solution(&b, &de, &Vector5::zeros(), &sol) {
                panic!("{solver}: {e}");
            }
        }
    }
}
