"""Benchmark of learning in physics: the cost of one 12-step pybullet episode, side by side.

Three ways to run the same episodes (the same 12-direction path, from the settled grasp):

- ``push_path``: :meth:`pushpath.scene.PushScene.push_path`, one scene, one episode at a time;
- ``env``: ``pushpath/BulletPush-v0``'s ``reset`` and 12 ``step`` calls (what SB3 would run);
- ``task``: :class:`pushpath.pathstudy.PhysicsPushTask`, a batch of ``--batch`` episodes in
  lockstep (one scene per row), as the learners run it (eNAC's batch is 25).

Rounds interleave the three, so the machine's drift hits each alike. CPU seconds per
episode (this process, one torch thread). Run from the repo root:

    .venv/bin/python benchmarks/bench_physics_task.py [--episodes 50] [--batch 25] [--rounds 3]

Last line: one JSON object (median ms per episode of each way, and their ratios to
``push_path``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
import torch

from pushpath.config import load_config
from pushpath.pathstudy import PhysicsPushTask
from pushpath.scene import BulletPushEnv, PushScene
from pushpath.tasks import DTYPE

PATH_DEG = [(38.0 + 2 * k, -5.0 + k) for k in range(12)]


def per_episode_ms(run, episodes: int) -> float:
    started = time.process_time()
    run(episodes)
    return (time.process_time() - started) / episodes * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--batch", type=int, default=25)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    torch.set_num_threads(1)
    cfg = load_config([])
    scene = PushScene(cfg.scene, cfg.sensors)
    env = BulletPushEnv(config=cfg)
    task = PhysicsPushTask(cfg)
    (t0, t1), (a0, a1) = env.theta_range, env.alpha_range
    env_actions = [
        np.array([2 * (t - t0) / (t1 - t0) - 1, 2 * (a - a0) / (a1 - a0) - 1]) for t, a in PATH_DEG
    ]
    task_actions = torch.deg2rad(torch.tensor(PATH_DEG, dtype=DTYPE))

    def by_push_path(n: int) -> None:
        for _ in range(n):
            scene.push_path(PATH_DEG, 10.0 / 12)

    def by_env(n: int) -> None:
        for _ in range(n):
            env.reset()
            for action in env_actions:
                env.step(action)

    def by_task(n: int) -> None:
        for start in range(0, n, args.batch):
            rows = min(args.batch, n - start)
            states = task.reset(torch.zeros(rows, 3, dtype=DTYPE))
            for k in range(task.horizon):
                states, _ = task.step(states, task_actions[k].expand(rows, 2))

    ways = {"push_path": by_push_path, "env": by_env, "task": by_task}
    by_task(args.batch)  # builds the task's scenes outside the timing
    times: dict[str, list[float]] = {name: [] for name in ways}
    for _ in range(args.rounds):
        for name, run in ways.items():
            times[name].append(per_episode_ms(run, args.episodes))
    medians = {name: statistics.median(values) for name, values in times.items()}
    for name, value in medians.items():
        print(f"{name}: {value:.1f} ms CPU per 12-step episode")
    task.close()
    env.close()
    scene.close()
    print(
        json.dumps(
            {
                "ms_per_episode": {k: round(v, 2) for k, v in medians.items()},
                "ratio_to_push_path": {
                    k: round(v / medians["push_path"], 3) for k, v in medians.items()
                },
                "episodes": args.episodes,
                "batch": args.batch,
                "rounds": args.rounds,
            }
        )
    )


if __name__ == "__main__":
    main()
