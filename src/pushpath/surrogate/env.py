"""``pushpath/SurrogatePush-v0``: the RBFN simulator, one episode at a time, as a Gymnasium env.

Observation ``(3,)`` float64, the state of :mod:`pushpath.surrogate.simulator`:

=====  =====  ==========================================  ====
index  name   meaning                                     unit
=====  =====  ==========================================  ====
0      theta  direction of the cumulative push (palm)      deg
1      alpha  its tilt, positive down into the palm        deg
2      P_l    its length                                   mm
=====  =====  ==========================================  ====

Action ``(2,)`` float64 in [-1, 1] (normalised, as Gymnasium recommends):

=====  =====  =====================================================  =====
index  name   meaning                                                unit
=====  =====  =====================================================  =====
0      theta  sideways direction of the next increment, -1..1 maps   1
              linearly onto the measured range (e.g. -60..60 deg)
1      alpha  tilt of the next increment (down positive), likewise   1
=====  =====  =====================================================  =====

Reward at step t (1-based) of H: ``gamma^(H-t) k^T r_step(x_t)`` for t < H and
``end_factor * r_stepV(x_H)`` at t = H, so the undiscounted sum of an episode's
rewards is exactly the study's return. The episode truncates after H steps.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch

from ..tasks.returns import return_weights
from .simulator import RBFNPushTask

ENV_ID = "pushpath/SurrogatePush-v0"


class SurrogatePushEnv(gym.Env):
    """One episode of :class:`RBFNPushTask` at a time."""

    metadata = {"render_modes": []}

    def __init__(self, task: RBFNPushTask, k, gamma: float, end_factor: float) -> None:
        self.task = task
        self.k = torch.as_tensor(k, dtype=torch.float64)
        self.end_factor = float(end_factor)
        self.discount = return_weights(task.horizon, gamma)
        self.observation_space = gym.spaces.Box(
            task.state_low.numpy(), task.state_high.numpy(), dtype=np.float64
        )
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)
        self._state: torch.Tensor | None = None
        self._t = 0

    @classmethod
    def from_config(cls, surrogate, cfg) -> SurrogatePushEnv:
        """The env of a composed config (reward condition, agent's gamma and H)."""
        return cls(
            RBFNPushTask.from_config(surrogate, cfg),
            cfg.reward.k,
            cfg.agent.gamma,
            cfg.reward.end_factor,
        )

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        noise = torch.as_tensor(self.np_random.standard_normal((1, 3)), dtype=torch.float64)
        self._state = self.task.reset(noise)
        self._t = 0
        return self._state[0].numpy().copy(), {}

    def step(self, action):
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        unit = torch.as_tensor(np.asarray(action, dtype=np.float64).reshape(1, 2)).clamp(-1, 1)
        low, high = self.task.action_low, self.task.action_high
        action = low + (unit + 1.0) * 0.5 * (high - low)  # [-1, 1] -> rad
        self._state, rewards = self.task.step(self._state, action)
        self._t += 1
        last = self._t >= self.task.horizon
        if last:
            reward = self.end_factor * float(rewards[0, 0])
        else:
            reward = float(self.discount[self._t - 1] * (self.k @ rewards[0]))
        info = {"r_stepV": float(rewards[0, 0]), "r_stepH": float(rewards[0, 1])}
        return self._state[0].numpy().copy(), reward, False, last, info


def register() -> None:
    """Register ``pushpath/SurrogatePush-v0`` (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point=SurrogatePushEnv)
