"""Which thread count is fastest for pushpath's work on this machine: one torch and BLAS
thread per process (what the pins give every process) against two, under the same pinned
kernels, side by side.

Two ways the work runs in the project:

- ``alone``: one process has the machine, as ``pushpath train``, a notebook's in-process
  training (steps 03-05) or a single Hydra job;
- ``pair``: two processes at once, as the worker processes of steps 01, 06 and 07, the
  learning steps' extra runs beside the study's table, and the sweeps' jobs.

The work is :func:`bench_numerics.work` (the RBFN's cross-validated fit, the simulator's
batched steps, 60 REINFORCE and 60 eNAC learners for 200 episodes). Two threads are the
pins with ``OMP_NUM_THREADS`` (and MKL's, OpenBLAS's) set to 2: the same kernels, so only
the thread count differs. Rounds interleave the settings so that the machine's drift hits
each alike. Run from the repo root:

    .venv/bin/python benchmarks/bench_threads.py [--rounds 2]

Last line: one JSON object (median seconds per setting and work; for ``pair`` the mean of
the two processes; ratios of 2 threads to 1).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

import bench_numerics  # benchmarks/ is on sys.path when this file runs as a script

THREADS = bench_numerics.THREADS


def environment(threads: int) -> dict[str, str]:
    """The pins' kernels at ``threads`` threads (``native`` so the pins' 1 is not written
    back over the count; every other pin set explicitly)."""
    from pushpath.numerics import pins

    return {"PUSHPATH_NUMERICS": "native"} | pins() | dict.fromkeys(THREADS, str(threads))


def start(env_vars: dict[str, str]) -> subprocess.Popen:
    """``bench_numerics.work()`` in a fresh process under the caller's environment with
    ``env_vars`` replacing its numerical settings."""
    pinned = {"PUSHPATH_NUMERICS", "MKL_CBWR", "ATEN_CPU_CAPABILITY", *THREADS}
    env = {k: v for k, v in bench_numerics.CALLER_ENV.items() if k not in pinned} | env_vars
    command = [sys.executable, bench_numerics.__file__, "--work"]
    return subprocess.Popen(command, env=env, stdout=subprocess.PIPE, text=True)


def finish(process: subprocess.Popen) -> dict:
    out, _ = process.communicate()
    if process.returncode:
        raise RuntimeError(f"bench_numerics --work exited {process.returncode}")
    return json.loads(out.strip().splitlines()[-1])


def measure(threads: int, processes: int) -> dict[str, float]:
    """Seconds per work item, the mean over ``processes`` run at once, and their wall."""
    begin = time.perf_counter()
    running = [start(environment(threads)) for _ in range(processes)]
    results = [finish(p) for p in running]
    wall = time.perf_counter() - begin
    for result in results:
        if result["threads"] != str(threads):
            raise RuntimeError(f"asked for {threads} torch threads, got {result['threads']}")
    keys = results[0]["timings"]
    timing = {k: statistics.mean(r["timings"][k] for r in results) for k in keys}
    return timing | {"wall_s": wall}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    settings = {
        f"{mode}_{threads}_thread{'s' * (threads > 1)}": (threads, processes)
        for mode, processes in (("alone", 1), ("pair", 2))
        for threads in (1, 2)
    }
    runs: dict[str, list[dict]] = {name: [] for name in settings}
    for _ in range(args.rounds):
        for name, (threads, processes) in settings.items():
            runs[name].append(measure(threads, processes))
    medians = {
        name: {k: round(statistics.median(r[k] for r in rs), 2) for k in rs[0]}
        for name, rs in runs.items()
    }
    ratios = {
        mode: {
            k: round(medians[f"{mode}_2_threads"][k] / medians[f"{mode}_1_thread"][k], 2)
            for k in medians[f"{mode}_1_thread"]
        }
        for mode in ("alone", "pair")
    }
    print(json.dumps({"rounds": args.rounds, "median_s": medians, "two_over_one": ratios}))


if __name__ == "__main__":
    main()
