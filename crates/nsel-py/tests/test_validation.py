"""Sec II.D (mirrors tests/validation.rs): the linear map against exact relative motion for Table
1's chief and deputy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _support import A_GEO, coe

import nsel

CHIEF = coe(A_GEO, 1e-4, 0.001, 0.0, 0.0, 0.0)
DEPUTY = coe(A_GEO, 1.1e-4, 0.002, 0.0, 0.0, 0.0)


def test_table1_linear_map_within_second_order_floor_and_hcw_far_worse() -> None:
    report = nsel.linear_map_accuracy(CHIEF, DEPUTY, orbits=5.0, samples=2000)
    lin_pos, lin_vel = report.linear_map_max
    hcw_pos, _ = report.hcw_max
    rho = report.separation.max()
    assert 1.0e3 <= rho < 1.3e3
    floor = rho * rho / (2.0 * A_GEO * (1.0 - 1e-4))
    assert 1e-4 < lin_pos <= 2.0 * floor
    assert lin_vel < 1e-5
    assert hcw_pos >= 100.0 * lin_pos
    assert report.time.shape == (2001,) and report.time[0] == 0.0
    period = 2 * math.pi * math.sqrt(A_GEO**3 / nsel.MU_EARTH)
    assert report.time[-1] == pytest.approx(5 * period, rel=1e-12)
    assert report.linear_map_position_error.max() == lin_pos
    assert np.all(report.hcw_position_error >= 0) and report.hcw_velocity_error.shape == (2001,)
    assert report.linear_map_velocity_error.max() == lin_vel
    assert repr(report).startswith("AccuracyReport(samples=2001")


def test_bad_arguments() -> None:
    for kwargs in (dict(samples=0), dict(samples=-3), dict(samples=10**12), dict(orbits=math.nan), dict(orbits=-1.0)):
        with pytest.raises(nsel.InvalidInputError):
            nsel.linear_map_accuracy(CHIEF, DEPUTY, **kwargs)
    with pytest.raises(nsel.InvalidInputError, match="deputy"):
        nsel.linear_map_accuracy(CHIEF, DEPUTY[:5])
