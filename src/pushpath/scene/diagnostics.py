"""Capture what pybullet's C code prints (warnings go to the process's stdout, fd 1)."""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
import tempfile
from collections.abc import Iterator

try:
    _LIBC = ctypes.CDLL(None)
except OSError:  # pragma: no cover - non-POSIX
    _LIBC = None


def _flush_c() -> None:
    if _LIBC is not None:
        _LIBC.fflush(None)


class CapturedOutput:
    """Text printed to fd 1 while the :func:`capture_c_stdout` block ran."""

    text: str = ""

    def warnings(self) -> list[str]:
        """Lines that look like pybullet/Bullet warnings or errors."""
        keys = ("warning", "error", "invalid", "nan", "cannot", "failed")
        return [line for line in self.text.splitlines() if any(k in line.lower() for k in keys)]


@contextlib.contextmanager
def capture_c_stdout() -> Iterator[CapturedOutput]:
    """Redirect the process-level stdout (fd 1) to a temp file and collect its text."""
    out = CapturedOutput()
    sys.stdout.flush()
    _flush_c()
    saved = os.dup(1)
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 1)
        try:
            yield out
        finally:
            sys.stdout.flush()
            _flush_c()
            os.dup2(saved, 1)
            os.close(saved)
            tmp.seek(0)
            out.text = tmp.read().decode(errors="replace")
