"""Learning push paths directly in physics, and the same learners on the simulator.

One job per arm, reward condition and seed (:func:`learn_in_physics`), in a worker, on one
torch thread. The arm is one of the comparison's (``conf/arm``: an agent at a step size;
the agents' registry trains it) or ``cmaes`` (:func:`pushpath.baselines.train_cmaes`, the
black-box baseline over the 12-direction sequence). The learner trains twice, with the same
config, seed and noise streams:

- in physics, on :class:`~.task.PhysicsPushTask` (every training episode a pybullet
  episode), evaluated on the usual schedule (``metrics.eval_every``) by its noise-free mean
  path executed in physics;
- on the configured simulator (the RBFN of step 03 by default), as the comparison trains it.

and each final mean path is read on both: in physics (the sim-trained path executed there:
the transfer) and on the simulator (the physics-trained path predicted there). Units: deg
for angles and r_stepV, mm for lengths.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
import torch

from ..agents import Learners, mean_path
from ..agents.curves import train_reporting_divergence
from ..agents.evaluation import EVALUATION_COLUMNS
from ..agents.registry import agent_spec
from ..baselines.blackbox import train_cmaes
from ..config import ConfigFamily, variant_overrides
from ..metrics.optimum import single_thread
from ..readings import ARMS
from ..scene import PushScene
from ..surrogate import RBFNPushTask, configured_simulator
from ..tasks import DTYPE
from .task import PhysicsPushTask

CMAES = "cmaes"
"""The black-box baseline's arm name (no ``conf/arm`` file: ``blackbox`` configures it)."""


@dataclass
class LearnerInPhysics:
    """One learner trained in physics and on the simulator (see the module docstring)."""

    arm: str
    agent: str
    condition: str
    seed: int
    evaluations: pd.DataFrame
    """:data:`~pushpath.agents.evaluation.EVALUATION_COLUMNS` in physics (r_stepV deg)."""
    physics_directions_deg: np.ndarray
    """``(H, 2)``: the physics-trained final mean path, (theta, alpha) per segment."""
    simulator_directions_deg: np.ndarray
    """``(H, 2)``: the simulator-trained final mean path."""
    step_mm: float
    physics_path_in_physics: float
    """r_stepV of the physics-trained path in physics (its last evaluation)."""
    physics_path_on_simulator: float
    """The simulator's r_stepV of the physics-trained path."""
    simulator_path_on_simulator: float
    simulator_path_in_physics: float
    """r_stepV of the simulator-trained path executed in physics (NaN: grasp lost)."""
    diverged: bool
    episodes: int
    """Physics episodes run for this learner (training, evaluations, references)."""
    lost_episodes: int
    """Physics episodes that lost the grasp (frozen from there, :mod:`.task`)."""
    seconds: float


def arm_family(overrides, arm: str, seed: int) -> ConfigFamily:
    """The config of one arm's learner ``seed`` (the arm's agent replaces the user's)."""
    if arm == CMAES:
        return ConfigFamily([*overrides, f"seed={seed}", "n_seeds=1"])
    selected = ConfigFamily(list(overrides)).cfg.agent.name
    arm_overrides = variant_overrides(overrides, {"agent": ARMS[arm][0]}, selected_agent=selected)
    return ConfigFamily([*arm_overrides, f"+arm={arm}", f"seed={seed}", "n_seeds=1"])


def evaluate_snapshots(task, policy, snapshots: torch.Tensor, max_rows: int) -> np.ndarray:
    """r_stepV(x_H) ``(n,)`` of the noise-free mean path of each parameter row ``(n, P)``,
    in batches of at most ``max_rows`` (a physics task holds that many scenes)."""
    outcomes = [
        mean_path(task, policy, snapshots[i : i + max_rows]).step_rewards[:, 0, -1, 0]
        for i in range(0, snapshots.shape[0], max_rows)
    ]
    return torch.cat(outcomes).numpy()


def _agent_run(task, family: ConfigFamily, reward, seed: int):
    """Train the arm's agent on ``task``: (evaluations frame, final mean-path directions
    ``(H, 2)`` deg, its params for the other task, policy) or None if it diverged."""
    cfg = family.cfg
    learners = Learners.grid([seed], [reward])
    result, _ = train_reporting_divergence(
        agent_spec(cfg.agent.name).train,
        task,
        cfg.agent,
        learners,
        eval_every=cfg.metrics.eval_every,
    )
    if result is None:
        return None
    max_rows = getattr(task, "max_scenes", result.snapshots.shape[0])
    flat = result.snapshots.reshape(result.snapshots.shape[0], -1)
    outcome = evaluate_snapshots(task, result.policy, flat, max_rows)
    evaluations = pd.DataFrame(
        {
            "agent": cfg.agent.name,
            "condition": reward.name,
            "seed": seed,
            "episode": np.asarray(result.snapshot_episodes, dtype=np.int64),
            "visual_outcome": outcome,
        }
    )[EVALUATION_COLUMNS]
    path = mean_path(task, result.policy, result.params)
    actions = torch.maximum(torch.minimum(path.actions[:, 0], task.action_high), task.action_low)
    return evaluations, torch.rad2deg(actions[0]).numpy(), result


def _cmaes_run(task, family: ConfigFamily, reward, seed: int, reference_episodes: int):
    """CMA-ES on ``task``: (evaluations, final sequence ``(H, 2)`` deg, None)."""
    cfg = family.cfg
    metrics = replace(cfg.metrics, eval_episodes=int(reference_episodes))
    run = train_cmaes(task, [reward], cfg.agent.gamma, cfg.blackbox, metrics, [seed])
    return run.evaluations, torch.rad2deg(run.final_actions[0]).numpy(), None


def _outcome_on(task, directions_deg: np.ndarray) -> float:
    """r_stepV(x_H) of an open-loop path ``(H, 2)`` deg on a batched task (one episode)."""
    from ..metrics.optimum import open_loop_rollout

    actions = torch.deg2rad(torch.as_tensor(directions_deg, dtype=DTYPE))[None]
    _, rewards = open_loop_rollout(task, actions)
    return float(rewards[0, -1, 0])


def learn_in_physics(
    overrides, arm: str, condition: str, seed: int, reference_episodes: int
) -> LearnerInPhysics:
    """Train learner ``seed`` of ``arm`` under ``condition`` in physics and on the simulator.

    ``reference_episodes``: CMA-ES's Monte Carlo R_init episodes in physics (the return
    criterion's reference, not reported here; physics episodes are dear)."""
    started = time.perf_counter()
    family = arm_family(overrides, arm, seed)
    cfg = family.cfg
    reward = family.variant(reward=condition).reward
    simulator = configured_simulator(cfg)
    with single_thread(), PhysicsPushTask(cfg, simulator.low, simulator.high) as physics:
        sim_task = RBFNPushTask.from_config(simulator, cfg)
        runs = {}
        for name, task in (("physics", physics), ("simulator", sim_task)):
            if arm == CMAES:
                runs[name] = _cmaes_run(task, family, reward, seed, reference_episodes)
            else:
                runs[name] = _agent_run(task, family, reward, seed)
        diverged = runs["physics"] is None or runs["simulator"] is None
        nan_path = np.full((physics.horizon, 2), np.nan)
        physics_path = nan_path if runs["physics"] is None else runs["physics"][1]
        sim_path = nan_path if runs["simulator"] is None else runs["simulator"][1]
        evaluations = (
            pd.DataFrame(columns=EVALUATION_COLUMNS)
            if runs["physics"] is None
            else runs["physics"][0]
        )
        on_sim = np.nan if diverged else _outcome_on(sim_task, physics_path)
        sim_on_sim = np.nan if diverged else _outcome_on(sim_task, sim_path)
        sim_in_physics = np.nan
        if not diverged:
            with PushScene(cfg.scene, cfg.sensors) as scene:
                pushed = scene.push_path([tuple(d) for d in sim_path], physics.step_mm)
            if pushed.valid:
                sim_in_physics = float(np.asarray(pushed.visual_rotvec_deg) @ physics.desired)
        agent = CMAES if arm == CMAES else cfg.agent.name
        return LearnerInPhysics(
            arm=arm,
            agent=agent,
            condition=condition,
            seed=int(seed),
            evaluations=evaluations.assign(arm=arm, agent=agent),
            physics_directions_deg=physics_path,
            simulator_directions_deg=sim_path,
            step_mm=physics.step_mm,
            physics_path_in_physics=(
                float(evaluations["visual_outcome"].iloc[-1]) if len(evaluations) else np.nan
            ),
            physics_path_on_simulator=on_sim,
            simulator_path_on_simulator=sim_on_sim,
            simulator_path_in_physics=sim_in_physics,
            diverged=diverged,
            episodes=physics.episodes,
            lost_episodes=physics.lost_episodes,
            seconds=time.perf_counter() - started,
        )
