"""The comparison step on a small synthetic simulator: the agents and baselines trained and
measured under both criteria, and the tables notebook 06 shows (headline summary,
sensitivity grid, verdict lines)."""

from __future__ import annotations

import io
import pickle

import matplotlib.pyplot as plt
import pandas as pd
import pytest
import torch
from joblib import delayed

from pushpath.config import ConfigError, ConfigFamily
from pushpath.plotting import plot_episodes_before_learned
from pushpath.steps.comparison import (
    PRIMARY,
    comparison_metrics,
    in_label_order,
    label,
    label_order,
    labelled,
    sensitivity_table,
    summary_table,
    train_all,
    verdict_lines,
    with_ceilings,
)

from .conftest import SMOKE

SYNTHETIC = [*SMOKE, "lobe=minor"]  # the synthetic simulator's response is positive yaw


@pytest.fixture(scope="module")
def family():
    return ConfigFamily(SYNTHETIC)


@pytest.fixture(scope="module")
def trained(surrogate, family):
    return train_all(family, surrogate, n_jobs=1, alongside={"beside": delayed(divmod)(7, 2)})


@pytest.mark.slow
def test_every_agent_and_baseline_is_trained_and_measured(trained, family):
    cfg = family.cfg
    seeds = trained.learned.groupby(["criterion", "agent", "condition"]).seed.nunique()
    for criterion in (PRIMARY, "return"):
        for condition in ("visual", "visual_haptic"):
            for agent in ("reinforce", "nac", "cmaes"):
                assert seeds[(criterion, agent, condition)] == cfg.n_seeds
            assert seeds[(criterion, "ppo", condition)] == cfg.ppo.n_seeds
    refs = trained.references[trained.references.agent.isin(["reinforce", "nac"])]
    assert (refs.r_opt > refs.r_init).all()  # the optimum beats every initial policy
    assert set(trained.return_optima) == {"visual", "visual_haptic"}
    # one evaluation schedule for everyone: 0, every, ..., each budget
    every = cfg.metrics.eval_every
    for agent, part in trained.evaluations.groupby("agent"):
        assert sorted(set(part.episode)) == list(range(0, part.episode.max() + 1, every)), agent
    censored = trained.learned[~trained.learned.learned]
    assert (censored.episodes_before_learned == censored.budget).all()
    assert trained.alongside == {"beside": (3, 1)}  # a job run beside the learners


@pytest.mark.slow
def test_the_trained_learners_pickle_for_a_spawned_physics_worker(trained):
    # where workers are spawned (no fork), step 06 sends them Trained pickled
    again = pickle.loads(pickle.dumps(trained))
    pd.testing.assert_frame_equal(again.learned, trained.learned)
    for agent, cell in trained.cells.items():
        assert torch.equal(again.cells[agent].result.params, cell.result.params)


def test_a_job_beside_the_learners_named_as_a_baseline_is_refused(surrogate, family):
    with pytest.raises(ValueError, match=r"named as the baselines' jobs: \['cmaes'\]"):
        train_all(family, surrogate, n_jobs=1, alongside={"cmaes": delayed(divmod)(7, 2)})


@pytest.mark.slow
def test_agent_overrides_reach_the_selected_agent_only(surrogate):
    family = ConfigFamily([*SYNTHETIC, "n_seeds=1", "agent=nac", "agent.max_episodes=10"])
    other = train_all(family, surrogate, n_jobs=1)
    budgets = other.learned.groupby("agent").budget.max().to_dict()
    assert budgets["nac"] == 10 and budgets["reinforce"] == 20


def test_agents_with_different_returns_are_refused(surrogate):
    with pytest.raises(ConfigError, match="agent.gamma differs"):
        train_all(ConfigFamily([*SYNTHETIC, "agent=nac", "agent.gamma=0.9"]), surrogate)


def test_an_unknown_agent_is_a_config_error_not_a_fallback(surrogate, family):
    with pytest.raises(ConfigError, match="known agents are 'reinforce', 'nac'"):
        train_all(family, surrogate, agents=("reinforce", "sarsa"))


@pytest.mark.slow
def test_sensitivity_covers_both_criteria(trained, family):
    table = sensitivity_table(trained, [0.8, 0.9], [5], family.cfg)
    assert set(table.criterion) == {PRIMARY, "return"}
    assert table[table.criterion == PRIMARY].window.isna().all()
    assert set(table[table.criterion == "return"].window) == {5}
    assert set(table.threshold) == {0.8, 0.9}
    assert table.verdict.str.match("supported|not reproduced|inconclusive|not testable").all()


def learned_rows(episodes: dict) -> pd.DataFrame:
    """Rows as episodes_before_learned gives them: (agent, condition) -> episodes per seed;
    a run at the budget of 10 is censored."""
    rows = []
    for (agent, condition), values in episodes.items():
        for seed, value in enumerate(values):
            rows.append(
                {
                    "agent": agent,
                    "condition": condition,
                    "seed": seed,
                    "episodes_before_learned": value,
                    "learned": value < 10,
                    "budget": 10,
                    "final_outcome": value / 10,
                    "auc_outcome": value / 20,
                    "criterion": PRIMARY,
                }
            )
    return labelled(pd.DataFrame(rows))


def test_summary_table_is_the_headline_table():
    learned = learned_rows({("nac", "visual"): [2, 4, 10], ("reinforce", "visual"): [10, 10, 6]})
    summary = summary_table(learned)
    assert summary.label.tolist() == ["REINFORCE visual", "NAC visual"]  # the display order
    summary = summary.set_index(["agent", "condition"])
    assert list(summary.columns) == [
        *["criterion", "label", "seeds", "learned", "median", "budget"],
        *["final_outcome", "auc_outcome"],
    ]
    nac = summary.loc[("nac", "visual")]
    assert nac[["seeds", "learned", "median", "budget"]].tolist() == [3, 2 / 3, 4.0, 10]
    assert nac.final_outcome == 0.4 and nac.auc_outcome == 0.2


def test_a_return_criterion_below_its_ceiling_is_marked_unattainable():
    learned = pd.concat(
        [
            learned_rows({("nac", "visual"): [2, 4], ("reinforce", "visual"): [10, 6]}),
            learned_rows({("nac", "visual"): [3, 5], ("reinforce", "visual"): [10, 10]}).assign(
                criterion="return"
            ),
        ]
    )
    references = pd.DataFrame(
        {
            "agent": ["nac", "nac", "reinforce", "reinforce"],
            "condition": "visual",
            "seed": [0, 1, 0, 1],
            "attainable": [0.96, 0.94, 0.80, 0.76],
        }
    )
    table = with_ceilings(summary_table(learned), references, 0.9)
    table = table.set_index(["criterion", "agent"])
    assert table.loc[("return", "nac"), "ceiling"] == pytest.approx(0.95)
    assert table.loc[("return", "reinforce"), "ceiling"] == pytest.approx(0.78)
    assert table.unattainable.sum() == 1 and table.loc[("return", "reinforce"), "unattainable"]
    assert table.loc[PRIMARY].ceiling.isna().all()


def test_labels_and_their_order():
    assert label("nac", "visual_haptic") == "NAC visual-haptic"
    assert label("ppo", "visual") == "PPO visual" and label("cmaes", "visual") == "CMA-ES visual"
    names = ["CMA-ES visual", "PPO visual", "NAC visual", "REINFORCE visual-haptic"]
    assert label_order(names) == [
        "REINFORCE visual-haptic",
        "NAC visual",
        "PPO visual",
        "CMA-ES visual",
    ]
    table = pd.DataFrame({"label": names, "i": range(4)})
    assert in_label_order(table).i.tolist() == [3, 2, 1, 0]


@pytest.mark.slow
def test_verdict_lines_and_metrics(trained):
    tests = pd.DataFrame(
        {
            "criterion": ["return", PRIMARY],
            "claim": ["c", "c"],
            "stratum": ["agent=nac", "agent=nac"],
            "verdict": ["y", "supported (x)"],
        }
    )
    transferred = pd.DataFrame(
        {"agent": ["nac", "nac", "reinforce"], "achieved_minus_continuous": [0.5, 1.5, -0.25]}
    )
    summary = pd.DataFrame(
        {
            "criterion": [PRIMARY, "return", "return"],
            "label": ["NAC visual", "NAC visual", "REINFORCE visual"],
            "learned": [1.0, 0.9, 0.13],
            "ceiling": [float("nan"), 0.95, 0.78],
            "unattainable": [False, False, True],
        }
    )
    assert verdict_lines(tests, transferred, summary, 0.9) == [
        f"criterion {PRIMARY}:",
        "  c [agent=nac]: supported (x)",
        "criterion return:",
        "  c [agent=nac]: y",
        "  unattainable for REINFORCE visual: its ceiling 0.78 is below the threshold 0.9, "
        "so its 13% learned are noise crossings",
        "learned paths vs the best continuous straight push in pybullet (deg): "
        "nac +1.00, reinforce -0.25",
    ]
    summary = summary_table(learned_rows({("nac", "visual"): [2, 4]}))
    optima = pd.DataFrame({"condition": ["visual"], "nominal_return": [3.5]})
    values = comparison_metrics(summary, optima, {"x": 1.0}, trained)
    assert values[PRIMARY] == {
        "median_episodes": {"nac/visual": 3.0},
        "fraction_learned": {"nac/visual": 1.0},
    }
    assert values["optimum_nominal_return"] == {"visual": 3.5} and values["transfer"] == {"x": 1.0}
    assert values["optimum_visual_outcome_deg"] == trained.visual_optimum.visual_outcome


def test_the_episodes_figure_is_byte_reproducible_from_its_file(tmp_path):
    learned = learned_rows({("nac", "visual"): [2, 4, 10, 3], ("ppo", "visual"): [10, 10, 6]})
    learned = labelled(learned)
    path = tmp_path / "learned.csv"
    learned.to_csv(path, index=False)

    def png() -> bytes:
        fig = plot_episodes_before_learned(
            pd.read_csv(path), (250.0, 400.0), label_order(learned.label)
        )
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", metadata={"Software": None})
        plt.close(fig)
        return buffer.getvalue()

    assert png() == png()


@pytest.mark.slow
@pytest.mark.parametrize("agent", ["reinforce", "nac"])
def test_step_06_loads_the_learners_steps_04_and_05_trained(agent, results, monkeypatch, tmp_path):
    """Notebook 06's cell of an agent (``train_all``, as the step trains) is the learners its
    own notebook trained, loaded from the training cache (no new entry), with the log that
    notebook wrote; and the pipeline runs step 06 after 04 and 05."""
    from pushpath.agents import kept as kept_module
    from pushpath.pipeline.steps import STEPS
    from pushpath.steps import learning
    from pushpath.surrogate import load_simulator

    kept = tmp_path / "cache" / "training"
    monkeypatch.setenv("PUSHPATH_CACHE", str(tmp_path / "cache"))
    family = ConfigFamily(SYNTHETIC)
    learning.run(family, results, agent)
    entries = sorted(kept.iterdir())
    assert [entry.name.split("-")[0] for entry in entries] == [agent]
    simulator = load_simulator(family.cfg, results.input("surrogate"), results.input("data"))

    def trained_again(*args, **kwargs):
        raise AssertionError("step 06 trained the learners again")

    monkeypatch.setattr(kept_module, "train_reporting_divergence", trained_again)
    cell = train_all(family, simulator, agents=[agent], n_jobs=1).cells[agent]
    assert sorted(kept.iterdir()) == entries
    written = pd.read_csv(results.root / "data" / f"{agent}_log.csv.gz")
    assert len(written) == len(cell.result.log) > 0
    for column in ("return", "visual_outcome", "param_norm"):
        assert (written[column].to_numpy() == cell.result.log[column].to_numpy()).all(), column
    assert not cell.evaluations.empty  # kept with step 06's evaluation snapshots
    assert {s.number: s.after for s in STEPS}["06"] == ("04", "05")
