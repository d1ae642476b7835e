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

Reward at step t (1-based) of H: :meth:`~pushpath.tasks.StudyReturn.step_reward`,
``gamma^(H-t) k^T r_step(x_t)`` for t < H and ``end_factor * r_stepV(x_H)`` at t = H,
so the undiscounted sum of an episode's rewards is the study's return.

End of an episode: step H *terminates* it (``terminated=True``, ``truncated=False``),
as for :class:`~pushpath.scene.BulletPushEnv`. The study's task is finite-horizon, so
nothing comes after x_H: a learner that bootstraps on truncation (stable-baselines3
adds ``gamma V(x_H)`` when ``TimeLimit.truncated`` is set) would optimise another
objective than the return.

Made with no arguments (``gym.make("pushpath/SurrogatePush-v0")``), the env is the
default config's task (the ``visual`` reward condition) on the configured simulator
(group ``surrogate``; the study's RBFN in ``cfg.task.surrogate_dir``, default the
committed ``results/surrogate/``; missing, a FileNotFoundError names ``pushpath
reproduce --only 03``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch

from ..config import load_config
from ..registration import SURROGATE_ENV_ID
from ..tasks import StudyReturn
from .choice import Simulator, configured_simulator
from .simulator import RBFNPushTask

ENV_ID = SURROGATE_ENV_ID  # the id gym.make knows this env by (registered by import pushpath)


class SurrogatePushEnv(gym.Env):
    """One episode of :class:`RBFNPushTask` at a time, rewarded by a :class:`StudyReturn`."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        task: RBFNPushTask | None = None,
        study_return: StudyReturn | None = None,
        *,
        overrides: list[str] | None = None,
        config=None,
    ) -> None:
        """``task`` and ``study_return`` left out come from ``config`` (default: composed
        from ``overrides``): :meth:`from_config` on :func:`configured_simulator`."""
        if task is None or study_return is None:
            if config is None:
                config = load_config(list(overrides or []))
            if task is None:
                task = RBFNPushTask.from_config(configured_simulator(config), config)
            study_return = study_return or StudyReturn.from_config(config)
        self.task = task
        self.study_return = study_return
        self.observation_space = gym.spaces.Box(
            task.state_low.numpy(), task.state_high.numpy(), dtype=np.float64
        )
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)
        self._state: torch.Tensor | None = None
        self._t = 0

    @classmethod
    def from_config(cls, surrogate: Simulator, cfg) -> SurrogatePushEnv:
        """The env of a composed config (reward condition, agent's gamma and H)."""
        return cls(RBFNPushTask.from_config(surrogate, cfg), StudyReturn.from_config(cfg))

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
        reward = float(self.study_return.step_reward(self._t, self.task.horizon, rewards[0]))
        terminated = self._t >= self.task.horizon
        info = {"r_stepV": float(rewards[0, 0]), "r_stepH": float(rewards[0, 1])}
        return self._state[0].numpy().copy(), reward, terminated, False, info
