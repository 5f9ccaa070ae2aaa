"""nsel.station_keep: a short campaign (two 2-day cycles, 4x4 field) through the same Rust code as
`nsel station-keep`, its arrays against its own summary, the progress callback and the errors."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import nsel
from _support import REPO, SHORT_STATION, cli_binary, short_station

@pytest.fixture(scope="module")
def short_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("station") / "short.toml"
    path.write_text(SHORT_STATION)
    return path


def test_the_report_is_the_command_lines(short_file: Path) -> None:
    report = short_station()
    cli = subprocess.run(
        [str(cli_binary()), "station-keep", str(short_file), "--format", "json"],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    assert report.to_json() + "\n" == cli
    data = json.loads(cli)
    assert report.dv_total == data["dv_total_m_s"] > 0
    assert report.dv_north_south == data["dv_north_south_m_s"]
    assert report.dv_east_west == data["dv_east_west_m_s"]
    assert report.dv_eccentricity == data["dv_eccentricity_m_s"]
    assert report.dv_per_year == data["dv_per_year_m_s"]
    assert report.time_outside_box_s == data["time_outside_box_s"] == 0.0
    assert report.cycles == len(data["cycles"]) == 2
    assert report.maneuver_epochs == [m["epoch_utc"] for m in data["maneuvers"]]
    assert report.name == "short" and report.longitude_deg == pytest.approx(19.2)


def test_the_arrays_agree_with_the_summary(short_file: Path) -> None:
    report = short_station()
    t = report.time
    n = t.size
    # Four days sampled at most every 10 minutes, with each segment's end points.
    assert n >= 4 * 144 and t[0] == 0.0 and t[-1] == pytest.approx(4 * 86400.0)
    assert np.all(np.diff(t) >= 0.0) and np.all(np.diff(t) <= 600.0 + 1e-6)
    for a in (report.longitude_offset_deg, report.latitude_deg):
        assert a.shape == (n,) and a.dtype == np.float64
    assert report.e_vector.shape == (n, 2) and report.i_vector.shape == (n, 2)
    assert np.max(np.abs(report.longitude_offset_deg)) == report.max_abs_longitude_offset_deg
    assert np.max(np.abs(report.latitude_deg)) == report.max_abs_latitude_deg
    assert report.max_abs_longitude_offset_deg < report.longitude_box_deg == pytest.approx(0.05)
    # The inclination vector's length is sin(i), and |latitude| is at most i.
    i = np.degrees(np.arcsin(np.hypot(report.i_vector[:, 0], report.i_vector[:, 1])))
    assert report.max_abs_latitude_deg <= np.max(i) * (1 + 1e-9)
    m = report.maneuver_dv_rtn.shape[0]
    assert m > 0 and report.maneuver_dv_rtn.shape == (m, 3)
    assert report.maneuver_time.shape == report.maneuver_dv.shape == report.maneuver_cycle.shape == (m,)
    np.testing.assert_allclose(report.maneuver_dv, np.linalg.norm(report.maneuver_dv_rtn, axis=1), rtol=1e-15)
    assert report.maneuver_dv.sum() == pytest.approx(report.dv_total, rel=1e-12)
    dv = report.maneuver_dv_rtn
    assert np.abs(dv[:, 2]).sum() == pytest.approx(report.dv_north_south, rel=1e-12)
    assert np.hypot(dv[:, 0], dv[:, 1]).sum() == pytest.approx(report.dv_east_west, rel=1e-12)
    assert set(report.maneuver_cycle.tolist()) <= {0, 1}
    assert np.all((report.maneuver_time > 0) & (report.maneuver_time < 4 * 86400.0))
    opm = report.to_opm(creation_date="2027-01-01T00:00:00 UTC")
    assert opm.count("MAN_EPOCH_IGNITION") == m and re.search(r"^CREATION_DATE\s+= 2027-01-01T00:00:00", opm, re.M)
    assert "StationKeepingReport(" in repr(report)


def test_text_and_progress(short_file: Path) -> None:
    calls: list[tuple[int, int, float]] = []
    report = nsel.station_keep(SHORT_STATION, progress=lambda k, n, dv: calls.append((k, n, dv)))
    assert [(k, n) for k, n, _ in calls] == [(1, 2), (2, 2)]
    assert 0.0 < calls[0][2] <= calls[1][2] == report.dv_total
    # The text and the file are the same campaign.
    assert report.to_json() == short_station().to_json()


def test_a_raising_progress_stops_the_campaign() -> None:
    calls: list[int] = []

    def stop(k: int, n: int, dv: float) -> None:
        calls.append(k)
        raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt, match="stop"):
        nsel.station_keep(SHORT_STATION, progress=stop)
    assert calls == [1]


def test_bad_scenarios_raise_the_scenario_errors(tmp_path: Path) -> None:
    with pytest.raises(nsel.ScenarioNotFoundError):
        nsel.station_keep(tmp_path / "missing.toml")
    with pytest.raises(nsel.ScenarioFileError) as info:
        nsel.station_keep(SHORT_STATION.replace("cycle_days = 2", "cycle_days = 1"))
    assert info.value.key == "station.cycle_days"
    with pytest.raises(nsel.ScenarioFileError) as info:
        nsel.station_keep(SHORT_STATION.replace('model = "perturbed"\ngravity = [4, 4]', 'model = "two-body"'))
    assert info.value.key == "dynamics.model"
    with pytest.raises(nsel.ScenarioFileError) as info:
        nsel.station_keep(SHORT_STATION.replace("[station]", "[station]\nbox = 1"))
    with pytest.raises(nsel.InvalidInputError):
        nsel.station_keep(SHORT_STATION.replace("srp_area_m2 = 30.0\n", ""))
    with pytest.raises(nsel.InvalidInputError, match="path or TOML text"):
        nsel.station_keep(3)  # type: ignore[arg-type]
