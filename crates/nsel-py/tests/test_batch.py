"""nsel.batch: the local process pool and a real Dask LocalCluster give the serial results bit for
bit; zero sigmas reproduce the plan; failures are recorded per run; mirrors
crates/nsel-scenario/tests/montecarlo.rs."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

import nsel
import nsel.batch
from nsel.batch import MonteCarloResult, monte_carlo, plan_many

SCENARIOS = Path(__file__).resolve().parents[3] / "examples" / "scenarios"
DISPERSED = SCENARIOS.parent / "montecarlo" / "example3-one-orbit.toml"
RUNS = 2000


def _same(a: MonteCarloResult, b: MonteCarloResult) -> None:
    assert a.total_dv.tobytes() == b.total_dv.tobytes()
    assert a.final_error_nonsingular.tobytes() == b.final_error_nonsingular.tobytes()
    assert np.array_equal(a.converged, b.converged)
    assert list(a.error) == list(b.error)


@pytest.fixture(scope="module")
def serial() -> MonteCarloResult:
    scenario = nsel.Scenario.from_file(DISPERSED)
    total, errors, converged, messages = nsel.monte_carlo_chunk(scenario, 0, RUNS)
    return MonteCarloResult(total, errors, converged, np.array(messages, dtype=np.str_), 42)


def test_local_pool_equals_serial(serial: MonteCarloResult) -> None:
    scenario = nsel.Scenario.from_file(DISPERSED)
    assert scenario.errors_seed == 42
    local = monte_carlo(scenario, RUNS, chunk=77)
    _same(local, serial)
    assert local.total_dv.shape == (RUNS,)
    assert local.final_error_nonsingular.shape == (RUNS, 5)
    assert local.failures == 0
    # Dispersed: every run differs.
    assert np.unique(local.total_dv).size == RUNS
    summary = local.summary()
    assert summary["runs"] == RUNS and summary["failures"] == 0
    assert summary["total_dv"]["sigma"] > 0
    assert summary["final_error_a"]["worst"] >= summary["final_error_a"]["p99"]


def test_dask_local_cluster_equals_serial(serial: MonteCarloResult) -> None:
    distributed = pytest.importorskip("distributed")
    scenario = nsel.Scenario.from_file(DISPERSED)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        on_dask = monte_carlo(scenario, RUNS, client=client)
        plans = plan_many([nsel.Scenario.paper_example(k) for k in (1, 2, 3)], client=client)
    _same(on_dask, serial)
    local = plan_many([nsel.Scenario.paper_example(k) for k in (1, 2, 3)])
    for a, b in zip(plans, local):
        assert isinstance(a, nsel.Plan) and isinstance(b, nsel.Plan)
        assert pickle.dumps(a) == pickle.dumps(b)


def test_zero_sigmas_reproduce_the_plan() -> None:
    scenario = nsel.Scenario.paper_example(3)
    plan = scenario.plan()
    result = monte_carlo(scenario, 3)
    assert np.all(result.total_dv == plan.total_dv)
    expected = np.array(list(plan.final_error_nonsingular.values()))
    assert np.all(result.final_error_nonsingular == expected)


def test_failures_are_counted_not_raised(tmp_path: Path) -> None:
    text = DISPERSED.read_text().replace("[plan]\n", "[plan]\nmin_radius_km = 50000\n")
    path = tmp_path / "bad.toml"
    path.write_text(text)
    result = monte_carlo(nsel.Scenario.from_file(path), 5)
    assert result.failures == 5 and result.summary()["failures"] == 5
    assert "perigee" in result.error[0]
    assert np.all(np.isnan(result.total_dv))
    fleet = plan_many([nsel.Scenario.from_file(path), nsel.Scenario.paper_example(1)])
    assert isinstance(fleet[0], nsel.NselError) and isinstance(fleet[1], nsel.Plan)


def test_arguments_are_checked() -> None:
    scenario = nsel.Scenario.paper_example(1)
    with pytest.raises(ValueError):
        monte_carlo(scenario, -1)
    with pytest.raises(ValueError):
        monte_carlo(scenario, 10, chunk=0)
    with pytest.raises(nsel.InvalidInputError):
        nsel.monte_carlo_chunk(scenario, -1, 3)
    empty = monte_carlo(scenario, 0)
    assert empty.total_dv.shape == (0,) and empty.final_error_nonsingular.shape == (0, 5)


def test_plot_draws_the_histograms() -> None:
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    result = monte_carlo(nsel.Scenario.from_file(DISPERSED), 50)
    figure = result.plot(bins=10)
    assert len(figure.axes) == 6


def test_a_phase_target_adds_the_phase_column(tmp_path: Path) -> None:
    text = (SCENARIOS / "geo-relocation.toml").read_text()
    text = text.replace("dlambda_deg = 10.0", "dlambda_deg = 1.0").replace("revolutions = 10", "revolutions = 3")
    text = text.replace('strategy = "shooting"', 'strategy = "feedback"')
    path = tmp_path / "relocation.toml"
    path.write_text(text + "\n[errors]\ndv_magnitude_sigma = 0.01\nseed = 7\n")
    scenario = nsel.Scenario.from_file(path)
    result = monte_carlo(scenario, 6, chunk=4)
    assert result.final_error_nonsingular.shape == (6, 6) and result.failures == 0
    summary = result.summary()
    assert summary["final_error_lambda"]["worst"] == np.max(np.abs(result.final_error_nonsingular[:, 5]))
    assert 0.0 < summary["final_error_lambda"]["worst"] < 1e-2
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    figure = result.plot(bins=5)
    assert sum(ax.get_visible() for ax in figure.axes) == 7
