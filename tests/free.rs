//! Free burn locations (issue 16): the exchange method against fine grids, and one-orbit plans.

use nalgebra::Vector5;
use nsel_core::plan::examples::paper_example;
use nsel_core::plan::{
    FreeOptions, ImpulseProblem, SolverOptions, control_matrix, solve, solve_free,
};
use nsel_core::{MU_EARTH, NonsingularElements};

fn first_orbit(k: u32) -> (NonsingularElements, Vector5<f64>, f64) {
    let ex = paper_example(k).unwrap();
    let start = ex.initial.to_nonsingular().unwrap();
    let de = ex.target_elements().unwrap().error_from(&start);
    (start, de, ex.burn_spacing)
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
    let free = solve_free(
        &start,
        &de,
        &Vector5::zeros(),
        MU_EARTH,
        &FreeOptions::new(spacing),
        &SolverOptions::default(),
        None,
    )
    .unwrap();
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
}
