"""Side-by-side timing of the first correction orbit of the paper's Example 3.

In ONE process and one run, for N = 72 and N = 360 burns, it times the same SOCP
(min sum ||dv_j|| s.t. B dv = de, Eq 92) solved by

* nsel through Python (``nsel.solve_impulses``, both back ends),
* Clarabel's own Python API, with the problem built by numpy/scipy,
* CVXPY with Clarabel,
* SciPy SLSQP from the paper's initial guess dv_j = (1, 1, 1) m/s (the open analog of fmincon).

Each method gets the same row-equilibrated problem (each row of B divided by its largest entry), as a
careful user would pose it; times include building the problem from B and de. It reports the median
over repeats, the ratio to nsel (structured), the cost and the constraint residual, so that speed is
never bought with a wrong answer.

Run with the project's venv after ``pip install './crates/nsel-py[bench]'``:

    .venv/bin/python benches/compare.py [--repeats 21]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from typing import Callable

import numpy as np
import scipy.sparse as sp

import nsel

DEG = np.pi / 180.0


def first_orbit(spacing_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """B (5 x 3N) and de of Example 3's first orbit."""
    initial = np.array([42164e3, 0.2, 10 * DEG, 0.0, 0.0, 0.0])
    target = np.array([42164.1e3, 0.21, 10.1 * DEG, 0.1 * DEG, 0.1 * DEG, 0.0])
    n0 = nsel.nonsingular_from_classical(initial)
    nt = nsel.nonsingular_from_classical(target)
    b = nsel.control_matrix(n0, spacing_deg * DEG)
    return b, (nt - n0)[:5]


def equilibrate(b: np.ndarray, de: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    d = 1.0 / np.abs(b).max(axis=1)
    return b * d[:, None], de * d


def residual(b: np.ndarray, de: np.ndarray, dv: np.ndarray) -> float:
    """max_i |B dv - de|_i / max_i |de|_i in the equilibrated rows."""
    bs, ds = equilibrate(b, de)
    return float(np.abs(bs @ dv.ravel() - ds).max() / np.abs(ds).max())


def solve_nsel(solver: str) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    def run(b: np.ndarray, de: np.ndarray) -> np.ndarray:
        dv, _cost, _bound = nsel.solve_impulses(b, de, solver=solver)
        return dv

    return run


def solve_clarabel_py(b: np.ndarray, de: np.ndarray) -> np.ndarray:
    import clarabel

    bs, ds = equilibrate(b, de)
    sigma = np.abs(ds).max()
    n = b.shape[1] // 3
    # Variables (t_j, v_j) per burn; rows: 5 equalities, then one SOC (t_j, v_j) per burn.
    cols = np.arange(4 * n).reshape(n, 4)[:, 1:].ravel()
    a_eq = sp.csc_matrix((bs.ravel(order="F"), (np.tile(np.arange(5), 3 * n), np.repeat(cols, 5))), shape=(5, 4 * n))
    a = sp.vstack([a_eq, -sp.identity(4 * n, format="csc")], format="csc")
    q = np.zeros(4 * n)
    q[0::4] = 1.0
    rhs = np.concatenate([ds / sigma, np.zeros(4 * n)])
    cones = [clarabel.ZeroConeT(5)] + [clarabel.SecondOrderConeT(4)] * n
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(sp.csc_matrix((4 * n, 4 * n)), q, a, rhs, cones, settings)
    x = np.asarray(solver.solve().x)
    return x.reshape(n, 4)[:, 1:] * sigma


def solve_cvxpy(b: np.ndarray, de: np.ndarray) -> np.ndarray:
    import cvxpy as cp

    bs, ds = equilibrate(b, de)
    sigma = np.abs(ds).max()
    n = b.shape[1] // 3
    v = cp.Variable((n, 3))
    problem = cp.Problem(cp.Minimize(cp.sum(cp.norm(v, 2, axis=1))), [bs @ cp.reshape(v, (3 * n,), order="C") == ds / sigma])
    problem.solve(solver=cp.CLARABEL)
    return np.asarray(v.value) * sigma


def solve_slsqp(b: np.ndarray, de: np.ndarray) -> np.ndarray:
    from scipy.optimize import minimize

    bs, ds = equilibrate(b, de)
    n = b.shape[1] // 3

    def cost(x: np.ndarray) -> float:
        return float(np.linalg.norm(x.reshape(n, 3), axis=1).sum())

    def grad(x: np.ndarray) -> np.ndarray:  # Eq (93)
        v = x.reshape(n, 3)
        return (v / np.maximum(np.linalg.norm(v, axis=1), 1e-300)[:, None]).ravel()

    res = minimize(
        cost,
        np.ones(3 * n),  # the paper's guess dv_j = (1, 1, 1) m/s
        jac=grad,
        method="SLSQP",
        constraints=[{"type": "eq", "fun": lambda x: bs @ x - ds, "jac": lambda x: bs}],
        options={"maxiter": 500, "ftol": 1e-12},
    )
    return np.asarray(res.x).reshape(n, 3)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    methods: list[tuple[str, Callable[[np.ndarray, np.ndarray], np.ndarray], int]] = [
        ("nsel structured (Python)", solve_nsel("structured"), args.repeats),
        ("nsel clarabel (Python)", solve_nsel("clarabel"), args.repeats),
        ("clarabel-py (numpy)", solve_clarabel_py, args.repeats),
        ("cvxpy + clarabel", solve_cvxpy, max(3, args.repeats // 3)),
        ("scipy SLSQP", solve_slsqp, 3),
    ]
    print(f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}")
    for spacing in (5.0, 1.0):
        b, de = first_orbit(spacing)
        n = b.shape[1] // 3
        print(f"\nExample 3, first orbit, N = {n}")
        print(f"{'method':<28} {'median (ms)':>12} {'x nsel':>8} {'cost (m/s)':>16} {'residual':>10}")
        reference = None
        for name, run, repeats in methods:
            times = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                dv = run(b, de)
                times.append(time.perf_counter() - t0)
            median = statistics.median(times)
            if reference is None:
                reference = median
            total = float(np.linalg.norm(dv, axis=1).sum())
            print(f"{name:<28} {median * 1e3:>12.3f} {median / reference:>8.1f} {total:>16.10f} {residual(b, de, dv):>10.1e}")


if __name__ == "__main__":
    main()
