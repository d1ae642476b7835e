"""``n`` copies of :class:`~pushpath.surrogate.env.SurrogatePushEnv` stepped as one batch.

An SB3 ``VecEnv`` (the extension point SB3 provides for simulators that step many copies
at once): the same episodes as a ``DummyVecEnv`` of ``n`` ``SurrogatePushEnv`` copies --
the same spaces, per-step rewards, termination at H with SB3's automatic reset
(``terminal_observation`` in the infos), per-copy initial-state noise from each copy's own
generator seeded as gymnasium seeds an env (``VecEnv.seed(s)`` gives copy ``i`` the seed
``s + i`` at the next reset) and float32 rewards -- but one call of the batched RBFN
simulator per step instead of ``n``. Equal to the ``DummyVecEnv`` up to float round-off
of the batched matrix products (tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from gymnasium.utils import seeding
from stable_baselines3.common.vec_env import VecEnv

from ..tasks import StudyReturn
from .simulator import RBFNPushTask


class SurrogatePushVecEnv(VecEnv):
    """``n_envs`` synchronous episodes of the RBFN simulator (module docstring)."""

    def __init__(self, task: RBFNPushTask, study_return: StudyReturn, n_envs: int) -> None:
        observation_space = gym.spaces.Box(
            task.state_low.numpy(), task.state_high.numpy(), dtype=np.float64
        )
        action_space = gym.spaces.Box(-1.0, 1.0, shape=(task.action_dim,), dtype=np.float64)
        self.num_envs, self.render_mode = n_envs, None  # read by VecEnv.__init__
        super().__init__(n_envs, observation_space, action_space)
        self.task, self.study_return = task, study_return
        self.generators = [seeding.np_random(None)[0] for _ in range(n_envs)]
        self._states: torch.Tensor | None = None
        self._actions: np.ndarray | None = None
        self._t = 0

    def _initial_states(self) -> torch.Tensor:
        for i, seed in enumerate(self._seeds):
            if seed is not None:
                self.generators[i] = seeding.np_random(seed)[0]
        self._reset_seeds()
        noise = np.concatenate(
            [g.standard_normal((1, self.task.state_dim)) for g in self.generators]
        )
        self._t = 0
        return self.task.reset(torch.as_tensor(noise, dtype=torch.float64))

    def reset(self) -> np.ndarray:
        self._states = self._initial_states()
        return self._states.numpy().copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        if self._states is None:
            raise RuntimeError("call reset() before step()")
        unit = torch.as_tensor(self._actions).clamp(-1.0, 1.0)
        low, high = self.task.action_low, self.task.action_high
        self._states, rewards = self.task.step(
            self._states, low + (unit + 1.0) * 0.5 * (high - low)
        )
        self._t += 1
        reward = self.study_return.step_reward(self._t, self.task.horizon, rewards)
        obs = self._states.numpy().copy()
        infos = [
            {"r_stepV": float(v), "r_stepH": float(h), "TimeLimit.truncated": False}
            for v, h in rewards.tolist()
        ]
        done = self._t >= self.task.horizon  # every copy ends at H, together
        if done:
            for info, final in zip(infos, obs, strict=True):
                info["terminal_observation"] = final
            self._states = self._initial_states()
            obs = self._states.numpy().copy()
        dones = np.full(self.num_envs, done)
        return obs, reward.numpy().astype(np.float32), dones, infos

    def close(self) -> None:
        return None

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *args, indices: Any = None, **kwargs) -> list[Any]:
        return [getattr(self, method_name)(*args, **kwargs) for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False] * len(self._indices(indices))

    def _indices(self, indices: Any) -> Sequence[int]:
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else list(indices)
