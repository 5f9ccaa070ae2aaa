"""The planner through Python (mirrors tests/planner.rs): the paper's examples from the scenario
files and from arrays, against the command line's JSON; the certificate; bad input."""

from __future__ import annotations

import json
import math
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from _support import (
    A_GEO,
    DEG,
    EXAMPLE_FILES,
    MU,
    NSEL_TOTALS,
    PAPER_TOTALS,
    SCENARIOS,
    assert_close,
    cli_json,
    cli_json_text,
)

import nsel

EXAMPLES = [1, 2, 3]

#: The scenario files' numbers, converted as the file reader does (a_km * 1e3, deg * pi / 180).
FILE_MU = 398600.4418 * 1e9
FILE_ARGS = {
    1: (
        [42164.0 * 1e3, 0.0001, 10.0 * DEG, 0.0, 0.0, 0.0],
        [42164.0 * 1e3, 0.0001, 10.001 * DEG, 0.0, 0.0],
        10.0,
        1,
    ),
    2: (
        [42164.0 * 1e3, 0.01, 0.001 * DEG, 0.0, 0.0, 0.0],
        [42164.1 * 1e3, 0.0, 0.001 * DEG, 0.0, 0.0],
        30.0,
        3,
    ),
    3: (
        [42164.0 * 1e3, 0.2, 10.0 * DEG, 0.0, 0.0, 0.0],
        [42164.1 * 1e3, 0.21, 10.1 * DEG, 0.1 * DEG, 0.1 * DEG],
        5.0,
        3,
    ),
}

_plans: dict[int, nsel.Plan] = {}


def file_plan(k: int) -> nsel.Plan:
    """Example k planned from its scenario file (cached: planning is the slow part)."""
    if k not in _plans:
        _plans[k] = nsel.Scenario.from_file(EXAMPLE_FILES[k]).plan()
    return _plans[k]


def assert_matches_cli(report: dict[str, object], cli: dict[str, object]) -> None:
    """The comparisons the task names, to 1e-12: totals, per-revolution dv, every burn's dv_rtn,
    final_error; then the whole report."""
    scale = float(cli["total_dv_m_s"])  # type: ignore[arg-type]
    assert math.isclose(report["total_dv_m_s"], scale, rel_tol=1e-12)  # type: ignore[arg-type]
    revs_py, revs_cli = report["revolutions"], cli["revolutions"]
    assert isinstance(revs_py, list) and isinstance(revs_cli, list) and len(revs_py) == len(revs_cli)
    for a, b in zip(revs_py, revs_cli):
        assert math.isclose(a["dv_m_s"], b["dv_m_s"], rel_tol=1e-12, abs_tol=1e-12 * scale)
    burns_py, burns_cli = report["burns"], cli["burns"]
    assert isinstance(burns_py, list) and isinstance(burns_cli, list) and len(burns_py) == len(burns_cli)
    for a, b in zip(burns_py, burns_cli):
        for x, y in zip(a["dv_rtn_m_s"], b["dv_rtn_m_s"]):
            assert math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-12 * scale), (a, b)
    assert_close(report["final_error"], cli["final_error"], where="final_error")
    assert_close({**report, "name": None}, {**cli, "name": None})


@pytest.mark.parametrize("k", EXAMPLES)
def test_paper_examples_beat_the_paper(k: int) -> None:
    p = file_plan(k)
    assert p.total_dv <= PAPER_TOTALS[k - 1]
    assert p.total_dv == pytest.approx(NSEL_TOTALS[k - 1], rel=1e-8)
    assert p.statuses == ["solved"] * p.scenario.revolutions
    assert np.all(p.lower_bounds <= p.revolution_costs * (1 + 1e-12))
    assert np.all(p.gaps <= 1e-6 * np.maximum(p.revolution_costs, 1e-300))
    assert p.total_lower_bound <= p.total_dv
    assert p.total_dv == pytest.approx(p.revolution_costs.sum(), rel=1e-15)
    assert len(p.burn_index) == p.burns_per_revolution * p.scenario.revolutions
    assert np.all(p.iterations > 0) and np.all(p.shooting_iterations == 1)


@pytest.mark.parametrize("k", EXAMPLES)
def test_scenario_files_agree_with_the_cli(k: int) -> None:
    p = file_plan(k)
    cli = cli_json(EXAMPLE_FILES[k])
    assert_matches_cli(p.to_dict(), cli)
    assert p.to_dict()["name"] == cli["name"] == f"paper-example-{k}"
    # to_json is the same report (the command line adds only the final newline).
    assert json.loads(p.to_json()) == p.to_dict()
    assert cli_json_text(EXAMPLE_FILES[k]).endswith("}\n")
    # The arrays are the report's numbers.
    burns = cli["burns"]
    assert np.array_equal(p.dv_rtn, np.array([b["dv_rtn_m_s"] for b in p.to_dict()["burns"]]))
    np.testing.assert_allclose(p.dv_rtn, np.array([b["dv_rtn_m_s"] for b in burns]), rtol=1e-12, atol=1e-12 * p.total_dv)
    np.testing.assert_allclose(p.dv_inertial, np.array([b["dv_eci_m_s"] for b in burns]), rtol=1e-12, atol=1e-12 * p.total_dv)
    np.testing.assert_allclose(np.degrees(p.burn_longitude), [b["longitude_deg"] for b in burns], rtol=1e-14)
    np.testing.assert_allclose(p.burn_time, [b["t_s"] for b in burns], rtol=1e-14)
    np.testing.assert_allclose(p.revolution_costs, [r["dv_m_s"] for r in cli["revolutions"]], rtol=1e-12)
    assert p.final_error.keys() == {"a_m", "e", "i_deg", "raan_deg", "argp_deg"}
    assert_close(p.final_error, cli["final_error"])
    assert len(p.history_time) == len(cli["history"])


# Every planning scenario (a `[station]` campaign is `nsel station-keep`'s, tested in test_station.py).
PLAN_SCENARIOS = sorted(p for p in SCENARIOS.glob("*.toml") if "[station]" not in p.read_text())


@pytest.mark.parametrize("path", PLAN_SCENARIOS, ids=lambda p: p.stem)
def test_to_json_is_the_cli_output(path: Path) -> None:
    """Same code, same numbers: the report is byte for byte the command line's (which adds the
    final newline)."""
    assert nsel.Scenario.from_file(path).plan().to_json() + "\n" == cli_json_text(path)


@pytest.mark.parametrize("k", EXAMPLES)
def test_plan_from_arrays_agrees_with_the_cli(k: int) -> None:
    initial, target, spacing_deg, revolutions = FILE_ARGS[k]
    p = nsel.plan(np.array(initial), np.array(target), spacing_deg, revolutions, mu=FILE_MU)
    report = p.to_dict()
    assert report["name"] is None and p.scenario.name is None
    assert_matches_cli(report, cli_json(EXAMPLE_FILES[k]))
    # A five-element target leaves the phase free (a sixth entry targets it: see test_phase.py).
    assert "lambda_deg" not in p.final_error and "lambda" not in p.final_error_nonsingular


@pytest.mark.parametrize("k", EXAMPLES)
def test_paper_example_is_the_scenario_file(k: int) -> None:
    s = nsel.Scenario.paper_example(k)
    assert s.name == f"paper-example-{k}"
    # The built-in example uses MU_EARTH; the file's 398600.4418 km^3/s^2 differs in the last bit.
    assert s.mu == MU and FILE_MU == pytest.approx(MU, rel=1e-15)
    assert_close(s.plan().to_dict(), file_plan(k).to_dict(), rel=1e-9, abs_tol=1e-9)


def test_examples_2_and_3_reach_the_target() -> None:
    for k in (2, 3):
        p = file_plan(k)
        e = p.final_error
        assert abs(e["a_m"]) < 1e-3, k
        assert abs(e["e"]) < 1e-12 and abs(e["i_deg"]) < 1e-10, (k, e)
        assert abs(e["raan_deg"]) < 1e-10 and abs(e["argp_deg"]) < 1e-10, (k, e)
        ns = p.final_error_nonsingular
        assert all(abs(ns[key]) < 1e-12 for key in ("xi", "eta", "zeta", "psi")), ns
        # The executed trajectory really is at the target: the final Cartesian state itself.
        r, v = p.final_state
        fin = nsel.classical_from_cartesian(r, v)
        _, target, _, _ = FILE_ARGS[k]
        assert abs(fin[0] - target[0]) < 1e-3 and abs(fin[1] - target[1]) < 1e-12
        np.testing.assert_allclose(p.history_classical[-1], fin, rtol=1e-12, atol=1e-9)
        assert p.history_error[-1, 0] == pytest.approx(e["a_m"], abs=1e-12)


def test_example1_is_one_cross_track_burn_at_the_cheaper_node() -> None:
    p = file_plan(1)
    total = p.total_dv
    big = np.flatnonzero(p.dv_magnitude > 1e-6 * total)
    assert big.tolist() == [17]  # burn 18 of 36, at 180 deg
    assert np.degrees(p.burn_longitude[17]) == pytest.approx(180.0, abs=1e-9)
    dv = p.dv_rtn[17]
    assert abs(dv[0]) < 1e-9 * total and abs(dv[1]) < 1e-9 * total
    a, e = 42_164.0e3, 1e-4
    v_apo = math.sqrt(MU / a * (1 - e) / (1 + e))
    di = 0.001 * DEG
    assert total == pytest.approx(2 * v_apo * math.sin(di / 2), rel=1e-6)


def test_plan_arrays_are_consistent() -> None:
    p = file_plan(3)
    n = len(p.burn_index)
    assert n == 216
    assert p.burn_revolution.dtype == np.int64 and p.burn_index.dtype == np.int64
    assert p.burn_revolution.tolist() == [r for r in range(3) for _ in range(72)]
    assert p.burn_index.tolist() == list(range(1, 73)) * 3
    assert np.all(np.diff(p.burn_longitude) > 0) and np.all(np.diff(p.burn_time) > 0)
    # Eq (95) within each orbit; the next orbit starts from the longitude actually reached.
    same_orbit = np.diff(p.burn_revolution) == 0
    np.testing.assert_allclose(np.diff(p.burn_longitude)[same_orbit], 5.0 * DEG, rtol=1e-9)
    assert p.dv_rtn.shape == (n, 3) and p.dv_inertial.shape == (n, 3)
    np.testing.assert_allclose(p.dv_magnitude, np.linalg.norm(p.dv_rtn, axis=1), rtol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(p.dv_inertial, axis=1), p.dv_magnitude, rtol=1e-12, atol=1e-18)
    assert p.total_dv == pytest.approx(p.dv_magnitude.sum(), rel=1e-9)
    m = len(p.history_time)
    assert p.history_classical.shape == (m, 6) and p.history_nonsingular.shape == (m, 6)
    assert p.history_error.shape == (m, 5)
    np.testing.assert_allclose(nsel.nonsingular_from_classical(p.history_classical), p.history_nonsingular, rtol=1e-9, atol=1e-12)
    assert p.history_time[0] == 0.0 and p.history_time[-1] == p.final_time == p.burn_time[-1]
    assert p.residuals.shape == (3, 5)
    r, v = p.final_state
    assert r.shape == (3,) and v.shape == (3,)
    assert repr(p).startswith('Plan(name="paper-example-3", strategy=\'feedback\', revolutions=3, burns=216')
    # Every property returns a fresh array: changing one does not change the plan.
    p.dv_rtn[0, 0] = 1e9
    assert p.dv_rtn[0, 0] != 1e9


def test_unreachable_change_is_infeasible() -> None:
    # One burn per orbit (spacing 360 deg) cannot change five elements.
    initial = [A_GEO, 0.1, 10.0 * DEG, 0.3, 0.2, 0.0]
    target = [A_GEO + 100.0, 0.11, 10.1 * DEG, 0.31, 0.2]
    with pytest.raises(nsel.InfeasibleError, match="cannot be reached") as info:
        nsel.plan(initial, target, 360.0, 1)
    assert info.value.residual > 1e-3
    assert isinstance(info.value, nsel.NselError) and not isinstance(info.value, ValueError)


def test_zero_change_costs_nothing() -> None:
    initial = [A_GEO, 0.1, 10.0 * DEG, 0.3, 0.2, 0.0]
    p = nsel.plan(initial, initial[:5], 30.0, 1)
    # Zero up to the round-off of classical -> Cartesian -> nonsingular (nm/s).
    assert p.total_dv < 1e-9 and len(p.dv_magnitude) == 12


BAD_PLANS: dict[str, tuple[dict[str, object], str]] = {
    "nan initial": (dict(initial=[math.nan, 0.1, 0.1, 0, 0, 0]), "initial"),
    "e >= 1": (dict(initial=[A_GEO, 1.0, 0.1, 0, 0, 0]), "e = 1"),
    "target e >= 1": (dict(target=[A_GEO, 1.2, 0.1, 0, 0]), "target"),
    "i = pi": (dict(target=[A_GEO, 0.1, math.pi, 0, 0]), "i = 3.14"),
    "negative a": (dict(target=[-1.0, 0.1, 0.1, 0, 0]), "a = -1"),
    "spacing 7 deg": (dict(burn_spacing_deg=7.0), "burn spacing 7"),
    "spacing 0": (dict(burn_spacing_deg=0.0), "burn spacing"),
    "spacing -5": (dict(burn_spacing_deg=-5.0), "burn spacing"),
    "spacing 361": (dict(burn_spacing_deg=361.0), "burn spacing"),
    "spacing nan": (dict(burn_spacing_deg=math.nan), "burn spacing"),
    "revolutions 0": (dict(revolutions=0), "revolutions must be at least 1, got 0"),
    "revolutions -1": (dict(revolutions=-1), "revolutions"),
    "too many burns": (dict(burn_spacing_deg=1.0, revolutions=1000), "cap"),
    "unknown strategy": (dict(strategy="newton"), "unknown strategy"),
    "mu": (dict(mu=-1.0), "mu"),
    "initial shape": (dict(initial=[A_GEO, 0.1, 0.1, 0, 0]), r"initial must have shape \(6,\)"),
    "initial batch": (dict(initial=[[A_GEO, 0.1, 0.1, 0, 0, 0]] * 2), "initial must have shape"),
    "target shape": (dict(target=[A_GEO, 0.1, 0.1, 0]), r"target must have shape \(5,\) or \(6,\)"),
}


@pytest.mark.parametrize("case", list(BAD_PLANS), ids=list(BAD_PLANS))
def test_bad_input_is_a_typed_error(case: str) -> None:
    initial, target, spacing, revs = FILE_ARGS[3]
    kwargs: dict[str, object] = dict(initial=initial, target=target, burn_spacing_deg=spacing, revolutions=revs)
    change, message = BAD_PLANS[case]
    kwargs.update(change)
    with pytest.raises(nsel.InvalidInputError, match=message):
        nsel.plan(**kwargs)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=message):
        nsel.Scenario(**kwargs)  # type: ignore[arg-type]


def test_planning_releases_the_interpreter() -> None:
    """While a plan runs in a thread, the main thread keeps running Python code."""
    # Example 3 with shooting, a burn every 0.5 deg and the Clarabel back end: long enough to see
    # (about 0.3 s; the structured solver takes a few milliseconds).
    initial, target, _, _ = FILE_ARGS[3]
    scenario = nsel.Scenario(initial, target, 0.5, 1, strategy="shooting", solver="clarabel")
    start = time.perf_counter()
    scenario.plan()
    alone = time.perf_counter() - start
    if alone < 0.05:
        pytest.skip(f"planning too fast to observe ({alone:.3f} s)")
    worker = threading.Thread(target=scenario.plan)
    # Stamp before start(): a worker holding the lock from its first instruction would otherwise
    # hide the whole stall inside start().
    stamps = [time.perf_counter()]
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
    stamps.append(time.perf_counter())
    worker.join()
    # Holding the lock would stall this loop for the whole plan (a gap of about `alone`); released,
    # the loop only ever waits for the worker's short stretches of Python (and the scheduler).
    longest = float(np.max(np.diff(stamps)))
    assert longest < 0.5 * alone, f"main thread stalled {longest:.3f} s of a {alone:.3f} s plan"


def test_plans_in_threads_are_independent() -> None:
    scenario = nsel.Scenario.paper_example(1)
    results: list[str] = []
    threads = [threading.Thread(target=lambda: results.append(scenario.plan().to_json())) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 4 and len(set(results)) == 1


def test_solve_impulses_matches_across_solvers() -> None:
    """Mirrors tests/structured.rs: the low-level API with both back ends on Example 3's first orbit."""
    deg = np.pi / 180
    n0 = nsel.nonsingular_from_classical([42164e3, 0.2, 10 * deg, 0, 0, 0])
    nt = nsel.nonsingular_from_classical([42164.1e3, 0.21, 10.1 * deg, 0.1 * deg, 0.1 * deg, 0])
    b = nsel.control_matrix(n0, 5 * deg)
    de = (nt - n0)[:5]
    dv_s, cost_s, lb_s = nsel.solve_impulses(b, de, solver="structured")
    dv_c, cost_c, lb_c = nsel.solve_impulses(b, de, solver="clarabel")
    assert dv_s.shape == (72, 3) and dv_c.shape == (72, 3)
    assert abs(cost_s - cost_c) <= 1e-8 * cost_c
    assert lb_s <= cost_s and (cost_s - lb_s) <= 1e-10 * cost_s
    d = 1 / np.abs(b).max(axis=1)
    assert np.abs(d * (b @ dv_s.ravel() - de)).max() <= 1e-12 * np.abs(d * de).max()
    assert np.isclose(np.linalg.norm(dv_s, axis=1).sum(), cost_s, rtol=1e-14)


def test_solver_selection_and_errors() -> None:
    scenario = nsel.Scenario.paper_example(2)
    assert scenario.solver == "structured"
    a = scenario.plan().total_dv
    b = scenario.with_solver("clarabel").plan().total_dv
    assert abs(a - b) <= 1e-9 * b
    assert scenario.with_solver("clarabel").plan().to_dict()["solver"] == "clarabel"
    with pytest.raises(nsel.InvalidInputError):
        scenario.with_solver("gurobi")
    with pytest.raises(nsel.InvalidInputError):
        nsel.solve_impulses(np.zeros((4, 6)), np.zeros(5))
    with pytest.raises(nsel.InvalidInputError):
        nsel.solve_impulses(np.zeros((5, 7)), np.zeros(5))
    b1 = nsel.control_matrix(nsel.nonsingular_from_classical([42164e3, 0.1, 0.2, 0.3, 0.2, 0]), 2 * np.pi)
    with pytest.raises(nsel.InfeasibleError):
        nsel.solve_impulses(b1, [100.0, 1e-3, 1e-3, 1e-4, 1e-4])
