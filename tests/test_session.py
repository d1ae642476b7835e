"""The test session's own set-up (``conftest.py``): caches shared between workers and runs."""

from __future__ import annotations

import os
import time
from pathlib import Path

from pushpath.config import kept

from .conftest import COMPOSE_CACHE, prune_compositions


def test_compositions_are_kept_in_pytests_cache_for_every_worker_and_run(request):
    folder = kept.folder()
    assert Path(os.environ["PUSHPATH_CACHE"]) in folder.parents  # the session's cache
    cache = getattr(request.config, "cache", None)  # None under -p no:cacheprovider
    if cache is None:
        assert not folder.is_symlink()  # then the session keeps its own
    else:
        assert folder.resolve() == cache.mkdir(COMPOSE_CACHE).resolve()


def test_pruning_drops_old_entries_all_but_the_newest_and_old_partial_files(tmp_path):
    now = time.time()
    for i, age_days in enumerate([0, 1, 2, 3, 30]):
        entry = tmp_path / f"{i}.pkl"
        entry.write_bytes(b"x")
        os.utime(entry, (now - age_days * 86400,) * 2)
    for name, age_hours in (("5.123.partial", 2), ("6.456.partial", 0)):  # a killed writer's
        partial = tmp_path / name
        partial.write_bytes(b"x")
        os.utime(partial, (now - age_hours * 3600,) * 2)
    prune_compositions(tmp_path, keep=3, days=14)
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == ["0.pkl", "1.pkl", "2.pkl", "6.456.partial"]
