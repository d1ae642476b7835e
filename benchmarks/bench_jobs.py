"""Starting jobs in worker processes: forked from this process (``pushpath.jobs.run_jobs``)
against joblib's loky workers, which are fresh interpreters.

The jobs are what a step hands its workers at the smoke profile: short (``--job-s`` of
work each, default 0.5 s) and needing the package's learning code (torch, the agents), so
a loky worker imports it first. Both sides run the same jobs in the same number of workers
(``--workers``, default 2), alternating, from a process that has imported that code (as a
step's kernel has). ``loky_worker_cpu_s``: a loky worker's CPU seconds for its import and
its jobs, read from the worker itself. Run from the repo root:

    .venv/bin/python benchmarks/bench_jobs.py [--jobs 4] [--workers 2] [--rounds 3]

Last line: one JSON object.
"""

from __future__ import annotations

import pushpath  # noqa: F401  (first: its numerical pins act when numpy and torch load)

# isort: split
import argparse
import importlib
import json
import statistics
import time

from joblib import Parallel, delayed

import pushpath.agents  # noqa: F401  (the learning code a step's jobs run)
from pushpath.jobs import run_jobs


def busy_job(seconds: float) -> float:
    """Work for ``seconds`` of CPU with the learning code loaded; this process's CPU seconds
    so far (its imports included)."""
    importlib.import_module("pushpath.agents")  # a loky worker imports it here

    start = time.process_time()
    while time.process_time() - start < seconds:
        pass
    return time.process_time()


def forked(calls: list, workers: int) -> float:
    start = time.perf_counter()
    list(run_jobs(calls, workers))
    return time.perf_counter() - start


def loky(calls: list, workers: int) -> tuple[float, float]:
    start = time.perf_counter()
    # a fresh pool each round: a step's kernel starts its workers once
    results = Parallel(n_jobs=workers, backend="loky")(calls)
    seconds = time.perf_counter() - start
    from joblib.externals.loky import get_reusable_executor

    get_reusable_executor().shutdown(wait=True, kill_workers=True)
    return seconds, max(results)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=4, help="jobs per round")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--job-s", type=float, default=0.5, help="CPU seconds of work per job")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (median)")
    args = parser.parse_args()
    calls = [delayed(busy_job)(args.job_s) for _ in range(args.jobs)]
    seconds = {"fork_s": [], "loky_s": []}
    worker_cpu = []
    for _ in range(args.rounds):
        seconds["fork_s"].append(forked(calls, args.workers))
        wall, cpu = loky(calls, args.workers)
        seconds["loky_s"].append(wall)
        worker_cpu.append(cpu)
    medians = {k: round(statistics.median(v), 3) for k, v in seconds.items()}
    ideal = args.jobs * args.job_s / args.workers
    print(
        json.dumps(
            {
                **medians,
                "work_s_per_worker": ideal,
                "loky_over_fork": round(medians["loky_s"] / medians["fork_s"], 2),
                "loky_worker_cpu_s": round(statistics.median(worker_cpu), 2),
                "jobs": args.jobs,
                "workers": args.workers,
                "rounds": args.rounds,
            }
        )
    )


if __name__ == "__main__":
    main()
