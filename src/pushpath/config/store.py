"""Registers the structured-config schemas in Hydra's ConfigStore."""

from __future__ import annotations

from hydra.core.config_store import ConfigStore
from hydra.core.plugins import Plugins
from omegaconf import OmegaConf

from .agent import AGENT_SCHEMAS
from .paths import REPO_ROOT, launcher_pid, runs_dir, train_run_name
from .schema import GROUP_SCHEMAS, PushPathConfig
from .surrogate import SURROGATE_SCHEMAS

ROOT_SCHEMA = "pushpath_schema"


def schema_entries() -> list[tuple[str, str, type]]:
    """(group, schema name, dataclass) of every group's schema, each registered agent's
    (``agent/<name>_schema``, :data:`~.agent.AGENT_SCHEMAS`) and simulator's
    (``surrogate/<kind>_schema``, :data:`~.surrogate.SURROGATE_SCHEMAS`) included."""
    agents = [("agent", f"{name}_schema", schema) for name, schema in AGENT_SCHEMAS.items()]
    simulators = [
        ("surrogate", f"{kind}_schema", schema) for kind, schema in SURROGATE_SCHEMAS.items()
    ]
    return [*GROUP_SCHEMAS, *agents, *simulators]


def register() -> None:
    """Store the root schema and every group's and agent's schema (idempotent); register the
    ``${repo_root:}`` (the repo's folder, whatever the current directory), ``${runs_root:}``
    (where runs write: ``$PUSHPATH_RUNS`` or ``<repo>/runs``), ``${pid:}`` (the launching
    command's pid, :func:`~.paths.launcher_pid`) and ``${train_name:agent,reward,task}``
    resolvers."""
    OmegaConf.register_new_resolver("repo_root", lambda: str(REPO_ROOT), replace=True)
    OmegaConf.register_new_resolver("runs_root", lambda: str(runs_dir()), replace=True)
    OmegaConf.register_new_resolver("pid", launcher_pid, replace=True)
    OmegaConf.register_new_resolver("train_name", train_run_name, replace=True)
    Plugins.instance()  # Hydra's launchers and sweepers store their configs when discovered
    store = ConfigStore.instance()
    for group, name, node in [(None, ROOT_SCHEMA, PushPathConfig), *schema_entries()]:
        if _stored.get((group, name)) is not node or _entry(group, name) is None:
            store.store(group=group, name=name, node=node)
            _stored[(group, name)] = node  # stored once: its entry stays the same object


_stored: dict[tuple[str | None, str], type] = {}


def _entry(group: str | None, name: str):
    folder = ConfigStore.instance().repo
    for part in group.split("/") if group else ():
        folder = folder.get(part, {})
    return folder.get(f"{name}.yaml")


def store_entries() -> list[tuple[str, object]]:
    """Every entry of Hydra's ConfigStore as ``(path, entry)``, the path ``group/name.yaml``
    (``name.yaml`` at the top level), sorted by path."""
    entries, folders = [], [("", ConfigStore.instance().repo)]
    while folders:
        path, folder = folders.pop()
        for key, value in folder.items():
            if isinstance(value, dict):
                folders.append((f"{path}{key}/", value))
            else:
                entries.append((f"{path}{key}", value))
    return sorted(entries, key=lambda item: item[0])


def store_state() -> tuple:
    """The identity of every entry in Hydra's ConfigStore (path, object id): it changes when
    an entry is stored anew or removed, as when a user registers an agent's schema."""
    return tuple((path, id(entry)) for path, entry in store_entries())
