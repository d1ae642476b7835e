"""One writer at a time: an exclusive lock on a results folder or a shared cache entry.

The lock is ``flock`` on a small file that also records who holds it (pid, start time,
command), so a second writer stops at once with one line naming the running pid. The
kernel releases the lock when its process ends, however it ends: a lock left by a dead
pid never blocks (its file is simply taken over).
"""

from __future__ import annotations

import datetime
import fcntl
import json
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


class Busy(RuntimeError):
    """Another live process holds the lock."""


def holder(lock_file: Path) -> dict:
    """What the lock file says of its last holder (empty if unreadable)."""
    try:
        return json.loads(lock_file.read_text())
    except (OSError, ValueError):
        return {}


@contextmanager
def exclusive(lock_file: Path, what: str, fix: str) -> Iterator[None]:
    """Hold ``lock_file`` for the block, or raise :class:`Busy` at once.

    ``what`` names the guarded thing in the message (``'results/'``); ``fix`` says what
    to do instead (``'wait for it, or write elsewhere with --run NAME'``).
    """
    lock_file = Path(lock_file)
    lock_file.parent.mkdir(parents=True, exist_ok=True)
    handle = open(lock_file, "a+")  # noqa: SIM115 (held open for the lock's lifetime)
    try:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            other = holder(lock_file)
            since = f", started {other['started']}" if "started" in other else ""
            raise Busy(
                f"another run (pid {other.get('pid', '?')}{since}) is writing {what}; {fix}"
            ) from None
        handle.seek(0)
        handle.truncate()
        handle.write(
            json.dumps(
                {
                    "pid": os.getpid(),
                    "started": datetime.datetime.now().isoformat(timespec="seconds"),
                    "command": " ".join(sys.argv),
                }
            )
        )
        handle.flush()
        yield
    finally:
        handle.close()  # releases the lock
