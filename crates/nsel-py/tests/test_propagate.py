"""Free drift through Python (mirrors crates/nsel-scenario/tests/propagate.rs)."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from _support import cli_binary

import nsel

DAY = 86_400.0
EPOCH = "2027-01-01T00:00:00 UTC"
A_GEO = 42_164_170.0
MU = nsel.MU_EARTH


def geo_state() -> tuple[np.ndarray, np.ndarray]:
    """A circular equatorial EME2000 orbit at a = 42164.17 km, at right ascension 0."""
    return np.array([A_GEO, 0.0, 0.0]), np.array([0.0, math.sqrt(MU / A_GEO), 0.0])


def at_longitude(lon_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """The same orbit turned about z so that its sub-satellite longitude is about `lon_deg`."""
    r, v = geo_state()
    lon0 = nsel.propagate(r, v, EPOCH, 1.0, step_s=1.0).longitude_deg[0]
    t = math.radians(lon_deg - lon0)
    rot = np.array([[math.cos(t), -math.sin(t), 0.0], [math.sin(t), math.cos(t), 0.0], [0.0, 0.0, 1.0]])
    return rot @ r, rot @ v


def fit(traj: nsel.Trajectory) -> tuple[float, float]:
    """(rate [deg/day], acceleration [deg/day^2]) of a parabola fit to the unwrapped longitude."""
    lon = np.unwrap(np.radians(traj.longitude_deg))
    c = np.polyfit(traj.t / DAY, np.degrees(lon), 2)
    return float(c[1]), float(2.0 * c[0])


def test_two_body_geostationary_keeps_its_elements_and_drifts_at_n_minus_earth_rate() -> None:
    r, v = geo_state()
    traj = nsel.propagate(r, v, EPOCH, 2.0 * DAY)
    assert traj.model == "two-body" and len(traj) == 289
    assert traj.t[-1] == 2.0 * DAY
    assert traj.r.shape == (289, 3) and traj.v.shape == (289, 3)
    assert traj.classical.shape == (289, 6) and traj.nonsingular.shape == (289, 6)
    assert np.allclose(traj.classical[:, 0], A_GEO, rtol=0, atol=1e-6)
    assert np.all(traj.classical[:, 1] < 1e-12) and np.all(np.abs(traj.classical[:, 2]) < 1e-12)
    assert np.all(np.abs(traj.latitude_deg) < 0.2)
    assert np.all((traj.longitude_deg > -180.0) & (traj.longitude_deg <= 180.0))
    assert traj.epochs[0] == "2027-01-01T00:00:00.000" and traj.epochs[-1] == "2027-01-03T00:00:00.000"
    expected = math.degrees(math.sqrt(MU / A_GEO**3) - 7.2921158553e-5) * DAY
    rate, acc = fit(traj)
    assert abs(rate - expected) < 5e-5, (rate, expected)
    assert abs(traj.mean_longitude_drift_deg_day - expected) < 5e-5
    assert abs(acc) < 1e-6


def test_perturbed_drift_at_30_east_accelerates_east_towards_75_east() -> None:
    r, v = at_longitude(30.0)
    gravity_only = nsel.Dynamics(sun=False, moon=False, srp=False)
    traj = nsel.propagate(r, v, EPOCH, 2.0 * DAY, step_s=1800.0, dynamics=gravity_only)
    assert traj.model == "perturbed"
    # Turned about the EME2000 pole, not the pole of date (0.15 deg apart): close, not exact.
    assert abs(traj.longitude_deg[0] - 30.0) < 1e-3
    _, acc = fit(traj)
    assert acc > 0.0 and abs(acc - 1.77e-3) < 0.3 * 1.77e-3, acc


def test_perturbed_samples_are_the_cli_s_own(tmp_path: Path) -> None:
    """The same state through `nsel propagate` (a scenario file) and nsel.propagate: equal."""
    r, v = geo_state()
    scenario = tmp_path / "drift.toml"
    scenario.write_text(
        f"""epoch = "{EPOCH}"
[initial]
r_km = [{float(r[0]) / 1e3!r}, {float(r[1]) / 1e3!r}, {float(r[2]) / 1e3!r}]
v_km_s = [{float(v[0]) / 1e3!r}, {float(v[1]) / 1e3!r}, {float(v[2]) / 1e3!r}]
[change]
da_km = 1.0
[plan]
burn_spacing_deg = 30.0
revolutions = 1
[spacecraft]
mass_kg = 3000.0
srp_area_m2 = 30.0
cr = 1.3
[dynamics]
model = "perturbed"
gravity = [4, 4]
"""
    )
    out = subprocess.run(
        [str(cli_binary()), "propagate", str(scenario), "--days", "0.5", "--step-s", "3600", "--format", "json"],
        capture_output=True,
        text=True,
        check=True,
    )
    samples = json.loads(out.stdout)["samples"]
    traj = nsel.propagate(
        np.array(r) / 1e3 * 1e3,  # the scenario file holds km: the same rounding
        np.array(v) / 1e3 * 1e3,
        EPOCH,
        0.5 * DAY,
        step_s=3600.0,
        dynamics=nsel.Dynamics(gravity=(4, 4)),
        spacecraft=nsel.Spacecraft(mass_kg=3000.0, srp_area_m2=30.0, cr=1.3),
    )
    assert len(samples) == len(traj) == 13
    for k, s in enumerate(samples):
        assert np.allclose(s["r_m"], traj.r[k], rtol=1e-12, atol=1e-6)
        assert s["epoch_utc"] == traj.epochs[k]
        assert abs(s["longitude_deg"] - traj.longitude_deg[k]) < 1e-9


def test_perturbed_defaults_and_dynamics_keys() -> None:
    d = nsel.Dynamics()
    assert (d.model, d.gravity, d.sun, d.moon, d.srp, d.ut1_minus_utc_s) == ("perturbed", (8, 8), True, True, True, 0.0)
    assert nsel.Dynamics() == nsel.Dynamics() and "gravity=(8, 8)" in repr(d) and "utc_s=0.0)" in repr(d)
    assert repr(nsel.Spacecraft(mass_kg=3.0)) == "Spacecraft(mass_kg=3.0, srp_area_m2=None, cr=None)"
    for kwargs in ({"model": "n-body"}, {"gravity": (13, 13)}, {"gravity": (4, 5)}, {"ut1_minus_utc_s": 1.0}):
        with pytest.raises(nsel.InvalidInputError):
            nsel.Dynamics(**kwargs)  # type: ignore[arg-type]
    with pytest.raises(nsel.InvalidInputError, match="mass_kg"):
        nsel.Spacecraft(mass_kg=-1.0)


def test_missing_srp_keys_are_named() -> None:
    r, v = geo_state()
    for given, missing in (
        ({}, "spacecraft.mass_kg"),
        ({"mass_kg": 3000.0}, "spacecraft.srp_area_m2"),
        ({"mass_kg": 3000.0, "srp_area_m2": 30.0}, "spacecraft.cr"),
    ):
        with pytest.raises(nsel.InvalidInputError, match=missing):
            nsel.propagate(r, v, EPOCH, DAY, dynamics=nsel.Dynamics(), spacecraft=nsel.Spacecraft(**given))


def test_missing_epoch_suffix_and_bad_state() -> None:
    r, v = geo_state()
    with pytest.raises(nsel.InvalidInputError, match="epoch"):
        nsel.propagate(r, v, "2027-01-01T00:00:00", DAY)
    with pytest.raises(nsel.InvalidInputError):
        nsel.propagate(r, v * 2.0, EPOCH, DAY)
    with pytest.raises(nsel.InvalidInputError, match="r must have shape"):
        nsel.propagate([1.0, 2.0], v, EPOCH, DAY)


def test_duration_and_step_limits() -> None:
    r, v = geo_state()
    for duration, step, name in (
        (0.0, 600.0, "duration_s"),
        (-DAY, 600.0, "duration_s"),
        (math.nan, 600.0, "duration_s"),
        (101 * 365.25 * DAY, 1e5, "duration_s"),
        (DAY, 0.5, "step_s"),
        (100 * 365.25 * DAY, 1.0, "step_s"),
    ):
        with pytest.raises(nsel.InvalidInputError, match=name):
            nsel.propagate(r, v, EPOCH, duration, step_s=step)
    assert len(nsel.propagate(r, v, EPOCH, 100.0)) == 1
