"""Jobs in worker processes forked from this one: no start-up imports, no pickled inputs.

A job is a joblib ``delayed`` call (``(function, args, kwargs)``). Where the platform can
fork (Linux), the workers are forked from the calling process once every job is known: they
inherit its imported modules (a fresh interpreter spends about 4 s importing torch, scipy and
the package) and the jobs' inputs as they are in memory, so only the index of a job goes to
a worker and only its result comes back pickled. Elsewhere the workers are spawned and the
calls pickled. Every pushpath process runs its math libraries on one thread
(:mod:`pushpath.numerics`), so no thread pool is forked half-way through its work.

A worker that dies (out of memory, a crash) stops the jobs with
:class:`~concurrent.futures.process.BrokenProcessPool`; an error in a job reaches the caller
as that error; leaving early (an error, Ctrl-C, a closed iterator) kills the workers at once.
"""

from __future__ import annotations

import itertools
import multiprocessing
import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

Call = tuple[Callable[..., Any], tuple, dict]
"""A job: joblib's ``delayed(function)(*args, **kwargs)``."""

_PENDING: dict[int, Sequence[Call]] = {}
"""Token -> the jobs of one running pool, read by that pool's forked workers."""
_tokens = itertools.count()


def start_method() -> str:
    """``fork`` where the platform has it, else ``spawn``."""
    return "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"


def n_workers(n_jobs: int, n_calls: int) -> int:
    """Worker processes for ``n_calls`` jobs: ``n_jobs`` (-1 or 0: one per core), at most one
    per job."""
    wanted = n_jobs if n_jobs > 0 else os.cpu_count() or 1
    return max(1, min(wanted, n_calls))


def run_jobs(
    calls: Sequence[Call], n_jobs: int, method: str | None = None, ordered: bool = True
) -> Iterator[Any]:
    """The results of ``calls`` in their order (``ordered=False``: as they finish), computed
    in ``n_workers(n_jobs, len(calls))`` worker processes, which start now (``method``: the
    start method, default :func:`start_method`); with ``n_jobs`` 1, in this process as the
    results are asked for."""
    calls = list(calls)
    if n_jobs == 1 or not calls:
        return (function(*args, **kwargs) for function, args, kwargs in calls)
    workers = n_workers(n_jobs, len(calls))
    method = method or start_method()
    token = next(_tokens)
    _PENDING[token] = calls  # before the fork: the workers see it
    before = set(multiprocessing.active_children())
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context(method))
    if method == "fork":
        futures = [pool.submit(_run_pending, token, i) for i in range(len(calls))]
    else:
        futures = [pool.submit(_run_call, call) for call in calls]
    started = set(multiprocessing.active_children()) - before  # forked at the first submit
    return _collect(futures if ordered else as_completed(futures), pool, started, token)


def _collect(futures, pool: ProcessPoolExecutor, workers: set, token: int) -> Iterator[Any]:
    finished = False
    try:
        for future in futures:
            yield future.result()
        finished = True
    finally:
        if not finished:  # a job failed or the caller left: stop the running ones too
            for worker in workers:
                worker.kill()
        # the pool's own thread reaps the workers: waiting for it, not joining them here,
        # leaves no worker whose end another thread has not yet recorded
        pool.shutdown(wait=True, cancel_futures=True)
        _PENDING.pop(token, None)


def _run_pending(token: int, index: int) -> Any:
    function, args, kwargs = _PENDING[token][index]
    return function(*args, **kwargs)


def _run_call(call: Call) -> Any:
    function, args, kwargs = call
    return function(*args, **kwargs)


def start_jobs(calls: Mapping[str, Call], n_jobs: int) -> Callable[[], dict[str, Any]]:
    """Start ``calls`` by name in worker processes (:func:`run_jobs`; ``n_jobs`` -1 or 0: one
    per core, 1: in this process when their results are asked for), in their order; the
    caller computes something else meanwhile. The returned function waits for them and gives
    name -> result (the same object on every call)."""
    results = run_jobs(list(calls.values()), n_jobs)
    done: dict[str, Any] = {}

    def wait() -> dict[str, Any]:
        if not done:  # all or nothing: a job that raised leaves no partial answer
            done.update(dict(zip(calls, results, strict=True)))
        return done

    return wait
