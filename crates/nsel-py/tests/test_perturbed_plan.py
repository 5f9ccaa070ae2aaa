"""Plans flown through the perturbed model from Python (mirrors
crates/nsel-scenario/tests/perturbed_plan.rs): `nsel.plan(..., dynamics=, spacecraft=, epoch=)` is
the scenario file's `[dynamics]`, and its history and OEM are the flown trajectory."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _support import SCENARIOS

import nsel

EPOCH = "2027-01-01T00:00:00 UTC"
DEG = math.pi / 180.0
# examples/scenarios/geo-drift-30e.toml: GEO at f = 130 deg, raise a by 1 km in one orbit of shooting.
INITIAL = [42_164_170.0, 0.0, 0.0, 0.0, 0.0, 130.0 * DEG]
TARGET = [42_165_170.0, 0.0, 0.0, 0.0, 0.0]
SPACECRAFT = nsel.Spacecraft(mass_kg=3000.0, srp_area_m2=30.0, cr=1.3)


def geo_plan(dynamics: nsel.Dynamics | None) -> nsel.Plan:
    return nsel.plan(
        INITIAL,
        TARGET,
        30.0,
        1,
        strategy="shooting",
        epoch=EPOCH,
        dynamics=dynamics,
        spacecraft=SPACECRAFT,
    )


def test_perturbed_history_and_oem_are_the_flown_trajectory() -> None:
    plan = geo_plan(nsel.Dynamics())
    two_body = geo_plan(None)
    from_file = nsel.Scenario.from_file(SCENARIOS / "geo-drift-30e.toml").plan()
    # The same flight as the scenario file's [dynamics] (a_km * 1000 may differ from the metres
    # here by an ulp).
    assert plan.total_dv == pytest.approx(from_file.total_dv, rel=1e-9)
    assert plan.to_dict()["dynamics"] == "perturbed" and two_body.to_dict()["dynamics"] == "two-body"
    # Shooting lands on the target through the perturbed flight; the burns differ from Kepler's.
    assert plan.converged and abs(plan.final_error["a_m"]) < 1.0
    assert not np.allclose(plan.dv_rtn, two_body.dv_rtn, rtol=0.0, atol=1e-7)
    # The history is re-flown: the flown states after the burns, dense output in between, not a
    # Kepler resampling (which the two-body plan's would be).
    t = plan.history_time
    assert t[0] == 0.0 and np.all(np.diff(t) >= 0.0)
    assert set(plan.burn_time) <= set(t)
    a = plan.history_classical[:, 0]
    burn_rows = np.isin(t, plan.burn_time)
    coasting = a[~burn_rows]
    # J2 and the rest swing the osculating a by kilometres over an orbit at GEO; Kepler keeps it.
    assert np.ptp(coasting) > 100.0
    # The OEM samples the flown trajectory.
    oem = plan.to_oem(600.0, creation_date=EPOCH)
    assert "executed perturbed trajectory" in oem
    assert oem.count("META_START") == len([m for m in plan.dv_magnitude if m >= 1e-6]) + 1


def test_perturbed_plan_needs_what_the_model_needs() -> None:
    with pytest.raises(nsel.InvalidInputError, match="epoch"):
        nsel.plan(INITIAL, TARGET, 30.0, 1, dynamics=nsel.Dynamics(), spacecraft=SPACECRAFT)
    with pytest.raises(nsel.InvalidInputError, match="spacecraft.mass_kg"):
        nsel.plan(INITIAL, TARGET, 30.0, 1, epoch=EPOCH, dynamics=nsel.Dynamics())
    with pytest.raises(nsel.InvalidInputError, match="GM"):
        nsel.plan(INITIAL, TARGET, 30.0, 1, mu=3.986e14, epoch=EPOCH, dynamics=nsel.Dynamics(srp=False))
    with pytest.raises(nsel.InvalidInputError, match="disagree"):
        nsel.plan(INITIAL, TARGET, 30.0, 1, epoch=EPOCH, mass_kg=1000.0, spacecraft=SPACECRAFT)
    # Without SRP the spacecraft is not needed; two-body needs no epoch.
    no_srp = nsel.plan(INITIAL, TARGET, 30.0, 1, epoch=EPOCH, dynamics=nsel.Dynamics(srp=False))
    assert no_srp.to_dict()["dynamics"] == "perturbed" and len(no_srp.burn_time) == 12
    kepler = nsel.plan(INITIAL, TARGET, 30.0, 1, dynamics=nsel.Dynamics(model="two-body"))
    assert kepler.to_dict()["dynamics"] == "two-body"
    # The same burns as no dynamics at all, bit for bit.
    assert np.array_equal(kepler.dv_rtn, nsel.plan(INITIAL, TARGET, 30.0, 1).dv_rtn)
