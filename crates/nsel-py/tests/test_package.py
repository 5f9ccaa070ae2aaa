"""The package itself: exports, documentation, exception classes, and the typing example."""

from __future__ import annotations

import doctest
import inspect
import runpy
from pathlib import Path

import pytest

import nsel
import nsel._nsel


def test_facade_exports_the_extension() -> None:
    public = {name for name in dir(nsel._nsel) if not name.startswith("_")}
    assert public <= set(nsel.__all__), public - set(nsel.__all__)
    for name in nsel.__all__:
        assert getattr(nsel, name) is getattr(nsel._nsel, name)
    assert nsel.__version__ == "0.1.0"
    assert nsel.MU_EARTH == 3.986004418e14


def test_every_function_is_documented_with_units() -> None:
    for name in nsel.__all__:
        obj = getattr(nsel, name)
        if callable(obj) and not (isinstance(obj, type) and issubclass(obj, BaseException)):
            assert obj.__doc__ and len(obj.__doc__) > 40, name
    for name in ("cartesian_from_classical", "hill_map", "gve_matrix", "control_matrix", "plan", "hill_state"):
        doc = getattr(nsel, name).__doc__
        assert doc is not None, name
        assert "[m]" in doc or "(m)" in doc or "m/s" in doc, name
    assert "rad" in (nsel.control_matrix.__doc__ or "")
    for cls in (nsel.Plan, nsel.Scenario, nsel.AccuracyReport):
        for attr, value in vars(cls).items():
            if not attr.startswith("_"):
                assert getattr(value, "__doc__", None), f"{cls.__name__}.{attr}"
    assert str(inspect.signature(nsel.plan)).startswith("(initial, target, burn_spacing_deg, revolutions, mu=")


def test_exception_hierarchy() -> None:
    assert issubclass(nsel.InvalidInputError, nsel.NselError) and issubclass(nsel.InvalidInputError, ValueError)
    assert issubclass(nsel.ScenarioFileError, nsel.InvalidInputError)
    assert issubclass(nsel.ScenarioNotFoundError, FileNotFoundError)
    assert issubclass(nsel.ScenarioNotFoundError, nsel.ScenarioReadError)
    assert issubclass(nsel.ScenarioReadError, OSError) and issubclass(nsel.ScenarioReadError, nsel.NselError)
    assert issubclass(nsel.ShootingError, nsel.SolverError) and issubclass(nsel.SolverError, nsel.NselError)
    assert issubclass(nsel.InfeasibleError, nsel.NselError) and not issubclass(nsel.InfeasibleError, ValueError)
    assert nsel.InvalidInputError.__module__ == "nsel"
    assert nsel.NselError.__doc__


def test_module_docstring_example() -> None:
    failures, tried = doctest.testmod(nsel, verbose=False)
    assert tried > 0 and failures == 0


def test_typing_usage_runs() -> None:
    """tests/typing_usage.py (checked by mypy --strict) also runs."""
    runpy.run_path(str(Path(__file__).with_name("typing_usage.py")), run_name="__main__")


def test_no_panic_reaches_python() -> None:
    """Hostile arguments raise nsel's (or Python's argument) errors, never a Rust panic."""
    values = [float("nan"), float("inf"), -float("inf"), 0.0, -1.0, 1e300, -1e300, 5e-324]
    calls = []
    for x in values:
        calls += [
            lambda x=x: nsel.nonsingular_from_classical([x] * 6),
            lambda x=x: nsel.cartesian_from_classical([x, 0.5, 0.5, x, x, x], mu=x),
            lambda x=x: nsel.cartesian_from_nonsingular([x, 0.1, 0.1, 0.1, 0.1, x], mu=x),
            lambda x=x: nsel.classical_from_cartesian([x, 1.0, 0.0], [0.0, x, 1.0], mu=x),
            lambda x=x: nsel.hill_map([x, 0.1, 0.1, 0.1, 0.1, x], mu=x),
            lambda x=x: nsel.gve_matrix([x, 0.1, 0.1, 0.1, 0.1, 0.0], mu=x),
            lambda x=x: nsel.control_matrix([4.2e7, 0.1, 0.1, 0.1, 0.1, 0.0], x),
            lambda x=x: nsel.hill_state([x, 1.0, 0.0], [0.0, x, 1.0], [1.0, 1.0, 1.0], [1.0, x, 1.0]),
            lambda x=x: nsel.plan([4.2e7, 0.1, 0.1, 0.0, 0.0, 0.0], [x, 0.1, 0.1, 0.0, 0.0], 30.0, 1),
            lambda x=x: nsel.plan([4.2e7, 0.1, 0.1, 0.0, 0.0, 0.0], [4.2e7, 0.1, 0.1, 0.0, 0.0], x, 1),
        ]
    for call in calls:
        try:
            call()
        except nsel.NselError:
            pass
        except BaseException as e:  # a pyo3 PanicException derives from BaseException
            pytest.fail(f"{type(e).__name__}: {e}")
