"""Issue 17's hostile inputs through Python: typed exceptions, pickles, Ctrl-C (mirrors tests/hardening.rs)."""

import copy
import math
import pickle
import signal
import threading

import numpy as np
import pytest

import nsel

DEG = math.pi / 180.0
A_GEO = 42164e3


def test_round_off_row_is_dropped_not_scaled_into_a_constraint() -> None:
    p = nsel.plan([42166e3, 4e-4, 0.05 * DEG, 0, 0, 0], [42164.17e3, 0, 0, 0, 0], 180.0, 3)
    assert p.total_dv == pytest.approx(2.754, abs=2e-3) and p.converged
    assert p.to_dict()["revolutions"][0]["dropped_elements"] == ["zeta"]


def test_change_in_an_immovable_row_is_unreachable() -> None:
    b = nsel.control_matrix([A_GEO, 0, 0, 0, 0, 0], math.pi)
    for solver in ("structured", "clarabel"):
        with pytest.raises(nsel.InfeasibleError, match="cannot change zeta") as info:
            nsel.solve_impulses(b, [0, 0, 0, 1e-6, 0], solver=solver)
        assert info.value.elements == ["zeta"] and info.value.residual is None


def test_unconverged_feedback_is_reported() -> None:
    p = nsel.plan([A_GEO, 0, 0, 0, 0, 0], [A_GEO - 30000e3, 0, 0, 0, 0], 10.0, 3)
    assert not p.converged and p.to_dict()["converged"] is False
    assert nsel.Scenario.paper_example(3).plan().converged


def test_huge_counts_are_invalid_input_not_overflow() -> None:
    for revolutions in (2**64, -(2**70), 0):
        with pytest.raises(nsel.InvalidInputError, match="revolutions"):
            nsel.plan([A_GEO, 0.1, 0.1, 0, 0, 0], [A_GEO, 0.1, 0.1, 0, 0], 30.0, revolutions)


def test_complex_and_string_arrays_are_refused() -> None:
    b = nsel.control_matrix([A_GEO, 0.01, 0.01, 0.01, 0.01, 0.0], 30 * DEG)
    de = np.array([100.0, 1e-5, 0, 0, 0])
    with pytest.raises(nsel.InvalidInputError, match="dtype kind 'c'"):
        nsel.solve_impulses(b, de.astype(complex))
    with pytest.raises(nsel.InvalidInputError, match="dtype kind 'c'"):
        nsel.nonsingular_from_classical([A_GEO, 0.1, 0.1, 0, 0, 1j])
    with pytest.raises(nsel.InvalidInputError, match="dtype kind 'U'"):
        nsel.nonsingular_from_classical(["1", "0.1", "0.1", "0", "0", "0"])
    # Integer arrays are real numbers.
    nsel.nonsingular_from_classical(np.array([42164000, 0, 0, 0, 0, 0]))


def test_plan_and_scenario_pickle_and_copy() -> None:
    s = nsel.Scenario.paper_example(2).with_strategy("shooting")
    p = s.plan()
    for q in (pickle.loads(pickle.dumps(p)), copy.copy(p), copy.deepcopy(p)):
        assert q.to_json() == p.to_json()
        np.testing.assert_array_equal(q.dv_rtn, p.dv_rtn)
    s2 = pickle.loads(pickle.dumps(s))
    assert s2.plan().to_json() == p.to_json()
    # Compact: far smaller than the JSON report.
    assert len(pickle.dumps(p)) < len(p.to_json()) / 3
    with pytest.raises(nsel.InvalidInputError, match="not an nsel pickle"):
        nsel.Plan._from_bytes(b"\x01\x02")


def test_ctrl_c_interrupts_a_long_plan() -> None:
    # 8000 orbits of 12 burns take seconds; SIGINT after 0.3 s must arrive within one orbit.
    def interrupt() -> None:
        signal.raise_signal(signal.SIGINT)

    timer = threading.Timer(0.3, interrupt)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            nsel.plan([A_GEO, 0.1, 0.1, 0, 0, 0], [A_GEO + 1e3, 0.1, 0.1, 0, 0], 30.0, 8000)
    finally:
        timer.cancel()


def test_solve_impulses_takes_any_row_count() -> None:
    # Five element rows plus a sixth linear row (the in-track sum), as the phase row will be.
    b5 = nsel.control_matrix([A_GEO, 0.01, 0.01, 0.01, 0.01, 0.0], 30 * DEG)
    b6 = np.vstack([b5, np.tile([0.0, 1.0, 0.0], b5.shape[1] // 3)])
    de = np.array([100.0, 1e-5, -1e-5, 2e-6, 0.0, 0.01])
    costs = [nsel.solve_impulses(b6, de, solver=s)[1] for s in ("structured", "clarabel")]
    assert costs[0] == pytest.approx(costs[1], rel=1e-8)
    with pytest.raises(nsel.InvalidInputError, match="de"):
        nsel.solve_impulses(b6, de[:5])
