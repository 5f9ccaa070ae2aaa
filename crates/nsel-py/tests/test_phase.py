"""Control of the sixth element, the mean longitude (issue 13); mirrors tests/phase.rs."""

import math

import pytest

import nsel

A_GEO = 42_164.0e3
DEG = math.pi / 180.0
GEO = [A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0]
SAME_ORBIT = [A_GEO, 0.0, 0.0, 0.0, 0.0]


def test_relocations_cost_the_drift_formula() -> None:
    """+1 deg in 7 revolutions: within 1% of dv = 2 a |dlambda| / (3 T), or below (see the Rust test)."""
    p = nsel.plan(GEO, SAME_ORBIT, 5.0, 7, strategy="shooting", dlambda=1.0 * DEG)
    formula = 2.0 * A_GEO * DEG / (3.0 * p.final_time)
    assert p.total_dv <= 1.01 * formula
    assert abs(p.final_error["lambda_deg"]) < 1e-6
    assert abs(p.final_error_nonsingular["lambda"]) < 1e-6 * DEG
    assert p.converged
    assert len(p.burn_time) == 72 * 7


def test_feedback_relocations_reach_the_phase() -> None:
    p = nsel.plan(GEO, SAME_ORBIT, 5.0, 3, strategy="feedback", dlambda=-3.0 * DEG)
    assert abs(p.final_error["lambda_deg"]) < 1e-3


def test_six_element_target_is_the_true_longitude_at_the_start() -> None:
    # On a circular orbit the true longitude is the mean longitude: the two forms are one target.
    a = nsel.plan(GEO, [*SAME_ORBIT, 0.5 * DEG], 5.0, 2, strategy="shooting")
    b = nsel.plan(GEO, SAME_ORBIT, 5.0, 2, strategy="shooting", dlambda=0.5 * DEG)
    assert a.total_dv == pytest.approx(b.total_dv, rel=1e-9)
    assert abs(a.final_error["lambda_deg"]) < 1e-6


def test_phase_given_twice_is_an_error() -> None:
    with pytest.raises(nsel.InvalidInputError, match="not both"):
        nsel.plan(GEO, [*SAME_ORBIT, 0.1], 5.0, 2, dlambda=0.1)
    with pytest.raises(nsel.InvalidInputError, match="dlambda"):
        nsel.plan(GEO, SAME_ORBIT, 5.0, 2, dlambda=math.nan)
