"""Element conversions (mirrors tests/elements.rs): round trips, an independent textbook
cross-check, conventions at e = 0 and i = 0, batches, domain errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _support import A_GEO, DEG, MU, ORBITS, coe, textbook_cartesian, textbook_nonsingular

import nsel


@pytest.mark.parametrize(("name", "c"), ORBITS, ids=[n for n, _ in ORBITS])
def test_classical_to_cartesian_matches_textbook(name: str, c: np.ndarray) -> None:
    r, v = nsel.cartesian_from_classical(c, mu=MU)
    r_ref, v_ref = textbook_cartesian(c, MU)
    assert r.shape == (3,) and v.shape == (3,) and r.dtype == np.float64
    assert np.linalg.norm(r - r_ref) <= 1e-13 * np.linalg.norm(r_ref), name
    assert np.linalg.norm(v - v_ref) <= 1e-13 * np.linalg.norm(v_ref), name


@pytest.mark.parametrize(("name", "c"), ORBITS, ids=[n for n, _ in ORBITS])
def test_round_trips_at_singular_geometry(name: str, c: np.ndarray) -> None:
    r, v = nsel.cartesian_from_classical(c)
    n = nsel.nonsingular_from_cartesian(r, v)
    r2, v2 = nsel.cartesian_from_nonsingular(n)
    assert np.linalg.norm(r - r2) <= 1e-12 * np.linalg.norm(r), name
    assert np.linalg.norm(v - v2) <= 1e-12 * np.linalg.norm(v), name
    c2 = nsel.classical_from_cartesian(r, v)
    r3, _ = nsel.cartesian_from_classical(c2)
    assert np.linalg.norm(r - r3) <= 1e-12 * np.linalg.norm(r), name
    # classical -> nonsingular -> classical -> Cartesian is the same orbit too.
    r4, _ = nsel.cartesian_from_classical(nsel.classical_from_nonsingular(nsel.nonsingular_from_classical(c)))
    assert np.linalg.norm(r - r4) <= 1e-12 * np.linalg.norm(r), name


def test_round_trips_at_zero_eccentricity_and_inclination() -> None:
    for c in (coe(A_GEO, 0.0, 0.0, 0.0, 0.0, 0.0), coe(A_GEO, 0.0, 0.0, 0.0, 0.0, 123.0)):
        r, v = nsel.cartesian_from_classical(c)
        n = nsel.nonsingular_from_cartesian(r, v)
        assert np.all(np.isfinite(n))
        assert n[1:5].tolist() == pytest.approx([0.0, 0.0, 0.0, 0.0], abs=1e-15)
        back = nsel.classical_from_nonsingular(n)
        # i = 0 exactly (h along z), so raan = 0 by convention; e is round-off, so argp is whatever
        # it is, but argp + f is the true longitude.
        assert back[2] == 0.0 and back[3] == 0.0
        assert math.remainder(back[4] + back[5] - c[5], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
        r2, v2 = nsel.cartesian_from_classical(back)
        assert np.linalg.norm(r2 - r) <= 1e-12 * np.linalg.norm(r)
        assert np.linalg.norm(v2 - v) <= 1e-12 * np.linalg.norm(v)


def test_conventions_at_zero_eccentricity_and_inclination() -> None:
    c = np.array([A_GEO, 0.0, 0.0, 0.3, 0.4, 0.5])
    n = nsel.nonsingular_from_classical(c)
    assert n[1:5].tolist() == [0.0, 0.0, 0.0, 0.0]
    assert n[5] == pytest.approx(1.2, abs=1e-15)
    back = nsel.classical_from_nonsingular(n)
    # e = 0: argp = 0; i = 0: raan = 0; all of the longitude is in f.
    assert (back[3], back[4]) == (0.0, 0.0)
    assert back[5] == pytest.approx(1.2, abs=1e-15)
    r, v = nsel.cartesian_from_classical(c)
    cc = nsel.classical_from_cartesian(r, v)
    assert np.all(np.isfinite(cc))
    assert math.fmod(cc[3] + cc[4] + cc[5], 2 * math.pi) == pytest.approx(1.2, abs=1e-12)


def test_nonsingular_definition_eq1() -> None:
    c = coe(A_GEO, 0.2, 10.0, 35.0, 60.0, 200.0)
    np.testing.assert_allclose(nsel.nonsingular_from_classical(c), textbook_nonsingular(c), rtol=1e-15, atol=1e-15)
    for _, c in ORBITS:
        np.testing.assert_allclose(nsel.nonsingular_from_classical(c), textbook_nonsingular(c), rtol=1e-14, atol=1e-15)


def test_batches_keep_their_shape() -> None:
    batch = np.array([c for _, c in ORBITS])
    n = nsel.nonsingular_from_classical(batch)
    assert n.shape == (len(ORBITS), 6) and n.dtype == np.float64
    for k, (_, c) in enumerate(ORBITS):
        assert n[k].tolist() == nsel.nonsingular_from_classical(c).tolist()
    r, v = nsel.cartesian_from_classical(batch)
    assert r.shape == (len(ORBITS), 3) and v.shape == (len(ORBITS), 3)
    for k, (_, c) in enumerate(ORBITS):
        rk, vk = nsel.cartesian_from_classical(c)
        assert r[k].tolist() == rk.tolist() and v[k].tolist() == vk.tolist()
    assert nsel.classical_from_cartesian(r, v).shape == (len(ORBITS), 6)
    assert nsel.nonsingular_from_cartesian(r, v).shape == (len(ORBITS), 6)
    rn, vn = nsel.cartesian_from_nonsingular(n)
    np.testing.assert_allclose(rn, r, rtol=1e-13)
    assert nsel.classical_from_nonsingular(n).shape == (len(ORBITS), 6)
    # An empty batch is an empty batch.
    assert nsel.nonsingular_from_classical(np.zeros((0, 6))).shape == (0, 6)
    r0, v0 = nsel.cartesian_from_classical(np.zeros((0, 6)))
    assert r0.shape == (0, 3) and v0.shape == (0, 3)


def test_any_array_like_and_layout_is_accepted() -> None:
    c = ORBITS[3][1]
    expected = nsel.nonsingular_from_classical(c)
    assert nsel.nonsingular_from_classical(c.tolist()).tolist() == expected.tolist()
    assert nsel.nonsingular_from_classical(tuple(c)).tolist() == expected.tolist()
    assert nsel.nonsingular_from_classical(np.asarray(c, dtype=np.float32)).shape == (6,)
    ints = nsel.nonsingular_from_classical([42164000, 0, 0, 0, 0, 1])
    assert ints.dtype == np.float64 and ints[5] == 1.0
    # Fortran order and strided views are read in logical (row-major) order.
    batch = np.array([c for _, c in ORBITS])
    fortran = np.asfortranarray(batch)
    assert nsel.nonsingular_from_classical(fortran).tolist() == nsel.nonsingular_from_classical(batch).tolist()
    strided = np.array([c for _, c in ORBITS for _ in range(2)])[::2]
    assert nsel.nonsingular_from_classical(strided).tolist() == nsel.nonsingular_from_classical(batch).tolist()
    wide = np.zeros((len(ORBITS), 12))
    wide[:, ::2] = batch
    assert nsel.nonsingular_from_classical(wide[:, ::2]).tolist() == nsel.nonsingular_from_classical(batch).tolist()


def test_domain_errors_name_the_field() -> None:
    good = coe(A_GEO, 0.1, 10.0, 0.0, 0.0, 0.0)
    cases = {
        "a": [-1.0, 0.1, 0.1, 0, 0, 0],
        "e": [A_GEO, 1.0, 0.1, 0, 0, 0],
        "i": [A_GEO, 0.1, math.pi, 0, 0, 0],
        "raan": [A_GEO, 0.1, 0.1, math.nan, 0, 0],
        "f": [A_GEO, 0.1, 0.1, 0, 0, math.inf],
    }
    for field, bad in cases.items():
        with pytest.raises(nsel.InvalidInputError, match=rf"\b{field}\b"):
            nsel.nonsingular_from_classical(bad)
        with pytest.raises(nsel.InvalidInputError, match=rf"\b{field}\b"):
            nsel.cartesian_from_classical(bad)
    # A batch names the row.
    with pytest.raises(nsel.InvalidInputError, match=r"coe\[1\]: e = 1\.5"):
        nsel.nonsingular_from_classical([good.tolist(), [A_GEO, 1.5, 0.1, 0, 0, 0]])
    # The exception classes: an InvalidInputError is an NselError and a ValueError.
    with pytest.raises(ValueError):
        nsel.nonsingular_from_classical([A_GEO, 1.5, 0.1, 0, 0, 0])
    with pytest.raises(nsel.NselError):
        nsel.nonsingular_from_classical([A_GEO, 1.5, 0.1, 0, 0, 0])
    # Nonsingular domain: e^2 = xi^2 + eta^2 < 1, sin^2(i/2) = zeta^2 + psi^2 < 1.
    with pytest.raises(nsel.InvalidInputError, match="xi"):
        nsel.classical_from_nonsingular([A_GEO, 0.8, 0.8, 0, 0, 0])
    with pytest.raises(nsel.InvalidInputError, match="zeta"):
        nsel.cartesian_from_nonsingular([A_GEO, 0, 0, 1.0, 0, 0])
    # Cartesian states without an elliptic orbit.
    r, v = nsel.cartesian_from_classical(good)
    with pytest.raises(nsel.InvalidInputError, match="energy"):
        nsel.classical_from_cartesian(r, 2 * v)
    with pytest.raises(nsel.InvalidInputError, match="parallel"):
        nsel.nonsingular_from_cartesian(r, r * 1e-4)
    with pytest.raises(nsel.InvalidInputError, match="origin"):
        nsel.nonsingular_from_cartesian([0.0, 0.0, 0.0], v)
    with pytest.raises(nsel.InvalidInputError, match="mu"):
        nsel.cartesian_from_classical(good, mu=-1.0)
    with pytest.raises(nsel.InvalidInputError, match="mu"):
        nsel.classical_from_cartesian(r, v, mu=math.nan)


@pytest.mark.parametrize(
    "bad",
    [np.zeros(5), np.zeros(7), np.zeros((2, 5)), np.zeros((2, 3, 6)), np.float64(1.0), [], "abc", None],
    ids=["5", "7", "2x5", "2x3x6", "scalar", "empty", "str", "none"],
)
def test_wrong_shapes_are_invalid_input(bad: object) -> None:
    with pytest.raises(nsel.InvalidInputError):
        nsel.nonsingular_from_classical(bad)  # type: ignore[arg-type]
    with pytest.raises(nsel.InvalidInputError):
        nsel.classical_from_nonsingular(bad)  # type: ignore[arg-type]
    with pytest.raises(nsel.InvalidInputError):
        nsel.cartesian_from_classical(bad)  # type: ignore[arg-type]


def test_position_and_velocity_shapes_must_agree() -> None:
    r, v = nsel.cartesian_from_classical(np.array([c for _, c in ORBITS]))
    with pytest.raises(nsel.InvalidInputError, match="same shape"):
        nsel.classical_from_cartesian(r, v[:-1])
    with pytest.raises(nsel.InvalidInputError, match="same shape"):
        nsel.nonsingular_from_cartesian(r[0], v[:1])
    with pytest.raises(nsel.InvalidInputError, match=r"shape \(3,\) or \(n, 3\)"):
        nsel.classical_from_cartesian(r[0][:2], v[0][:2])


def test_retrograde_orbits_convert_and_i_pi_is_rejected() -> None:
    c = coe(A_GEO, 0.1, 170.0, 20.0, 30.0, 40.0)
    r, v = nsel.cartesian_from_classical(c)
    assert nsel.classical_from_cartesian(r, v)[2] == pytest.approx(170.0 * DEG, rel=1e-12)
    # An exactly retrograde equatorial state (h along -z) has i = pi: outside the set's domain.
    with pytest.raises(nsel.InvalidInputError, match=r"\bi\b"):
        nsel.nonsingular_from_cartesian([A_GEO, 0.0, 0.0], [0.0, -3000.0, 0.0])
