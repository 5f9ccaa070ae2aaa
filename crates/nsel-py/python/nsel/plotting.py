"""The figures of ``Plan.plot()`` and ``StationKeepingReport.plot()``, drawn with matplotlib (the
optional ``plot`` extra).

``Plan.plot()`` draws the command line's ``nsel plan --plot DIR`` figures (``burns.svg``,
``errors.svg``): the burn sequence per axis against true longitude since the start, as stems, and
the classical element errors (achieved - target) against time.

``StationKeepingReport.plot()`` draws those of ``nsel station-keep --plot DIR`` (``longitude.svg``,
``latitude.svg``, ``vectors.svg``, ``maneuvers.svg``): the longitude offset and the latitude
against time with the box lines, the inclination and eccentricity vectors' components against
time, and the dv of each maneuver, east-west and north-south, as stems.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from nsel._nsel import Plan, StationKeepingReport

__all__ = ["plot_plan", "plot_station_keeping"]

#: The command line's panel colours.
COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e")


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt  # type: ignore[import-not-found, unused-ignore]
    except ImportError as exc:
        raise ImportError(
            "plot() needs matplotlib, which is the optional 'plot' extra of nsel: "
            "pip install 'nsel[plot]' (or pip install matplotlib)"
        ) from exc
    return plt


def plot_plan(plan: Plan) -> tuple[Any, Any]:
    """Draws the burn sequence and the element errors of ``plan``.

    Returns the two matplotlib figures ``(burns, errors)``; raises ImportError, naming the
    ``plot`` extra, if matplotlib is not installed.
    """
    plt = _pyplot()
    scenario = plan.scenario
    name = scenario.name if scenario.name is not None else "scenario"

    # Burns: x is the true longitude since the start of the plan, which is one spacing before the
    # first burn (Eq 95), in degrees.
    longitude = plan.burn_longitude
    start = longitude[0] - np.radians(scenario.burn_spacing_deg) if longitude.size else 0.0
    x = np.degrees(longitude - start)
    dv = plan.dv_rtn
    burns, axes = plt.subplots(3, 1, sharex=True, figsize=(9.0, 7.0), squeeze=False)
    for k, label in enumerate(("dv radial", "dv in-track", "dv cross-track")):
        ax = axes[k][0]
        if x.size:
            markers, stems, base = ax.stem(x, dv[:, k], basefmt="k-")
            markers.set_color(COLORS[k])
            stems.set_color(COLORS[k])
        ax.set_ylabel(f"{label} (m/s)")
        ax.grid(True, alpha=0.3)
    axes[-1][0].set_xlabel("true longitude since start (deg)")
    burns.suptitle(f"{name}: burn sequence")

    # Errors: achieved - target along the trajectory, angles in degrees, time in hours.
    t = plan.history_time / 3600.0
    err = plan.history_error
    series = [
        ("a error (m)", err[:, 0]),
        ("e error", err[:, 1]),
        ("i error (deg)", np.degrees(err[:, 2])),
        ("raan error (deg)", np.degrees(err[:, 3])),
        ("argp error (deg)", np.degrees(err[:, 4])),
    ]
    phase = plan.history_phase_error
    if phase is not None:
        # With a phase target: the mean-longitude error against the virtual target.
        series.append(("lambda error (deg)", np.degrees(phase)))
    errors, axes = plt.subplots(len(series), 1, sharex=True, figsize=(9.0, 10.0), squeeze=False)
    for k, (label, y) in enumerate(series):
        ax = axes[k][0]
        ax.plot(t, y, color=COLORS[k % len(COLORS)])
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1][0].set_xlabel("time (h)")
    errors.suptitle(f"{name}: classical element errors (achieved - target)")
    return burns, errors


def _panels(plt: Any, title: str, x_label: str, panels: list[tuple[str, Any, Any, bool]]) -> Any:
    """One figure of stacked panels sharing x: each ``(y label, x, y, stems)``."""
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(9.0, 2.4 * len(panels) + 1.0), squeeze=False)
    for k, (label, x, y, stems) in enumerate(panels):
        ax = axes[k][0]
        color = COLORS[k % len(COLORS)]
        if stems:
            if x.size:
                markers, lines, _ = ax.stem(x, y, basefmt="k-")
                markers.set_color(color)
                lines.set_color(color)
        else:
            ax.plot(x, y, color=color)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1][0].set_xlabel(x_label)
    fig.suptitle(title)
    return fig, axes


def plot_station_keeping(report: StationKeepingReport) -> tuple[Any, Any, Any, Any]:
    """Draws a station-keeping campaign.

    Returns the four matplotlib figures ``(longitude, latitude, vectors, maneuvers)``: the
    longitude offset and the latitude against time in days with the box lines (dashed, at the
    box half-widths), the inclination vector's and the eccentricity vector's x and y components
    against time, and the east-west and north-south dv of each maneuver as stems. Raises
    ImportError, naming the ``plot`` extra, if matplotlib is not installed.
    """
    plt = _pyplot()
    name = report.name if report.name is not None else "scenario"
    days = report.time / 86400.0
    x_label = "time (days)"
    boxed = []
    for title, label, y, half_width in (
        ("longitude offset", "longitude - slot (deg)", report.longitude_offset_deg, report.longitude_box_deg),
        ("latitude", "latitude (deg)", report.latitude_deg, report.latitude_box_deg),
    ):
        fig, axes = _panels(plt, f"{name}: {title} and box", x_label, [(label, days, y, False)])
        for side in (-half_width, half_width):
            axes[0][0].axhline(side, color="k", linestyle="--", linewidth=1.0)
        boxed.append(fig)
    i_vec, e_vec = report.i_vector, report.e_vector
    vectors, _ = _panels(
        plt,
        f"{name}: inclination and eccentricity vectors",
        x_label,
        [
            ("i_x (deg)", days, np.degrees(i_vec[:, 0]), False),
            ("i_y (deg)", days, np.degrees(i_vec[:, 1]), False),
            ("e_x", days, e_vec[:, 0], False),
            ("e_y", days, e_vec[:, 1], False),
        ],
    )
    dv = report.maneuver_dv_rtn
    burn_days = report.maneuver_time / 86400.0
    maneuvers, _ = _panels(
        plt,
        f"{name}: dv per maneuver",
        x_label,
        [
            ("dv east-west (m/s)", burn_days, np.hypot(dv[:, 0], dv[:, 1]), True),
            ("dv north-south (m/s)", burn_days, np.abs(dv[:, 2]), True),
        ],
    )
    return boxed[0], boxed[1], vectors, maneuvers
