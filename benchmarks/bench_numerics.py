"""What the numerical pins cost: the same work under the pins and under the libraries' own
choices, side by side, each in fresh processes (the pins act when torch and numpy load).

Settings (:mod:`pushpath.numerics`), rounds interleaved so that the machine's drift hits
each alike:

- ``native``: ``PUSHPATH_NUMERICS=native``, the libraries' own CPU dispatch and threads;
- ``native_1_thread``: the same with one thread (separates the threads' share);
- ``pinned``: the pins (MKL's COMPATIBLE branch, ATen avx2, OpenBLAS Haswell, 1 thread);
- ``pinned_aten_default``: the pins with ATen's scalar ``default`` kernels (the choice not
  taken: the pins' value on a CPU without AVX2);
- ``pinned_numpy_own_loops``: the pins with numpy's own choice of loops (on an AVX-512 CPU
  its AVX-512 ``exp`` and ``log``; elsewhere the same as ``pinned``).

Work per process: the RBFN's cross-validated fit on the committed grid (step 03's core),
the simulator's batched steps (4096 rows x 12 steps, as ``bench_simulator``), and 60
REINFORCE and 60 eNAC learners batched (30 seeds x 2 rewards) for 200 episodes each on the
committed simulator; then the GP simulator (numpy's loops, through scikit-learn): its fit
from the committed grid and 2 x 4096 of its episodes. Run from the repo root:

    .venv/bin/python benchmarks/bench_numerics.py [--rounds 3]

Last line: one JSON object (median seconds per setting and work, ratios to ``native``).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

THREADS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")
CALLER_ENV = dict(os.environ)
"""The environment before ``import pushpath`` wrote its pins into this process's."""


def settings() -> dict[str, dict[str, str]]:
    """Each setting's environment (its variables replace the caller's)."""
    from pushpath.numerics import NUMPY_DISABLE, pins

    native = {"PUSHPATH_NUMERICS": "native"}
    return {
        "native": native,
        "native_1_thread": native | dict.fromkeys(THREADS, "1"),
        "pinned": {"PUSHPATH_NUMERICS": "pinned"},
        "pinned_aten_default": native | pins() | {"ATEN_CPU_CAPABILITY": "default"},
        "pinned_numpy_own_loops": native | {k: v for k, v in pins().items() if k != NUMPY_DISABLE},
    }


EPISODES = 200
PINNED = (
    *("MKL_CBWR", "ATEN_CPU_CAPABILITY", "OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES"),
    *("OMP_NUM_THREADS", "numpy_dispatch"),
)


def work() -> dict:
    """One process's timings (seconds), under whatever its environment pins."""
    import numpy as np

    from pushpath.agents import Learners, train_enac, train_reinforce
    from pushpath.config import load_config
    from pushpath.density import load_dataset
    from pushpath.numerics import in_force
    from pushpath.surrogate import RBFNPushTask, Surrogate, fit_surrogate, load_simulator

    cfg = load_config()
    frame, meta = load_dataset("results/data")
    timings = {}
    start = time.perf_counter()
    fit_surrogate(frame, np.array(meta["pk_ref"]), cfg.rbfn)
    timings["rbfn_fit_s"] = time.perf_counter() - start

    task = RBFNPushTask.from_config(Surrogate.load("results/surrogate"), cfg)
    timings["simulator_10x4096_episodes_s"] = _episodes(task, 10)

    gp_cfg = load_config(["surrogate=gp"])
    start = time.perf_counter()
    gp = load_simulator(gp_cfg, "results/surrogate", "results/data")
    timings["gp_fit_s"] = time.perf_counter() - start
    timings["gp_simulator_2x4096_episodes_s"] = _episodes(RBFNPushTask.from_config(gp, gp_cfg), 2)

    rewards = [load_config([f"reward={name}"]).reward for name in ("visual", "visual_haptic")]
    learners = Learners.grid(range(30), rewards)
    for agent, train in (("reinforce", train_reinforce), ("nac", train_enac)):
        agent_cfg = load_config([f"agent={agent}", f"agent.max_episodes={EPISODES}"]).agent
        start = time.perf_counter()
        train(task, agent_cfg, learners)
        timings[f"{agent}_60x{EPISODES}_s"] = time.perf_counter() - start
    state = in_force()
    return {
        "timings": timings,
        "capability": state.get("torch_cpu_capability"),
        "threads": state.get("torch_threads"),
        "env": {name: state.get(name) for name in PINNED},
    }


def _episodes(task, batches: int) -> float:
    """Seconds for ``batches`` x 4096 random episodes of ``task``."""
    import torch

    generator = torch.Generator().manual_seed(0)
    with torch.no_grad():
        start = time.perf_counter()
        for _ in range(batches):
            states = task.reset(torch.randn(4096, 3, generator=generator, dtype=torch.float64))
            for _ in range(task.horizon):
                actions = 0.5 * torch.randn(4096, 2, generator=generator, dtype=torch.float64)
                states, _ = task.step(states, actions)
        return time.perf_counter() - start


def run_setting(environment: dict[str, str]) -> dict:
    """``work()`` in a fresh process under ``environment``."""
    pinned = {"PUSHPATH_NUMERICS", "MKL_CBWR", "ATEN_CPU_CAPABILITY", *THREADS}
    env = {key: value for key, value in CALLER_ENV.items() if key not in pinned}
    env.update(environment)
    out = subprocess.run(
        [sys.executable, __file__, "--work"], env=env, capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--work", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.work:
        # pushpath before work() loads torch and numpy: they read the pins when they load
        import pushpath  # noqa: F401

        print(json.dumps(work()))
        return
    environments = settings()
    runs: dict[str, list[dict]] = {name: [] for name in environments}
    for _ in range(args.rounds):
        for name, environment in environments.items():
            runs[name].append(run_setting(environment))
    medians = {
        name: {
            key: round(statistics.median(r["timings"][key] for r in results), 3)
            for key in results[0]["timings"]
        }
        for name, results in runs.items()
    }
    ratios = {
        name: {key: round(value / medians["native"][key], 2) for key, value in timing.items()}
        for name, timing in medians.items()
        if name != "native"
    }
    print(
        json.dumps(
            {
                "rounds": args.rounds,
                "median_s": medians,
                "ratio_to_native": ratios,
                "settings": {
                    name: {k: results[0][k] for k in ("capability", "threads", "env")}
                    for name, results in runs.items()
                },
            }
        )
    )


if __name__ == "__main__":
    main()
