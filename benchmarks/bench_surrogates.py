"""The simulator choices side by side: fit time on the committed data and one sweep cell.

Per ``surrogate`` kind (rbfn, gp, thin_plate), on the committed density data
(``results/data``, validated against the default config): seconds to fit the simulator
(:func:`pushpath.surrogate.fit_simulator`; the RBFN's includes its CV search), seconds
of one ``step_rewards`` call at the learners' batch (10 seeds x 2 conditions) and at
CEM's population, and seconds of one REINFORCE cell
(:func:`pushpath.readings.cell.run_cell`: 10 seeds x both conditions, with the CEM optima
and the evaluations), each with its ratio to the RBFN's. ``gp_sklearn_predict``: the GP
simulator evaluated model by model through ``GaussianProcessRegressor.predict`` instead of
in one pass (:mod:`pushpath.surrogate.one_pass`; the same bits; both paths' per-call times
side by side: ``bench_one_pass.py``).
One thread (as run_cell runs). Arguments: the kinds to run (default all). Last line: one
JSON object.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import torch

from pushpath.config import ConfigFamily
from pushpath.density import load_dataset
from pushpath.metrics.optimum import single_thread
from pushpath.readings.cell import run_cell
from pushpath.surrogate import RBFNPushTask, RegressorSimulator, fit_simulator

DATA = Path("results/data")
KINDS = ("rbfn", "gp", "gp_sklearn_predict", "thin_plate")


class SklearnPredict(RegressorSimulator):
    """A fitted GP simulator evaluated through scikit-learn's ``predict`` (with its checks)."""

    def predict(self, name: str, x: np.ndarray) -> np.ndarray:
        return self.models[name].predict(self._normalise(x)).reshape(len(x), -1)


CELL = ["+arm=reinforce_lr_5e-3", "n_seeds=10"]


def call_seconds(task: RBFNPushTask, batch: int, calls: int) -> float:
    """Mean seconds of one ``step_rewards`` call on ``batch`` random in-range states."""
    generator = torch.Generator().manual_seed(0)
    unit = torch.rand(batch, 3, generator=generator, dtype=torch.float64)
    states = task.state_low + unit * (task.state_high - task.state_low)
    task.step_rewards(states)  # warm-up
    start = time.perf_counter()
    for _ in range(calls):
        task.step_rewards(states)
    return (time.perf_counter() - start) / calls


def bench(kind: str, frame, meta) -> dict:
    family = ConfigFamily([*CELL, f"surrogate={kind.removesuffix('_sklearn_predict')}"])
    start = time.perf_counter()
    simulator = fit_simulator(family.cfg, frame, np.array(meta["pk_ref"]), meta["content_sha256"])
    fit = time.perf_counter() - start
    if kind == "gp_sklearn_predict":
        simulator = SklearnPredict(
            simulator.kind,
            simulator.models,
            simulator.low,
            simulator.high,
            simulator.pk_ref,
            one_pass=False,
        )
    task = RBFNPushTask.from_config(simulator, family.cfg)
    population = family.cfg.metrics.cem_population
    start = time.perf_counter()
    cell = run_cell(family, simulator)
    return {
        "fit_s": round(fit, 2),
        "step_rewards_batch20_us": round(1e6 * call_seconds(task, 20, 500), 1),
        f"step_rewards_batch{population}_us": round(1e6 * call_seconds(task, population, 100), 1),
        "cell_s": round(time.perf_counter() - start, 1),
        "visual_optimum_deg": round(cell.visual_optimum.visual_outcome, 3),
    }


def main(kinds=KINDS) -> None:
    frame, meta = load_dataset(DATA, ConfigFamily().cfg)
    results = {}
    with single_thread():
        for kind in kinds:
            results[kind] = bench(kind, frame, meta)
            print(kind, results[kind], flush=True)
    if "rbfn" in results:
        for kind in results:
            for key in ("fit_s", "cell_s", "step_rewards_batch20_us"):
                results[kind][f"{key}_over_rbfn"] = round(
                    results[kind][key] / results["rbfn"][key], 2
                )
    print(json.dumps({"data": str(DATA), "cell": CELL, "surrogates": results}))


if __name__ == "__main__":
    main(sys.argv[1:] or KINDS)
