"""nsel.Limits and Plan.propellant (issue 15 through Python): the same limits as a scenario
file's [limits] table, the rocket equation, and the typed infeasible error with the binding limit."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from _support import SCENARIOS
from test_shooting import EXAMPLES

import nsel

G0 = 9.80665  # standard gravity, m/s^2


def example3(**kwargs: object) -> nsel.Plan:
    initial, target, spacing_deg = EXAMPLES[3]
    return nsel.plan(initial, target, spacing_deg, 3, **kwargs)  # type: ignore[arg-type]


def test_a_cap_is_the_scenario_files_cap(tmp_path: Path) -> None:
    path = tmp_path / "capped.toml"
    text = (SCENARIOS / "example3-general.toml").read_text()
    path.write_text(text + "\n[spacecraft]\nmass_kg = 3000.0\nisp_s = 300.0\n\n[limits]\nmax_dv_per_burn_m_s = 0.5\n")
    from_file = nsel.Scenario.from_file(path).plan()
    limits = nsel.Limits(max_dv_per_burn_m_s=0.5)
    p = example3(limits=limits, mass_kg=3000.0, isp_s=300.0)
    assert p.total_dv == pytest.approx(from_file.total_dv, rel=1e-12)
    free = example3()
    # The cap binds: the capped plan costs more than the free one, and no burn exceeds it.
    assert p.total_dv > free.total_dv * (1 + 1e-6)
    assert np.max(np.linalg.norm(p.dv_rtn, axis=1)) <= 0.5 * (1 + 1e-9)
    # Propellant by the rocket equation, mass decreasing burn by burn.
    propellant = p.propellant
    assert propellant is not None and propellant.shape == (len(p.burn_time),)
    mass = 3000.0
    for dv, used in zip(np.linalg.norm(p.dv_rtn, axis=1), propellant, strict=True):
        expected = -mass * math.expm1(-dv / (300.0 * G0))
        assert used == pytest.approx(expected, rel=1e-12, abs=1e-15)
        mass -= expected
    assert propellant.sum() == pytest.approx(p.to_dict()["propellant_kg"], rel=1e-12)
    assert free.propellant is None


def test_axes_and_axis_caps() -> None:
    assert nsel.Limits(axes=["t", "n"]) == nsel.Limits(axes="tn")
    p = example3(limits=nsel.Limits(axes="tn", axis_max_m_s={"t": 1.0}))
    assert np.all(p.dv_rtn[:, 0] == 0.0)
    assert np.max(np.abs(p.dv_rtn[:, 1])) <= 1.0 * (1 + 1e-9)
    limits = nsel.Limits(0.5, "tn", {"n": 2.0}, [(270.0, 300.0), (0.0, 180.0)])
    assert limits.max_dv_per_burn_m_s == 0.5 and limits.axes == "tn"
    assert limits.axis_max_m_s == {"n": 2.0}
    assert limits.windows_deg == [(0.0, 180.0), (270.0, 300.0)]
    assert repr(limits) == (
        "Limits(max_dv_per_burn_m_s=0.5, axes='tn', axis_max_m_s={'n': 2.0}, "
        "windows_deg=[(0.0, 180.0), (270.0, 300.0)])"
    )
    assert nsel.Limits().axes == "rtn" and nsel.Limits().windows_deg == []


def test_windows_place_every_burn_inside() -> None:
    p = example3(limits=nsel.Limits(windows_deg=[(0.0, 180.0)]))
    assert p.total_dv > example3().total_dv * (1 + 1e-6)
    # The report keeps every slot; those outside the window carry no dv.
    lon = np.degrees(np.mod(p.burn_longitude, 2 * math.pi))[p.dv_magnitude > 0.0]
    assert lon.size > 0 and np.all((lon <= 180.0 + 1e-6) | (lon >= 360.0 - 1e-6))


def test_a_cap_too_small_names_itself_and_the_least_feasible_cap() -> None:
    initial, target, spacing_deg = EXAMPLES[2]
    with pytest.raises(nsel.InfeasibleError) as info:
        nsel.plan(initial, target, spacing_deg, 1, limits=nsel.Limits(max_dv_per_burn_m_s=0.5))
    e = info.value
    assert e.limit == "max_dv_per_burn_m_s" and e.cap_m_s == 0.5
    least = e.min_feasible_cap_m_s
    assert least is not None and least > 0.5
    assert "max_dv_per_burn_m_s" in str(e)
    # Just above the least feasible cap, the plan exists and keeps to it.
    p = nsel.plan(initial, target, spacing_deg, 1, limits=nsel.Limits(max_dv_per_burn_m_s=1.01 * least))
    assert np.max(np.linalg.norm(p.dv_rtn, axis=1)) <= 1.01 * least * (1 + 1e-9)


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"max_dv_per_burn_m_s": 0.0}, "max_dv_per_burn_m_s"),
        ({"max_dv_per_burn_m_s": math.nan}, "max_dv_per_burn_m_s"),
        ({"axes": "x"}, "axes"),
        ({"axes": "tt"}, "axes"),
        ({"axes": 3}, "axes"),
        ({"axis_max_m_s": {"q": 1.0}}, "axis_max_m_s"),
        ({"axis_max_m_s": {"n": -1.0}}, "axis_max_m_s"),
        ({"windows_deg": [(10.0, 5.0)]}, "windows_deg"),
        ({"windows_deg": [(0.0, 90.0), (45.0, 100.0)]}, "windows_deg"),
        ({"windows_utc": [("2027-01-02T05:00:00 UTC", "2027-01-02T01:00:00 UTC")]}, "windows_utc"),
        ({"windows_utc": [("tomorrow", "2027-01-02T01:00:00 UTC")]}, "windows_utc"),
        ({"windows_utc": [("2027-01-02T00:00:00 UTC", "2027-01-02T01:00:00")]}, "windows_utc"),
    ],
)
def test_bad_limits_raise_invalid_input(kwargs: dict[str, object], key: str) -> None:
    with pytest.raises(nsel.InvalidInputError, match=key):
        nsel.Limits(**kwargs)  # type: ignore[arg-type]


def test_free_locations_with_limits_are_refused() -> None:
    with pytest.raises(nsel.InvalidInputError, match="free"):
        example3(burn_locations="free", limits=nsel.Limits(max_dv_per_burn_m_s=0.5))


def test_min_feasible_cap_of_your_own_b() -> None:
    # Two burns that both move the one row by their in-track dv: 2 is reached with two burns of 1.
    b = np.array([[0.0, 1.0, 0.0, 0.0, 1.0, 0.0]])
    cap, lower, ray, dv = nsel.min_feasible_cap(b, [2.0])
    assert cap == pytest.approx(1.0, rel=1e-9) and lower <= cap * (1 + 1e-12)
    np.testing.assert_allclose(b @ dv.reshape(-1), [2.0], rtol=1e-12)
    # A random B: the ray certifies the lower bound, the plan the cap.
    rng = np.random.default_rng(7)
    b = rng.normal(size=(5, 3 * 24))
    de = rng.normal(size=5)
    cap, lower, ray, dv = nsel.min_feasible_cap(b, de, axes="tn")
    blocks = b.reshape(5, 24, 3).transpose(1, 2, 0)  # (N, 3, m): B_j^T
    assert np.sum(np.linalg.norm(blocks[:, 1:, :] @ ray, axis=1)) == pytest.approx(1.0, rel=1e-9)
    assert ray @ de == pytest.approx(lower, rel=1e-9)
    assert np.all(dv[:, 0] == 0.0)
    np.testing.assert_allclose(b @ dv.reshape(-1), de, rtol=1e-9, atol=1e-9)
    assert np.max(np.linalg.norm(dv, axis=1)) == pytest.approx(cap, rel=1e-12)
    assert lower <= cap <= lower * (1 + 1e-8)
    # A change the allowed axes cannot make at all.
    with pytest.raises(nsel.InfeasibleError):
        nsel.min_feasible_cap(np.array([[0.0, 1.0, 0.0]]), [1.0], axes="n")
    with pytest.raises(nsel.InvalidInputError, match="axes"):
        nsel.min_feasible_cap(b, de, axes="q")


EPOCH = "2027-01-01T00:00:00 UTC"
HALF_OF_THE_SECOND_ORBIT = ("2027-01-02T00:00:00 UTC", "2027-01-02T12:00:00 UTC")


def test_windows_utc_keep_the_burns_in_time_and_cost_more(tmp_path: Path) -> None:
    text = (SCENARIOS / "example3-general.toml").read_text()
    text = text.replace("mu_km3_s2", f'epoch = "{EPOCH}"\nmu_km3_s2')
    text = text.replace("revolutions = 3", 'revolutions = 3\nstrategy = "shooting"')
    start, end = HALF_OF_THE_SECOND_ORBIT
    path = tmp_path / "timed.toml"
    path.write_text(text + f'\n[limits]\nwindows_utc = [["{start}", "{end}"]]\n')
    from_file = nsel.Scenario.from_file(path).plan()
    limits = nsel.Limits(windows_utc=[HALF_OF_THE_SECOND_ORBIT])
    p = example3(limits=limits, epoch=EPOCH, strategy="shooting")
    assert p.total_dv == pytest.approx(from_file.total_dv, rel=1e-12)
    # Converted with the plan's epoch: every burn with dv inside the window, as flown (the plan's
    # burns; the slots that do not fire are exactly zero).
    t = p.burn_time[p.dv_magnitude > 0.0]
    assert t.size >= 2 and np.all((t >= 86_400.0) & (t <= 129_600.0))
    assert p.total_dv > example3(strategy="shooting").total_dv * 1.01
    assert limits.windows_utc == [HALF_OF_THE_SECOND_ORBIT]
    assert repr(limits).endswith(f"windows_utc=[('{start}', '{end}')])")
    # Without an epoch the windows have no time origin.
    with pytest.raises(nsel.InvalidInputError, match="windows_utc"):
        example3(limits=limits)
    # A window that opens nothing the plan reaches names itself.
    before = nsel.Limits(windows_utc=[("2026-12-31T00:00:00 UTC", "2026-12-31T12:00:00 UTC")])
    with pytest.raises(nsel.InfeasibleError) as info:
        example3(limits=before, epoch=EPOCH, strategy="shooting")
    assert info.value.limit == "windows_utc"
