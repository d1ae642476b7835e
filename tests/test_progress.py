"""Progress bars that also report to the pipeline's log."""

from __future__ import annotations

import os
import time

import pytest

from pushpath import progress
from pushpath.pipeline.heartbeat import elapsed, heartbeat, read_status


@pytest.fixture
def status_folder(tmp_path, monkeypatch):
    monkeypatch.setenv(progress.STATUS_ENV, str(tmp_path))
    monkeypatch.setattr(progress, "STATUS_EVERY_S", 0.0)  # write on every update
    return tmp_path


def own_status(folder) -> str:
    return (folder / f"{os.getpid()}.txt").read_text()


def test_open_bars_write_their_state_outermost_first(status_folder):
    with progress.Bar(3, "jobs", "jobs", show=False) as outer:
        outer.update()
        for _ in progress.track(range(2), 2, "eNAC", "episodes", show=False):
            pass
        assert own_status(status_folder) == "jobs 1/3 jobs"  # the inner bar closed
        items = progress.track(range(4), 4, "eNAC", "episodes", show=False)
        next(items), next(items)
        assert own_status(status_folder) == "jobs 1/3 jobs > eNAC 1/4 episodes"
        assert list(items) == [2, 3]
    assert own_status(status_folder) == "" and progress.status_line() == ""


def test_without_the_variable_nothing_is_written(tmp_path, monkeypatch):
    monkeypatch.delenv(progress.STATUS_ENV, raising=False)
    monkeypatch.chdir(tmp_path)
    assert list(progress.track(range(3), 3, "x", show=False)) == [0, 1, 2]
    assert list(tmp_path.iterdir()) == []


def test_the_status_keeps_the_live_processes_lines_kernel_first(tmp_path):
    import subprocess
    import sys

    older, younger = sorted([os.getppid(), os.getpid()])  # two live processes
    gone = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    (tmp_path / f"{younger}.txt").write_text("PPO visual 3/50 updates")
    (tmp_path / f"{older}.txt").write_text("jobs 1/2 jobs")
    (tmp_path / "1.txt").write_text("")  # a process with no open bar
    (tmp_path / f"{gone}.txt").write_text("a killed job 9/9")  # its process has ended
    (tmp_path / "notes.txt").write_text("not a process's")
    assert read_status(tmp_path) == "jobs 1/2 jobs; PPO visual 3/50 updates"


def test_the_heartbeat_logs_elapsed_time_and_status_then_cleans_up(tmp_path, monkeypatch):
    monkeypatch.delenv(progress.STATUS_ENV, raising=False)
    monkeypatch.setattr(progress, "STATUS_EVERY_S", 0.0)
    lines, folder = [], tmp_path / "progress" / "07"
    monkeypatch.setenv(progress.STATUS_ENV, str(folder))  # as the runner starts the kernel
    with heartbeat("[7/8] 07_robustness", folder, lines.append, every_s=0.05):
        with progress.Bar(14, "variants", "jobs", show=False) as bar:
            bar.update(5)
            deadline = time.monotonic() + 5
            while not any("variants 5/14 jobs" in line for line in lines):
                assert time.monotonic() < deadline, lines
                time.sleep(0.02)
    assert lines[0].startswith("[7/8] 07_robustness: 0 s")
    assert not folder.parent.exists()
    assert elapsed(150.4) == "2 min 30 s" and elapsed(45) == "45 s"
