"""CCSDS messages through Python (mirrors crates/nsel-scenario/tests/messages.rs)."""

import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import nsel

DEG = math.pi / 180.0
REPO = pathlib.Path(__file__).resolve().parents[3]
DATA = REPO / "crates" / "nsel-ccsds" / "tests" / "data"
CREATED = "2027-01-02T00:00:00 UTC"

SCENARIO = """name = "geo"
epoch = "2027-01-01T00:00:00 UTC"
[initial]
a_km = 42166.0
e = 4e-4
i_deg = 0.05
raan_deg = 80.0
argp_deg = 30.0
f_deg = 10.0
[target]
a_km = 42164.17
e = 0.0
i_deg = 0.0
raan_deg = 0.0
argp_deg = 0.0
[plan]
burn_spacing_deg = 10.0
revolutions = 1
strategy = "shooting"
[spacecraft]
mass_kg = 3000.0
isp_s = 300.0
"""


def cli(*args: str) -> str:
    exe = REPO / "target" / "debug" / "nsel"
    if not exe.exists():
        pytest.skip("the nsel binary is not built (cargo build -p nsel-cli)")
    return subprocess.run([str(exe), *args], check=True, capture_output=True, text=True).stdout


def test_to_opm_and_to_oem_are_the_cli_bytes(tmp_path: pathlib.Path) -> None:
    path = tmp_path / "geo.toml"
    path.write_text(SCENARIO)
    p = nsel.Scenario.from_file(path).plan()
    assert p.to_opm(creation_date=CREATED) == cli("plan", str(path), "--format", "opm", "--creation-date", CREATED)
    assert p.to_oem(900.0, creation_date=CREATED) == cli(
        "plan", str(path), "--format", "oem", "--step-s", "900", "--creation-date", CREATED
    )


def test_read_opm_round_trip(tmp_path: pathlib.Path) -> None:
    path = tmp_path / "geo.toml"
    path.write_text(SCENARIO)
    p = nsel.Scenario.from_file(path).plan()
    (tmp_path / "state.opm").write_text(p.to_opm(creation_date=CREATED))
    opm = nsel.read_opm(tmp_path / "state.opm")
    assert opm.epoch == "2027-01-01T00:00:00.000000000" and opm.frame == "EME2000"
    assert opm.mass_kg == 3000.0 and opm.mu is None
    r, v = opm.r, opm.v
    r0, v0 = p.scenario.initial_state
    np.testing.assert_allclose(r, r0, atol=1e-6)
    kept = p.dv_magnitude >= 1e-6
    np.testing.assert_allclose(opm.maneuver_dv, p.dv_rtn[kept], atol=1e-12)
    assert set(opm.maneuver_frames) == {"RTN"}
    assert all(m is not None and m < 0 for m in opm.maneuver_delta_mass)
    # The OPM as the initial state of a scenario: the same plan.
    (tmp_path / "from-opm.toml").write_text(
        SCENARIO.replace('epoch = "2027-01-01T00:00:00 UTC"\n', "").split("[initial]")[0]
        + '[initial]\nopm = "state.opm"\n'
        + "[target]" + SCENARIO.split("[target]")[1]
    )
    q = nsel.Scenario.from_file(tmp_path / "from-opm.toml").plan()
    assert q.total_dv == pytest.approx(p.total_dv, rel=1e-12)


def test_read_opm_errors_name_line_and_keyword() -> None:
    with pytest.raises(nsel.InvalidInputError, match="REF_FRAME"):
        nsel.read_opm(DATA / "bad_frame.opm")
    with pytest.raises(FileNotFoundError):
        nsel.read_opm(DATA / "missing.opm")
    gcrf = nsel.read_opm(DATA / "gcrf.opm")
    assert gcrf.frame == "GCRF" and gcrf.r.shape == (3,) and gcrf.v.shape == (3,)


def test_messages_need_an_epoch_and_a_mass() -> None:
    p = nsel.plan([42164e3, 1e-4, 0.01, 0, 0, 0], [42164e3, 0, 0, 0, 0], 30.0, 1)
    with pytest.raises(nsel.InvalidInputError, match="epoch"):
        p.to_oem()
    p = nsel.plan([42164e3, 1e-4, 0.01, 0, 0, 0], [42164e3, 0, 0, 0, 0], 30.0, 1, epoch="2027-01-01T00:00:00 UTC")
    assert p.to_oem(creation_date=CREATED).startswith("CCSDS_OEM_VERS")
    with pytest.raises(nsel.InvalidInputError, match="mass_kg"):
        p.to_opm()
    with pytest.raises(nsel.InvalidInputError, match="time-scale suffix"):
        nsel.plan([42164e3, 1e-4, 0.01, 0, 0, 0], [42164e3, 0, 0, 0, 0], 30.0, 1, epoch="2027-01-01T00:00:00")
    os.environ["SOURCE_DATE_EPOCH"] = "1798761600"
    try:
        p = nsel.plan([42164e3, 1e-4, 0.01, 0, 0, 0], [42164e3, 0, 0, 0, 0], 30.0, 1,
                      epoch="2027-01-01T00:00:00 UTC", mass_kg=1000.0, isp_s=220.0)
        assert "CREATION_DATE        = 2027-01-01T00:00:00.000" in p.to_opm()
    finally:
        del os.environ["SOURCE_DATE_EPOCH"]
