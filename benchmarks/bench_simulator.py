"""Throughput of the RBFN simulator: batched state-steps per second, and the one-episode env.

Uses the fitted simulator in results/surrogate when it exists, else one fitted
on the synthetic grid (same network sizes as the default search picks there).
Runs on one core (torch.set_num_threads(1)). Last line: one JSON object.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import torch

from pushpath.config import load_config
from pushpath.surrogate import RBFNPushTask, Surrogate, SurrogatePushEnv, fit_surrogate
from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

BATCH = 4096
RESULTS = Path("results/surrogate")


def surrogate_for(cfg) -> tuple[Surrogate, str]:
    if (RESULTS / "rbfn.pt").is_file():
        return Surrogate.load(RESULTS), str(RESULTS)
    surrogate, _ = fit_surrogate(synthetic_frame(noise=1.0), PK_REF, cfg.rbfn)
    return surrogate, "synthetic grid"


def batched_steps_per_s(task: RBFNPushTask, batch: int, episodes: int) -> float:
    generator = torch.Generator().manual_seed(0)
    with torch.no_grad():
        start = time.perf_counter()
        for _ in range(episodes):
            states = task.reset(torch.randn(batch, 3, generator=generator, dtype=torch.float64))
            for _ in range(task.horizon):
                actions = 0.5 * torch.randn(batch, 2, generator=generator, dtype=torch.float64)
                states, _ = task.step(states, actions)
        elapsed = time.perf_counter() - start
    return batch * episodes * task.horizon / elapsed


def env_steps_per_s(env: SurrogatePushEnv, episodes: int) -> float:
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for episode in range(episodes):
        env.reset(seed=episode)
        for _ in range(env.task.horizon):
            env.step(rng.uniform(-1, 1, 2))
    return episodes * env.task.horizon / (time.perf_counter() - start)


def main() -> None:
    torch.set_num_threads(1)
    cfg = load_config()
    surrogate, source = surrogate_for(cfg)
    task = RBFNPushTask.from_config(surrogate, cfg)
    batched_steps_per_s(task, BATCH, 2)  # warm-up
    batched = batched_steps_per_s(task, BATCH, 20)
    single = batched_steps_per_s(task, 1, 200)
    env = SurrogatePushEnv.from_config(surrogate, cfg)
    env_rate = env_steps_per_s(env, 200)
    print(
        json.dumps(
            {
                "surrogate": source,
                "centres": {name: int(m.centres.shape[0]) for name, m in surrogate.models.items()},
                "batch": BATCH,
                "steps_per_s": round(batched),
                "batch1_steps_per_s": round(single),
                "batched_over_batch1": round(batched / single, 1),
                "env_steps_per_s": round(env_rate),
                "threads": torch.get_num_threads(),
            }
        )
    )


if __name__ == "__main__":
    main()
