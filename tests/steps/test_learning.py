"""The learning step (notebooks 04, 05) on a small synthetic simulator."""

from __future__ import annotations

import json
import shutil
import types

import pandas as pd
import pytest

from pushpath.config import ConfigError, ConfigFamily, load_config
from pushpath.steps import learning

from .conftest import SMOKE


@pytest.mark.slow
def test_run_trains_on_the_configured_simulator_fitted_on_the_data(results):
    """surrogate=thin_plate: refitted from inputs/data (no saved RBFN needed), then trained."""
    from pushpath.density import DatasetError, save_dataset
    from pushpath.surrogate.synthetic import as_dataset, synthetic_frame

    shutil.rmtree(results.input("surrogate"))
    overrides = [*SMOKE, "surrogate=thin_plate"]
    with pytest.raises(DatasetError, match="is missing"):
        learning.run(ConfigFamily(overrides), results, "reinforce")
    save_dataset(as_dataset(synthetic_frame()), results.input("data"), load_config(overrides))
    step = learning.run(ConfigFamily(overrides), results, "reinforce")
    assert step.metrics["n_learners"] == 4 and step.metrics["n_diverged"] == 0
    with pytest.raises(DatasetError, match="stale data"):
        learning.run(ConfigFamily([*overrides, "scene/object=bottle"]), results, "reinforce")


def test_curve_window_is_the_configured_one_capped_at_a_tenth_of_the_budget():
    report = types.SimpleNamespace(curve_window=50)
    window = learning.curve_window
    assert window(types.SimpleNamespace(max_episodes=2000), report) == 50
    assert window(types.SimpleNamespace(max_episodes=200), report) == 20
    assert window(types.SimpleNamespace(max_episodes=5), report) == 1


def test_the_nac_window_is_one_batch_and_follows_m():
    assert load_config(["agent=nac"]).report.curve_window == 25
    assert load_config(["agent=nac", "agent.batch_size=40"]).report.curve_window == 40
    assert load_config(["agent=reinforce"]).report.curve_window == 50  # no batches: 50


def test_sweep_values_start_with_the_table_value():
    reinforce, nac = load_config([]), load_config(["agent=nac"])
    rates = learning.EXTRA_RUNS["reinforce"].sweeps[0].values(reinforce.agent, reinforce.report)
    updates, sizes = (
        sweep.values(nac.agent, nac.report) for sweep in learning.EXTRA_RUNS["nac"].sweeps
    )
    assert rates == [0.005, 0.0005, 5e-05]
    assert updates == ["standard", "scale_free", "literal"]
    assert sizes == [15, 25, 50]


def test_value_keys_as_the_metrics_name_them():
    assert [learning.value_key(v) for v in (0.0005, 15, "literal")] == ["0.0005", "15", "literal"]


@pytest.mark.parametrize("agent", ["reinforce", "nac"])
@pytest.mark.slow
def test_run_writes_every_file_and_the_figures_redraw_from_them(agent, results):
    step = learning.run(ConfigFamily(SMOKE), results, agent)
    report = learning.EXTRA_RUNS[agent]
    root = results.root
    for name in ("diverged", "final"):
        assert (root / "tables" / f"{agent}_{name}.csv").is_file()
    for sweep in report.sweeps:
        table = pd.read_csv(root / "tables" / f"{agent}_{sweep.table}.csv")
        assert (root / "tables" / f"{agent}_{sweep.prefix}_diverged.csv").is_file()
        assert (root / "data" / f"{agent}_{sweep.prefix}_curves.csv").is_file()
        # the table's own value reuses the main run: its row equals the main final table's
        own = getattr(load_config([*SMOKE, f"agent={agent}"]).agent, sweep.field)
        first = table[table[sweep.field] == own]
        assert len(first) == 4  # two conditions x two metrics
        main = step.final.set_index(["condition", "metric"])
        for row in first.itertuples():
            assert row.last_mean == pytest.approx(
                main.loc[(row.condition, row.metric), "last_mean"]
            )
    metrics = json.loads((root / "metrics" / f"{agent}.json").read_text())
    assert metrics == step.metrics
    assert metrics["n_learners"] == 4 and metrics["n_diverged"] == 0
    assert ("visual_fraction_saturated_units" in metrics) == report.diagnostic_metrics
    assert len(step.findings) == 2 * 3  # per condition: return, visual outcome, norms
    figures = learning.figures(results, agent)
    expected = {f"{agent}_learning_curves", f"{agent}_paths"}
    expected |= {f"{agent}_{s.table}" for s in report.sweeps}
    expected |= {f"{agent}_param_norm"} if report.param_norm_figure else set()
    assert set(figures) == expected


@pytest.mark.slow
def test_the_learning_step_trains_on_the_simulator_only(results):
    with pytest.raises(ConfigError, match="drop the task= override"):
        learning.run(ConfigFamily([*SMOKE, "task=lqr"]), results, "reinforce")


@pytest.mark.slow
def test_an_extra_run_in_a_worker_equals_the_same_training_here(results):
    """The sweep's runs train in worker processes: a run's curves are the ones this process
    gives for the same config and learners, bit for bit (one code path, another process)."""
    import dataclasses

    import numpy as np

    from pushpath.agents import Learners
    from pushpath.agents.curves import mean_curves, train_reporting_divergence
    from pushpath.agents.registry import agent_spec
    from pushpath.surrogate import RBFNPushTask, load_simulator
    from pushpath.vocabulary import CONDITIONS

    family = ConfigFamily(SMOKE)
    learning.run(family, results, "reinforce")
    written = pd.read_csv(results.root / "data" / "reinforce_sensitivity_curves.csv")
    cfg = family.variant(agent="reinforce")
    rate = learning.EXTRA_RUNS["reinforce"].sweeps[0].values(cfg.agent, cfg.report)[-1]
    rewards = [family.variant(agent="reinforce", reward=name).reward for name in CONDITIONS]
    task = RBFNPushTask.from_config(
        load_simulator(cfg, results.input("surrogate"), results.input("data")), cfg
    )
    learners = Learners.grid([cfg.seed + i for i in range(cfg.n_seeds)], rewards)
    here, _ = train_reporting_divergence(
        agent_spec("reinforce").train,
        task,
        dataclasses.replace(cfg.agent, learning_rate=rate),
        learners,
    )
    window = learning.curve_window(cfg.agent, cfg.report)
    curves = mean_curves(here.log, window=window, by=["condition"])
    run = written[written.learning_rate == rate].drop(columns="learning_rate")
    assert len(run) == len(curves) > 0
    for column in curves.columns.drop("condition"):
        assert np.array_equal(run[column].to_numpy(), curves[column].to_numpy()), column
