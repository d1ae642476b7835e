"""The CMA-ES baseline: exact budget, tidy log, evaluation schedule, independence, the box."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest
import torch

from pushpath.agents import LOG_COLUMNS
from pushpath.baselines import train_cmaes
from pushpath.baselines.blackbox import make_strategy, sequence_actions
from pushpath.config import ConfigError, load_config
from pushpath.metrics import open_loop_rollout
from pushpath.tasks import StudyReturn

GAMMA = 0.8
BUDGET = 30  # two generations of cma's 13 and a partial third of 4
EVAL_EVERY = 5
POPSIZE = 13  # cma's default 4 + floor(3 ln 24) for the 24 numbers of H = 12, A = 2
NUMERIC = ["episode", "update", "return", "visual_outcome", "haptic_outcome", "haptic_term"]
NUMERIC += ["param_norm", "mean_action_0", "mean_action_1"]


@pytest.fixture(scope="module")
def smoke():
    cfg = load_config(["profile=smoke"])
    metrics = dataclasses.replace(cfg.metrics, eval_every=EVAL_EVERY)
    return dataclasses.replace(cfg, metrics=metrics)


@pytest.fixture(scope="module")
def rewards():
    # visual first: learner i of seeds [0, 1] is (visual, i), then (visual_haptic, i)
    return {name: load_config([f"reward={name}"]).reward for name in ("visual", "visual_haptic")}


def train(task, rewards, smoke, seeds=(0, 1), **blackbox):
    cfg = dataclasses.replace(smoke.blackbox, **{"max_episodes": BUDGET, **blackbox})
    return train_cmaes(task, rewards, GAMMA, cfg, smoke.metrics, list(seeds))


@pytest.fixture(scope="module")
def run(rbfn_task, rewards, smoke):
    return train(rbfn_task, rewards, smoke)


def test_config_composes_with_the_agents_budget():
    cfg, smoke = load_config([]), load_config(["profile=smoke"])
    assert cfg.blackbox.max_episodes == load_config(["agent=nac"]).agent.max_episodes
    assert smoke.blackbox.max_episodes == smoke.agent.max_episodes
    with pytest.raises(ConfigError):
        load_config(["blackbox.sigma0=0"])
    with pytest.raises(ConfigError):
        load_config(["blackbox.popsize=-1"])


def test_every_candidate_is_one_logged_episode_and_the_budget_is_exact(run):
    log = run.log
    expected = [c for c in LOG_COLUMNS if c != "mean_action_<i>"]
    assert list(log.columns) == expected + ["mean_action_0", "mean_action_1"]
    assert len(log) == 4 * BUDGET
    assert (log["agent"] == "cmaes").all() and log["baseline"].isna().all()
    for _, rows in log.groupby(["condition", "seed"]):
        assert list(rows["episode"]) == list(range(1, BUDGET + 1))
        np.testing.assert_array_equal(rows["update"], (rows["episode"] - 1) // POPSIZE + 1)
    assert list(log.drop_duplicates("learner")[["condition", "seed"]].itertuples(index=False)) == [
        ("visual", 0),
        ("visual", 1),
        ("visual_haptic", 0),
        ("visual_haptic", 1),
    ]
    # the first generation is sampled around x0 = 0: the straight push (0, 0)
    first = log[log["update"] == 1]
    assert (first[["param_norm", "mean_action_0", "mean_action_1"]] == 0).all().all()
    assert (log.loc[log["update"] > 1, "param_norm"] > 0).all()
    visual = log["condition"] == "visual"
    assert (log.loc[visual, "haptic_term"] == 0).all()
    assert (log.loc[~visual, "haptic_term"] < 0).all() and (log["haptic_outcome"] <= 0).all()
    assert np.isfinite(log[NUMERIC].to_numpy(dtype=float)).all()


def test_the_first_generation_replays_from_the_learner_s_own_streams(
    run, rbfn_task, rewards, smoke
):
    """Generation 1 of learner (visual_haptic, seed 1): cma's first ask from its own generator,
    each candidate from a start with the seed's torch noise, scored by the study's return."""
    strategy = make_strategy(rbfn_task, smoke.blackbox, 1)
    points = np.asarray(strategy.ask())
    generator = torch.Generator().manual_seed(1)
    noise = torch.randn(POPSIZE, rbfn_task.state_dim, generator=generator, dtype=torch.float64)
    _, step_rewards = open_loop_rollout(rbfn_task, sequence_actions(rbfn_task, points), noise)
    study = StudyReturn.of_reward(rewards["visual_haptic"], GAMMA)
    log = run.log
    rows = log[(log["condition"] == "visual_haptic") & (log["seed"] == 1) & (log["update"] == 1)]
    np.testing.assert_allclose(rows["return"], study.total(step_rewards), rtol=1e-12)
    np.testing.assert_allclose(rows["haptic_term"], study.terms(step_rewards).haptic, rtol=1e-12)
    # One population scored here, 30 learners' populations batched in the run: MKL blocks a
    # matrix product by its row count, so the two agree to float64 round-off, not bit for bit.
    np.testing.assert_allclose(rows["visual_outcome"], step_rewards[:, -1, 0], rtol=1e-12)
    np.testing.assert_allclose(rows["haptic_outcome"], step_rewards[:, -1, 1], rtol=1e-12)
    assert study.k[0] == 1.0  # the default unit, deg: r_stepV enters unscaled


def test_evaluations_follow_the_schedule_with_the_mean_in_force(run, rbfn_task):
    ev = run.evaluations
    assert list(ev.columns) == ["agent", "condition", "seed", "episode", "visual_outcome"]
    schedule = list(range(0, BUDGET + 1, EVAL_EVERY))
    for _, rows in ev.groupby(["condition", "seed"]):
        assert list(rows["episode"]) == schedule
        outcome = dict(zip(rows["episode"], rows["visual_outcome"], strict=True))
        # the mean in force after e episodes: floor(e / 13) generations told
        assert outcome[0] == outcome[5] == outcome[10]  # none told
        assert outcome[15] == outcome[20] == outcome[25]  # the first
        assert outcome[10] != outcome[15] and outcome[25] != outcome[30]
    # at 0: the straight push, noise-free from the nominal start
    zeros = torch.zeros(1, rbfn_task.horizon, rbfn_task.action_dim, dtype=torch.float64)
    straight = float(open_loop_rollout(rbfn_task, zeros)[1][0, -1, 0])
    assert (ev.loc[ev["episode"] == 0, "visual_outcome"] == straight).all()
    # at the budget: the final mean (the partial last generation is not told)
    _, step_rewards = open_loop_rollout(rbfn_task, run.final_actions)
    final = ev[ev["episode"] == BUDGET]
    np.testing.assert_array_equal(final["visual_outcome"], step_rewards[:, -1, 0].numpy())


def test_references_are_the_initial_distribution_per_condition(run):
    refs = run.references
    assert list(refs.columns) == ["agent", "condition", "seed", "r_init"]
    assert len(refs) == 4 and (refs["agent"] == "cmaes").all()
    for condition, rows in refs.groupby("condition"):
        assert rows["r_init"].nunique() == 1  # every learner starts from the same distribution
        # the first generation samples that distribution: its returns scatter around R_init
        first = run.log[(run.log["condition"] == condition) & (run.log["update"] == 1)]
        error = 4 * first["return"].std() / np.sqrt(len(first))
        assert abs(first["return"].mean() - rows["r_init"].iloc[0]) < error


def test_same_seeds_same_numbers_other_seed_other_numbers_global_rng_untouched(
    rbfn_task, rewards, smoke, run
):
    # cma's default sampler is numpy's global RNG: the learners must neither move nor read it
    np.random.seed(123)  # noqa: NPY002
    state = np.random.get_state()[1].copy()  # noqa: NPY002
    again = train(rbfn_task, rewards, smoke)
    assert np.array_equal(np.random.get_state()[1], state)  # noqa: NPY002
    np.random.seed(7)  # noqa: NPY002
    other_global = train(rbfn_task, rewards, smoke)
    for result in (again, other_global):
        pd.testing.assert_frame_equal(run.log, result.log)
        pd.testing.assert_frame_equal(run.evaluations, result.evaluations)
        pd.testing.assert_frame_equal(run.references, result.references)
    other = train(rbfn_task, rewards, smoke, seeds=(2,))
    ours = run.log[(run.log["seed"] == 0) & (run.log["condition"] == "visual")]
    assert not np.array_equal(ours["return"], other.log["return"][: len(ours)])


def test_a_learner_alone_equals_the_same_learner_in_a_batch(rbfn_task, rewards, smoke, run):
    alone = train(rbfn_task, {"visual_haptic": rewards["visual_haptic"]}, smoke, seeds=(1,))
    in_batch = run.log[(run.log["condition"] == "visual_haptic") & (run.log["seed"] == 1)]
    for column in NUMERIC:
        np.testing.assert_allclose(
            alone.log[column].to_numpy(), in_batch[column].to_numpy(), rtol=1e-10, atol=1e-12
        )
    ev = run.evaluations
    batch_ev = ev[(ev["condition"] == "visual_haptic") & (ev["seed"] == 1)]
    np.testing.assert_allclose(
        alone.evaluations["visual_outcome"], batch_ev["visual_outcome"], rtol=1e-10, atol=1e-12
    )
    torch.testing.assert_close(alone.final_actions[0], run.final_actions[3], rtol=1e-10, atol=0)


class RecordingTask:
    """A task that records every action it is asked to apply, before its own clip."""

    def __init__(self, task):
        self.task, self.actions = task, []

    def __getattr__(self, name):
        return getattr(self.task, name)

    def step(self, states, actions):
        self.actions.append(actions.clone())
        return self.task.step(states, actions)


def test_every_applied_action_lies_within_the_box(rbfn_task, rewards, smoke):
    recording = RecordingTask(rbfn_task)
    # sigma0 = 2 (the box's whole width): without cma's bound transform most samples leave it
    train(recording, rewards, smoke, sigma0=2.0)
    actions = torch.cat(recording.actions).reshape(-1, rbfn_task.action_dim)
    low, high = rbfn_task.action_low, rbfn_task.action_high
    assert (actions >= low - 1e-12).all() and (actions <= high + 1e-12).all()
    # and the whole box is searched, up to its bounds
    assert (actions.amin(0) < low + 0.01 * (high - low)).all()
    assert (actions.amax(0) > high - 0.01 * (high - low)).all()


@pytest.mark.slow
def test_cmaes_gets_near_the_known_lqr_optimum_and_beats_random_search(lqr, lqr_optimum, smoke):
    """On the LQR (noisy start, std 0.05) with 3000 episodes; measured gaps 0.07-0.12.

    The gap is ``(R_opt - R(final mean)) / (R_opt - R(straight push))``, noise-free from
    the nominal start. The LQR's return depends only on the cumulative actions, a badly
    conditioned 24-d problem for open-loop search: CMA-ES needs thousands of episodes
    to learn its covariance (at 1000 episodes the gaps are 0.14-0.59). Random search with
    the same budget (the best noisy candidate of uniform samples in the box) leaves
    0.46-0.91. A CMA-ES that minimised the return, or never updated, leaves >= 1.
    """
    reward = load_config(["reward=visual", "reward.visual_unit=deg"]).reward
    study = StudyReturn.of_reward(reward, GAMMA)
    budget, seeds = 3000, [0, 1, 2]
    cfg = dataclasses.replace(smoke.blackbox, max_episodes=budget)
    result = train_cmaes(lqr, [reward], GAMMA, cfg, smoke.metrics, seeds)

    def nominal(actions):
        return study.total(open_loop_rollout(lqr, actions)[1])

    best = float(nominal(lqr_optimum(lqr, study.k.tolist())[None]))
    straight = float(nominal(torch.zeros(1, lqr.horizon, 2, dtype=torch.float64)))
    gaps = (best - nominal(result.final_actions)) / (best - straight)

    random_gaps = []
    low, high = lqr.action_low, lqr.action_high
    for seed in seeds:
        generator = torch.Generator().manual_seed(seed)
        uniform = torch.rand(budget, lqr.horizon, 2, generator=generator, dtype=torch.float64)
        actions = low + (high - low) * uniform
        noise = torch.randn(budget, lqr.state_dim, generator=generator, dtype=torch.float64)
        chosen = int(study.total(open_loop_rollout(lqr, actions, noise)[1]).argmax())
        random_gaps.append(
            (best - float(nominal(actions[chosen : chosen + 1]))) / (best - straight)
        )

    assert (gaps >= 0).all()  # nothing beats the exact optimum
    assert (gaps < 0.2).all()
    assert float(gaps.max()) < 0.5 * min(random_gaps)


def test_the_visual_return_s_unit_does_not_change_the_search(rbfn_task, rewards, smoke, run):
    """CMA-ES uses only the ranks of the returns: rad and deg (a factor pi/180) search alike."""
    in_rad = dataclasses.replace(rewards["visual"], visual_unit="rad")
    rad = train(rbfn_task, {"visual": in_rad}, smoke).log
    deg = run.log[run.log["condition"] == "visual"].reset_index(drop=True)
    columns = ["episode", "update", "visual_outcome", "param_norm", "mean_action_0"]
    pd.testing.assert_frame_equal(deg[columns], rad[columns])
    np.testing.assert_allclose(rad["return"], deg["return"] * np.pi / 180, rtol=1e-12)
