"""Throughput of dispersed Monte Carlo runs (issue #18): plans per second for 1 and 2 workers on
the local process pool (nsel.batch, client=None), on a Dask LocalCluster, and on the Rust
thread pool of `nsel montecarlo`, for 10^4 one-orbit plans of Example 3 with the dispersions of
examples/montecarlo/example3-one-orbit.toml. A benchmark, not a test: the numbers depend on the
machine and its load.

    .venv/bin/python benches/montecarlo.py [--runs 10000]

Needs the wheel installed (scripts/python-tests.sh does it), dask[distributed], and a release
build of the CLI (cargo build --release -p nsel-cli).
"""

from __future__ import annotations

import argparse
import subprocess
import time
from pathlib import Path

import nsel
import nsel.batch

REPO = Path(__file__).resolve().parents[1]
SCENARIO = REPO / "examples" / "montecarlo" / "example3-one-orbit.toml"


def rate(runs: int, seconds: float) -> str:
    return f"{runs / seconds:9.0f} plans/s ({seconds:6.2f} s)"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10_000)
    args = parser.parse_args()
    runs = args.runs
    scenario = nsel.Scenario.from_file(SCENARIO)
    results: dict[str, float] = {}

    for workers in (1, 2):
        t0 = time.perf_counter()
        nsel.batch.monte_carlo(scenario, runs, workers=workers)
        results[f"local pool, {workers} worker(s)"] = time.perf_counter() - t0

    import distributed

    for workers in (1, 2):
        with distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, dashboard_address=None
        ) as cluster, distributed.Client(cluster) as client:
            nsel.batch.monte_carlo(scenario, 100, client=client)  # warm the workers
            t0 = time.perf_counter()
            nsel.batch.monte_carlo(scenario, runs, client=client)
            results[f"Dask LocalCluster, {workers} worker(s)"] = time.perf_counter() - t0

    cli = REPO / "target" / "release" / "nsel"
    if cli.exists():
        for workers in (1, 2):
            t0 = time.perf_counter()
            subprocess.run(
                [cli, "montecarlo", SCENARIO, "--runs", str(runs), "--workers", str(workers)],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            results[f"nsel montecarlo, {workers} thread(s)"] = time.perf_counter() - t0

    for name, seconds in results.items():
        print(f"{name:<36} {rate(runs, seconds)}")
    for kind in ("local pool", "Dask LocalCluster", "nsel montecarlo"):
        one = next((s for n, s in results.items() if n.startswith(kind) and ", 1 " in n), None)
        two = next((s for n, s in results.items() if n.startswith(kind) and ", 2 " in n), None)
        if one and two:
            print(f"scaling on 2 workers, {kind}: {one / two:.2f}x")


if __name__ == "__main__":
    main()
