"""Gymnasium environment ``pushpath/BulletPush-v0``: learn a push path in the pybullet scene.

The physical counterpart of the study's learning problem (docs/design.md, "The
learning problem"): each of the ``H`` steps advances the pusher's set-point
by ``P_max / H`` along the chosen direction, continuing the simulation (no
reset between steps); the state is the cumulative set-point displacement as
push parameters, clipped to the measured range.

Observation (``Box``, float32, shape (6,)):

| index | observation | unit | range |
|---|---|---|---|
| 0 | theta of the cumulative push (in the palm plane, + towards +y) | deg | grid theta range |
| 1 | alpha of the cumulative push (+ = down into the palm) | deg | grid alpha range |
| 2 | P_l, length of the cumulative push | mm | [0, P_max] |
| 3 | pk1, pusher PDC | counts | [0, saturation] |
| 4 | pk2, fixed-support PDC | counts | [0, saturation] |
| 5 | pk4, spring-support PDC | counts | [0, saturation] |

Action (``Box``, float32, shape (2,), normalised to [-1, 1]):

| index | action | unit | maps to |
|---|---|---|---|
| 0 | theta of the next push increment | 1 | ``physics.theta_range_deg`` linearly (deg) |
| 1 | alpha of the next push increment | 1 | ``physics.alpha_range_deg`` linearly (deg) |

Reward: the study's return split over the steps
(:meth:`pushpath.tasks.StudyReturn.step_reward`), so that the undiscounted sum
of an episode's rewards is ``r = sum_{k=1}^{H-1} gamma^(H-k) k^T r_step(x_k) +
end_factor * r_stepV(x_H)``, with ``r_stepV = V_r . V_r'`` (deg) and ``r_stepH =
-||pK - pK'||`` (counts): step ``k < H`` returns ``gamma^(H-k) k^T r_step(x_k)``,
step ``H`` returns ``end_factor * r_stepV(x_H)``. ``k``, ``end_factor``,
``V_r'`` come from the ``reward`` config, ``gamma`` and ``H`` from the ``agent``
config, ``P_max`` is the grid's longest push.

Termination: step ``H`` *terminates* the episode (``terminated=True``,
``truncated=False``), as for :class:`~pushpath.surrogate.SurrogatePushEnv`: the
study's task is finite-horizon, so a learner that bootstraps on truncation
(stable-baselines3 adds ``gamma V(x_H)`` when ``TimeLimit.truncated`` is set)
would optimise another objective than the return. An invalid push (grasp lost
or blow-up; ``info["reason"]``) terminates it earlier. If the AprilTag source
misses the tag, the last detected ``V_r`` is held for the reward and
``info["visual_detected"]`` is False. The initial state is the settled grasp at
zero push (no noise).

Measurement: steps ``1..H-1`` read the scene right after their move (the object may still
be turning: the simulation continues into the next step); step ``H`` first holds the last
set-point for ``physics.push_settle_s``, as :func:`~pushpath.scene.push.push_path` and the
density grid do, so an episode's final ``r_stepV`` is the grid's quantity for that path
(tested against ``push_path`` on the same path).

Made with no arguments (``gym.make("pushpath/BulletPush-v0")``), the env is the
default config's (``overrides=[...]`` or ``config=`` choose another).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..registration import BULLET_ENV_ID
from .geometry import direction, push_params
from .haptics import haptic_reward
from .push import PushExecution, PushScene

ENV_ID = BULLET_ENV_ID  # the id gym.make knows this env by (registered by import pushpath)


class BulletPushEnv(gym.Env):
    """Push-path learning in the pybullet scene (see the module docstring for the tables)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self, overrides: list[str] | None = None, config: Any = None, render_mode: str | None = None
    ) -> None:
        if config is None:
            from ..config import load_config

            config = load_config(list(overrides or []))
        self.config = config
        self.scene = PushScene(config.scene, config.sensors)
        ph = config.scene.physics
        self.theta_range = tuple(float(v) for v in ph.theta_range_deg)
        self.alpha_range = tuple(float(v) for v in ph.alpha_range_deg)
        grid = config.grid
        self.state_theta = (float(grid.theta_min_deg), float(grid.theta_max_deg))
        self.state_alpha = (float(grid.alpha_min_deg), float(grid.alpha_max_deg))
        self.p_max = float(max(grid.lengths_mm))
        self.horizon = int(config.agent.horizon)
        from ..tasks import StudyReturn  # here, not at the top: importing scene needs no torch

        self.study_return = StudyReturn.from_config(config)
        desired = np.array(config.reward.desired_rotation, dtype=float)
        self.desired = desired / np.linalg.norm(desired)
        sat = float(config.sensors.haptic_saturation_counts)
        low = np.array([self.state_theta[0], self.state_alpha[0], 0.0, 0.0, 0.0, 0.0])
        high = np.array([self.state_theta[1], self.state_alpha[1], self.p_max, sat, sat, sat])
        self.observation_space = spaces.Box(
            low.astype(np.float32), high.astype(np.float32), dtype=np.float32
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.render_mode = render_mode
        self.run = PushExecution(self.scene)
        self.t = 0
        self.last_visual = np.zeros(3)

    # ------------------------------------------------------------------ helpers
    def action_to_deg(self, action: np.ndarray) -> tuple[float, float]:
        """(theta_deg, alpha_deg) of a normalised action (clipped to [-1, 1])."""
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        (t0, t1), (a0, a1) = self.theta_range, self.alpha_range
        return t0 + (a[0] + 1) / 2 * (t1 - t0), a0 + (a[1] + 1) / 2 * (a1 - a0)

    def _obs(self, params: tuple[float, float, float], pk: np.ndarray) -> np.ndarray:
        sat = float(self.config.sensors.haptic_saturation_counts)
        pk = np.nan_to_num(np.asarray(pk, float), nan=0.0, posinf=sat, neginf=0.0)
        obs = np.array([*params, *pk], dtype=np.float64)
        return np.clip(obs, self.observation_space.low, self.observation_space.high).astype(
            np.float32
        )

    # ------------------------------------------------------------------ API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.run.start()
        self.t = 0
        self.last_visual = np.zeros(3)
        result = self.run.measure(step_mm=self.p_max / self.horizon, noise_key=(0.0,))
        self.pk_initial = result.haptic_pdc_initial
        return self._obs((0.0, 0.0, 0.0), result.haptic_pdc), {"valid": True, "reason": ""}

    def step(self, action: np.ndarray):
        theta, alpha = self.action_to_deg(action)
        step = self.p_max / self.horizon
        target = self.run.displacement_mm + direction(theta, alpha) * step
        th, al, length = push_params(target)
        th = float(np.clip(th, *self.state_theta))
        al = float(np.clip(al, *self.state_alpha))
        length = float(np.clip(length, 0.0, self.p_max))
        clipped = direction(th, al) * length
        self.run.move(clipped - self.run.displacement_mm, direction_deg=(theta, alpha))
        self.t += 1
        if self.t >= self.horizon:
            # the last reward reads the settled object, as push_path and the density grid do
            self.run.settle()
        result = self.run.measure(step_mm=step, noise_key=(float(self.t),))
        if result.visual_detected:
            self.last_visual = result.visual_rotvec_deg
        r_v = float(np.dot(self.last_visual, self.desired))
        r_h = haptic_reward(result.haptic_pdc, self.pk_initial)
        reward = self.study_return.step_reward(self.t, self.horizon, [r_v, r_h])
        reward = float(np.nan_to_num(float(reward)))
        terminated = self.t >= self.horizon or not result.valid
        info = {
            "valid": result.valid,
            "reason": result.reason,
            "visual_rotvec_deg": result.visual_rotvec_deg,
            "visual_detected": result.visual_detected,
            "r_stepV": r_v,
            "r_stepH": r_h,
            "direction_deg": (theta, alpha),
        }
        return self._obs((th, al, length), result.haptic_pdc), reward, terminated, False, info

    def render(self):
        if self.render_mode == "rgb_array":
            return self.scene.render()
        return None

    def close(self) -> None:
        self.scene.close()
