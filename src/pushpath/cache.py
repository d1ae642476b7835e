"""Computations kept on disk, keyed by what they were computed from: a finished one is
loaded, not recomputed, while its inputs are the same (step 03's fit, step 07's jobs).

The inputs name everything the result depends on (data hashes, config hashes, the package's
code, :func:`libraries_and_pins`), so an entry is never stale: another input is another file.
Entries live under :func:`pushpath.config.paths.cache_dir` (``.cache/``, ignored by git).
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
from collections.abc import Callable
from pathlib import Path

import joblib

from .numerics import SWITCH, in_force

PACKAGE = Path(__file__).resolve().parent
"""The pushpath package, whose code (:func:`pushpath.files.tree_sha256`) keys most entries."""


def libraries_and_pins() -> list[str]:
    """The versions of the libraries whose numbers a cached result holds, and the kernels
    they run (:func:`pushpath.numerics.in_force`): a result computed under other pins, or
    none, is another entry, never loaded into a pinned run. Torch's thread count is left
    out: a job sets it to one for its work, after its key is made."""
    import numpy
    import pybullet
    import scipy
    import sklearn
    import torch

    return [
        str(pybullet.getAPIVersion()),
        numpy.__version__,
        scipy.__version__,
        sklearn.__version__,
        torch.__version__,
        json.dumps(_kernels(in_force()), sort_keys=True),
    ]


def _kernels(state: dict) -> dict:
    """``state`` without torch's thread count, the switch's default spelled out."""
    kept = {key: value for key, value in state.items() if key != "torch_threads"}
    kept[SWITCH] = kept.get(SWITCH) or "pinned"
    return kept


def cached(folder: Path, name: str, inputs: dict, compute: Callable[[], object]) -> object:
    """``compute()``, or its result kept in ``folder`` by an earlier call with the same
    ``inputs`` (JSON-serialisable). Written to a temporary file and renamed: a process killed
    mid-write leaves no entry; an entry that cannot be read is computed again (a warning)."""
    text = json.dumps(inputs, sort_keys=True, default=str)
    path = Path(folder) / f"{name}-{hashlib.sha256(text.encode()).hexdigest()[:16]}.joblib"
    if path.is_file():
        try:
            return joblib.load(path)
        except Exception as error:  # truncated or foreign: no result of these inputs
            warnings.warn(
                f"cache entry {path} is unreadable ({type(error).__name__}: {error}); "
                f"computing it again and replacing it",
                stacklevel=2,
            )
    result = compute()
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_suffix(f".{os.getpid()}.partial")
    joblib.dump(result, partial)
    partial.replace(path)
    return result
