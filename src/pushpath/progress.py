"""Progress of long work, shown where someone is looking.

:class:`Bar` is a tqdm bar (``tqdm.auto``: a widget in a notebook, text in a terminal;
``show=False`` hides it) that also keeps a status line for ``pushpath reproduce``, which
runs notebooks where no bar is seen: when the environment variable :data:`STATUS_ENV`
names a folder (the pipeline sets it for each step, :mod:`pushpath.pipeline.heartbeat`),
each process writes the state of its open bars, ``desc done/total unit`` from the
outermost in, to its own file there (``<pid>.txt``, write then rename, at most every
:data:`STATUS_EVERY_S` seconds), and the pipeline prints the freshest lines every 30 s.
A job in a worker process reports from there too.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TypeVar

from tqdm.auto import tqdm

STATUS_ENV = "PUSHPATH_PROGRESS"
STATUS_EVERY_S = 2.0

T = TypeVar("T")
_open: list[Bar] = []
_last_write = 0.0


class Bar:
    """A progress bar of ``total`` ``unit`` (module doc); a context manager."""

    def __init__(
        self, total: int, desc: str, unit: str = "it", show: bool = True, initial: int = 0
    ) -> None:
        self.total, self.desc, self.unit, self.n = int(total), desc, unit, int(initial)
        self._bar = tqdm(total=total, initial=initial, desc=desc, unit=unit, disable=not show)
        _open.append(self)
        _write_status(force=True)

    def update(self, n: int = 1) -> None:
        """``n`` more done."""
        self.n += n
        self._bar.update(n)
        _write_status()

    def close(self) -> None:
        self._bar.close()
        if self in _open:
            _open.remove(self)
            _write_status(force=True)

    def __enter__(self) -> Bar:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __str__(self) -> str:
        return f"{self.desc} {self.n}/{self.total} {self.unit}"


def track(
    items: Iterable[T], total: int, desc: str, unit: str = "it", show: bool = True
) -> Iterator[T]:
    """``items``, one :meth:`Bar.update` after each."""
    with Bar(total, desc, unit, show) as bar:
        for item in items:
            yield item
            bar.update()


def status_line() -> str:
    """This process's open bars, outermost first (empty when none is open)."""
    return " > ".join(str(bar) for bar in _open)


def _write_status(force: bool = False) -> None:
    global _last_write
    folder = os.environ.get(STATUS_ENV)
    now = time.monotonic()
    if not folder or (not force and now - _last_write < STATUS_EVERY_S):
        return
    _last_write = now
    path = Path(folder) / f"{os.getpid()}.txt"
    part = path.with_name(f".{path.name}.part")
    try:
        part.write_text(status_line())
        os.replace(part, path)
    except OSError:  # the folder went away (the step ended): progress is advisory
        pass
