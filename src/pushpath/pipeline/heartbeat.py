"""A running step's progress in the pipeline's log, at least every 30 s.

While a step's notebook runs, :func:`heartbeat` makes a fresh folder for it (the runner
starts the step's kernel with :data:`pushpath.progress.STATUS_ENV` pointing there, and its
worker processes inherit it; their progress bars write their state there) and logs, every
``every_s`` seconds, the elapsed time and the status lines of the processes still alive,
e.g.
``[7/8] 07_robustness: 2 min 30 s, variants (grid, simulator, reading) 5/14 jobs``.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

EVERY_S = 30.0


def elapsed(seconds: float) -> str:
    """``2 min 05 s`` or ``45 s``."""
    minutes, seconds = divmod(int(seconds), 60)
    return f"{minutes} min {seconds:02d} s" if minutes else f"{seconds} s"


def read_status(folder: Path) -> str:
    """The non-empty status lines in ``folder`` of processes still alive, the oldest writer
    (the kernel) first, joined with ``; ``. A line stays until its process rewrites it: an
    outer bar that advances once a minute is still shown."""
    writers = sorted((int(p.stem), p) for p in folder.glob("*.txt") if p.stem.isdigit())
    lines = []
    for pid, path in writers:
        try:
            if pid_alive(pid) and (text := path.read_text().strip()):
                lines.append(text)
        except OSError:  # replaced or removed meanwhile
            continue
    return "; ".join(lines)


def pid_alive(pid: int) -> bool:
    """Whether a process ``pid`` exists (one of another user's counts)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextmanager
def heartbeat(
    head: str, folder: Path, log: Callable[[str], None], every_s: float = EVERY_S
) -> Iterator[None]:
    """Log ``head``'s progress every ``every_s`` seconds while the block runs (module doc),
    read from ``folder`` (made fresh here, removed after)."""
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    stop, start = threading.Event(), time.monotonic()

    def beat() -> None:
        while not stop.wait(every_s):
            status = read_status(folder)
            log(f"{head}: {elapsed(time.monotonic() - start)}{', ' + status if status else ''}")

    thread = threading.Thread(target=beat, name="pipeline-heartbeat", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
        shutil.rmtree(folder, ignore_errors=True)
        with contextlib.suppress(OSError):  # the parent too, once no step uses it
            folder.parent.rmdir()
