"""The PPO baseline: VecNormalize, whole-episode rollouts, exact budget, evaluations, seeds."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import torch
from stable_baselines3.common.vec_env import VecNormalize

from pushpath.baselines.ppo import (
    EVALUATION_COLUMNS,
    log_columns,
    make_ppo,
    make_vec_env,
    noise_free_outcome,
    policy_expected_return,
    train_ppo_learner,
)
from pushpath.baselines.ppo_batched import run_ppo_learners
from pushpath.config import ConfigError, load_config
from pushpath.metrics import episodes_before_learned
from pushpath.surrogate.vec_env import SurrogatePushVecEnv
from pushpath.tasks import StudyReturn

pytestmark = pytest.mark.slow  # trains PPO (stable-baselines3)


@pytest.fixture(scope="module")
def smoke():
    # 20 episodes in 4 rollouts of 5; evaluations every 2 episodes (inside rollouts too)
    return load_config(["profile=smoke", "reward=visual_haptic", "metrics.eval_every=2"])


@pytest.fixture(scope="module")
def train(rbfn_task, smoke):
    def train(seed=0, eval_every=None, **kwargs):
        every = smoke.metrics.eval_every if eval_every is None else eval_every
        return train_ppo_learner(
            rbfn_task, smoke.reward, smoke.agent.gamma, smoke.ppo, seed, every, 100, **kwargs
        )

    return train


@pytest.fixture(scope="module")
def learner(train):
    return train()


def test_defaults_give_at_least_50_whole_rollout_updates_and_30_seeds():
    ppo = load_config([]).ppo
    assert ppo.max_episodes % ppo.rollout_episodes == 0
    assert ppo.max_episodes // ppo.rollout_episodes >= 50 and ppo.n_seeds == 30
    assert not set(ppo.search_seeds) & set(range(ppo.n_seeds))


@pytest.mark.parametrize("override", ["ppo.rollout_episodes=3", "ppo.search_seeds=[1000,29]"])
def test_rollouts_must_divide_the_budget_and_search_seeds_stay_apart(override):
    with pytest.raises(ConfigError):
        load_config([override])


def test_log_is_tidy_with_exactly_the_budget_in_whole_rollouts(learner, smoke):
    log, ppo = learner.log, smoke.ppo
    assert list(log.columns) == log_columns(2)
    assert list(log["episode"]) == list(range(1, ppo.max_episodes + 1))
    np.testing.assert_array_equal(log["update"], (log["episode"] - 1) // ppo.rollout_episodes + 1)
    assert log["update"].max() == ppo.max_episodes // ppo.rollout_episodes == 4
    assert (log["agent"] == "ppo").all() and (log["condition"] == "visual_haptic").all()
    assert (log["haptic_term"] <= 0).all() and log["baseline"].isna().all()
    assert np.isfinite(log[["return", "visual_outcome", "param_norm"]].to_numpy()).all()
    # one policy per rollout: its parameter norm is constant inside and changes between
    norms = log.groupby("update").param_norm
    assert (norms.nunique() == 1).all() and norms.first().nunique() == 4
    assert (log[["mean_action_0", "mean_action_1"]].abs() <= np.pi / 3 + 1e-12).all().all()


def test_vecnormalize_wraps_the_copies_and_its_statistics_follow_training(learner, smoke):
    env, ppo = learner.model.get_env(), smoke.ppo
    assert isinstance(env, VecNormalize) and env.norm_obs and env.norm_reward
    assert env.gamma == ppo.gamma and env.num_envs == ppo.rollout_episodes
    assert learner.model.n_steps == smoke.agent.horizon  # H per copy: whole episodes
    # every reset and every step of every copy updated the statistics (epsilon 1e-4 start)
    seen = ppo.rollout_episodes + ppo.max_episodes * smoke.agent.horizon
    assert env.obs_rms.count == pytest.approx(1e-4 + seen, abs=1e-9)


def test_evaluation_is_the_mean_action_rollout_on_normalised_observations(learner, rbfn_task):
    model, env, task = learner.model, learner.model.get_env(), rbfn_task
    mean, var = env.obs_rms.mean, env.obs_rms.var

    def rollout(normalise):
        state = task.reset(torch.zeros(1, 3, dtype=torch.float64))
        for _ in range(task.horizon):
            obs = state.numpy()
            if normalise:
                obs = np.clip((obs - mean) / np.sqrt(var + 1e-8), -10.0, 10.0)
            unit, _ = model.predict(obs, deterministic=True)
            unit = torch.as_tensor(unit, dtype=torch.float64)
            action = task.action_low + (unit + 1) * 0.5 * (task.action_high - task.action_low)
            state, reward = task.step(state, action)
        return float(reward[0, 0])

    final = learner.evaluations.set_index("episode").visual_outcome.iloc[-1]
    assert final == pytest.approx(rollout(normalise=True), rel=1e-12, abs=1e-12)
    assert abs(final - rollout(normalise=False)) > 1e-6  # the normalisation matters


def test_evaluations_frame_and_schedule(learner, smoke):
    evaluations, budget = learner.evaluations, smoke.ppo.max_episodes
    assert list(evaluations.columns) == EVALUATION_COLUMNS
    assert list(evaluations["episode"]) == list(range(0, budget + 1, 2))
    assert evaluations["episode"].dtype == np.int64
    assert (evaluations["seed"] == 0).all() and (evaluations["agent"] == "ppo").all()
    # episode e is evaluated with the policy after e // 5 updates: equal inside a rollout
    policy = evaluations.episode // smoke.ppo.rollout_episodes
    per_policy = evaluations.groupby(policy).visual_outcome
    assert (per_policy.nunique() == 1).all() and per_policy.first().nunique() == 5


def test_evaluating_changes_nothing_training_does(train, learner, rbfn_task, smoke):
    quiet = train(eval_every=0)
    assert quiet.evaluations.empty
    pd.testing.assert_frame_equal(quiet.log, learner.log)
    # nor do R_init's or the evaluation's draws touch the global generators SB3 trains with
    torch_state, numpy_state = torch.get_rng_state(), np.random.get_state()  # noqa: NPY002
    env, study = learner.model.get_env(), StudyReturn.of_reward(smoke.reward, 0.8)
    policy_expected_return(learner.model, env, rbfn_task, study, 10, 0)
    noise_free_outcome(learner.model, env, rbfn_task)
    assert torch.equal(torch.get_rng_state(), torch_state)
    assert all(
        np.array_equal(a, b)
        for a, b in zip(np.random.get_state(), numpy_state, strict=True)  # noqa: NPY002
    )


def test_log_return_is_the_study_return_of_the_raw_step_rewards(rbfn_task, monkeypatch):
    cfg = load_config(["profile=smoke", "reward=visual_haptic", "reward.visual_unit=rad"])
    calls = []  # (raw rewards (n,), [r_stepV, r_stepH] (n, 2)) of every batched step, in order
    original = SurrogatePushVecEnv.step_wait

    def step_wait(self):
        out = original(self)
        calls.append((out[1], [[i["r_stepV"], i["r_stepH"]] for i in out[3]]))
        return out

    monkeypatch.setattr(SurrogatePushVecEnv, "step_wait", step_wait)
    learner = train_ppo_learner(rbfn_task, cfg.reward, cfg.agent.gamma, cfg.ppo, 3, 0, 10)
    n, horizon = cfg.ppo.rollout_episodes, rbfn_task.horizon
    assert len(calls) * n == cfg.ppo.max_episodes * horizon
    # batched step j is step j % H of every copy, in rollout j // H
    raw = np.array([r for r, _ in calls]).reshape(-1, horizon, n).transpose(0, 2, 1)
    steps = (
        torch.tensor([s for _, s in calls], dtype=torch.float64)
        .reshape(-1, horizon, n, 2)
        .transpose(1, 2)
    )
    expected = StudyReturn.of_reward(cfg.reward, cfg.agent.gamma).total(steps).reshape(-1)
    np.testing.assert_allclose(learner.log["return"], expected.numpy(), rtol=0, atol=1e-12)
    # the env hands SB3 float32 rewards (as DummyVecEnv does): their sum is the return
    np.testing.assert_allclose(learner.log["return"], raw.sum(-1).reshape(-1), atol=1e-5)
    np.testing.assert_array_equal(learner.log["visual_outcome"], steps[..., -1, 0].reshape(-1))


def test_env_copies_draw_their_own_initial_noise_from_the_seed(rbfn_task, smoke):
    study = StudyReturn.of_reward(smoke.reward, smoke.agent.gamma)

    def starts(seed):
        env = make_vec_env(rbfn_task, study, smoke.ppo)
        make_ppo(env, smoke.ppo, seed)
        env.reset()
        return env.get_original_obs()

    first, again, other = starts(0), starts(0), starts(1)
    np.testing.assert_array_equal(first, again)
    assert len({tuple(row) for row in first}) == smoke.ppo.rollout_episodes
    assert not {tuple(row) for row in first} & {tuple(row) for row in other}


def test_runs_are_deterministic_for_any_n_jobs(rbfn_task, smoke):
    names = ("visual", "visual_haptic")
    rewards = {name: load_config(["profile=smoke", f"reward={name}"]).reward for name in names}

    def run(n_jobs):
        return run_ppo_learners(
            rbfn_task, rewards, smoke.agent.gamma, smoke.ppo, smoke.metrics, [0], n_jobs
        )

    first, again, parallel = run(1), run(1), run(2)  # 2 workers: their start is most of it
    for other in (again, parallel):
        pd.testing.assert_frame_equal(first.log, other.log)
        pd.testing.assert_frame_equal(first.references, other.references)
        pd.testing.assert_frame_equal(first.evaluations, other.evaluations)
    assert list(first.references.columns) == ["agent", "condition", "seed", "r_init"]
    jobs = first.log.groupby(["condition", "seed"], sort=False).size()
    assert list(jobs.index) == [(c, 0) for c in rewards]
    assert (jobs == smoke.ppo.max_episodes).all()


def test_seeds_differ(train, learner):
    assert not np.array_equal(train(seed=1, eval_every=0).log["return"], learner.log["return"])


def test_learned_criterion_applies_to_the_ppo_log(learner):
    refs = pd.DataFrame([learner.reference]).assign(r_opt=learner.reference["r_init"] + 100.0)
    table = episodes_before_learned(learner.log, refs, threshold=0.9, window=5)
    assert len(table) == 1 and table["agent"].iloc[0] == "ppo"
    assert table["budget"].iloc[0] == len(learner.log)
    # R_init is the initial policy's expected return: the first rollout's mean is near it
    first = learner.log.loc[learner.log["update"] == 1, "return"]
    assert abs(first.mean() - refs["r_init"].iloc[0]) < 4 * first.std() / np.sqrt(len(first)) + 1


def test_training_leaves_no_folder_in_the_temp_directory(train, tmp_path, monkeypatch):
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # SB3 logs under gettempdir()
    assert tempfile.gettempdir() == str(tmp_path)
    train(seed=3)
    assert not list(tmp_path.iterdir())
