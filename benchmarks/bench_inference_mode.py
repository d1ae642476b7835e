"""The learners and the CEM ceiling in torch's inference mode, against autograd's default mode.

REINFORCE and eNAC (their full budgets, the study's tables) and one CEM ceiling
(:func:`~pushpath.metrics.optimum.cem_optimum`, the visual condition) on the RBFN
simulator: the fitted one in ``results/surrogate`` (else one fitted on the synthetic grid).
Each is timed as the code runs it (``@torch.inference_mode()``) and through
``__wrapped__`` (the same function in the default mode, where every op does autograd's
bookkeeping though nothing is differentiated; the CEM's last step, its noisy evaluation,
stays in inference mode, so its ratio is slightly understated), side by side in
interleaved rounds (median seconds). The learners at a step-07 reading's batch (10 seeds x
2 conditions) and at the comparison's (30 x 2). ``same_bits``: whether both modes gave the
same parameters (learners) or actions and return (CEM).

One thread, under the numerical pins. Run from the repo root:

    .venv/bin/python benchmarks/bench_inference_mode.py [--rounds 3]

Last line: one JSON object.
"""

from __future__ import annotations

import pushpath  # noqa: F401  (first: its numerical pins act when numpy and torch load)

# isort: split
import argparse
import json
import statistics
import time

import torch
from bench_learning import rbfn_task  # benchmarks/ is on sys.path when this file runs as a script

from pushpath.agents import Learners, train_enac, train_reinforce
from pushpath.config import load_config
from pushpath.metrics.optimum import cem_optimum
from pushpath.tasks import return_weights

TRAIN = {"reinforce": train_reinforce, "nac": train_enac}


def timed(function, *args) -> tuple[float, object]:
    start = time.perf_counter()
    result = function(*args)
    return time.perf_counter() - start, result


def side_by_side(function, args: tuple, rounds: int, same) -> dict:
    """Median seconds of ``function`` (inference mode) and its ``__wrapped__`` (default mode)
    in interleaved rounds, their ratio and whether ``same(a, b)`` held in every round."""
    seconds = {"inference_mode_s": [], "default_mode_s": []}
    identical = True
    for _ in range(rounds):
        fast, a = timed(function, *args)
        slow, b = timed(function.__wrapped__, *args)
        seconds["inference_mode_s"].append(fast)
        seconds["default_mode_s"].append(slow)
        identical = identical and same(a, b)
    medians = {name: round(statistics.median(values), 2) for name, values in seconds.items()}
    ratio = medians["default_mode_s"] / medians["inference_mode_s"]
    return {**medians, "speedup": round(ratio, 2), "same_bits": identical}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    rounds = parser.parse_args().rounds
    torch.set_num_threads(1)
    cfg = load_config()
    task, source = rbfn_task(cfg)
    rewards = [load_config([f"reward={name}"]).reward for name in ("visual", "visual_haptic")]
    same_params = lambda a, b: torch.equal(a.params, b.params)  # noqa: E731
    learning = {}
    for seeds in (10, 30):
        learners = Learners.grid(range(seeds), rewards)
        for agent, train in TRAIN.items():
            agent_cfg = load_config([f"agent={agent}"]).agent
            key = f"{agent}_{seeds}x2"
            learning[key] = side_by_side(train, (task, agent_cfg, learners), rounds, same_params)
    k, end_factor = return_weights(rewards[0])
    ceiling = side_by_side(
        cem_optimum,
        (task, k, cfg.agent.gamma, end_factor, cfg.metrics),
        rounds,
        lambda a, b: torch.equal(a.actions, b.actions) and a.nominal_return == b.nominal_return,
    )
    print(
        json.dumps(
            {
                "task": f"RBFNPushTask ({source} surrogate)",
                "threads": torch.get_num_threads(),
                "rounds": rounds,
                **learning,
                "cem_ceiling": ceiling,
            }
        )
    )


if __name__ == "__main__":
    main()
