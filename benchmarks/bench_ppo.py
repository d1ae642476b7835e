"""PPO's learners: stable-baselines3 one by one against one batch (pushpath.baselines.ppo_batched).

Trains ``--learners`` seeds of the visual condition for ``--episodes`` episodes (the
config's rollouts of 20) on the committed RBFN simulator (``results/surrogate``), first
each as its own SB3 model (:func:`~pushpath.baselines.ppo.train_ppo_learner`), then all as
one batch (:func:`~pushpath.baselines.ppo_batched.train_ppo_batch`), in one process on one
thread, and reports the seconds of each, per learner, their ratio, and how far the two
runs' returns are apart (they share the first rollout exactly, then differ by round-off
that learning amplifies). The step-06 run trains 30 seeds x 2 conditions x 1000 episodes.
Last line: one JSON object.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pandas as pd

import pushpath  # noqa: F401  (its numerical pins first)
from pushpath.baselines.ppo import train_ppo_learner
from pushpath.baselines.ppo_batched import train_ppo_batch
from pushpath.config import load_config
from pushpath.metrics.optimum import single_thread
from pushpath.surrogate import RBFNPushTask, Surrogate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--learners", type=int, default=6)
    parser.add_argument("--episodes", type=int, default=200)
    args = parser.parse_args()
    cfg = load_config([f"ppo.max_episodes={args.episodes}"])
    task = RBFNPushTask.from_config(Surrogate.load("results/surrogate"), cfg)
    seeds = list(range(args.learners))
    every, episodes, eval_seed = cfg.metrics.eval_every, cfg.metrics.eval_episodes, 0
    train_ppo_learner(task, cfg.reward, cfg.agent.gamma, cfg.ppo, 99, 0, 10)  # imports, warm-up
    with single_thread():
        start = time.perf_counter()
        one_by_one = [
            train_ppo_learner(
                task, cfg.reward, cfg.agent.gamma, cfg.ppo, seed, every, episodes, eval_seed
            ).log
            for seed in seeds
        ]
        sb3_s = time.perf_counter() - start
        start = time.perf_counter()
        batch, _, _ = train_ppo_batch(
            task, cfg.reward, cfg.agent.gamma, cfg.ppo, seeds, every, episodes, eval_seed
        )
        batch_s = time.perf_counter() - start
    sb3 = pd.concat(one_by_one, ignore_index=True)
    first = (sb3["update"] == 1).to_numpy()
    apart = np.abs(batch["return"].to_numpy() - sb3["return"].to_numpy())
    print(
        json.dumps(
            {
                "learners": args.learners,
                "episodes": args.episodes,
                "sb3_one_by_one_s": round(sb3_s, 2),
                "batch_s": round(batch_s, 2),
                "sb3_s_per_learner": round(sb3_s / args.learners, 2),
                "batch_s_per_learner": round(batch_s / args.learners, 2),
                "speedup": round(sb3_s / batch_s, 1),
                "max_return_gap_first_rollout": float(apart[first].max()),
                "max_return_gap": float(apart.max()),
                "mean_return_sb3": round(float(sb3["return"].mean()), 4),
                "mean_return_batch": round(float(batch["return"].mean()), 4),
            }
        )
    )


if __name__ == "__main__":
    main()
