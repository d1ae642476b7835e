"""Named jobs in worker processes, started now and waited for later (joblib)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any


def start_jobs(calls: Mapping[str, Any], n_jobs: int) -> Callable[[], dict[str, Any]]:
    """Start joblib ``delayed`` calls, by name, in ``n_jobs`` worker processes (joblib's
    meaning: -1 one per core; 1 runs them in this process when their results are asked
    for), in their order; the caller computes something else meanwhile. The returned
    function waits for them and gives name -> result (the same object on every call)."""
    from joblib import Parallel

    results = Parallel(n_jobs=n_jobs, return_as="generator")(calls.values())
    done: dict[str, Any] = {}

    def wait() -> dict[str, Any]:
        if not done:  # all or nothing: a job that raised leaves no partial answer
            done.update(dict(zip(calls, results, strict=True)))
        return done

    return wait
