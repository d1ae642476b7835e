"""The regressor simulators' groups in one pass per call against model by model.

Per kind (gp, thin_plate), fitted on the committed density data (``results/data``,
validated against the default config): seconds of one ``outcomes(states)`` call (what
the learners call, about 30,000 times per step-07 job) model by model
(``RegressorSimulator(..., one_pass=False)``: scipy's ``model(z)``, the GP through
:func:`~pushpath.surrogate.backends.gp_mean`) and in one pass
(:mod:`pushpath.surrogate.one_pass`), side by side in interleaved rounds (median), at the
learners' batches (10 and 20 rows, 256 in a step-07 job's evaluations) and CEM's 4096.

Exactness against each model's own library call (scipy's ``model(z)``, scikit-learn's
``predict``), per batch (1 to 10,000 rows; ``_outside``: half the box's size beyond each
side): the largest absolute difference, the largest relative to the value and to the
column's largest value, whether the outputs are the same bits, and how many rows are not.

``exp_ns_per_element``: numpy's and torch's float64 ``exp`` in place on 4 x 256 x 486
values (the GP's kernel values at 256 rows): what the GP's one pass would gain from
torch's, which is not bit-identical to the numpy ``exp`` scikit-learn uses.

One thread, under the numerical pins. Run from the repo root:

    .venv/bin/python benchmarks/bench_one_pass.py [--rounds 5]

Last line: one JSON object.
"""

from __future__ import annotations

import pushpath  # noqa: F401  (first: its numerical pins act when numpy and torch load)

# isort: split
import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np
import torch

from pushpath.config import ConfigFamily
from pushpath.density import load_dataset
from pushpath.metrics.optimum import single_thread
from pushpath.surrogate import RegressorSimulator, fit_simulator

DATA = Path("results/data")
KINDS = ("gp", "thin_plate")
TIMED_BATCHES = {10: 2000, 20: 1000, 256: 100, 4096: 8}
"""Rows per call -> calls per round."""
EXACTNESS_BATCHES = {"1": (1, 0.0), "20": (20, 0.0), "256": (256, 0.0), "4096": (4096, 0.0)}
EXACTNESS_BATCHES |= {"10000": (10000, 0.0), "20_outside": (20, 0.5), "4096_outside": (4096, 0.5)}
"""Name -> (rows, margin beyond each side of the box, as a share of its size)."""


def states(simulator, rows: int, margin: float, seed: int) -> torch.Tensor:
    """``(rows, 3)`` uniform over the simulator's box, widened by ``margin`` per side."""
    unit = np.random.default_rng(seed).uniform(-margin, 1.0 + margin, (rows, 3))
    return torch.from_numpy(simulator.low + unit * (simulator.high - simulator.low))


def library_outcomes(simulator, x: torch.Tensor) -> np.ndarray:
    """``(B, 6)``: each group's model called as its library documents, one after another."""
    z = simulator._normalise(x.numpy())
    outputs = []
    for model in simulator.models.values():
        predicted = model.predict(z) if simulator.kind == "gp" else model(z)
        outputs.append(predicted.reshape(len(z), -1))
    return np.hstack(outputs)


def exactness(one_pass, x: torch.Tensor) -> dict:
    one, reference = one_pass.outcomes(x).numpy(), library_outcomes(one_pass, x)
    difference = np.abs(one - reference)
    return {
        "max_abs": float(difference.max()),
        "max_rel": float((difference / np.abs(reference)).max()),
        "max_over_column_scale": float((difference / np.abs(reference).max(axis=0)).max()),
        "bit_identical": bool(np.array_equal(one, reference)),
        "rows_differing": int((one != reference).any(axis=1).sum()),
    }


def call_us(simulator, x: torch.Tensor, calls: int) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        simulator.outcomes(x)
    return 1e6 * (time.perf_counter() - start) / calls


def exp_ns_per_element(rounds: int) -> dict:
    values = -np.random.default_rng(0).uniform(0.0, 40.0, (4, 256, 486))
    work = np.empty_like(values)
    tensor = torch.from_numpy(work)
    times = {"numpy": [], "torch": []}
    for _ in range(rounds):
        for name, exp in (("numpy", lambda: np.exp(work, out=work)), ("torch", tensor.exp_)):
            elapsed = 0.0
            for _ in range(50):
                np.copyto(work, values)
                start = time.perf_counter()
                exp()
                elapsed += time.perf_counter() - start
            times[name].append(1e9 * elapsed / 50 / values.size)
    medians = {name: round(statistics.median(t), 2) for name, t in times.items()}
    return {**medians, "numpy_over_torch": round(medians["numpy"] / medians["torch"], 2)}


def bench(kind: str, frame, meta, rounds: int) -> dict:
    cfg = ConfigFamily([f"surrogate={kind}"]).cfg
    one_pass = fit_simulator(cfg, frame, np.array(meta["pk_ref"]), meta["content_sha256"])
    per_model = RegressorSimulator(
        kind, one_pass.models, one_pass.low, one_pass.high, one_pass.pk_ref, one_pass=False
    )
    timings = {}
    for rows, calls in TIMED_BATCHES.items():
        x = states(one_pass, rows, 0.0, seed=rows)
        per_model.outcomes(x), one_pass.outcomes(x)  # warm-up
        times = {"per_model": [], "one_pass": []}
        for _ in range(rounds):
            times["per_model"].append(call_us(per_model, x, calls))
            times["one_pass"].append(call_us(one_pass, x, calls))
        per_call = {f"{path}_us": round(statistics.median(t), 1) for path, t in times.items()}
        speedup = per_call["per_model_us"] / per_call["one_pass_us"]
        timings[f"batch{rows}"] = {**per_call, "speedup": round(speedup, 2)}
        print(kind, rows, timings[f"batch{rows}"], flush=True)
    exact = {
        name: exactness(one_pass, states(one_pass, rows, margin, seed=1))
        for name, (rows, margin) in EXACTNESS_BATCHES.items()
    }
    print(kind, "exactness", exact, flush=True)
    return {"per_call": timings, "exactness": exact}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    frame, meta = load_dataset(DATA, ConfigFamily().cfg)
    with single_thread():
        results = {kind: bench(kind, frame, meta, args.rounds) for kind in KINDS}
        exp = exp_ns_per_element(args.rounds)
    print("exp ns per element", exp)
    print(json.dumps({"data": str(DATA), "rounds": args.rounds, **results, "exp_ns": exp}))


if __name__ == "__main__":
    main()
