"""Scenario files of the command line read from Python: properties, the JSON form, and every
kind of bad file."""

from __future__ import annotations

import errno
import json
import math
from pathlib import Path

import numpy as np
import pytest
from _support import DEG, EXAMPLE_FILES, SCENARIOS

import nsel


def test_from_file_reads_the_cli_format() -> None:
    s = nsel.Scenario.from_file(str(EXAMPLE_FILES[3]))
    assert s.name == "paper-example-3"
    assert s.mu == 398600.4418 * 1e9
    assert s.burn_spacing_deg == 5.0 and s.burns_per_revolution == 72
    assert s.revolutions == 3 and s.strategy == "feedback"
    coe = np.array([42164.0 * 1e3, 0.2, 10.0 * DEG, 0.0, 0.0, 0.0])
    r, v = s.initial_state
    r_ref, v_ref = nsel.cartesian_from_classical(coe, mu=s.mu)
    assert r.tolist() == r_ref.tolist() and v.tolist() == v_ref.tolist()
    target = nsel.nonsingular_from_classical([42164.1 * 1e3, 0.21, 10.1 * DEG, 0.1 * DEG, 0.1 * DEG, 0.0])
    assert s.target.shape == (5,) and s.target.tolist() == target[:5].tolist()
    assert repr(s) == "Scenario(name=\"paper-example-3\", strategy='feedback', burn_spacing_deg=5, revolutions=3, mu=3.986004418e14)"
    # A pathlib.Path works as well as a str.
    assert nsel.Scenario.from_file(EXAMPLE_FILES[3]).name == s.name


def test_properties_are_read_only() -> None:
    s = nsel.Scenario.paper_example(1)
    with pytest.raises(AttributeError):
        s.revolutions = 5  # type: ignore[misc]
    p = s.plan()
    with pytest.raises(AttributeError):
        p.total_dv = 0.0  # type: ignore[misc]


def test_json_scenario_file_is_the_same_scenario(tmp_path: Path) -> None:
    data = {
        "name": "paper-example-2",
        "mu_km3_s2": 398600.4418,
        "initial": {"a_km": 42164.0, "e": 0.01, "i_deg": 0.001, "raan_deg": 0.0, "argp_deg": 0.0, "f_deg": 0.0},
        "target": {"a_km": 42164.1, "e": 0.0, "i_deg": 0.001, "raan_deg": 0.0, "argp_deg": 0.0},
        "plan": {"burn_spacing_deg": 30.0, "revolutions": 3},
    }
    path = tmp_path / "example2.json"
    path.write_text(json.dumps(data))
    from_json = nsel.Scenario.from_file(path).plan()
    from_toml = nsel.Scenario.from_file(EXAMPLE_FILES[2]).plan()
    assert from_json.to_json() == from_toml.to_json()


def test_cartesian_and_change_tables(tmp_path: Path) -> None:
    path = tmp_path / "change.toml"
    path.write_text(
        "[initial]\nr_km = [42164.0, 0.0, 0.0]\nv_km_s = [0.0, 3.0746, 0.0]\n"
        "[change]\nda_km = 0.1\n[plan]\nburn_spacing_deg = 30.0\nrevolutions = 2\n"
    )
    s = nsel.Scenario.from_file(path)
    assert s.name is None and s.mu == nsel.MU_EARTH
    r, v = s.initial_state
    assert r.tolist() == [42164.0 * 1e3, 0.0, 0.0] and v.tolist() == [0.0, 3.0746 * 1e3, 0.0]
    p = s.plan()
    assert p.to_dict()["name"] is None and math.isfinite(p.total_dv)


def test_missing_file_is_file_not_found(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(nsel.ScenarioNotFoundError) as info:
        nsel.Scenario.from_file(missing)
    e = info.value
    assert isinstance(e, FileNotFoundError) and isinstance(e, OSError) and isinstance(e, nsel.NselError)
    assert isinstance(e, nsel.ScenarioReadError) and not isinstance(e, ValueError)
    assert e.errno == errno.ENOENT and e.filename == str(missing)
    assert str(e) == f"[Errno {errno.ENOENT}] No such file or directory: '{missing}'"
    with pytest.raises(FileNotFoundError):
        nsel.Scenario.from_file("no/such/dir/scenario.toml")


def test_unreadable_file_is_a_read_error(tmp_path: Path) -> None:
    with pytest.raises(nsel.ScenarioReadError) as info:
        nsel.Scenario.from_file(tmp_path)  # a directory
    assert isinstance(info.value, OSError) and not isinstance(info.value, FileNotFoundError)
    assert str(tmp_path) in str(info.value)


BAD_FILES = {
    "unknown key": ("[initial]\na_km = 42164.0\nbogus = 1\n", "bogus", None),
    "syntax": ("[initial\n", "bad.toml", None),
    "missing key": (
        "[initial]\na_km = 42164.0\n[target]\na_km = 42164.0\n[plan]\nburn_spacing_deg = 30.0\nrevolutions = 1\n",
        "missing key",
        "initial.e",
    ),
    "e out of range": (
        "[initial]\na_km = 42164.0\ne = 1.5\ni_deg = 1.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0\n"
        "[change]\nda_km = 0.1\n[plan]\nburn_spacing_deg = 30.0\nrevolutions = 1\n",
        "0 <= e < 1",
        "initial.e",
    ),
    "spacing 7 deg": (
        "[initial]\na_km = 42164.0\ne = 0.1\ni_deg = 1.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0\n"
        "[change]\nda_km = 0.1\n[plan]\nburn_spacing_deg = 7.0\nrevolutions = 1\n",
        "divide 360",
        "plan.burn_spacing_deg",
    ),
    "unknown strategy": (
        "[initial]\na_km = 42164.0\ne = 0.1\ni_deg = 1.0\nraan_deg = 0.0\nargp_deg = 0.0\nf_deg = 0.0\n"
        "[change]\nda_km = 0.1\n[plan]\nburn_spacing_deg = 30.0\nrevolutions = 1\nstrategy = \"newton\"\n",
        "unknown strategy",
        "plan.strategy",
    ),
}


@pytest.mark.parametrize("case", list(BAD_FILES), ids=list(BAD_FILES))
def test_bad_file_content_is_invalid_input(tmp_path: Path, case: str) -> None:
    text, message, key = BAD_FILES[case]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(nsel.ScenarioFileError, match=message) as info:
        nsel.Scenario.from_file(path)
    e = info.value
    assert isinstance(e, nsel.InvalidInputError) and isinstance(e, ValueError) and isinstance(e, nsel.NselError)
    assert e.path == str(path) and e.key == key
    assert str(path) in str(e)


def test_infeasible_scenario_file(tmp_path: Path) -> None:
    path = tmp_path / "infeasible.toml"
    path.write_text(
        "[initial]\na_km = 42164.0\ne = 0.1\ni_deg = 10.0\nraan_deg = 17.0\nargp_deg = 11.0\nf_deg = 0.0\n"
        "[change]\nda_km = 0.1\nde = 0.01\ndi_deg = 0.1\ndraan_deg = 0.5\ndargp_deg = 0.5\n"
        "[plan]\nburn_spacing_deg = 360.0\nrevolutions = 1\n"
    )
    s = nsel.Scenario.from_file(path)
    with pytest.raises(nsel.InfeasibleError):
        s.plan()


def test_paper_example_out_of_range() -> None:
    for k in (0, 4, -1, 2**40):
        with pytest.raises(nsel.InvalidInputError):
            nsel.Scenario.paper_example(k)


def test_scenario_from_arrays() -> None:
    s = nsel.Scenario(
        [42164e3, 0.01, 0.001 * DEG, 0.0, 0.0, 0.0], [42164.1e3, 0.0, 0.001 * DEG, 0.0, 0.0], 30.0, 3, name="mine"
    )
    assert (s.name, s.burn_spacing_deg, s.revolutions, s.strategy, s.mu) == ("mine", 30.0, 3, "feedback", nsel.MU_EARTH)
    assert s.plan().to_dict()["name"] == "mine"
    with pytest.raises(nsel.InvalidInputError, match="unknown strategy"):
        s.with_strategy("bogus")  # type: ignore[arg-type]
    assert s.with_strategy("shooting").strategy == "shooting"
