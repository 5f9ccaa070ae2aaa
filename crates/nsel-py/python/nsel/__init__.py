"""nsel: fuel-optimal impulsive maneuver planning with nonsingular elements.

After Anderson & Schaub (2012), "Impulsive Feedback Control of Nonsingular Elements in the
Geostationary Regime". Units are SI everywhere (m, m/s, s, rad) unless a name says otherwise
(``burn_spacing_deg``, ``i_deg``); arrays are float64 numpy arrays.

* classical elements ``coe = (a, e, i, raan, argp, f)``;
* nonsingular elements ``nse = (a, xi, eta, zeta, psi, lambda)`` (Eq 1);
* inertial Cartesian states ``(r, v)``.

Conversions accept one (6,) vector or an (n, 6) batch and return the same shape. Planning runs
the same Rust code as the ``nsel`` command line, and ``Plan.to_json()`` is its JSON report.

>>> import nsel
>>> plan = nsel.Scenario.paper_example(1).plan()
>>> round(plan.total_dv, 5)
0.05366
"""

from nsel._nsel import (
    MU_EARTH,
    AccuracyReport,
    Dynamics,
    InfeasibleError,
    InvalidInputError,
    Limits,
    NselError,
    Opm,
    Plan,
    Scenario,
    ScenarioFileError,
    ScenarioNotFoundError,
    ScenarioReadError,
    ShootingError,
    SolverError,
    Spacecraft,
    StationKeepingReport,
    Trajectory,
    __version__,
    cartesian_from_classical,
    cartesian_from_nonsingular,
    classical_from_cartesian,
    classical_from_nonsingular,
    control_matrix,
    gve_matrix,
    hill_map,
    hill_state,
    linear_map_accuracy,
    min_feasible_cap,
    monte_carlo_chunk,
    nonsingular_from_cartesian,
    nonsingular_from_classical,
    plan,
    propagate,
    read_opm,
    solve_impulses,
    station_keep,
)

__all__ = [
    "MU_EARTH",
    "AccuracyReport",
    "Dynamics",
    "InfeasibleError",
    "InvalidInputError",
    "Limits",
    "NselError",
    "Opm",
    "Plan",
    "Scenario",
    "ScenarioFileError",
    "ScenarioNotFoundError",
    "ScenarioReadError",
    "ShootingError",
    "SolverError",
    "Spacecraft",
    "StationKeepingReport",
    "Trajectory",
    "__version__",
    "cartesian_from_classical",
    "cartesian_from_nonsingular",
    "classical_from_cartesian",
    "classical_from_nonsingular",
    "control_matrix",
    "gve_matrix",
    "hill_map",
    "hill_state",
    "linear_map_accuracy",
    "min_feasible_cap",
    "monte_carlo_chunk",
    "nonsingular_from_cartesian",
    "nonsingular_from_classical",
    "plan",
    "propagate",
    "read_opm",
    "solve_impulses",
    "station_keep",
]
