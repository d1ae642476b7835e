"""The claims' statistics: time of one reading's claim family, aggregates and Kaplan-Meier curves.

One reading = one criterion of a learned table of 30 seeds x 4 agents (REINFORCE with a
2000-episode budget, NAC, PPO, CMA-ES with 1000) x 2 reward conditions, synthetic times to
learn (exponential, some censored) and outcomes; the 10 claim tests of
:data:`pushpath.metrics.ALL_CLAIMS` and the aggregate table (8 IQM groups, 10 probabilities
of improvement, 2 measures each), at scipy's default 9999 bootstrap resamples and at 1999.
Run from the repo root:

    .venv/bin/python benchmarks/bench_claim_stats.py

Last line: one JSON object.
"""

from __future__ import annotations

import json
import time

import numpy as np
import pandas as pd

from pushpath.metrics import ALL_CLAIMS, aggregate_table, claim_family, not_yet_learned_curves

AGENTS = {
    "reinforce": (2000, 900.0),
    "nac": (1000, 250.0),
    "ppo": (1000, 600.0),
    "cmaes": (1000, 400.0),
}
SEEDS = 30


def learned_table() -> pd.DataFrame:
    rng = np.random.default_rng(0)
    rows = []
    for agent, (budget, scale) in AGENTS.items():
        for seed in range(SEEDS):
            base = rng.exponential(scale)
            for condition in ("visual", "visual_haptic"):
                episodes = int(np.clip(base + rng.normal(0, 30), 25, None)) // 25 * 25
                outcome = float(rng.uniform(0.3, 1.0))
                rows.append(
                    dict(agent=agent, condition=condition, seed=seed, criterion="task_outcome")
                    | dict(episodes_before_learned=min(episodes, budget), learned=episodes < budget)
                    | dict(budget=budget, final_outcome=outcome, auc_outcome=0.6 * outcome)
                )
    return pd.DataFrame(rows)


def seconds(function, *args, **kwargs) -> float:
    start = time.perf_counter()
    function(*args, **kwargs)
    return round(time.perf_counter() - start, 3)


def main() -> None:
    learned = learned_table()
    claim_family(learned, ALL_CLAIMS, n_resamples=99)  # imports, caches
    figures = {}
    for n in (9999, 1999):
        options = dict(seed=0, n_resamples=n)
        figures[str(n)] = {
            "claim_family": seconds(claim_family, learned, ALL_CLAIMS, **options),
            "aggregate_table": seconds(aggregate_table, learned, ALL_CLAIMS, **options),
        }
    figures["kaplan_meier"] = seconds(not_yet_learned_curves, learned, horizon=1000)
    print(json.dumps({"learners": len(learned), "tests": 10, "seconds": figures}))


if __name__ == "__main__":
    main()
