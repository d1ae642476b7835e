"""Shared fixtures: no test writes into the repo's runs/, .cache/ or committed results/; the
objects several test packages need (the study's rewards, the LQR, a fitted RBFN simulator) are
built once per session here.

The session moves ``runs/`` and every cache (``$PUSHPATH_RUNS``, ``$PUSHPATH_CACHE``) to a
temporary folder before ``pushpath`` is imported, so processes the tests start (notebook
kernels, workers, Hydra jobs) inherit it too; :func:`working_tree_untouched` fails the
session if a test left a file in the checkout anyway. The one cache kept between sessions
is the compositions' (:func:`pytest_configure`), in pytest's own cache folder.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SESSION_ROOT = Path(tempfile.mkdtemp(prefix="pushpath-tests-"))
os.environ["PUSHPATH_RUNS"] = str(SESSION_ROOT / "runs")
os.environ["PUSHPATH_CACHE"] = str(SESSION_ROOT / ".cache")

import pushpath  # noqa: E402, F401  (its numerical pins, before a test module loads numpy)
from pushpath.config import load_config  # noqa: E402
from pushpath.tasks.lqr import LinearQuadraticTask  # noqa: E402

IGNORED_NOISE = ("__pycache__", ".pytest_cache", ".ruff_cache")
"""Caches of the tools themselves (Python's bytecode, pytest's, ruff's): not the tests'."""


def checkout_state(repo: Path = REPO) -> dict[str, tuple[int, int]]:
    """(size, mtime) of every file git would show or ignore in the checkout, less the tools'
    own caches and .venv: what a test run must leave as it found it."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "-x", ".venv", "-z"],  # and ignored ones
        cwd=repo,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    state = {}
    for name in filter(None, (entry.decode() for entry in listed)):
        if name.startswith(".venv/") or any(part in IGNORED_NOISE for part in name.split("/")):
            continue
        path = repo / name
        if path.is_file():
            stat = path.stat()
            state[name] = (stat.st_size, stat.st_mtime_ns)
    return state


@pytest.fixture(scope="session", autouse=True)
def working_tree_untouched():
    """Fail the session when its tests created, changed or removed a file in the checkout."""
    before = checkout_state()
    yield
    after = checkout_state()
    changed = sorted(
        name for name in set(before) | set(after) if before.get(name) != after.get(name)
    )
    shutil.rmtree(SESSION_ROOT, ignore_errors=True)
    assert not changed, f"the tests wrote into the checkout: {changed[:20]}"


@pytest.fixture(autouse=True)
def isolated_run_folders(tmp_path_factory, monkeypatch):
    """Point the run folders, the local skip cache and the failed-notebook folder at a
    temporary folder per test (the committed results/ stay the repo's, read only); a command
    run in process (``cli.main``) marks its process the launcher only for that test."""
    import pushpath.pipeline.runner as runner
    import pushpath.runs as runs
    from pushpath.config.paths import LAUNCHER_PID

    monkeypatch.delenv(LAUNCHER_PID, raising=False)  # restored when the test ends
    root = tmp_path_factory.mktemp("repo-local")
    monkeypatch.setattr(runs, "RUNS_DIR", root / "runs")
    monkeypatch.setattr(runner, "LOCAL_CACHE", root / ".cache" / "pipeline")
    monkeypatch.setattr(runner, "FAILED_DIR", root / ".cache" / "pipeline" / "failed")
    return root


COMPOSE_CACHE = "pushpath-compose"
"""pytest's cache folder (under ``.pytest_cache/d/``) of the compositions the tests keep."""
COMPOSE_KEPT = 2000
"""How many kept compositions (about 26 kB each) the shared folder holds at most."""
COMPOSE_DAYS = 14
"""Kept compositions older than this many days are removed."""


@pytest.hookimpl(trylast=True)  # after the cache plugin made config.cache
def pytest_configure(config):
    """Every xdist worker, its subprocesses and later runs share the compositions one of them
    kept (:mod:`pushpath.config.kept`): the session's ``.cache/compose`` is a link to pytest's
    cache folder :data:`COMPOSE_CACHE`. An entry is keyed by everything a composition is made
    of, so a shared entry is never stale; without pytest's cache each session keeps its own."""
    cache = getattr(config, "cache", None)
    if cache is None:
        return
    try:
        shared = cache.mkdir(COMPOSE_CACHE)
        if not hasattr(config, "workerinput"):  # the controller (or a run without xdist) prunes
            prune_compositions(shared)
        link = SESSION_ROOT / ".cache" / "compose"
        link.parent.mkdir(parents=True, exist_ok=True)
        if not link.exists():
            link.symlink_to(shared, target_is_directory=True)
    except OSError:  # a read-only checkout: the session keeps its own, as pytest's cache warns
        return


def prune_compositions(folder: Path, keep: int = COMPOSE_KEPT, days: float = COMPOSE_DAYS):
    """Remove the entries older than ``days`` (last written) and all but the newest ``keep``,
    and the partial files of writers killed over an hour ago."""
    import time

    now = time.time()
    written = {}
    for path in folder.glob("*.p*"):
        try:
            written[path] = path.stat().st_mtime
        except FileNotFoundError:  # another session pruned it
            continue
    entries = sorted((p for p in written if p.suffix == ".pkl"), key=written.get, reverse=True)
    for i, entry in enumerate(entries):
        if i >= keep or written[entry] < now - days * 86400:
            entry.unlink(missing_ok=True)
    for partial in (p for p in written if p.suffix == ".partial"):
        if written[partial] < now - 3600:
            partial.unlink(missing_ok=True)


SMOKE_REPRODUCTION = 'make reproduce OVERRIDES="profile=smoke"'
"""The README's smoke reproduction: every step of the pipeline at the smoke profile."""


def pytest_collection_modifyitems(items):
    """Under pytest-xdist (``make test`` runs ``-n auto --dist loadgroup``) a fixture is built
    once per worker that needs it: every test of the smoke reproduction goes to one worker, so
    the session fixture runs once, and the tests of a module that share a module-scoped
    fixture go to one worker, so it is built once."""
    for item in items:
        if "smoke_pipeline" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("smoke_pipeline"))
        elif _uses_a_module_fixture(item):
            item.add_marker(pytest.mark.xdist_group(f"module {item.module.__name__}"))


def _uses_a_module_fixture(item) -> bool:
    definitions = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
    return any(defs[-1].scope == "module" for defs in definitions.values() if defs)


def with_venv_tools() -> dict[str, str]:
    """This process's environment with the venv's tools first on PATH, so that a command
    runs as a user types it (``pushpath ...``)."""
    import sys

    return dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")


@pytest.fixture(scope="session")
def smoke_pipeline() -> tuple[Path, str]:
    """``(run folder, its log)`` of :data:`SMOKE_REPRODUCTION`, run once per session as a
    user types it (make, from the repo root, into ``$PUSHPATH_RUNS``); the notebook tests
    and the README examples read it."""
    import re
    import shlex

    stale = subprocess.run(["make", "-q", "setup"], cwd=REPO, capture_output=True)
    assert stale.returncode == 0, "make would rebuild .venv under the tests: run `make setup`"
    done = subprocess.run(
        shlex.split(SMOKE_REPRODUCTION),
        cwd=REPO,
        env=with_venv_tools(),
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, f"{SMOKE_REPRODUCTION}: exit {done.returncode}\n{done.stderr}"
    folders = re.findall(r"writing to (\S+) \(the committed results/", done.stdout)
    assert folders, done.stdout[-2000:]
    return Path(folders[-1]), done.stdout


# Built once per session and shared by the agents, baselines, metrics, steps and surrogate tests.


@pytest.fixture(scope="session")
def cfg():
    """The default composed config (the full profile)."""
    return load_config([])


@pytest.fixture(scope="session")
def rewards():
    """The study's two reward conditions (visual, visual-haptic) as composed from conf/."""
    # r_stepV in the return as the tasks give it (the LQR's rewards have no degrees to convert)
    unit = "reward.visual_unit=deg"
    return [load_config([f"reward={name}", unit]).reward for name in ("visual", "visual_haptic")]


@pytest.fixture(scope="session")
def surrogate():
    """A small RBFN simulator fitted (smoke search) on the synthetic push data with a known
    response (seconds, no physics)."""
    from pushpath.surrogate import fit_surrogate
    from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

    return fit_surrogate(synthetic_frame(), PK_REF, load_config(["profile=smoke"]).rbfn)[0]


@pytest.fixture(scope="session")
def rbfn_task(surrogate):
    """The study's push task on :func:`surrogate`; the synthetic response's lobe is positive
    yaw (tests/surrogate's known surface), so the task aims at the minor lobe."""
    from pushpath.surrogate import RBFNPushTask

    return RBFNPushTask.from_config(surrogate, load_config(["lobe=minor"]))


@pytest.fixture(scope="session")
def lqr():
    """The push-shaped LQR with 10x the control gain: its optimum lies inside the +-60 deg box."""
    base = LinearQuadraticTask.default()
    return dataclasses.replace(base, control=10.0 * base.control)


@pytest.fixture(scope="session")
def lqr_optimum():
    """:func:`lqr_open_loop_optimum`, for the tests."""
    return lqr_open_loop_optimum


def lqr_open_loop_optimum(task: LinearQuadraticTask, k):
    """The exact best open-loop sequence ``(H, A)`` (a torch tensor) of the study's return on
    the LQR ``task`` with reward weights ``k``, unclipped.

    With ``A = I``, ``x_t = x_0 + B S_t`` with ``S_t = u_0 + .. + u_{t-1}``; the
    return is a sum over t of concave quadratics each in its own ``S_t`` (the
    ``S_t`` are an invertible transform of ``U``), so each ``S_t`` is maximised
    alone: for t < H of ``-k_V q_V - k_H q_H`` (the discount factors out), for
    ``t = H`` of ``-q_V`` (r_end is visual only). Then ``u_t = S_{t+1} - S_t``.
    """
    import torch

    b, qv, qh = task.control, task.visual_weight, task.haptic_weight
    c, x0 = task.visual_target, task.initial_mean
    kv, kh = k
    m = kv * qv + kh * qh
    s_mid = -torch.linalg.solve(b.T @ m @ b, b.T @ (m @ x0 - kv * qv @ c))
    s_end = -torch.linalg.solve(b.T @ qv @ b, b.T @ (qv @ x0 - qv @ c))
    s = torch.stack([s_mid] * (task.horizon - 1) + [s_end])
    return torch.diff(torch.cat([torch.zeros(1, 2, dtype=s.dtype), s]), dim=0)
