"""Uses every part of the public API with annotated types, so that `mypy --strict` checks the
hand-written stubs (nsel/_nsel.pyi) against real usage. It also runs (tests/test_package.py)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import nsel

F64 = NDArray[np.float64]
EXAMPLE3 = Path(__file__).resolve().parents[3] / "examples" / "scenarios" / "example3-general.toml"


def conversions() -> float:
    deg = math.pi / 180.0
    coe: F64 = np.array([42164e3, 0.2, 10 * deg, 35 * deg, 60 * deg, 200 * deg])
    nse: F64 = nsel.nonsingular_from_classical(coe)
    back: F64 = nsel.classical_from_nonsingular(nse)
    r, v = nsel.cartesian_from_classical(coe, mu=nsel.MU_EARTH)
    r2, v2 = nsel.cartesian_from_nonsingular(nse)
    c2: F64 = nsel.classical_from_cartesian(r, v)
    n2: F64 = nsel.nonsingular_from_cartesian(r2, v2, mu=nsel.MU_EARTH)
    batch: F64 = nsel.nonsingular_from_classical(np.stack([coe, coe]))
    listed: F64 = nsel.nonsingular_from_classical([42164e3, 0.0, 0.0, 0.0, 0.0, 0.0])
    return float(back[0] + c2[0] + n2[0] + batch.shape[0] + listed[0])


def linear_maps() -> float:
    nse = nsel.nonsingular_from_classical([42164e3, 0.1, 0.2, 0.3, 0.4, 0.5])
    a: F64 = nsel.hill_map(nse)
    g: F64 = nsel.gve_matrix(nse, mu=nsel.MU_EARTH)
    b: F64 = nsel.control_matrix(nse, math.pi / 6)
    rc, vc = nsel.cartesian_from_nonsingular(nse)
    x: F64 = nsel.hill_state(rc, vc, rc + 1.0, vc)
    report: nsel.AccuracyReport = nsel.linear_map_accuracy(
        [42164e3, 1e-4, 1e-5, 0.0, 0.0, 0.0], [42164e3, 1.1e-4, 2e-5, 0.0, 0.0, 0.0], orbits=1.0, samples=10
    )
    worst: tuple[float, float] = report.linear_map_max
    series: F64 = report.hcw_position_error + report.separation + report.time
    return float(a[0, 0] + g[0, 1] + b[0, 1] + x[0] + worst[0] + series[0])


def planning() -> dict[str, Any]:
    scenario: nsel.Scenario = nsel.Scenario.from_file(EXAMPLE3)
    name: str | None = scenario.name
    spacing: float = scenario.burn_spacing_deg
    revs: int = scenario.revolutions
    strategy: str = scenario.strategy
    mu: float = scenario.mu
    r0, v0 = scenario.initial_state
    target: F64 = scenario.target
    example: nsel.Scenario = nsel.Scenario.paper_example(1).with_strategy("shooting")
    plan: nsel.Plan = example.plan()
    total: float = plan.total_dv + plan.total_lower_bound
    costs: F64 = plan.revolution_costs + plan.lower_bounds + plan.gaps
    statuses: list[str] = plan.statuses
    iterations: NDArray[np.int64] = plan.iterations + plan.shooting_iterations
    burns: NDArray[np.int64] = plan.burn_revolution + plan.burn_index
    per_burn: F64 = plan.burn_longitude + plan.burn_time + plan.dv_magnitude
    dv: F64 = plan.dv_rtn - plan.dv_inertial
    final: dict[str, float] = plan.final_error
    final_ns: dict[str, float] = plan.final_error_nonsingular
    rf, vf = plan.final_state
    history: F64 = plan.history_classical - plan.history_nonsingular
    limits = nsel.Limits(max_dv_per_burn_m_s=0.5, axes=["t", "n"], axis_max_m_s={"n": 2.0}, windows_deg=[(0.0, 180.0)])
    caps: tuple[float | None, str, dict[str, float], list[tuple[float, float]]] = (
        limits.max_dv_per_burn_m_s,
        limits.axes,
        limits.axis_max_m_s,
        limits.windows_deg,
    )
    limited = nsel.plan([42164e3, 0.2, 0.17, 0.0, 0.0, 0.0], [42164.1e3, 0.21, 0.18, 1e-3, 1e-3], 5.0, 1, mass_kg=3000.0, isp_s=300.0, limits=nsel.Limits(axes="tn"))
    propellant: F64 | None = limited.propellant
    errors: F64 = plan.history_error
    t: F64 = plan.history_time
    json_text: str = plan.to_json()
    report: dict[str, Any] = plan.to_dict()
    built = nsel.Scenario([42164e3, 1e-4, 0.17, 0.0, 0.0, 0.0], [42164e3, 1e-4, 0.171, 0.0, 0.0], 30.0, 1, name="x")
    other: nsel.Plan = nsel.plan(
        [42164e3, 1e-4, 0.17, 0.0, 0.0, 0.0], [42164e3, 1e-4, 0.171, 0.0, 0.0], 30.0, 1, strategy="feedback"
    )
    assert name and spacing and revs and strategy and mu and statuses and json_text and built.name
    assert np.all(np.isfinite(r0 + v0 + rf + vf)) and target.shape == (5,) and errors.shape[1] == 5
    assert total > 0 and costs.size and iterations.size and burns.size and per_burn.size and dv.size
    assert history.size and t.size and final and final_ns and other.total_dv >= 0
    return report


def errors() -> list[str]:
    caught: list[str] = []
    try:
        nsel.nonsingular_from_classical([1.0, 2.0, 0.0, 0.0, 0.0, 0.0])
    except nsel.InvalidInputError as e:
        caught.append(str(e))
    try:
        nsel.Scenario.from_file("does-not-exist.toml")
    except nsel.ScenarioNotFoundError as e:
        filename: str | None = e.filename
        caught.append(str(filename))
    try:
        nsel.plan([42164e3, 0.1, 0.17, 0.3, 0.2, 0.0], [42264e3, 0.11, 0.18, 0.31, 0.2], 360.0, 1)
    except nsel.InfeasibleError as e:
        residual: float | None = e.residual
        elements: list[str] = e.elements
        caught.append(f"{residual} {elements}")
    except nsel.ShootingError as e:
        caught.append(f"{e.iterations} {e.residual_a_m} {e.residual_max} {e.status}")
    except nsel.SolverError as e:
        caught.append(e.status)
    except nsel.ScenarioFileError as e:
        caught.append(f"{e.path} {e.key}")
    except (nsel.ScenarioReadError, nsel.NselError) as e:
        caught.append(str(e))
    return caught


def drift() -> float:
    r: F64 = np.array([42164.17e3, 0.0, 0.0])
    v: F64 = np.array([0.0, 3074.66, 0.0])
    dynamics = nsel.Dynamics(model="perturbed", gravity=(4, 4), sun=True, moon=True, srp=True)
    spacecraft = nsel.Spacecraft(mass_kg=3000.0, srp_area_m2=30.0, cr=1.3)
    traj: nsel.Trajectory = nsel.propagate(
        r, v, "2027-01-01T00:00:00 UTC", 3600.0, step_s=600.0, dynamics=dynamics, spacecraft=spacecraft
    )
    t: F64 = traj.t
    rs: F64 = traj.r + traj.v
    lon: F64 = traj.longitude_deg + traj.latitude_deg
    elements: F64 = traj.classical + traj.nonsingular
    epochs: list[str] = traj.epochs
    gravity: tuple[int, int] = dynamics.gravity
    mass: float | None = spacecraft.mass_kg
    two_body: nsel.Trajectory = nsel.propagate(r, v, "2027-01-01T00:00:00 UTC", 600.0)
    assert len(traj) == 7 and len(epochs) == 7 and gravity == (4, 4) and mass == 3000.0
    assert traj.model == "perturbed" and two_body.model == "two-body" and traj.mu > 0
    flown: nsel.Plan = nsel.plan(
        [42164.17e3, 0.0, 0.0, 0.0, 0.0, 0.0],
        [42165.17e3, 0.0, 0.0, 0.0, 0.0],
        90.0,
        1,
        epoch="2027-01-01T00:00:00 UTC",
        dynamics=dynamics,
        spacecraft=spacecraft,
    )
    assert flown.to_dict()["dynamics"] == "perturbed"
    return float(t[-1] + rs[0, 0] + lon[0] + elements[0, 0] + traj.mean_longitude_drift_deg_day)


def station() -> float:
    scenario = Path(__file__).resolve().parent / "station-short.toml"
    seen: list[int] = []
    report: nsel.StationKeepingReport = nsel.station_keep(scenario, progress=lambda k, n, dv: seen.append(k))
    t: F64 = report.time + report.longitude_offset_deg + report.latitude_deg
    vectors: F64 = report.e_vector + report.i_vector
    cycle: NDArray[np.int64] = report.maneuver_cycle
    text: str = report.to_json() + report.to_opm(creation_date="2027-01-01T00:00:00 UTC")
    mass: float | None = report.propellant_kg
    assert seen == [1, 2] and text and cycle.size == report.maneuver_dv.size and mass is not None
    return float(t[-1] + vectors[0, 0] + report.dv_total + report.time_outside_box_s)


def main() -> None:
    assert conversions() > 0
    assert linear_maps() != 0
    assert planning()["strategy"] == "shooting"
    assert len(errors()) == 3
    assert drift() != 0
    assert station() > 0
    version: str = nsel.__version__
    assert version


if __name__ == "__main__":
    main()
