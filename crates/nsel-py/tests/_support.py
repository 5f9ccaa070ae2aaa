"""Shared helpers of the Python tests: test orbits, independent textbook formulas written with
numpy (not nsel's code), and the command line's JSON for comparison."""

from __future__ import annotations

import functools
import json
import math
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import nsel

REPO = Path(__file__).resolve().parents[3]
SCENARIOS = REPO / "examples" / "scenarios"
EXAMPLE_FILES = {
    1: SCENARIOS / "example1-inclination.toml",
    2: SCENARIOS / "example2-circularize.toml",
    3: SCENARIOS / "example3-general.toml",
}
MU = nsel.MU_EARTH
DEG = math.pi / 180.0
A_GEO = 42_164.0e3

#: nsel's own totals (m/s), from the Rust tests (tests/planner.rs), and the paper's.
NSEL_TOTALS = (0.053_657_663_670, 15.451_260_835_751, 16.828_232_060_907)
PAPER_TOTALS = (0.05376, 15.70, 17.63)


def coe(a: float, e: float, i_deg: float, raan_deg: float, argp_deg: float, f_deg: float) -> NDArray[np.float64]:
    """Classical elements from degrees, as tests/common/mod.rs builds them."""
    return np.array([a, e, i_deg * DEG, raan_deg * DEG, argp_deg * DEG, f_deg * DEG])


#: The orbits of tests/common/mod.rs: circular / eccentric, equatorial / inclined, near-GEO, a LEO.
ORBITS: list[tuple[str, NDArray[np.float64]]] = [
    ("circular equatorial", coe(A_GEO, 0.0, 0.0, 0.0, 0.0, 30.0)),
    ("circular inclined", coe(A_GEO, 0.0, 10.0, 40.0, 0.0, 75.0)),
    ("eccentric equatorial", coe(A_GEO, 0.1, 0.0, 0.0, 20.0, 130.0)),
    ("eccentric inclined", coe(A_GEO, 0.2, 10.0, 35.0, 60.0, 200.0)),
    ("table 1 chief", coe(A_GEO, 0.0001, 0.001, 0.0, 0.0, 0.0)),
    ("leo", coe(7000.0e3, 0.01, 98.0, 250.0, 90.0, 300.0)),
]


def textbook_cartesian(c: NDArray[np.float64], mu: float = MU) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Classical -> Cartesian through the perifocal frame and the 3-1-3 rotation
    R3(-raan) R1(-i) R3(-argp) (Vallado, Algorithm 10)."""
    a, e, i, raan, argp, f = c
    p = a * (1.0 - e * e)
    r = p / (1.0 + e * math.cos(f))
    r_pqw = np.array([r * math.cos(f), r * math.sin(f), 0.0])
    v_pqw = math.sqrt(mu / p) * np.array([-math.sin(f), e + math.cos(f), 0.0])

    def r3(t: float) -> NDArray[np.float64]:
        return np.array([[math.cos(t), -math.sin(t), 0.0], [math.sin(t), math.cos(t), 0.0], [0.0, 0.0, 1.0]])

    def r1(t: float) -> NDArray[np.float64]:
        return np.array([[1.0, 0.0, 0.0], [0.0, math.cos(t), -math.sin(t)], [0.0, math.sin(t), math.cos(t)]])

    rot = r3(raan) @ r1(i) @ r3(argp)
    return rot @ r_pqw, rot @ v_pqw


def textbook_hill_frame(r: NDArray[np.float64], v: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rows o_r, o_i, o_c of the Hill frame of (r, v), and its angular velocity omega = h / r^2."""
    h = np.cross(r, v)
    o_r = r / np.linalg.norm(r)
    o_c = h / np.linalg.norm(h)
    o_i = np.cross(o_c, o_r)
    return np.vstack([o_r, o_i, o_c]), h / np.dot(r, r)


def textbook_hill_state(
    rc: NDArray[np.float64], vc: NDArray[np.float64], rd: NDArray[np.float64], vd: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Relative position and rotating-frame velocity of a deputy in the chief's Hill frame."""
    c, omega = textbook_hill_frame(rc, vc)
    dr = rd - rc
    return np.concatenate([c @ dr, c @ (vd - vc - np.cross(omega, dr))])


def textbook_nonsingular(c: NDArray[np.float64]) -> NDArray[np.float64]:
    """Eq (1) of the paper."""
    a, e, i, raan, argp, f = c
    varpi = argp + raan
    s = math.sin(i / 2.0)
    return np.array(
        [a, e * math.sin(varpi), e * math.cos(varpi), s * math.sin(raan), s * math.cos(raan), (f + varpi) % (2 * math.pi)]
    )


@functools.cache
def cli_binary() -> Path:
    """The `nsel` command line, built (debug) from this checkout."""
    subprocess.run(["cargo", "build", "-q", "-p", "nsel-cli"], cwd=REPO, check=True)
    exe = REPO / "target" / "debug" / "nsel"
    assert exe.exists(), exe
    return exe


@functools.cache
def cli_json_text(path: Path) -> str:
    """stdout of `nsel plan PATH --format json`."""
    out = subprocess.run(
        [str(cli_binary()), "plan", str(path), "--format", "json"], cwd=REPO, check=True, capture_output=True, text=True
    )
    return out.stdout


def cli_json(path: Path) -> dict[str, Any]:
    report: dict[str, Any] = json.loads(cli_json_text(path))
    return report


def assert_close(a: Any, b: Any, rel: float = 1e-12, abs_tol: float = 1e-12, where: str = "") -> None:
    """Recursive comparison of two JSON values, floats to `rel` (and `abs_tol` near zero)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), f"{where}: keys {list(a)} vs {list(b)}"
        for k in a:
            assert_close(a[k], b[k], rel, abs_tol, f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{where}: lengths differ"
        for k, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, rel, abs_tol, f"{where}[{k}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=rel, abs_tol=abs_tol), f"{where}: {a!r} vs {b!r}"
    else:
        assert a == b, f"{where}: {a!r} vs {b!r}"


#: A short station-keeping campaign (tests/station-short.toml): two 2-day cycles, seconds.
SHORT_STATION = Path(__file__).with_name("station-short.toml").read_text()


@functools.cache
def short_station() -> nsel.StationKeepingReport:
    """The campaign of SHORT_STATION, run once."""
    return nsel.station_keep(SHORT_STATION)
