"""The study's learning problem in the pybullet scene, as a batched task the learners take.

:class:`PhysicsPushTask` follows :class:`pushpath.tasks.BatchedTask` (the protocol the
RBFN simulator follows), so REINFORCE, eNAC and the CMA-ES baseline learn in physics with
the code, config and registry they use on the simulator. Each of the ``B`` rows of a batch
is one episode in its own scene (its own pybullet client, ~30 MB), so the rows step in
lockstep without saving and restoring states; a task holds at most ``max_scenes`` of them.

State ``(B, 3)``, as the simulator's (and ``BulletPush-v0``'s observation 0-2):

| index | state | unit | range |
|---|---|---|---|
| 0 | theta of the cumulative set-point displacement | deg | ``state_low[0]..state_high[0]`` |
| 1 | alpha of it (+ = down into the palm) | deg | ``state_low[1]..state_high[1]`` |
| 2 | P_l, its length | mm | ``state_low[2]..state_high[2]`` |

Action ``(B, 2)``: the next increment's direction (theta, alpha) in rad, clipped to
``action_low..action_high`` (the state box's angles); the set-point moves ``P_max / H``
along it at the push speed, continuing the simulation; the cumulative displacement is
clipped to the state box and the set-point follows the clipped point (as the simulator's
state and the env do).

Step rewards ``(B, 2)`` = ``[r_stepV, r_stepH]`` read in the scene after the move:
``r_stepV = V_r . V_r'`` (deg, the configured visual source; an AprilTag miss holds the
last detection) and ``r_stepH = -||pK - pK_0||`` (counts, ``pK_0`` the settled grasp's).
Steps ``1..H-1`` read right after their move; step ``H`` first holds the set-point for
``physics.push_settle_s`` (as ``push_path``, the density grid and ``BulletPush-v0``), so the
final ``r_stepV`` is the grid's quantity for that path.

The start: the initial-state noise ``(B, 3)`` scaled as the simulator's
(``rbfn.initial_noise_deg``, ``rbfn.initial_noise_mm``; ``|P_l|``) is a real set-point
displacement here: each row first moves to its noisy start from the settled grasp.

A lost grasp (``PushResult.valid`` False: support lost, blow-up) freezes the row: its
state and step rewards stay those of its last valid step for the rest of the episode (the
pusher stops where the grasp held), so no learner is paid for dropping the object.
``lost_episodes`` counts such rows since the task was made; ``lost_rows`` ``(B,)`` marks
those of the current (last) batch.
"""

from __future__ import annotations

import numpy as np
import torch

from ..scene import PushExecution, PushScene, direction, haptic_reward, pdc
from ..surrogate.simulator import push_params as cumulative_push
from ..surrogate.simulator import unit_directions
from ..tasks.protocol import DTYPE

MAX_SCENES = 64
"""Default cap on scenes (rows) a task holds, ~30 MB each: eNAC's batch of 25, CMA-ES's
population of 13 and one learner's 41 or 81 evaluations fit."""


class PhysicsPushTask:
    """Batched episodes of the study's task in the pybullet scene (see the module docstring)."""

    state_dim = 3
    action_dim = 2

    def __init__(
        self,
        cfg,
        state_low: np.ndarray | None = None,
        state_high: np.ndarray | None = None,
        max_scenes: int = MAX_SCENES,
    ) -> None:
        """``cfg``: a composed config (scene, sensors, grid, reward, agent, rbfn).
        ``state_low`` / ``state_high`` ``(3,)``: the state box (default: the grid's angle
        bounds and ``P_l`` in ``[0, P_max]``); pass a simulator's ``low`` / ``high`` so a
        policy normalises its input as it does on that simulator."""
        grid = cfg.grid
        p_max = float(max(grid.lengths_mm))
        low = [grid.theta_min_deg, grid.alpha_min_deg, 0.0] if state_low is None else state_low
        high = [grid.theta_max_deg, grid.alpha_max_deg, p_max] if state_high is None else state_high
        self.cfg = cfg
        self.horizon = int(cfg.agent.horizon)
        self.state_low = torch.as_tensor(np.asarray(low, float), dtype=DTYPE)
        self.state_high = torch.as_tensor(np.asarray(high, float), dtype=DTYPE)
        self.p_max_mm = float(self.state_high[2])
        self.step_mm = self.p_max_mm / self.horizon
        self.action_low = torch.deg2rad(self.state_low[:2])
        self.action_high = torch.deg2rad(self.state_high[:2])
        self.initial_noise = torch.tensor(
            [cfg.rbfn.initial_noise_deg, cfg.rbfn.initial_noise_deg, cfg.rbfn.initial_noise_mm],
            dtype=DTYPE,
        )
        desired = np.asarray(cfg.reward.desired_rotation, float)
        self.desired = desired / np.linalg.norm(desired)
        self.max_scenes = int(max_scenes)
        self.scenes: list[PushScene] = []
        self.runs: list[PushExecution] = []
        self._pk0: list[np.ndarray] = []
        self.lost_episodes = 0
        self.episodes = 0
        self._t = 0
        self._frozen = np.zeros(0, bool)

    # ------------------------------------------------------------------ rows
    def _ensure_scenes(self, rows: int) -> None:
        if rows > self.max_scenes:
            raise ValueError(
                f"a batch of {rows} episodes needs {rows} scenes; this task holds at most "
                f"max_scenes={self.max_scenes}: run the batch in parts of at most that many"
            )
        while len(self.scenes) < rows:
            scene = PushScene(self.cfg.scene, self.cfg.sensors)
            self.scenes.append(scene)
            self.runs.append(PushExecution(scene))
            # the settled grasp's pK, what every measure() reports as haptic_pdc_initial
            self._pk0.append(pdc(scene.contacts0.tip_force_n, self.cfg.sensors))

    @property
    def lost_rows(self) -> np.ndarray:
        """``(B,)`` bool: the rows of the current batch that lost the grasp."""
        return self._frozen.copy()

    def clip_state(self, states: torch.Tensor) -> torch.Tensor:
        """States ``(B, 3)`` clipped to the state box."""
        return torch.maximum(torch.minimum(states, self.state_high), self.state_low)

    def _move_to(self, row: int, state: np.ndarray) -> None:
        """Move row's set-point to the cumulative push ``state`` = (theta deg, alpha deg, mm)."""
        run = self.runs[row]
        target = direction(float(state[0]), float(state[1])) * float(state[2])
        delta = target - run.displacement_mm
        if np.any(delta):  # a noise-free start moves nothing (and logs no segment)
            run.move(delta, direction_deg=(float(state[0]), float(state[1])))

    def _read(self, row: int) -> np.ndarray:
        """``[r_stepV, r_stepH]`` of row's scene now; ``valid`` in ``self._valid[row]``."""
        run = self.runs[row]
        result = run.measure(step_mm=self.step_mm, noise_key=(float(self._t),))
        if result.visual_detected:
            self._visual[row] = np.asarray(result.visual_rotvec_deg, float)
        r_v = float(self._visual[row] @ self.desired)
        r_h = haptic_reward(result.haptic_pdc, self._pk0[row])
        self._valid[row] = bool(result.valid)
        return np.nan_to_num(np.array([r_v, r_h], float))

    # ------------------------------------------------------------------ protocol
    def reset(self, noise: torch.Tensor) -> torch.Tensor:
        """Initial states ``(B, 3)``; each row's set-point is moved to its noisy start."""
        rows = noise.shape[0]
        self._ensure_scenes(rows)
        states = noise * self.initial_noise
        states = self.clip_state(torch.cat([states[:, :2], states[:, 2:].abs()], dim=1))
        self._t = 0
        self._visual = np.zeros((rows, 3))
        self._valid = np.ones(rows, bool)
        self._frozen = np.zeros(rows, bool)
        for row in range(rows):
            self.runs[row].start()
            self._move_to(row, states[row].numpy())
        self._states = states.clone()
        self._rewards = torch.zeros(rows, 2, dtype=DTYPE)
        self.episodes += rows
        return states

    def step(
        self, states: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Next states ``(B, 3)`` and step rewards ``(B, 2)``: each row's move in its scene."""
        actions = torch.maximum(torch.minimum(actions, self.action_high), self.action_low)
        self._t += 1
        # the simulator's transition, to the same bits: physics only reads where it leads
        theta, alpha = torch.deg2rad(states[:, 0]), torch.deg2rad(states[:, 1])
        displacement = states[:, 2:3] * unit_directions(theta, alpha)
        displacement = displacement + self.step_mm * unit_directions(actions[:, 0], actions[:, 1])
        targets = self.clip_state(cumulative_push(displacement))
        next_states, rewards = self._states.clone(), self._rewards.clone()
        for row in range(states.shape[0]):
            if self._frozen[row]:
                continue  # lost grasp: state and rewards stay those of the last valid step
            state = targets[row]
            self._move_to(row, state.numpy())
            if self._t >= self.horizon:
                self.runs[row].settle()
            reading = self._read(row)
            if not self._valid[row]:
                self._frozen[row] = True
                self.lost_episodes += 1
                continue
            next_states[row] = state
            rewards[row] = torch.as_tensor(reading, dtype=DTYPE)
        self._states, self._rewards = next_states, rewards
        return next_states.clone(), rewards.clone()

    def close(self) -> None:
        """Disconnect every scene's pybullet client."""
        for scene in self.scenes:
            scene.close()
        self.scenes, self.runs, self._pk0 = [], [], []

    def __enter__(self) -> PhysicsPushTask:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
