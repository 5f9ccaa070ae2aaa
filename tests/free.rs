//! Free burn locations (issue 16): the exchange method against fine grids, and one-orbit plans.

use nalgebra::Vector5;
use nsel_core::plan::examples::paper_example;
use nsel_core::plan::{
    BurnLocations, FreeOptions, FreeSolution, ImpulseProblem, PlanConfig, SolverOptions, Strategy,
    control_matrix, plan, solve, solve_free,
};
use nsel_core::{CartesianState, MU_EARTH, NonsingularElements};

fn first_orbit(k: u32) -> (NonsingularElements, Vector5<f64>, f64) {
    let ex = paper_example(k).unwrap();
    let start = ex.initial.to_nonsingular().unwrap();
    let de = ex.target_elements().unwrap().error_from(&start);
    (start, de, ex.burn_spacing)
}

/// The free-location solve of the first orbit from `start` with the default options of `spacing`
/// and the row tolerance `negligible`.
fn free_orbit(
    start: &NonsingularElements,
    de: &Vector5<f64>,
    negligible: &Vector5<f64>,
    spacing: f64,
) -> FreeSolution {
    solve_free(
        start,
        de,
        negligible,
        MU_EARTH,
        &FreeOptions::new(spacing),
        &SolverOptions::default(),
        None,
    )
    .unwrap()
}

fn grid_cost(start: &NonsingularElements, de: &Vector5<f64>, n: usize) -> f64 {
    let b = control_matrix(start, std::f64::consts::TAU / n as f64, MU_EARTH).unwrap();
    let problem = ImpulseProblem::new(&b, de).unwrap();
    solve(&problem, &SolverOptions::default(), None)
        .unwrap()
        .cost
}

#[test]
fn example3_first_orbit_free_beats_the_fine_grid_and_is_certified() {
    let (start, de, spacing) = first_orbit(3);
    let free = free_orbit(&start, &de, &Vector5::zeros(), spacing);
    let s = &free.solution;
    let grid = grid_cost(&start, &de, 3600);
    eprintln!(
        "free {:.12} lb {:.12} burns {} at {:?} c {} exch {} grid3600 {:.12}",
        s.cost,
        s.lower_bound,
        free.longitudes.len(),
        free.longitudes
            .iter()
            .map(|l| l.to_degrees())
            .collect::<Vec<_>>(),
        free.dual_norm_bound,
        free.exchanges,
        grid
    );
    assert!(s.cost <= grid);
    assert!(s.gap() <= 1e-9 * s.cost, "{}", s.relative_gap());
    assert!(free.longitudes.len() <= 4);
    // Newton's local reduction from the grid's burns lands on the continuous optimum: the
    // certificate holds at once, with no exchange round (which took 14 before it).
    assert_eq!(free.exchanges, 0);
}

#[test]
fn example3_fine_grid_lies_between_free_and_coarser_grid() {
    let (start, de, spacing) = first_orbit(3);
    let free = free_orbit(&start, &de, &Vector5::zeros(), spacing);
    let (n3600, n36000) = (grid_cost(&start, &de, 3600), grid_cost(&start, &de, 36000));
    eprintln!(
        "free {} 36000 {} 3600 {}",
        free.solution.cost, n36000, n3600
    );
    // The grids' optima are upper bounds on the continuous one; the free cost is within its
    // certified gap of that optimum.
    assert!(free.solution.lower_bound <= n36000 && n36000 <= n3600);
    assert!(free.solution.cost <= n36000 * (1.0 + 1e-9));
}

#[test]
fn example2_first_orbit_free_burns_at_the_apsides() {
    let (start, de, spacing) = first_orbit(2);
    let free = free_orbit(
        &start,
        &de,
        &Vector5::new(1.0, 1e-9, 1e-9, 1e-9, 1e-9),
        spacing,
    );
    let degrees: Vec<f64> = free.longitudes.iter().map(|l| l.to_degrees()).collect();
    eprintln!(
        "{degrees:?} {} {}",
        free.solution.cost, free.solution.lower_bound
    );
    assert_eq!(free.longitudes.len(), 2);
    // Perigee at 0 deg (argp = raan = 0), apogee at 180 deg.
    for (d, apsis) in degrees.iter().zip([180.0, 360.0]) {
        assert!((d - apsis).abs() < 1e-3, "{d}");
    }
    assert!(free.solution.gap() <= 1e-9 * free.solution.cost);
}

/// One orbit of shooting with free burn locations (a burn at the start allowed or not).
fn shoot_free(k: u32, burn_at_start: bool) -> nsel_core::plan::Plan {
    let ex = paper_example(k).unwrap();
    let init = CartesianState::from_classical(&ex.initial, MU_EARTH).unwrap();
    let config = PlanConfig {
        burn_at_start,
        ..PlanConfig::new(ex.burn_spacing, 1)
            .with_strategy(Strategy::Shooting)
            .with_burn_locations(BurnLocations::Free)
    };
    plan(&init, &ex.target_elements().unwrap(), &config).unwrap()
}

#[test]
fn one_orbit_shooting_with_free_locations() {
    for (k, start) in [(2, false), (3, false), (3, true)] {
        let p = shoot_free(k, start);
        let r = &p.revolutions[0];
        let primer = r.primer.unwrap();
        let longitudes: Vec<f64> = p.burns.iter().map(|b| b.longitude.to_degrees()).collect();
        eprintln!(
            "example {k} start {start}: {:.9} m/s, {} solves, burns {longitudes:?}, {primer:?}",
            p.total_dv(),
            r.shooting_iterations
        );
        assert!(p.converged());
        assert_eq!(r.burn_locations.certificate(), "continuous");
        assert!(primer.max_norm.is_finite() && primer.max_norm >= 1.0 - 1e-6);
        if k == 2 {
            // The exact two-impulse transfer, and the primer condition holds on the flown orbit.
            assert!((p.total_dv() - 15.3544).abs() <= 1e-4 * 15.3544);
            assert!(primer.holds(1e-6), "{primer:?}");
        } else {
            // Below the grid's one-orbit shooting cost; the fixed point is not the nonlinear
            // optimum over placement: the primer exceeds 1 (reported, see the README).
            assert!(p.total_dv() < 16.765);
            assert!(!primer.holds(1e-3), "{primer:?}");
        }
    }
}

#[test]
fn free_never_costs_more_than_the_grid_it_starts_from() {
    for k in 1..=3 {
        let (start, de, spacing) = first_orbit(k);
        let tol = Vector5::new(1.0, 1e-9, 1e-9, 1e-9, 1e-9);
        let b = control_matrix(&start, spacing, MU_EARTH).unwrap();
        let grid = solve(
            &ImpulseProblem::with_tolerance(&b, &de, &tol).unwrap(),
            &SolverOptions::default(),
            None,
        )
        .unwrap();
        let free = free_orbit(&start, &de, &tol, spacing);
        let active = grid
            .dv
            .iter()
            .filter(|d| d.iter().any(|x| x.abs() > 1e-6 * grid.cost))
            .count();
        eprintln!(
            "| Example {k} | {} | {:.9} | {:.9} | {} | {:.9} | {:.9} |",
            active,
            grid.cost,
            grid.lower_bound,
            free.longitudes.len(),
            free.solution.cost,
            free.solution.lower_bound
        );
        assert!(free.solution.cost <= grid.cost * (1.0 + 1e-12));
        assert!(free.solution.lower_bound <= free.solution.cost);
        assert!(free.solution.gap() <= 1e-9 * free.solution.cost);
    }
}
