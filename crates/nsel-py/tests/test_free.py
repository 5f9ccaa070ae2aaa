"""Free burn locations (mirrors tests/free.rs)."""

from __future__ import annotations

import math

import pytest
from test_shooting import EXAMPLES

import nsel


def test_one_orbit_shooting_with_free_locations() -> None:
    initial, target, spacing_deg = EXAMPLES[2]
    p = nsel.plan(initial, target, spacing_deg, 1, strategy="shooting", burn_locations="free")
    assert p.certificates == ["continuous"]
    assert p.total_dv == pytest.approx(15.3544, rel=1e-4)
    assert p.primer_max[0] == pytest.approx(1.0, abs=1e-6)
    # Two burns, at the apsides.
    assert sorted(round(math.degrees(x), 3) for x in p.burn_longitude) == [180.0, 360.0]


def test_grid_is_the_default_and_unknown_locations_are_rejected() -> None:
    initial, target, spacing_deg = EXAMPLES[2]
    p = nsel.plan(initial, target, spacing_deg, 1)
    assert p.certificates == ["grid"] and math.isnan(p.primer_max[0])
    with pytest.raises(nsel.InvalidInputError):
        nsel.plan(initial, target, spacing_deg, 1, burn_locations="anywhere")  # type: ignore[arg-type]
