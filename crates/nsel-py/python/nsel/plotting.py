"""The figures of ``Plan.plot()``, drawn with matplotlib (the optional ``plot`` extra).

They are the command line's ``nsel plan --plot DIR`` figures (``burns.svg``, ``errors.svg``): the
burn sequence per axis against true longitude since the start, as stems, and the classical element
errors (achieved - target) against time.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from nsel._nsel import Plan

__all__ = ["plot_plan"]

#: The command line's panel colours.
COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e")


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt  # type: ignore[import-not-found, unused-ignore]
    except ImportError as exc:
        raise ImportError(
            "Plan.plot() needs matplotlib, which is the optional 'plot' extra of nsel: "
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
