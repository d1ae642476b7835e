"""The comparison step on a small synthetic simulator: training, references, PPO jobs, and
the tables notebook 06 shows (headline summary, sensitivity grid, verdict lines)."""

from __future__ import annotations

import io

import matplotlib.pyplot as plt
import pandas as pd
import pytest

from pushpath.config import ConfigError, ConfigFamily
from pushpath.metrics.learned import episodes_before_learned
from pushpath.metrics.stats import CLAIMS
from pushpath.plotting import plot_episodes_before_learned
from pushpath.steps.comparison import (
    comparison_metrics,
    condition_rewards,
    label,
    label_order,
    labelled,
    run_ppo,
    sensitivity_table,
    summary_table,
    train_agents,
    verdict_lines,
)

from .conftest import SMOKE


@pytest.fixture(scope="module")
def comparison(surrogate, smoke_family):
    return train_agents(smoke_family, surrogate)


def test_every_agent_and_condition_is_trained_and_referenced(comparison, smoke_family):
    cfg = smoke_family.cfg
    keys = comparison.log.groupby(["agent", "condition"]).seed.nunique()
    assert keys.to_dict() == {
        (a, c): cfg.n_seeds for a in ("nac", "reinforce") for c in ("visual", "visual_haptic")
    }
    assert len(comparison.log) == 4 * cfg.n_seeds * cfg.agent.max_episodes
    refs = comparison.references
    assert len(refs) == 4 * cfg.n_seeds
    assert (refs.r_opt > refs.r_init).all()  # the optimum beats every initial policy
    assert set(comparison.optima) == {"visual", "visual_haptic"}


def test_learned_table_has_one_row_per_learner(comparison):
    table = episodes_before_learned(comparison.log, comparison.references, 0.9, 5)
    assert len(table) == len(comparison.references)
    censored = table[~table.learned]
    assert (censored.episodes_before_learned == censored.budget).all()


def test_agent_overrides_reach_the_selected_agent_only(surrogate):
    family = ConfigFamily([*SMOKE, "n_seeds=1", "agent=nac", "agent.max_episodes=10"])
    other = train_agents(family, surrogate)
    assert other.log.groupby("agent").episode.max().to_dict() == {"nac": 10, "reinforce": 20}
    assert other.log.groupby("agent").seed.nunique().to_dict() == {"nac": 1, "reinforce": 1}


def test_ppo_jobs_give_the_same_numbers_in_any_number_of_processes(
    surrogate, comparison, smoke_family
):
    one, refs_one = run_ppo(smoke_family, surrogate, comparison.optima, n_jobs=1)
    two, refs_two = run_ppo(smoke_family, surrogate, comparison.optima, n_jobs=2)
    pd.testing.assert_frame_equal(one, two)
    pd.testing.assert_frame_equal(refs_one, refs_two)
    assert set(one.condition) == {"visual", "visual_haptic"} and set(one.agent) == {"ppo"}
    assert refs_one.r_opt.notna().all()


def test_reward_field_overrides_reach_both_conditions():
    rewards = condition_rewards(ConfigFamily(["reward=visual_haptic", "reward.end_factor=5"]))
    assert {r.name: r.end_factor for r in rewards.values()} == {"visual": 5.0, "visual_haptic": 5.0}
    assert rewards["visual_haptic"].k == [1.0, 0.01]


def test_agents_with_different_returns_are_refused(surrogate):
    with pytest.raises(ConfigError, match="agent.gamma differs"):
        train_agents(ConfigFamily([*SMOKE, "agent=nac", "agent.gamma=0.9"]), surrogate)


def test_an_unknown_agent_is_a_config_error_not_a_fallback(surrogate, smoke_family):
    with pytest.raises(ConfigError, match="known agents are 'reinforce', 'nac'"):
        train_agents(smoke_family, surrogate, agents=("reinforce", "sarsa"))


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
                    "final_normalised": value / 10,
                }
            )
    return pd.DataFrame(rows)


def test_summary_table_is_the_headline_table():
    learned = learned_rows({("nac", "visual"): [2, 4, 10], ("reinforce", "visual"): [10, 10, 6]})
    summary = summary_table(learned).set_index(["agent", "condition"])
    assert list(summary.columns) == ["seeds", "learned", "median", "budget", "final_normalised"]
    assert summary.loc[("nac", "visual")].tolist() == [3, pytest.approx(2 / 3), 4.0, 10, 0.4]
    assert summary.loc[("reinforce", "visual")].tolist() == [3, pytest.approx(1 / 3), 10, 10, 1.0]


def test_sensitivity_table_gives_each_grid_point_its_verdict_label():
    # two learners per group; normalised returns that reach 0.9 fast (nac) or late (reinforce)
    log, refs = [], []
    for agent, curve in {"nac": [0, 1, 1, 1, 1, 1], "reinforce": [0, 0, 0, 0, 1, 1]}.items():
        for condition in ("visual", "visual_haptic"):
            for seed in range(6):
                refs.append({"agent": agent, "condition": condition, "seed": seed})
                refs[-1].update(r_init=0.0, r_opt=1.0)
                for e, value in enumerate(curve, start=1):
                    log.append(
                        {"agent": agent, "condition": condition, "seed": seed, "episode": e}
                        | {"return": value, "visual_outcome": value}
                    )
    table = sensitivity_table(
        pd.DataFrame(log), pd.DataFrame(refs), [0.9, 0.95], [1, 2], claims=CLAIMS[:1]
    )
    assert len(table) == 2 * 2 * 2  # grid points x two strata (conditions are not pooled)
    assert list(table.columns) == [
        "threshold",
        "window",
        "claim",
        "stratum",
        "verdict",
        "median_a",
        "median_b",
    ]
    window_1 = table[table.window == 1]
    assert set(window_1.median_a) == {2.0} and set(window_1.median_b) == {5.0}
    assert set(table.verdict) == {"supported"}  # log-rank p ~ 1e-3, Holm over the 2 strata


def test_labels_and_their_order():
    assert label("nac", "visual_haptic") == "NAC visual-haptic"
    assert label("ppo", "visual") == "PPO visual"
    assert label_order(["PPO visual", "NAC visual", "REINFORCE visual-haptic"]) == [
        "REINFORCE visual-haptic",
        "NAC visual",
        "PPO visual",
    ]


def test_verdict_lines_and_metrics():
    tests = pd.DataFrame(
        {"claim": ["c", "c"], "stratum": ["agent=nac", "all"], "verdict": ["supported (x)", "y"]}
    )
    transferred = pd.DataFrame(
        {"agent": ["nac", "nac", "reinforce"], "achieved_minus_straight": [0.5, 1.5, -0.25]}
        | {"achieved_r_stepV": [1.0, 2.0, 0.5]}
    )
    assert verdict_lines(tests, transferred) == [
        "c:",
        "  agent=nac: supported (x)",
        "  all: y",
        "learned paths vs the best straight push in pybullet (deg): nac +1.00, reinforce -0.25",
    ]
    summary = summary_table(learned_rows({("nac", "visual"): [2, 4]}))
    optima = pd.DataFrame({"condition": ["visual"], "nominal_return": [3.5]})
    assert comparison_metrics(summary, optima, transferred) == {
        "median_episodes": {"nac/visual": 3.0},
        "fraction_learned": {"nac/visual": 1.0},
        "optimum_nominal_return": {"visual": 3.5},
        "transfer_achieved_r_stepV": {"nac": 1.5, "reinforce": 0.5},
    }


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
