"""Run the density push grid in worker processes, resumably.

Each worker owns one pybullet client (a :class:`~pushpath.scene.PushScene`)
and every push starts from the scene's saved grasp, so a push's result does
not depend on which worker ran it or what ran before: the table is the same
for any number of workers (tested). Finished pushes are appended to a partial
file as they come in; an interrupted run started again with the same config
keeps them and runs only the rest.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
from collections.abc import Iterator
from pathlib import Path

import pandas as pd

from ..config.paths import cache_dir
from ..files import tree_sha256
from ..locks import exclusive
from ..progress import Bar
from .dataset import dataset_config_hash, result_row
from .grid import GridPush, grid_pushes

_worker_scene = None


def partial_path_for(cfg) -> Path:
    """Where an unfinished run keeps its pushes (``$PUSHPATH_CACHE`` or .cache/), per config
    and per scene/density code, so rows made by other code never mix in."""
    root = cache_dir()
    package = Path(__file__).resolve().parents[1]
    code = tree_sha256(package / "scene") + tree_sha256(package / "density")
    key = hashlib.sha256((dataset_config_hash(cfg) + code).encode()).hexdigest()[:16]
    return root / "density" / f"{key}.partial.jsonl"


def _start_worker(scene_cfg, sensors_cfg) -> None:
    global _worker_scene
    from ..scene import PushScene

    _worker_scene = PushScene(scene_cfg, sensors_cfg)


def _run_push(push: GridPush) -> dict:
    result = _worker_scene.push(push.theta_deg, push.alpha_deg, push.length_mm, push.repeat)
    return result_row(push, result)


def _read_partial(path: Path, n_pushes: int) -> dict[int, dict]:
    """Rows already finished; a torn last line (interrupted mid-write) is dropped."""
    done: dict[int, dict] = {}
    if not path.is_file():
        return done
    for line in path.read_text().splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if 0 <= row.get("push_index", -1) < n_pushes:
            done[row["push_index"]] = row
    return done


def _results(todo: list[GridPush], cfg, n_workers: int) -> Iterator[dict]:
    if n_workers == 1:
        _start_worker(cfg.scene, cfg.sensors)
        try:
            yield from map(_run_push, todo)
        finally:
            _worker_scene.close()
        return
    # fork: workers start at once and need no `if __name__ == "__main__"` guard in the caller;
    # each builds its own pybullet client after the fork, so no simulator state is shared
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    context = multiprocessing.get_context(method)
    with context.Pool(
        n_workers, initializer=_start_worker, initargs=(cfg.scene, cfg.sensors)
    ) as pool:
        yield from pool.imap_unordered(_run_push, todo, chunksize=8)


def run_grid(
    cfg, n_workers: int | None = None, partial_path: Path | None = None, progress: bool = True
) -> pd.DataFrame:
    """The data-set table of the grid in ``cfg.grid`` on the scene in ``cfg.scene``.

    ``n_workers`` defaults to ``cfg.grid.n_workers`` (0: one per core). Rows
    come back in push order whatever the workers did.
    """
    pushes = grid_pushes(cfg.grid)
    n_workers = n_workers if n_workers is not None else cfg.grid.n_workers
    n_workers = max(1, min(n_workers or os.cpu_count() or 1, len(pushes)))
    partial_path = Path(partial_path or partial_path_for(cfg))
    partial_path.parent.mkdir(parents=True, exist_ok=True)
    with exclusive(
        partial_path.with_suffix(".lock"),
        f"this grid's cache ({partial_path.name})",
        "wait for it to finish; its pushes are then read from its data set",
    ):
        return _run_pushes(pushes, cfg, n_workers, partial_path, progress)


def _run_pushes(pushes, cfg, n_workers: int, partial_path: Path, progress: bool) -> pd.DataFrame:
    """The grid's rows, resuming from (and appending to) ``partial_path``."""
    done = _read_partial(partial_path, len(pushes))
    todo = [push for push in pushes if push.index not in done]
    with Bar(len(pushes), "density push grid", "pushes", show=progress, initial=len(done)) as bar:
        with open(partial_path, "a") as partial:
            for row in _results(todo, cfg, n_workers):
                partial.write(json.dumps(row) + "\n")
                partial.flush()
                done[row["push_index"]] = row
                bar.update()
    frame = pd.DataFrame([done[i] for i in range(len(pushes))])
    partial_path.unlink()
    return frame
