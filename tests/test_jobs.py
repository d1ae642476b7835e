"""Named background jobs (pushpath.jobs)."""

from __future__ import annotations

import os

from joblib import delayed

from pushpath.jobs import start_jobs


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
