"""Batches of plans and dispersed Monte Carlo runs, on a local process pool or on Dask.

``client=None`` runs on a local process pool with one process per core. A
``dask.distributed.Client`` runs the same chunks on its cluster (``pip install 'nsel[dask]'``).
Run k of a Monte Carlo with seed s is computed from counter-based random streams keyed by
(s, k) in Rust, so the results are the same, bit for bit and in run order, whoever computes them.
Scenarios and plans cross process boundaries as their compact pickles; chunks come back as numpy
arrays.

>>> import nsel, nsel.batch
>>> result = nsel.batch.monte_carlo(nsel.Scenario.from_file("mc.toml"), 1000)  # doctest: +SKIP
>>> result.summary()["total_dv"]["mean"]  # doctest: +SKIP
"""

from __future__ import annotations

import importlib
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from nsel._nsel import NselError, Plan, Scenario, monte_carlo_chunk

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence

    from matplotlib.figure import Figure

__all__ = ["MonteCarloResult", "monte_carlo", "plan_many"]

#: Names of the final nonsingular errors, with units.
ERROR_NAMES = ("a (m)", "xi", "eta", "zeta", "psi", "lambda (rad)")

_Chunk = tuple[
    npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.bool_], list[str]
]


def _statistics(values: npt.NDArray[np.float64]) -> dict[str, float]:
    """Mean and sigma (ddof 0) of ``values``, 99th percentile and largest of ``|values|``."""
    if values.size == 0:
        nan = float("nan")
        return {"mean": nan, "sigma": nan, "p99": nan, "worst": nan}
    magnitude = np.abs(values)
    return {
        "mean": float(np.mean(values)),
        "sigma": float(np.std(values)),
        "p99": float(np.percentile(magnitude, 99.0)),
        "worst": float(np.max(magnitude)),
    }


@dataclass(frozen=True)
class MonteCarloResult:
    """Per-run results of a dispersed Monte Carlo, in run order.

    A failed run (infeasible, shooting not converged, ...) has its message in ``error``, NaN in
    ``total_dv`` and ``final_error_nonsingular``, and ``converged`` False.
    """

    #: Total commanded velocity change of each run, (runs,) [m/s].
    total_dv: npt.NDArray[np.float64]
    #: Final errors achieved - target (a [m], xi, eta, zeta, psi), (runs, 5); with a phase
    #: target also the mean longitude [rad] at the end of the horizon, (runs, 6).
    final_error_nonsingular: npt.NDArray[np.float64]
    #: Whether each run ended within the scenario's tolerance, (runs,).
    converged: npt.NDArray[np.bool_]
    #: Each run's error message, empty where it succeeded, (runs,).
    error: npt.NDArray[np.str_]
    #: The seed of the runs.
    seed: int

    @property
    def runs(self) -> int:
        """Number of runs."""
        return int(self.total_dv.shape[0])

    @property
    def failures(self) -> int:
        """Number of failed runs."""
        return int(np.count_nonzero(self.error != ""))

    def summary(self) -> dict[str, Any]:
        """Mean, sigma, 99th percentile of |x| and worst |x| of the total dv and of each final
        error, over the runs that succeeded; with the counts of runs, failures and converged
        runs. The same numbers as ``nsel montecarlo --format json``."""
        ok = self.error == ""
        out: dict[str, Any] = {
            "runs": self.runs,
            "failures": self.failures,
            "converged": int(np.count_nonzero(self.converged)),
            "total_dv": _statistics(self.total_dv[ok]),
        }
        for k, name in enumerate(ERROR_NAMES[: self.final_error_nonsingular.shape[1]]):
            key = "final_error_" + name.split(" ")[0]
            out[key] = _statistics(self.final_error_nonsingular[ok, k])
        return out

    def plot(self, bins: int = 50) -> Figure:
        """Histograms of the total dv and of each final error (needs matplotlib)."""
        import matplotlib.pyplot as plt

        ok = self.error == ""
        columns = self.final_error_nonsingular.shape[1]
        figure, axes = plt.subplots(2, 3 if columns == 5 else 4, figsize=(12, 6.5), layout="constrained")
        panels = [("total dv (m/s)", self.total_dv[ok])] + [
            (f"final error {name}", self.final_error_nonsingular[ok, k])
            for k, name in enumerate(ERROR_NAMES[:columns])
        ]
        for ax, (title, values) in zip(axes.flat, panels):
            ax.hist(values, bins=bins, color="tab:blue")
            ax.set_xlabel(title)
            ax.set_ylabel("runs")
        for ax in axes.flat[len(panels) :]:
            ax.set_visible(False)
        figure.suptitle(f"Monte Carlo: {self.runs} runs, {self.failures} failed, seed {self.seed}")
        return figure


def _chunk(scenario: Scenario, seed: int, start: int, count: int) -> _Chunk:
    """One chunk of runs (a picklable top-level function for process pools and Dask)."""
    return monte_carlo_chunk(scenario, start, count, seed)


def _plan_one(scenario: Scenario) -> Plan | NselError:
    """A scenario's plan, or the NselError that planning it raised."""
    try:
        return scenario.plan()
    except NselError as e:
        return e


def _require_dask() -> Any:
    try:
        import distributed
    except ImportError as e:
        raise ImportError(
            "a Dask client needs dask.distributed: pip install 'nsel[dask]' "
            "(or pass client=None for the local process pool)"
        ) from e
    return distributed


def _workers() -> int:
    return os.cpu_count() or 1


def _progress(iterable: Iterable[Any], total: int, enabled: bool) -> Iterable[Any]:
    if not enabled:
        return iterable
    try:
        tqdm = importlib.import_module("tqdm").tqdm
    except ImportError:
        return iterable
    bar: Iterable[Any] = tqdm(iterable, total=total, unit="chunk")
    return bar


def plan_many(scenarios: Sequence[Scenario], client: Any = None) -> list[Plan | NselError]:
    """Plans many scenarios (a fleet), in order.

    Parameters
    ----------
    scenarios : sequence of Scenario
    client : dask.distributed.Client or None, optional
        None for a local process pool with one process per core.

    Returns
    -------
    list
        One Plan per scenario, or the NselError (InfeasibleError, ShootingError, ...) that
        planning it raised: one failure does not lose the others.
    """
    if client is not None:
        _require_dask()
        futures = client.map(_plan_one, list(scenarios), pure=False)
        result: list[Plan | NselError] = client.gather(futures)
        return result
    with ProcessPoolExecutor(max_workers=_workers()) as pool:
        return list(pool.map(_plan_one, scenarios))


def monte_carlo(
    scenario: Scenario,
    runs: int,
    client: Any = None,
    chunk: int | None = None,
    progress: bool = False,
    seed: int | None = None,
    workers: int | None = None,
) -> MonteCarloResult:
    """A dispersed Monte Carlo of ``scenario``, with the dispersions of its ``[errors]`` table.

    Parameters
    ----------
    scenario : Scenario
    runs : int
        Number of runs (>= 0).
    client : dask.distributed.Client or None, optional
        None for a local process pool with one process per core.
    chunk : int or None, optional
        Runs per task (default: about 8 tasks per worker, at least 1 run).
    progress : bool, optional
        Show progress: a tqdm bar if tqdm is installed (local pool), ``distributed.progress``
        on Dask.
    seed : int or None, optional
        Override the scenario's ``[errors] seed``.
    workers : int or None, optional
        Processes of the local pool (default: one per core; ignored with a client).

    Returns
    -------
    MonteCarloResult
        Identical, bit for bit, for any client and chunk.

    Raises
    ------
    ValueError
        runs < 0 or chunk < 1.
    ImportError
        A client without dask.distributed installed.
    """
    if runs < 0:
        raise ValueError(f"runs must be >= 0, got {runs}")
    if chunk is not None and chunk < 1:
        raise ValueError(f"chunk must be >= 1, got {chunk}")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if seed is None:
        seed = scenario.errors_seed
    dask = _require_dask() if client is not None else None
    if client is None:
        workers = workers or _workers()
    else:
        workers = max(1, len(client.scheduler_info()["workers"]))
    size = chunk or max(1, -(-runs // (8 * workers)))
    starts = list(range(0, runs, size))
    counts = [min(size, runs - s) for s in starts]
    chunks: list[_Chunk]
    if dask is not None:
        shared = client.scatter(scenario, broadcast=True)
        futures = client.map(_chunk, [shared] * len(starts), [seed] * len(starts), starts, counts)
        if progress:
            dask.progress(futures)
        chunks = client.gather(futures)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            mapped = pool.map(_chunk, [scenario] * len(starts), [seed] * len(starts), starts, counts)
            chunks = list(_progress(mapped, len(starts), progress))
    if not chunks:
        chunks = [_chunk(scenario, seed, 0, 0)]
    return MonteCarloResult(
        total_dv=np.concatenate([c[0] for c in chunks]),
        final_error_nonsingular=np.concatenate([c[1] for c in chunks]),
        converged=np.concatenate([c[2] for c in chunks]),
        error=np.array([e for c in chunks for e in c[3]], dtype=np.str_),
        seed=seed,
    )
