"""The exact tier's unit: one value against the committed one, within the tolerance of the
first matching rule of :data:`TOLERANCES`; what differs is a :class:`Drift`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fnmatch import fnmatch


@dataclass(frozen=True)
class Tolerance:
    """Numbers in matching files and columns/keys may differ by rtol * |committed| + atol."""

    files: str
    where: str
    rtol: float
    atol: float
    reason: str


TOLERANCES: tuple[Tolerance, ...] = (
    Tolerance("tables/parameters.csv", "*", 0.0, 0.0, "config values: exact"),
    Tolerance("metrics/*.json", "*seconds*", math.inf, math.inf, "wall time: not a result"),
    Tolerance(
        "*/rbfn_*",
        "*",
        1e-7,
        1e-10,
        "the RBFN fit: its ridge solves amplify round-off (another BLAS branch moved values "
        "by up to 1.8e-8 relative, 6e-12 absolute)",
    ),
    Tolerance("*", "*", 1e-9, 1e-12, "deterministic pipeline: float round-off only"),
)


@dataclass(frozen=True)
class Drift:
    """One value that differs beyond tolerance (or a file that is missing or reshaped)."""

    file: str
    where: str
    committed: object
    fresh: object
    tolerance: str

    def __str__(self) -> str:
        return (
            f"{self.file} [{self.where}]: committed {self.committed!r}, fresh "
            f"{self.fresh!r} ({self.tolerance})"
        )


def tolerance_for(file: str, where: str) -> Tolerance:
    """The first rule of TOLERANCES that matches ``file`` and ``where``."""
    return next(t for t in TOLERANCES if fnmatch(file, t.files) and fnmatch(where, t.where))


def _close(committed: float, fresh: float, tol: Tolerance) -> bool:
    if math.isnan(committed) or math.isnan(fresh):
        return math.isnan(committed) and math.isnan(fresh)
    return abs(fresh - committed) <= tol.rtol * abs(committed) + tol.atol


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def compare_values(file: str, where: str, committed: object, fresh: object) -> Drift | None:
    """A Drift if the two values differ beyond the tolerance for (file, where)."""
    tol = tolerance_for(file, where)
    label = f"rtol={tol.rtol:g}, atol={tol.atol:g}: {tol.reason}"
    if _is_number(committed) and _is_number(fresh):
        ok = _close(float(committed), float(fresh), tol)
    else:
        ok = committed == fresh
    return None if ok else Drift(file, where, committed, fresh, label)
