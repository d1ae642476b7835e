"""Where pushpath finds its config tree (``conf/``) and where its folders live.

The config tree ships inside the package as ``pushpath/conf``: in a source checkout that
is a symlink to the checkout's ``conf/`` (an editable install reads the files you edit), in
an installed wheel a copy. The repo root is the checkout holding that ``conf/`` (results/,
runs/ and notebooks/ live there); outside a checkout (an installed wheel) it is the current
directory.
"""

from __future__ import annotations

import os
from pathlib import Path

from .fields import ConfigError

PACKAGE_DIR = Path(__file__).resolve().parent.parent
"""The installed ``pushpath`` package folder."""

CONF_DIR = (PACKAGE_DIR / "conf").resolve()
"""The config tree Hydra composes (``config.yaml`` and one folder per group)."""


def _repo_root() -> Path:
    checkout = CONF_DIR.parent
    if (checkout / "pyproject.toml").is_file() and (checkout / "src" / "pushpath").is_dir():
        return checkout
    return Path.cwd()


REPO_ROOT = _repo_root()
"""The source checkout (``conf/``'s parent), or the current directory outside one."""


def runs_dir() -> Path:
    """Users' own runs, one folder each: ``$PUSHPATH_RUNS``, default ``<repo>/runs``."""
    return Path(os.environ.get("PUSHPATH_RUNS", REPO_ROOT / "runs"))


def cache_dir() -> Path:
    """This machine's caches: ``$PUSHPATH_CACHE``, default ``<repo>/.cache`` (ignored by git)."""
    return Path(os.environ.get("PUSHPATH_CACHE", REPO_ROOT / ".cache"))


LAUNCHER_PID = "PUSHPATH_LAUNCHER_PID"
"""The environment variable holding the pid of the command that started a run."""


def mark_launcher() -> None:
    """Make this process the launcher of the runs it starts: a multirun's worker processes
    (joblib, submitit) inherit the variable, so every job resolves the same folder."""
    os.environ[LAUNCHER_PID] = str(os.getpid())


def launcher_pid() -> int:
    """The pid a run's folder is named after (``${pid:}``): its launcher's (set by
    :func:`mark_launcher`), else this process's."""
    return int(os.environ.get(LAUNCHER_PID) or os.getpid())


def train_run_name(agent: str, reward: str, task: str) -> str:
    """A training run's folder name (``${train_name:...}``) after what ran: ``nac_visual``
    on the simulator, ``reinforce_lqr`` on the LQR test task (which has no reward choice)."""
    return f"{agent}_{reward}" if task == "rbfn" else f"{agent}_{task}"


def require_conf_dir(conf_dir: Path = CONF_DIR) -> Path:
    """``conf_dir``, resolved, if it holds ``config.yaml``; a one-line ConfigError otherwise."""
    conf_dir = Path(conf_dir).resolve()
    if not (conf_dir / "config.yaml").is_file():
        raise ConfigError(
            f"config tree not found: {conf_dir} has no config.yaml (fix: reinstall pushpath, "
            "whose wheel ships pushpath/conf, or in a checkout restore conf/)"
        )
    return conf_dir
