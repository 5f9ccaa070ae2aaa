"""One-orbit shooting on the exact trajectory (mirrors tests/shooting.rs)."""

from __future__ import annotations

import numpy as np
import pytest
from _support import DEG, EXAMPLE_FILES, SCENARIOS

import nsel

#: nsel's one-orbit shooting totals, m/s (tests/shooting.rs).
SHOOTING_TOTALS = (0.053_657_684_162, 15.354_441_381_690, 16.765_055_164_237)


#: The paper's examples as (initial, target, spacing_deg) arrays, as nsel_core::plan::examples has them.
EXAMPLES = {
    1: ([42164e3, 1e-4, 10.0 * DEG, 0.0, 0.0, 0.0], [42164e3, 1e-4, 10.001 * DEG, 0.0, 0.0], 10.0),
    2: ([42164e3, 0.01, 0.001 * DEG, 0.0, 0.0, 0.0], [42164e3 + 100.0, 0.0, 0.001 * DEG, 0.0, 0.0], 30.0),
    3: ([42164e3, 0.2, 10.0 * DEG, 0.0, 0.0, 0.0], [42164e3 + 100.0, 0.21, 10.1 * DEG, 0.1 * DEG, 0.1 * DEG], 5.0),
}


def shoot(k: int) -> nsel.Plan:
    initial, target, spacing_deg = EXAMPLES[k]
    return nsel.plan(initial, target, spacing_deg, 1, strategy="shooting")


def test_one_orbit_reaches_the_target() -> None:
    p = shoot(2)
    assert p.scenario.strategy == "shooting" and p.scenario.revolutions == 1
    assert len(p.revolution_costs) == 1
    assert 2 <= p.shooting_iterations[0] <= 8
    ns = p.final_error_nonsingular
    assert abs(ns["a_m"]) < 1e-3, ns
    assert all(abs(ns[key]) < 1e-12 for key in ("xi", "eta", "zeta", "psi")), ns
    assert abs(p.final_error["a_m"]) < 1e-3 and abs(p.final_error["e"]) < 1e-12
    assert p.residuals[0].tolist() == [-ns[key] for key in ("a_m", "xi", "eta", "zeta", "psi")]
    assert p.gaps[0] <= 1e-6 * p.revolution_costs[0] and p.lower_bounds[0] > 0.0
    assert p.total_dv == pytest.approx(SHOOTING_TOTALS[1], rel=1e-8)
    # The same plan as the built-in example with the strategy changed, one orbit.
    assert shoot(1).total_dv == pytest.approx(SHOOTING_TOTALS[0], rel=1e-8)


def test_shooting_beats_three_orbits_of_feedback() -> None:
    ex2 = shoot(2).total_dv
    assert ex2 == pytest.approx(15.3544, rel=5e-4)
    feedback = nsel.Scenario.from_file(EXAMPLE_FILES[2]).plan().total_dv
    assert ex2 < feedback


def test_strategy_from_the_scenario_file() -> None:
    s = nsel.Scenario.from_file(SCENARIOS / "geo-station-keeping.toml")
    assert s.strategy == "shooting"
    p = s.plan()
    assert abs(p.final_error["a_m"]) < 1e-3 and abs(p.final_error["e"]) < 1e-12
    feedback = s.with_strategy("feedback")
    assert feedback.strategy == "feedback" and s.strategy == "shooting"
    assert np.all(feedback.plan().shooting_iterations == 1)
