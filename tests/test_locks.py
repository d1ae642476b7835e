"""One writer per results folder or cache entry: a second stops at once, naming the pid."""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest

from pushpath.locks import Busy, exclusive
from pushpath.pipeline import PipelineError, reproduce
from pushpath.pipeline.manifest import MANIFEST_DIR

HOLD = """
import sys
from pushpath.locks import exclusive
with exclusive(sys.argv[1], "the folder", "wait"):
    print("held", flush=True)
    sys.stdin.read()  # until the test closes stdin (or kills us)
"""


@pytest.fixture
def holder(tmp_path):
    """Start a process that holds a lock file; yields (its Popen, the lock file)."""
    started = []

    def hold(lock_file):
        process = subprocess.Popen(
            [sys.executable, "-c", HOLD, str(lock_file)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        assert process.stdout.readline() == "held\n"
        started.append(process)
        return process

    yield hold
    for process in started:
        process.kill()
        process.wait()


def test_a_second_writer_stops_at_once_naming_the_running_pid(holder, tmp_path):
    lock_file = tmp_path / "run.lock"
    process = holder(lock_file)
    with pytest.raises(Busy, match=rf"another run \(pid {process.pid}, started .*\) is writing"):
        with exclusive(lock_file, "the folder", "wait for it"):
            pass


def test_a_lock_left_by_a_dead_process_is_taken_over(holder, tmp_path):
    lock_file = tmp_path / "run.lock"
    process = holder(lock_file)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert lock_file.exists()  # the dead holder's file is still there...
    with exclusive(lock_file, "the folder", "wait"):  # ...and does not block
        pass


def test_the_lock_is_released_when_the_block_ends(tmp_path):
    lock_file = tmp_path / "run.lock"
    with exclusive(lock_file, "the folder", "wait"):
        pass
    with exclusive(lock_file, "the folder", "wait"):
        pass


def test_reproduce_refuses_a_folder_another_run_is_writing(holder, tmp_path):
    results = tmp_path / "results"
    process = holder(results / MANIFEST_DIR / "run.lock")
    with pytest.raises(PipelineError, match=rf"pid {process.pid}.*--run NAME"):
        reproduce(["profile=smoke"], results_dir=results, log=lambda _: None)
    assert not (results / "notebooks").exists()  # no step started
