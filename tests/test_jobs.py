"""Named background jobs (pushpath.jobs)."""

from __future__ import annotations

import multiprocessing
import os
import time
from concurrent.futures.process import BrokenProcessPool

import pytest
from joblib import delayed

from pushpath import jobs
from pushpath.jobs import n_workers, run_jobs, start_jobs, start_method


def square_and_pid(x: int) -> tuple[int, int]:
    return x * x, os.getpid()


def touch_after(path: str, seconds: float) -> str:
    import time
    from pathlib import Path

    time.sleep(seconds)
    Path(path).touch()
    return path


def test_jobs_start_before_anyone_waits(tmp_path):
    import time

    marker = tmp_path / "started"
    wait = start_jobs({"touch": delayed(touch_after)(str(marker), 0.1)}, 2)
    deadline = time.monotonic() + 60
    while not marker.exists():  # the worker runs it though nobody asked for the result
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert wait() == {"touch": str(marker)}


def test_named_results_are_the_same_in_this_process_or_workers():
    calls = {name: delayed(square_and_pid)(x) for name, x in [("b", 3), ("a", 2), ("c", 5)]}
    here, there = start_jobs(calls, 1)(), start_jobs(calls, 2)
    assert list(here) == ["b", "a", "c"]
    assert {name: value for name, (value, _) in here.items()} == {"b": 9, "a": 4, "c": 25}
    assert {pid for _, pid in here.values()} == {os.getpid()}
    waited = there()
    assert {name: value for name, (value, _) in waited.items()} == {"b": 9, "a": 4, "c": 25}
    assert os.getpid() not in {pid for _, pid in waited.values()}
    assert there() is waited  # waiting again gives the same results


@pytest.mark.parametrize("n_jobs", [1, 2])
def test_the_jobs_close_with_their_block_in_this_process_or_workers(n_jobs):
    calls = {"a": delayed(square_and_pid)(2)}
    with start_jobs(calls, n_jobs) as started:
        assert started()["a"][0] == 4


def apply(function, value):
    return function(value), os.getpid()


def sleep_then(seconds: float, value):
    import time

    time.sleep(seconds)
    return value


def fail(message: str):
    raise ValueError(message)


def die():
    os._exit(3)


def test_results_come_in_the_calls_order_whatever_finishes_first():
    calls = [delayed(sleep_then)(s, i) for i, s in enumerate([0.3, 0.0, 0.1])]
    assert list(run_jobs(calls, 2)) == [0, 1, 2]
    assert list(run_jobs(calls, 1)) == [0, 1, 2]
    assert list(run_jobs([], 2)) == []


def test_forked_workers_take_the_inputs_from_memory_unpickled():
    # a lambda cannot be pickled: only a fork of this process can run it
    assert start_method() == "fork"
    [(value, pid)] = run_jobs([delayed(apply)(lambda x: x + 1, 2)], 2)
    assert (value, pid != os.getpid()) == (3, True)


def test_spawned_workers_run_the_pickled_calls():
    results = list(run_jobs([delayed(square_and_pid)(x) for x in (2, 3)], 2, method="spawn"))
    assert [value for value, _ in results] == [4, 9]
    assert os.getpid() not in {pid for _, pid in results}


def test_an_error_in_a_job_reaches_the_caller_and_a_dead_worker_stops_the_jobs():
    with pytest.raises(ValueError, match="bad push"):
        list(run_jobs([delayed(sleep_then)(0.0, 1), delayed(fail)("bad push")], 2))
    with pytest.raises(BrokenProcessPool):  # not a wait for a result that never comes
        list(run_jobs([delayed(die)(), delayed(sleep_then)(0.0, 1)], 2))


def _new_workers(before: set) -> set:
    return set(multiprocessing.active_children()) - before


def test_leaving_early_kills_the_running_workers_at_once():
    for read_one in (True, False):  # closed after a result, or before any
        before = set(multiprocessing.active_children())
        results = run_jobs([delayed(sleep_then)(0.0, 0), delayed(sleep_then)(600.0, 1)], 2)
        workers = _new_workers(before)
        assert len(workers) == 2
        if read_one:
            assert next(results) == 0
        started = time.monotonic()
        results.close()  # as an error or Ctrl-C in the caller would
        assert time.monotonic() - started < 30  # not a wait for the 600 s job
        assert not any(worker.is_alive() for worker in workers)
        assert not jobs._PENDING


def test_an_error_in_the_callers_own_work_ends_the_background_jobs():
    before = set(multiprocessing.active_children())
    started = time.monotonic()
    with pytest.raises(RuntimeError, match="the caller's own work"):
        with start_jobs({"slow": delayed(sleep_then)(600.0, 1)}, 2):
            workers = _new_workers(before)
            raise RuntimeError("the caller's own work failed")
    assert time.monotonic() - started < 30
    assert len(workers) == 1 and not any(worker.is_alive() for worker in workers)


def test_a_fork_that_fails_leaves_no_worker_and_no_pending_jobs(monkeypatch):
    real_fork, forks = os.fork, []

    def second_fork_fails():
        forks.append(1)
        if len(forks) == 2:
            raise BlockingIOError("fork: resource temporarily unavailable")
        return real_fork()

    before = set(multiprocessing.active_children())
    monkeypatch.setattr(os, "fork", second_fork_fails)
    with pytest.raises(BlockingIOError):
        run_jobs([delayed(sleep_then)(600.0, i) for i in range(2)], 2)
    monkeypatch.undo()
    assert len(forks) == 2 and not jobs._PENDING
    assert not any(worker.is_alive() for worker in _new_workers(before))


def test_unordered_results_come_as_they_finish():
    calls = [delayed(sleep_then)(s, i) for i, s in enumerate([1.0, 0.0])]
    assert list(run_jobs(calls, 2, ordered=False)) == [1, 0]


def test_workers_are_one_per_core_at_most_one_per_job():
    cores = os.cpu_count() or 1
    assert n_workers(-1, 100) == n_workers(0, 100) == cores
    assert n_workers(-2, 100) == max(1, cores - 1)  # joblib's all but one
    assert n_workers(8, 3) == 3 and n_workers(2, 1) == 1
