"""The RBFN simulator's cross-validated fit: per-candidate search vs the shared-work search.

On the committed data set (results/data) and the default ``rbfn`` config, side by side in
one run: the reference search (every candidate of every approximator fitted on its own,
as before: :func:`~pushpath.surrogate.crossval.per_candidate_held_out`) and the search
``fit_surrogate`` runs (:func:`~pushpath.surrogate.grid_fit.closed_form_held_out`), with
whether their CV tables, choices and held-out predictions are bit-identical; then one
whole ``fit_surrogate`` and whether its weights equal results/surrogate/rbfn.pt (fitted
with torch's default thread count: other counts may differ in the last bits).

``--threads N`` sets torch's thread count (default: torch's own). Last line: one JSON object.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch

from pushpath.config import ConfigFamily
from pushpath.density import load_dataset
from pushpath.surrogate import fit_surrogate
from pushpath.surrogate.crossval import best_candidate, per_candidate_held_out
from pushpath.surrogate.grid_fit import candidate_grid, closed_form_held_out
from pushpath.surrogate.model import anchored_data, training_set

DATA, WEIGHTS = Path("results/data"), Path("results/surrogate/rbfn.pt")


def timed(function, *args):
    start = time.perf_counter()
    result = function(*args)
    return result, time.perf_counter() - start


def same_search(a, b) -> bool:
    return a.best == b.best and a.table.equals(b.table) and np.array_equal(a.held_out, b.held_out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=None, help="torch threads")
    args = parser.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    rbfn_cfg = ConfigFamily().cfg.rbfn
    frame, meta = load_dataset(DATA)
    pk_ref = np.array(meta["pk_ref"])
    data = anchored_data(training_set(frame, pk_ref), rbfn_cfg.folds, rbfn_cfg.fit_seed)
    x, splits, n, low, high = data.x, data.splits, data.n_measured, data.low, data.high
    targets = data.targets
    grid = (rbfn_cfg.centre_counts, rbfn_cfg.betas, rbfn_cfg.ridges)
    candidates, seed = candidate_grid(*grid), rbfn_cfg.fit_seed
    y = list(targets.values())

    new, new_s = timed(closed_form_held_out, x, y, splits, low, high, *grid, seed)
    old, old_s = timed(per_candidate_held_out, x, y, splits, low, high, candidates, seed)
    identical = all(
        same_search(best_candidate(candidates, a, t[:n]), best_candidate(candidates, b, t[:n]))
        for a, b, t in zip(old, new, y, strict=True)
    )
    (surrogate, _), fit_s = timed(fit_surrogate, frame, pk_ref, rbfn_cfg)
    committed = torch.load(WEIGHTS, weights_only=True) if WEIGHTS.is_file() else None
    matches_committed = committed is not None and all(
        torch.equal(value, committed[f"{name}.{key}"])
        for name, model in surrogate.models.items()
        for key, value in model.state_dict().items()
    )
    print(
        json.dumps(
            {
                "rows": int(len(x)),
                "measured_rows": int(n),
                "candidates": len(candidates),
                "folds": len(splits),
                "approximators": len(targets),
                "threads": torch.get_num_threads(),
                "old_search_s": round(old_s, 2),
                "new_search_s": round(new_s, 2),
                "old_over_new": round(old_s / new_s, 1),
                "identical": bool(identical),
                "fit_surrogate_s": round(fit_s, 2),
                "weights_equal_committed": bool(matches_committed),
            }
        )
    )


if __name__ == "__main__":
    main()
