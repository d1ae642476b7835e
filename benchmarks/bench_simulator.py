"""Throughput of the RBFN simulator: batched state-steps per second, and the one-episode env.

The machine's floor for the fused evaluation of a batch of ``BATCH`` states, measured in
the same run on one thread: ``exp`` alone in place on a preallocated ``(BATCH, J_total)``
tensor, and the three kernels the evaluation cannot avoid (``(BATCH, 4) @ (4, J)``,
``exp``, ``(BATCH, J) @ (J, 6)``) into preallocated outputs. ``fraction_of_floor`` is the
floor's time over the evaluation's (1: at the floor). The evaluation is timed for
several block sizes too (:data:`pushpath.surrogate.simulator.BLOCK_ROWS` is the default).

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
from pushpath.surrogate import RBFNPushTask, Surrogate, SurrogatePushEnv, fit_surrogate, simulator
from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

BATCH = 4096
BLOCK_SIZES = (128, 256, 512, 1024, 2048, BATCH)  # BATCH: one block, no blocking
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


def best_ms(function, repeats: int = 30) -> float:
    """The fastest of ``repeats`` calls, in ms (the least disturbed by other load)."""
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return 1e3 * min(times)


def floor_ms(fused: simulator.FusedApproximators, states: torch.Tensor) -> dict[str, float]:
    """The machine's floor for one evaluation of ``states`` (module doc), in ms: ``exp``
    alone, and the three kernels at their best block size; and, for comparison, the
    three kernels on the whole batch into fresh tensors (the evaluation before blocking)."""
    z_aug = torch.cat([states, torch.ones_like(states[:, :1])], dim=1)
    n_centres, n_out = fused.weights.shape
    whole = torch.zeros(len(states), n_centres, dtype=torch.float64)
    outputs = torch.empty(len(states), n_out, dtype=torch.float64)

    def kernels(rows: int) -> None:
        buffer = whole[:rows]
        for start in range(0, len(states), rows):
            stop = min(start + rows, len(states))
            block = buffer[: stop - start]
            torch.matmul(z_aug[start:stop], fused.exponent_rows, out=block).exp_()
            torch.matmul(block, fused.weights, out=outputs[start:stop])

    def fresh() -> None:
        (z_aug @ fused.exponent_rows).exp_() @ fused.weights

    by_block = {rows: best_ms(lambda rows=rows: kernels(rows)) for rows in BLOCK_SIZES}
    return {
        "exp_only": best_ms(whole.exp_),
        "matmul_exp_matmul": min(by_block.values()),
        "matmul_exp_matmul_fresh_tensors": best_ms(fresh),
    }


def evaluation_ms(surrogate: Surrogate, states: torch.Tensor, block_rows: int) -> float:
    """One fused evaluation of ``states`` with blocks of ``block_rows`` rows, in ms."""
    default = simulator.BLOCK_ROWS
    simulator.BLOCK_ROWS = block_rows
    try:
        fused = simulator.FusedApproximators(surrogate)
        return best_ms(lambda: fused(states))
    finally:
        simulator.BLOCK_ROWS = default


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
    generator = torch.Generator().manual_seed(1)
    low, high = task.state_low, task.state_high
    states = low + (high - low) * torch.rand(BATCH, 3, generator=generator, dtype=torch.float64)
    floor = floor_ms(task.approximators, states)
    by_block = {rows: evaluation_ms(surrogate, states, rows) for rows in BLOCK_SIZES}
    default_ms = by_block[simulator.BLOCK_ROWS]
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
                "floor_ms": {name: round(ms, 2) for name, ms in floor.items()},
                "evaluation_ms_by_block_rows": {n: round(ms, 2) for n, ms in by_block.items()},
                "block_rows": simulator.BLOCK_ROWS,
                "fraction_of_floor": round(floor["matmul_exp_matmul"] / default_ms, 2),
                "fraction_of_exp_floor": round(floor["exp_only"] / default_ms, 2),
                "speedup_over_fresh_tensors": round(
                    floor["matmul_exp_matmul_fresh_tensors"] / default_ms, 2
                ),
                "threads": torch.get_num_threads(),
            }
        )
    )


if __name__ == "__main__":
    main()
