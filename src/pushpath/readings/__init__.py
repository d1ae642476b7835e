"""The open choices of the comparison, swept as one experiment (issue 11).

A *cell* trains one agent arm (:data:`ARMS`: an agent with one of its open settings)
under both reward conditions for one reading of the task (one value of each sweep axis,
:data:`SWEEP_AXES`: the task's lobe) and measures both criteria (:mod:`.cell`). The sweep
is the Hydra multirun grid over cells (:func:`sweep_grid`) (:mod:`.app`; any launcher:
joblib, submitit/SLURM); :mod:`.report` tests each distinct comparison once, per value of
every axis and criterion (claim 1: a NAC arm against a REINFORCE arm; claim 2: one arm's two
rewards), Holm over the whole sweep.

Everything here is read from ``conf/``: the arms are ``conf/arm/*.yaml``, the grid and its
axes ``conf/readings.yaml``'s ``hydra.sweeper.params``, the primary reading the config's
defaults. A new sweep axis is one line there (a dotted config key, or a config group whose
files set the field of the group's name in their package, as ``conf/lobe`` sets
``reward.lobe``); the cells' columns, the readings and the verdict tables follow.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from pathlib import Path

ARM_KEY = "+arm"
"""The grid's arm axis (``conf/arm/<name>.yaml``)."""

SWEEP_CONFIG = "readings"
"""``conf/readings.yaml``: the sweep's primary config, whose ``hydra.sweeper.params`` is the
grid (the single place it is written)."""


def sweep_grid(conf_dir: Path | None = None) -> dict[str, list[str]]:
    """The multirun grid of ``conf/readings.yaml`` (or ``conf_dir``'s): Hydra override key ->
    its values."""
    from omegaconf import OmegaConf

    if conf_dir is None:
        from ..config import CONF_DIR as conf_dir

    params = OmegaConf.load(conf_dir / f"{SWEEP_CONFIG}.yaml").hydra.sweeper.params
    return {key: str(values).split(",") for key, values in params.items()}


def read_arms(conf_dir: Path, order: Sequence[str] = ()) -> dict[str, tuple[str, str, object]]:
    """Arm name (``<conf_dir>/arm/<name>.yaml``) -> (agent, agent field, value), read from
    each file (its ``override /agent`` and its one ``agent`` setting); the names in
    ``order`` first, then the rest by name. A file that is not one agent with one setting is
    a ConfigError naming it."""
    from omegaconf import OmegaConf

    from ..config import ConfigError

    found = {}
    for path in sorted((conf_dir / "arm").glob("*.yaml")):
        node = OmegaConf.to_container(OmegaConf.load(path))
        agents = [d["override /agent"] for d in node.get("defaults", []) if "override /agent" in d]
        settings = node.get("agent", {})
        if len(agents) != 1 or len(settings) != 1:
            raise ConfigError(
                f"{path}: an arm is one agent ('defaults: [override /agent: <name>]') with "
                f"one setting ('agent: {{<field>: <value>}}'), got agents {agents} and "
                f"settings {settings}"
            )
        ((field, value),) = settings.items()
        found[path.stem] = (agents[0], field, value)
    first = [a for a in order if a in found]
    return {name: found[name] for name in [*first, *(n for n in found if n not in first)]}


@cache
def arms() -> dict[str, tuple[str, str, object]]:
    """The arms of ``conf/arm`` (:func:`read_arms`), the grid's first, in its order."""
    from ..config import CONF_DIR

    return read_arms(CONF_DIR, sweep_grid().get(ARM_KEY, []))


def axis_key(override: str, conf_dir: Path | None = None) -> str:
    """The config key a sweep axis sets: a dotted key as is (``reward.visual_unit``); a
    group (``lobe``) the field of its name in the group's package (``reward.lobe``)."""
    if "." in override:
        return override
    if conf_dir is None:
        from ..config import CONF_DIR as conf_dir

    files = sorted((conf_dir / override).glob("*.yaml"))
    first = files[0].read_text().splitlines()[0] if files else ""
    package = first.removeprefix("# @package").strip() if first.startswith("# @package") else ""
    return f"{package}.{override}" if package and package != "_global_" else override


@cache
def sweep_axes(conf_dir: Path | None = None) -> dict[str, str]:
    """The sweep's axes besides the arm, from ``conf/readings.yaml`` (or ``conf_dir``'s):
    column name (the key's last part: ``visual_unit``, ``lobe``) -> the config key it reads
    (:func:`axis_key`)."""
    keys = [axis_key(k, conf_dir) for k in sweep_grid(conf_dir) if k != ARM_KEY]
    return {key.rsplit(".", 1)[-1]: key for key in keys}


def axis_values(cfg) -> dict[str, object]:
    """A composed config's value of every sweep axis (column name -> value)."""
    from operator import attrgetter

    return {column: attrgetter(key)(cfg) for column, key in sweep_axes().items()}


READING_ARMS = {"nac_update": "nac", "reinforce_lr": "reinforce"}
"""A reading's arm columns -> the agent whose arm each names: the claims compare a NAC arm
with a REINFORCE arm (:data:`pushpath.metrics.stats.CLAIMS`)."""


@cache
def primary_reading() -> dict[str, object]:
    """The primary reading: the config's defaults on every axis, the default setting of the
    NAC and the REINFORCE arms (the agents' tables), and the primary criterion."""
    from ..config import load_config
    from ..vocabulary import PRIMARY_CRITERION

    reading = axis_values(load_config())
    for column, agent in READING_ARMS.items():
        field = next(f for a, f, _ in arms().values() if a == agent)
        reading[column] = getattr(load_config([f"agent={agent}"]).agent, field)
    return {**reading, "criterion": PRIMARY_CRITERION}


def __getattr__(name: str):
    """``ARMS``, ``SWEEP_AXES`` and ``PRIMARY``: read from ``conf/`` when first asked."""
    if name == "ARMS":
        return arms()
    if name == "SWEEP_AXES":
        return sweep_axes()
    if name == "PRIMARY":
        return primary_reading()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def grid_overrides(grid: dict[str, list]) -> list[str]:
    """The grid as Hydra multirun override strings (``key=v1,v2``)."""
    return [f"{key}={','.join(str(v) for v in values)}" for key, values in grid.items()]
