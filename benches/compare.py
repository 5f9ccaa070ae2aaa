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

A second table times whole one-orbit PLANS of Example 3 (N = 72, one revolution, exact two-body
execution): ``nsel.plan`` with feedback and with shooting, the same feedback orbit assembled by hand from
clarabel-py and a numpy Kepler coast, and Basilisk's ``spacecraftReconfig``
(a closed-form three-burn relative-orbit controller) planning the same pair of orbits, timed three
ways: the module's own call (Reset + UpdateState, where it schedules its burns), one step of an
existing Basilisk simulation, and a simulation built for the call. Basilisk (``bsk`` on PyPI) is
optional: without it the script says so and skips those rows.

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


def median_time(run: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


EXAMPLE3_INITIAL = [42164e3, 0.2, 10 * DEG, 0.0, 0.0, 0.0]
EXAMPLE3_TARGET = [42164.1e3, 0.21, 10.1 * DEG, 0.1 * DEG, 0.1 * DEG]


def basilisk_planners() -> list[tuple[str, Callable[[], object]]] | str:
    """spacecraftReconfig set up on Example 3's orbits (deputy = initial, chief = target), or why not."""
    try:
        from Basilisk.architecture import messaging
        from Basilisk.fswAlgorithms import spacecraftReconfig
        from Basilisk.utilities import SimulationBaseClass, fswSetupThrusters, macros, orbitalMotion
    except ImportError:
        return "Basilisk not installed (pip install bsk): its rows are skipped"
    mu = nsel.MU_EARTH

    def nav(a: float, e: float, i: float, raan: float, argp: float) -> object:
        oe = orbitalMotion.ClassicElements()
        oe.a, oe.e, oe.i, oe.Omega, oe.omega, oe.f = a, e, i, raan, argp, 0.0
        r, v = orbitalMotion.elem2rv(mu, oe)
        payload = messaging.NavTransMsgPayload()
        payload.r_BN_N, payload.v_BN_N = r, v
        return messaging.NavTransMsg().write(payload)

    module = spacecraftReconfig.spacecraftReconfig()
    module.mu = mu
    module.attControlTime = 0.0
    module.targetClassicOED = [0.0] * 6
    messages = [nav(*EXAMPLE3_TARGET), nav(*EXAMPLE3_INITIAL[:5])]  # kept alive with the module
    module.chiefTransInMsg.subscribeTo(messages[0])
    module.deputyTransInMsg.subscribeTo(messages[1])
    vehicle = messaging.VehicleConfigMsgPayload()
    vehicle.massSC = 3000.0
    messages.append(messaging.VehicleConfigMsg().write(vehicle))
    module.vehicleConfigInMsg.subscribeTo(messages[-1])
    fswSetupThrusters.clearSetup()
    fswSetupThrusters.create([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 22.6)
    messages.append(fswSetupThrusters.writeConfigMessage())
    module.thrustConfigInMsg.subscribeTo(messages[-1])
    module.SelfInit()

    def direct() -> object:  # Reset clears the schedule, so UpdateState plans the three burns again
        module.Reset(0)
        module.UpdateState(0)
        return messages

    step = macros.sec2nano(0.1)
    sim = SimulationBaseClass.SimBaseClass()
    sim.CreateNewProcess("planning").addTask(sim.CreateNewTask("reconfig", step))
    sim.AddModelToTask("reconfig", module)
    sim.InitializeSimulation()
    clock = [0]

    def one_step() -> object:
        module.Reset(0)
        clock[0] += step
        sim.ConfigureStopTime(clock[0])
        sim.ExecuteSimulation()
        return sim

    def fresh_simulation() -> object:
        fresh = SimulationBaseClass.SimBaseClass()
        fresh.CreateNewProcess("planning").addTask(fresh.CreateNewTask("reconfig", step))
        fresh.AddModelToTask("reconfig", module)
        fresh.InitializeSimulation()
        fresh.ConfigureStopTime(step)
        fresh.ExecuteSimulation()
        return fresh

    return [
        ("basilisk reconfig (direct)", direct),
        ("basilisk reconfig (sim step)", one_step),
        ("basilisk reconfig (new sim)", fresh_simulation),
    ]


def kepler_coast(r: np.ndarray, v: np.ndarray, dlambda: float, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """The two-body state after the true longitude advances by ``dlambda`` (> 0): Lagrange's f and g
    coefficients in the true anomaly (Vallado, Algorithm 7 with the change of true anomaly)."""
    rn = np.linalg.norm(r)
    h = np.cross(r, v)
    p = h @ h / mu
    c, s = np.cos(dlambda), np.sin(dlambda)
    rv = r @ v
    r1 = p / (1.0 + (p / rn - 1.0) * c - np.sqrt(p / mu) * rv / rn * s)
    f = 1.0 - r1 / p * (1.0 - c)
    g = r1 * rn * s / np.sqrt(mu * p)
    fdot = np.sqrt(mu / p) * np.tan(dlambda / 2.0) * ((1.0 - c) / p - 1.0 / rn - 1.0 / r1)
    gdot = 1.0 - rn / p * (1.0 - c)
    return f * r + g * v, fdot * r + gdot * v


def true_longitude(r: np.ndarray, v: np.ndarray) -> float:
    """lambda = raan + argument of latitude of the osculating orbit of (r, v), rad."""
    h = np.cross(r, v)
    node = np.array([-h[1], h[0], 0.0])
    node /= np.linalg.norm(node)
    latitude = np.arctan2(r @ np.cross(h / np.linalg.norm(h), node), r @ node)
    return float(np.arctan2(node[1], node[0]) + latitude)


def plan_clarabel_numpy(spacing_deg: float) -> Callable[[], np.ndarray]:
    """The same one-orbit feedback plan by hand: B and de from nsel's conversions and
    ``nsel.control_matrix``, the SOCP by clarabel-py, the burns flown exactly by a numpy Kepler
    coast (to the burns that carry dv only) with dv rotated from the Hill frame. As in nsel, each burn
    is made where the orbit being flown reaches the burn's true longitude (a burn moves the node, so
    lambda jumps with it)."""
    mu = nsel.MU_EARTH

    def run() -> np.ndarray:
        n0 = nsel.nonsingular_from_classical(EXAMPLE3_INITIAL)
        nt = nsel.nonsingular_from_classical(EXAMPLE3_TARGET + [0.0])
        b = nsel.control_matrix(n0, spacing_deg * DEG)
        dv = solve_clarabel_py(b, (nt - n0)[:5])
        r, v = nsel.cartesian_from_classical(EXAMPLE3_INITIAL)
        step = spacing_deg * DEG

        def coast_to(r: np.ndarray, v: np.ndarray, longitude: float) -> tuple[np.ndarray, np.ndarray]:
            ahead = (longitude - true_longitude(r, v)) % (2.0 * np.pi)
            if min(ahead, 2.0 * np.pi - ahead) <= 1e-12:  # there already
                return r, v
            return kepler_coast(r, v, ahead, mu)

        for k, burn in enumerate(dv, start=1):
            if np.linalg.norm(burn) <= 1e-9 * np.abs(dv).max():
                continue
            r, v = coast_to(r, v, n0[5] + k * step)
            radial = r / np.linalg.norm(r)
            normal = np.cross(r, v)
            normal /= np.linalg.norm(normal)
            v = v + burn[0] * radial + burn[1] * np.cross(normal, radial) + burn[2] * normal
        if np.linalg.norm(dv[-1]) <= 1e-9 * np.abs(dv).max():
            r, v = coast_to(r, v, n0[5] + 2.0 * np.pi)
        return np.concatenate([r, v, [np.linalg.norm(dv, axis=1).sum()]])

    return run


def compare_plans(repeats: int) -> None:
    """One-orbit plans of Example 3, N = 72, in this process: nsel against Basilisk."""
    print("\nExample 3, one-orbit PLAN (N = 72, exact execution), through Python")
    print(f"{'method':<30} {'median (us)':>12} {'x nsel fb':>10} {'total dv (m/s)':>16}")
    rows: list[tuple[str, Callable[[], object], int]] = [
        (
            f"nsel.plan {strategy}",
            lambda strategy=strategy: nsel.plan(
                EXAMPLE3_INITIAL, EXAMPLE3_TARGET, burn_spacing_deg=5.0, revolutions=1, strategy=strategy
            ),
            repeats * 10,
        )
        for strategy in ("feedback", "shooting")
    ]
    rows.append(("clarabel-py + numpy execution", plan_clarabel_numpy(5.0), repeats * 10))
    basilisk = basilisk_planners()
    if isinstance(basilisk, str):
        print(f"  ({basilisk})")
    else:
        rows += [(name, run, repeats * (1 if "new sim" in name else 10)) for name, run in basilisk]
    reference = None
    for name, run, count in rows:
        median = median_time(run, count)
        reference = reference or median
        result = run()
        if isinstance(result, nsel.Plan):
            dv = f"{result.total_dv:>16.6f}"
        elif isinstance(result, np.ndarray):
            dv = f"{result[-1]:>16.6f}"
        else:
            dv = f"{'(closed form)':>16}"
        print(f"{name:<30} {median * 1e6:>12.1f} {median / reference:>10.2f} {dv}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument(
        "--only", choices=("solve", "plan", "all"), default="all", help="the SOCP table, the plan table, or both"
    )
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}")
    if args.only != "plan":
        compare_solvers(args.repeats)
    if args.only != "solve":
        compare_plans(args.repeats)


def compare_solvers(repeats: int) -> None:
    """The SOCP of Example 3's first orbit from B, at N = 72 and 360, by every method."""
    methods: list[tuple[str, Callable[[np.ndarray, np.ndarray], np.ndarray], int]] = [
        ("nsel structured (Python)", solve_nsel("structured"), repeats),
        ("nsel clarabel (Python)", solve_nsel("clarabel"), repeats),
        ("clarabel-py (numpy)", solve_clarabel_py, repeats),
        ("cvxpy + clarabel", solve_cvxpy, max(3, repeats // 3)),
        ("scipy SLSQP", solve_slsqp, 3),
    ]
    for spacing in (5.0, 1.0):
        b, de = first_orbit(spacing)
        n = b.shape[1] // 3
        print(f"\nExample 3, first orbit, N = {n}")
        print(f"{'method':<28} {'median (ms)':>12} {'x nsel':>8} {'cost (m/s)':>16} {'residual':>10}")
        reference = None
        for name, run, count in methods:
            median = median_time(lambda: run(b, de), count)
            reference = reference or median
            dv = run(b, de)
            total = float(np.linalg.norm(dv, axis=1).sum())
            print(f"{name:<28} {median * 1e3:>12.3f} {median / reference:>8.1f} {total:>16.10f} {residual(b, de, dv):>10.1e}")


if __name__ == "__main__":
    main()
