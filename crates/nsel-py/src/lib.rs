//! Python bindings of nsel: the extension module `nsel._nsel` behind the `nsel` package.
//!
//! Thin wrappers: every function validates its arguments, copies them out of Python, calls
//! nsel-core or nsel-scenario (with the interpreter released for anything that takes time) and
//! copies the result into new float64 numpy arrays. Planning and the JSON report go through
//! `nsel_scenario`, the same code as the `nsel` command line.
//!
//! The doc comments of the `#[pyfunction]`s and `#[pyclass]`es are the Python docstrings
//! (numpydoc, with units as `[m]`), not rustdoc markup, so rustdoc's link check is off here.
#![allow(rustdoc::broken_intra_doc_links)]

mod arrays;
mod batch;
mod elements;
mod errors;
mod limits;
mod linear;
mod messages;
mod planning;
mod propagation;
mod station;

use pyo3::prelude::*;

/// Fuel-optimal impulsive maneuver planning with nonsingular elements (Anderson & Schaub 2012).
/// The compiled core of the `nsel` package; import `nsel` instead.
#[pymodule(name = "_nsel")]
fn nsel_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MU_EARTH", nsel_core::MU_EARTH)?;
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(elements::nonsingular_from_classical, m)?)?;
    m.add_function(wrap_pyfunction!(elements::classical_from_nonsingular, m)?)?;
    m.add_function(wrap_pyfunction!(elements::cartesian_from_classical, m)?)?;
    m.add_function(wrap_pyfunction!(elements::cartesian_from_nonsingular, m)?)?;
    m.add_function(wrap_pyfunction!(elements::classical_from_cartesian, m)?)?;
    m.add_function(wrap_pyfunction!(elements::nonsingular_from_cartesian, m)?)?;
    m.add_function(wrap_pyfunction!(linear::hill_state, m)?)?;
    m.add_function(wrap_pyfunction!(linear::hill_map, m)?)?;
    m.add_function(wrap_pyfunction!(linear::gve_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(linear::control_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(linear::linear_map_accuracy, m)?)?;
    m.add_function(wrap_pyfunction!(planning::plan, m)?)?;
    m.add_function(wrap_pyfunction!(planning::solve_impulses, m)?)?;
    m.add_function(wrap_pyfunction!(limits::min_feasible_cap, m)?)?;
    m.add_function(wrap_pyfunction!(batch::monte_carlo_chunk, m)?)?;
    m.add_class::<planning::PyScenario>()?;
    m.add_class::<planning::PyPlan>()?;
    m.add_class::<linear::PyAccuracyReport>()?;
    m.add_function(wrap_pyfunction!(messages::read_opm, m)?)?;
    m.add_class::<messages::PyOpm>()?;
    m.add_function(wrap_pyfunction!(propagation::propagate, m)?)?;
    m.add_class::<propagation::PyDynamics>()?;
    m.add_class::<propagation::PySpacecraft>()?;
    m.add_class::<limits::PyLimits>()?;
    m.add_class::<propagation::PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(station::station_keep, m)?)?;
    m.add_class::<station::PyStationKeepingReport>()?;
    Ok(())
}
