"""Learning throughput: 30 seeds x 2 reward conditions batched, against one learner at a time.

Both agents with their full budgets (REINFORCE 2000, eNAC 1000 episodes) and
the study's tables, on one core (``torch.set_num_threads(1)``), on two tasks:
the push-shaped linear-quadratic task
(:class:`pushpath.tasks.lqr.LinearQuadraticTask`, key ``lqr``) and the RBFN
simulator (:class:`pushpath.surrogate.RBFNPushTask`, key ``rbfn``; the fitted
simulator in results/surrogate when it exists, else one fitted on the
synthetic grid, which takes a few seconds first). The batched run trains all 60 learners in one
batch, as the training app does. The sequential variant trains the same
learners one at a time; it is timed on the first ``SEQUENTIAL_LEARNERS``
learners (full budget each) and extrapolated linearly to all 60 (each
learner's cost does not depend on the others). Run from the repo root:

    .venv/bin/python benchmarks/bench_learning.py

Last line: one JSON object.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import torch

from pushpath.agents import Learners, train_enac, train_reinforce
from pushpath.config import load_config
from pushpath.tasks.lqr import LinearQuadraticTask

SEEDS = 30
SEQUENTIAL_LEARNERS = 4
SURROGATE = Path("results/surrogate")
TRAIN = {"reinforce": train_reinforce, "nac": train_enac}


def timed(function, *args) -> float:
    start = time.perf_counter()
    function(*args)
    return time.perf_counter() - start


def rbfn_task(cfg):
    from pushpath.surrogate import RBFNPushTask, Surrogate, fit_surrogate
    from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

    if (SURROGATE / "rbfn.pt").is_file():
        surrogate, source = Surrogate.load(SURROGATE), str(SURROGATE)
    else:
        surrogate, source = (
            fit_surrogate(synthetic_frame(noise=1.0), PK_REF, cfg.rbfn)[0],
            "synthetic",
        )
    return RBFNPushTask.from_config(surrogate, cfg), source


def bench_agent(agent: str, task, learners: Learners) -> dict:
    cfg = load_config([f"agent={agent}"]).agent
    train = TRAIN[agent]
    episodes = cfg.max_episodes
    batched_s = timed(train, task, cfg, learners)
    subset = range(SEQUENTIAL_LEARNERS)
    sequential_subset_s = sum(timed(train, task, cfg, learners.subset([i])) for i in subset)
    sequential_s = sequential_subset_s * len(learners) / SEQUENTIAL_LEARNERS
    batched_rate = len(learners) * episodes / batched_s
    sequential_rate = SEQUENTIAL_LEARNERS * episodes / sequential_subset_s
    return {
        "episodes_per_learner": episodes,
        "learners": len(learners),
        "batched_s": round(batched_s, 2),
        "batched_episodes_per_s": round(batched_rate),
        "sequential_episodes_per_s": round(sequential_rate),
        "sequential_s_extrapolated": round(sequential_s, 1),
        "ratio": round(batched_rate / sequential_rate, 1),
    }


def bench_task(task, learners: Learners) -> dict:
    warm = learners.subset([0])
    for agent, train in TRAIN.items():  # warm-up: first calls of the torch kernels
        train(task, load_config([f"agent={agent}", "agent.max_episodes=30"]).agent, warm)
    results = {agent: bench_agent(agent, task, learners) for agent in TRAIN}
    total = sum(r["batched_s"] for r in results.values())
    return {
        **results,
        "total_batched_s": round(total, 2),
        "goal_total_under_60_s": total < 60.0,
        "goal_ratio_at_least_30": all(r["ratio"] >= 30 for r in results.values()),
    }


def main() -> None:
    torch.set_num_threads(1)
    cfg = load_config()
    rewards = [load_config([f"reward={name}"]).reward for name in ("visual", "visual_haptic")]
    learners = Learners.grid(range(SEEDS), rewards)
    lqr = LinearQuadraticTask.default(horizon=cfg.agent.horizon)
    rbfn, source = rbfn_task(cfg)
    print(
        json.dumps(
            {
                "threads": torch.get_num_threads(),
                "seeds": SEEDS,
                "conditions": [r.name for r in rewards],
                "sequential": (
                    f"timed on {SEQUENTIAL_LEARNERS} learners one at a time (full budget), "
                    f"extrapolated linearly to {len(learners)}"
                ),
                "lqr": {"task": "LinearQuadraticTask.default (S=3, A=2, H=12)"}
                | bench_task(lqr, learners),
                "rbfn": {"task": f"RBFNPushTask ({source} surrogate)"} | bench_task(rbfn, learners),
            }
        )
    )


if __name__ == "__main__":
    main()
