"""The batched VecEnv gives the episodes of a DummyVecEnv of SurrogatePushEnv copies."""

from __future__ import annotations

import numpy as np
import pytest
from stable_baselines3.common.env_checker import check_env
from stable_baselines3.common.vec_env import DummyVecEnv

from pushpath.config import load_config
from pushpath.surrogate import RBFNPushTask, SurrogatePushEnv, fit_surrogate
from pushpath.surrogate.synthetic import PK_REF
from pushpath.surrogate.vec_env import SurrogatePushVecEnv
from pushpath.tasks import StudyReturn

N_ENVS = 5
FLOAT32_RTOL = 2**-23
"""One float32 ulp: a float64 round-off difference can flip the last bit of a float32."""


@pytest.fixture(scope="module")
def task_and_return(frame):
    cfg = load_config(["profile=smoke", "lobe=minor"])
    surrogate = fit_surrogate(frame, PK_REF, cfg.rbfn)[0]
    return RBFNPushTask.from_config(surrogate, cfg), StudyReturn.from_config(cfg)


def test_two_episodes_equal_the_dummy_vec_env(task_and_return):
    task, study_return = task_and_return
    dummy = DummyVecEnv([lambda: SurrogatePushEnv(task, study_return)] * N_ENVS)
    batched = SurrogatePushVecEnv(task, study_return, N_ENVS)
    for env in (dummy, batched):
        env.seed(7)
    # N_ENVS single-row evaluations against one N_ENVS-row batch: different matrix-product
    # blockings, equal to float64 round-off (a float32 observation may differ in its last bit).
    np.testing.assert_allclose(dummy.reset(), batched.reset(), rtol=FLOAT32_RTOL)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(2 * task.horizon):
        actions = rng.uniform(-1.2, 1.2, (N_ENVS, 2))  # outside [-1, 1] too: both clip
        one, two = dummy.step(actions), batched.step(actions)
        np.testing.assert_allclose(one[0], two[0], rtol=FLOAT32_RTOL)  # observations
        np.testing.assert_allclose(one[1], two[1], rtol=FLOAT32_RTOL)  # rewards
        np.testing.assert_array_equal(one[2], two[2])  # dones: the same steps
        assert one[1].dtype == two[1].dtype == np.float32
        for info_a, info_b in zip(one[3], two[3], strict=True):
            assert info_a.keys() == info_b.keys()
            for key in ("r_stepV", "r_stepH"):
                assert info_a[key] == pytest.approx(info_b[key], rel=1e-12)
            if "terminal_observation" in info_a:
                ends += 1
                np.testing.assert_allclose(
                    info_a["terminal_observation"],
                    info_b["terminal_observation"],
                    rtol=FLOAT32_RTOL,
                )
    assert ends == 2 * N_ENVS  # every copy ended at H, twice, and reset itself


def test_each_copy_draws_its_own_initial_noise(task_and_return):
    task, study_return = task_and_return
    env = SurrogatePushVecEnv(task, study_return, N_ENVS)
    env.seed(3)
    first = env.reset()
    assert len({tuple(row) for row in first}) == N_ENVS
    env.seed(3)
    np.testing.assert_array_equal(env.reset(), first)


def test_one_copy_passes_the_gymnasium_checker_as_the_env_it_batches(task_and_return):
    task, study_return = task_and_return
    check_env(SurrogatePushEnv(task, study_return))  # the spaces the VecEnv copies
    env = SurrogatePushVecEnv(task, study_return, 1)
    assert env.observation_space == SurrogatePushEnv(task, study_return).observation_space
    assert env.action_space == SurrogatePushEnv(task, study_return).action_space
