"""Plan.plot(): the command line's two figures, drawn with matplotlib, which is imported lazily
and is an optional extra. The drawing is checked against a stand-in pyplot that records the calls
(matplotlib itself is not a test dependency); with matplotlib installed, the real one is used too."""

from __future__ import annotations

import sys
import types
from typing import Any

import numpy as np
import pytest

import nsel
from _support import short_station


class _Recorder:
    """Records every method call made on it; returns itself (or a 3-tuple for stem)."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, tuple[Any, ...], dict[str, Any]]] = []

    def __getattr__(self, name: str) -> Any:
        def method(*args: Any, **kwargs: Any) -> Any:
            self.calls.append((name, args, kwargs))
            if name == "stem":
                return (_Recorder(), _Recorder(), _Recorder())
            return None

        return method

    def called(self, name: str) -> list[tuple[tuple[Any, ...], dict[str, Any]]]:
        return [(a, k) for n, a, k in self.calls if n == name]


@pytest.fixture
def fake_pyplot(monkeypatch: pytest.MonkeyPatch) -> list[tuple[_Recorder, list[list[_Recorder]]]]:
    figures: list[tuple[_Recorder, list[list[_Recorder]]]] = []

    def subplots(nrows: int, ncols: int, **kwargs: Any) -> tuple[_Recorder, list[list[_Recorder]]]:
        assert kwargs.get("sharex") is True and kwargs.get("squeeze") is False
        fig, axes = _Recorder(), [[_Recorder() for _ in range(ncols)] for _ in range(nrows)]
        figures.append((fig, axes))
        return fig, axes

    matplotlib = types.ModuleType("matplotlib")
    pyplot = types.ModuleType("matplotlib.pyplot")
    pyplot.subplots = subplots  # type: ignore[attr-defined]
    matplotlib.pyplot = pyplot  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "matplotlib", matplotlib)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", pyplot)
    return figures


def test_plot_draws_the_cli_figures(fake_pyplot: list[tuple[_Recorder, list[list[_Recorder]]]]) -> None:
    plan = nsel.Scenario.paper_example(2).plan()
    burns, errors = plan.plot()
    assert len(fake_pyplot) == 2
    (fig_b, axes_b), (fig_e, axes_e) = fake_pyplot
    assert (burns, errors) == (fig_b, fig_e)
    assert fig_b.called("suptitle")[0][0] == ("paper-example-2: burn sequence",)
    assert fig_e.called("suptitle")[0][0] == ("paper-example-2: classical element errors (achieved - target)",)
    # Burns: three stem panels, x = true longitude since the start in deg (30, 60, ..., 1080).
    assert len(axes_b) == 3
    for k, label in enumerate(("dv radial (m/s)", "dv in-track (m/s)", "dv cross-track (m/s)")):
        ax = axes_b[k][0]
        ((x, y), _), = ax.called("stem")
        np.testing.assert_allclose(x, 30.0 * np.arange(1, 37), rtol=1e-12)
        assert np.array_equal(y, plan.dv_rtn[:, k])
        assert ax.called("set_ylabel")[0][0] == (label,)
    assert axes_b[-1][0].called("set_xlabel")[0][0] == ("true longitude since start (deg)",)
    # Errors: five line panels against time in hours; angles in degrees.
    assert len(axes_e) == 5
    t = plan.history_time / 3600.0
    err = plan.history_error
    expected = [err[:, 0], err[:, 1], np.degrees(err[:, 2]), np.degrees(err[:, 3]), np.degrees(err[:, 4])]
    labels = ["a error (m)", "e error", "i error (deg)", "raan error (deg)", "argp error (deg)"]
    for k in range(5):
        ax = axes_e[k][0]
        ((x, y), _), = ax.called("plot")
        assert np.array_equal(x, t) and np.array_equal(y, expected[k])
        assert ax.called("set_ylabel")[0][0] == (labels[k],)
    assert axes_e[-1][0].called("set_xlabel")[0][0] == ("time (h)",)
    # The errors start at initial - target: e went from 0.01 to 0.
    assert err[0, 1] == pytest.approx(0.01, rel=1e-12) and err[0, 0] == pytest.approx(-100.0, abs=1e-6)


def test_plot_without_matplotlib_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    plan = nsel.Scenario.paper_example(1).plan()
    with pytest.raises(ImportError, match=r"nsel\[plot\]"):
        plan.plot()


def test_plot_with_matplotlib() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # type: ignore[import-not-found, unused-ignore]

    burns, errors = nsel.Scenario.paper_example(3).plan().plot()
    assert len(burns.axes) == 3 and len(errors.axes) == 5
    plt.close(burns)
    plt.close(errors)


def test_station_plot_draws_the_cli_figures(fake_pyplot: list[tuple[_Recorder, list[list[_Recorder]]]]) -> None:
    report = short_station()
    figures = report.plot()
    assert len(fake_pyplot) == 4
    assert figures == tuple(fig for fig, _ in fake_pyplot)
    titles = [fig.called("suptitle")[0][0][0] for fig, _ in fake_pyplot]
    assert titles == [
        "short: longitude offset and box",
        "short: latitude and box",
        "short: inclination and eccentricity vectors",
        "short: dv per maneuver",
    ]
    days = report.time / 86400.0
    (_, [[lon]]), (_, [[lat]]), (_, vectors), (_, burns) = fake_pyplot
    for ax, y, half_width in ((lon, report.longitude_offset_deg, 0.05), (lat, report.latitude_deg, 0.05)):
        ((x, yy), _), = ax.called("plot")
        assert np.array_equal(x, days) and np.array_equal(yy, y)
        # The box lines at +- the half-width.
        assert [a[0] for a, _ in ax.called("axhline")] == pytest.approx([-half_width, half_width])
    expected = [
        np.degrees(report.i_vector[:, 0]),
        np.degrees(report.i_vector[:, 1]),
        report.e_vector[:, 0],
        report.e_vector[:, 1],
    ]
    assert len(vectors) == 4
    for row, y in zip(vectors, expected):
        ((x, yy), _), = row[0].called("plot")
        assert np.array_equal(x, days) and np.array_equal(yy, y)
    dv = report.maneuver_dv_rtn
    for row, y in zip(burns, (np.hypot(dv[:, 0], dv[:, 1]), np.abs(dv[:, 2]))):
        ((x, yy), _), = row[0].called("stem")
        assert np.array_equal(x, report.maneuver_time / 86400.0) and np.array_equal(yy, y)
    assert burns[-1][0].called("set_xlabel")[0][0] == ("time (days)",)


def test_station_plot_with_matplotlib() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # type: ignore[import-not-found, unused-ignore]

    figures = short_station().plot()
    assert [len(f.axes) for f in figures] == [1, 1, 4, 2]
    for f in figures:
        plt.close(f)
