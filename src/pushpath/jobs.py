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
    """Worker processes for ``n_calls`` jobs: ``n_jobs``, where 0 and -1 mean one per core
    and -2 all cores but one (as in joblib), at most one per job."""
    cores = os.cpu_count() or 1
    wanted = n_jobs if n_jobs > 0 else cores if n_jobs == 0 else cores + 1 + n_jobs
    return max(1, min(wanted, n_calls))


def run_jobs(
    calls: Sequence[Call], n_jobs: int, method: str | None = None, ordered: bool = True
) -> Iterator[Any]:
    """The results of ``calls`` in their order (``ordered=False``: as they finish), computed
    in ``n_workers(n_jobs, len(calls))`` worker processes, which start now (``method``: the
    start method, default :func:`start_method`); with ``n_jobs`` 1, in this process as the
    results are asked for. Closing the iterator (or dropping it) kills the workers."""
    calls = list(calls)
    if n_jobs == 1 or not calls:
        return (_run_call(call) for call in calls)  # a generator: BackgroundJobs closes it
    method = method or start_method()
    token = next(_tokens)
    _PENDING[token] = calls  # before the fork: the workers see it
    before = set(multiprocessing.active_children())
    pool = ProcessPoolExecutor(
        n_workers(n_jobs, len(calls)), mp_context=multiprocessing.get_context(method)
    )
    try:
        if method == "fork":
            futures = [pool.submit(_run_pending, token, i) for i in range(len(calls))]
        else:
            futures = [pool.submit(_run_call, call) for call in calls]
    except BaseException:  # a fork that failed, Ctrl-C: no worker waits on for work
        _end(pool, set(multiprocessing.active_children()) - before, token, kill=True)
        raise
    started = set(multiprocessing.active_children()) - before  # forked at the first submit
    results = _collect(futures if ordered else as_completed(futures), pool, started, token)
    next(results)  # into its try: from now on closing it or dropping it ends the workers
    return results


def _collect(futures, pool: ProcessPoolExecutor, workers: set, token: int) -> Iterator[Any]:
    finished = False
    try:
        yield None  # primed by run_jobs
        for future in futures:
            yield future.result()
        finished = True
    finally:  # a job failed or the caller left before the end: stop the running ones too
        _end(pool, workers, token, kill=not finished)


def _end(pool: ProcessPoolExecutor, workers: set, token: int, kill: bool) -> None:
    if kill:
        for worker in workers:
            worker.kill()
    # the pool's thread, when it started, reaps the workers: joining them only once it has
    # ended leaves no worker whose end another thread has not yet recorded
    pool.shutdown(wait=True, cancel_futures=True)
    for worker in workers:
        worker.join()
    _PENDING.pop(token, None)


def _run_pending(token: int, index: int) -> Any:
    return _run_call(_PENDING[token][index])


def _run_call(call: Call) -> Any:
    function, args, kwargs = call
    return function(*args, **kwargs)


class BackgroundJobs:
    """Jobs started by name in worker processes while the caller computes something else;
    calling it waits for them. Closing it, or leaving its ``with`` block, kills the workers
    of the jobs not yet finished (an error in the caller's own work does not wait for them)."""

    def __init__(self, calls: Mapping[str, Call], n_jobs: int):
        self._names = list(calls)
        self._results = run_jobs(list(calls.values()), n_jobs)
        self._done: dict[str, Any] = {}

    def __call__(self) -> dict[str, Any]:
        """Name -> result, in the calls' order (the same object on every call)."""
        if not self._done:  # all or nothing: a job that raised leaves no partial answer
            self._done.update(dict(zip(self._names, self._results, strict=True)))
        return self._done

    def close(self) -> None:
        self._results.close()

    def __enter__(self) -> BackgroundJobs:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def start_jobs(calls: Mapping[str, Call], n_jobs: int) -> BackgroundJobs:
    """Start ``calls`` by name in worker processes (:func:`run_jobs`; ``n_jobs`` -1 or 0: one
    per core, 1: in this process when their results are asked for), in their order."""
    return BackgroundJobs(calls, n_jobs)
