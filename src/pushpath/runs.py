"""Where a run writes: the committed record (``results/``) or a run folder of its own.

``results/`` is the record of the canonical run: ``pushpath reproduce`` with no overrides.
Every other run (overrides, another profile, a notebook run by hand or interactively
without an explicit ``results_dir``) writes to ``runs/<name>/`` (ignored by git), which
states its overrides in ``run.json`` and never rewrites ``results/``.
"""

from __future__ import annotations

import datetime
import hashlib
import json
import re
import subprocess
from collections.abc import Sequence
from pathlib import Path

from .config import REPO_ROOT
from .config.paths import cache_dir, runs_dir
from .files import write_json_atomic

COMMITTED_RESULTS = REPO_ROOT / "results"
"""The record of the canonical run (committed)."""
RUNS_DIR = runs_dir()
"""Users' own runs, one folder each (ignored by git; ``$PUSHPATH_RUNS`` moves it)."""

LOCAL_CACHE = cache_dir() / "pipeline"
"""This machine's skip cache for the canonical run (ignored by git)."""
RUN_FILE = "run.json"
RESERVED = ("train", "figures", "sweep")
"""Folders of runs/ that ``pushpath train``, ``figures`` and ``sweep`` write."""


def run_name(overrides: Sequence[str], prefix: str = "") -> str:
    """A readable, stable folder name for a run under ``overrides``.

    >>> run_name(["profile=smoke"])
    'profile-smoke-2a4981'
    >>> run_name([], prefix="manual")
    'manual-defaults-e3b0c4'
    """
    text = " ".join(overrides)
    slug = re.sub(r"[^A-Za-z0-9.]+", "-", text).strip("-")[:60] or "defaults"
    digest = hashlib.sha256("\n".join(overrides).encode()).hexdigest()[:6]
    return "-".join(part for part in (prefix, slug, digest) if part)


def command_folder(name: str, overrides: Sequence[str]) -> Path:
    """Where a command of its own (``pushpath paths``, ``pushpath refine``) writes: the
    canonical run (no overrides) ``results/<name>``, any other ``runs/<name>/<run name>``."""
    if not overrides:
        return COMMITTED_RESULTS / name
    return RUNS_DIR / name / run_name(list(overrides))


def _git_commit() -> str:
    try:
        return subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=REPO_ROOT, capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def open_run(overrides: Sequence[str], name: str | None = None, prefix: str = "") -> Path:
    """Create (or reuse) ``runs/<name>/`` and write its ``run.json`` (overrides, commit, time)."""
    if name is not None and (
        not re.fullmatch(r"[A-Za-z0-9._=-]+", name) or set(name) == {"."} or name in RESERVED
    ):
        raise ValueError(
            f"run name {name!r}: use letters, digits and . _ = - (not only dots), and not "
            f"{' or '.join(sorted(RESERVED))}"
        )
    folder = RUNS_DIR / (name or run_name(overrides, prefix))
    if folder.resolve().parent != RUNS_DIR.resolve():
        raise ValueError(f"run folder {folder} is not directly inside {RUNS_DIR}")
    folder.mkdir(parents=True, exist_ok=True)
    record = folder / RUN_FILE
    previous = json.loads(record.read_text()) if record.is_file() else {}
    if previous and previous.get("overrides") != list(overrides):
        raise ValueError(
            f"run folder {folder} holds a run with overrides {previous.get('overrides')}, "
            f"not {list(overrides)}: pick another name (--run NAME) or remove the folder"
        )
    write_json_atomic(
        record,
        {
            "overrides": list(overrides),
            "git_commit": _git_commit(),
            "created": previous.get("created")
            or datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            "reads_committed_inputs_from": str(COMMITTED_RESULTS),
        },
    )
    return folder
