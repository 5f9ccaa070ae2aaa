"""The Hill state, the linear map of Eq (35), the GVE of Eqs (56)-(61) and the control matrix B of
Eq (90) (mirrors tests/linear_map.rs and the control-matrix test of tests/planner.rs), against
finite differences and textbook formulas written here with numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _support import DEG, MU, ORBITS, textbook_hill_frame, textbook_hill_state

import nsel

IDS = [n for n, _ in ORBITS]

#: Element steps for the finite differences: 1 m in a, 1e-7 in the others (as the Rust test).
STEPS = np.array([1.0, 1e-7, 1e-7, 1e-7, 1e-7, 1e-7])
EPS = np.finfo(np.float64).eps


@pytest.mark.parametrize(("name", "c"), ORBITS, ids=IDS)
def test_hill_state_matches_textbook(name: str, c: np.ndarray) -> None:
    rc, vc = nsel.cartesian_from_classical(c)
    deputy = c + np.array([300.0, 1e-4, 1e-5, 2e-5, -1e-5, 1e-5])
    if deputy[1] < 0:
        deputy[1] = 1e-4
    rd, vd = nsel.cartesian_from_classical(deputy)
    x = nsel.hill_state(rc, vc, rd, vd)
    ref = textbook_hill_state(rc, vc, rd, vd)
    assert x.shape == (6,) and x.dtype == np.float64
    scale = np.array([np.linalg.norm(ref[:3])] * 3 + [np.linalg.norm(ref[3:])] * 3)
    floor = np.array([np.linalg.norm(rc)] * 3 + [np.linalg.norm(vc)] * 3) * 8 * EPS
    assert np.all(np.abs(x - ref) <= 1e-12 * scale + floor), f"{name}: {x - ref}"
    # A deputy on the chief: zero.
    assert np.all(nsel.hill_state(rc, vc, rc, vc) == 0.0)


@pytest.mark.parametrize(("name", "c"), ORBITS, ids=IDS)
def test_hill_map_matches_finite_differences(name: str, c: np.ndarray) -> None:
    chief_n = nsel.nonsingular_from_classical(c)
    rc, vc = nsel.cartesian_from_classical(c)
    a = nsel.hill_map(chief_n, mu=MU)
    assert a.shape == (6, 6) and a.dtype == np.float64
    # Deputies with one element stepped up and down, all converted in one batch.
    plus = chief_n + np.diag(STEPS)
    minus = chief_n - np.diag(STEPS)
    rp, vp = nsel.cartesian_from_nonsingular(plus)
    rm, vm = nsel.cartesian_from_nonsingular(minus)
    for k in range(6):
        fd = (nsel.hill_state(rc, vc, rp[k], vp[k]) - nsel.hill_state(rc, vc, rm[k], vm[k])) / (2 * STEPS[k])
        col = a[:, k]
        # Rounding floor of the difference quotient: |state| eps / step, with margin.
        floor = np.array([np.linalg.norm(rc)] * 3 + [np.linalg.norm(vc)] * 3) * 64 * EPS / STEPS[k]
        block = np.array([np.linalg.norm(col[:3])] * 3 + [np.linalg.norm(col[3:])] * 3)
        assert np.all(np.abs(fd - col) <= 1e-7 * block + floor), f"{name}: column {k}: {col} vs {fd}"


@pytest.mark.parametrize(("name", "c"), ORBITS, ids=IDS)
def test_gve_matches_exact_impulse(name: str, c: np.ndarray) -> None:
    n = nsel.nonsingular_from_classical(c)
    r, v = nsel.cartesian_from_nonsingular(n)
    frame, _ = textbook_hill_frame(r, v)
    g = nsel.gve_matrix(n)
    assert g.shape == (6, 3)
    dv = 1e-3
    for axis in range(3):
        kick = frame[axis] * dv  # a local-frame impulse in inertial components
        plus = nsel.nonsingular_from_cartesian(r, v + kick)
        minus = nsel.nonsingular_from_cartesian(r, v - kick)
        diff = plus - minus
        diff[5] = math.remainder(diff[5], 2 * math.pi)
        fd = diff / (2 * dv)
        for row in range(6):
            magnitude = n[0] if row == 0 else 8.0
            tol = 1e-6 * np.max(np.abs(g[row])) + 64 * EPS * magnitude / dv
            assert abs(fd[row] - g[row, axis]) <= tol, f"{name}: G[{row},{axis}] {g[row, axis]} vs {fd[row]}"


def test_matrices_are_row_major() -> None:
    """nalgebra is column-major, numpy row-major: entries that are zero in one triangle and not
    in the other must be where the paper puts them."""
    c = ORBITS[3][1]  # eccentric inclined
    n = nsel.nonsingular_from_classical(c)
    a, xi, eta, zeta, psi, lam = n
    p = a * (1 - xi * xi - eta * eta)
    r = p / (1 + eta * math.cos(lam) + xi * math.sin(lam))
    h = math.sqrt(MU * p)
    hill = nsel.hill_map(n)
    # y = r dlambda + 2r (zeta dpsi - psi dzeta) (Eq 14): row 1 (y), column 5 (lambda) is r; the
    # transposed entry (z' against a) is zero.
    assert hill[1, 5] == pytest.approx(r, rel=1e-14)
    assert hill[5, 1] == 0.0 and hill[1, 0] == 0.0
    assert hill[0, 0] == pytest.approx(r / a, rel=1e-14)
    assert hill[1, 3] == pytest.approx(-2 * r * psi, rel=1e-14)
    g = nsel.gve_matrix(n)
    # Eq (56): da = 2 a^2 / h (p / r) dv_in-track; no cross-track term (row 0, column 2 is zero).
    assert g[0, 1] == pytest.approx(2 * a * a / h * p / r, rel=1e-14)
    assert g[0, 2] == 0.0 and g[2, 0] != 0.0
    # Eq (59): zeta responds to the cross-track burn only.
    assert g[3, 0] == 0.0 and g[3, 1] == 0.0 and g[3, 2] != 0.0


@pytest.mark.parametrize(("name", "c"), ORBITS, ids=IDS)
def test_control_matrix_blocks_are_gve_rows(name: str, c: np.ndarray) -> None:
    n = nsel.nonsingular_from_classical(c)
    spacing = 30.0 * DEG
    b = nsel.control_matrix(n, spacing)
    assert b.shape == (5, 36) and b.dtype == np.float64
    for j in range(12):
        at = n.copy()
        at[5] = n[5] + 2 * math.pi * (j + 1) / 12  # Eq (95)
        np.testing.assert_allclose(b[:, 3 * j : 3 * j + 3], nsel.gve_matrix(at)[:5], rtol=1e-12, atol=1e-18, err_msg=name)
    assert nsel.control_matrix(n, 2 * math.pi).shape == (5, 3)


def test_bad_input_is_invalid_input() -> None:
    n = nsel.nonsingular_from_classical(ORBITS[3][1])
    for bad in (7.0 * DEG, 0.0, -1.0, math.nan, 3 * math.pi, 1e-9):
        with pytest.raises(nsel.InvalidInputError):
            nsel.control_matrix(n, bad)
    for f in (nsel.hill_map, nsel.gve_matrix):
        with pytest.raises(nsel.InvalidInputError, match="must have shape"):
            f(n[:5])
        with pytest.raises(nsel.InvalidInputError, match="must have shape"):
            f(np.vstack([n, n]))
        with pytest.raises(nsel.InvalidInputError, match="lambda"):
            f(np.where(np.arange(6) == 5, math.nan, n))
        with pytest.raises(nsel.InvalidInputError, match="mu"):
            f(n, mu=0.0)
    rc, vc = nsel.cartesian_from_nonsingular(n)
    with pytest.raises(nsel.InvalidInputError, match="r_deputy"):
        nsel.hill_state(rc, vc, rc[:2], vc)
    with pytest.raises(nsel.InvalidInputError, match="deputy"):
        nsel.hill_state(rc, vc, [math.nan, 0.0, 0.0], vc)
    with pytest.raises(nsel.InvalidInputError, match="parallel"):
        nsel.hill_state(rc, rc, rc, vc)
