"""Compose and validate the config from ``conf/`` with Hydra's compose API."""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import os
import re
from pathlib import Path
from typing import Any

from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from . import kept
from .fields import ConfigError, validate
from .overrides import composition_layers
from .paths import CONF_DIR, require_conf_dir
from .schema import PushPathConfig
from .store import register, schema_entries, store_entries, store_state

COMPOSED_KEPT = 256
"""How many compositions :func:`compose_config` remembers, the group overrides' ones
included (the least recently used is dropped first)."""

_composed: dict[tuple, DictConfig] = {}
_groups: dict[tuple, set[str]] = {}


def compose_config(
    overrides: list[str] | tuple[str, ...] = (), conf_dir: Path = CONF_DIR
) -> DictConfig:
    """The composed, typed OmegaConf config (not yet range-checked).

    Hydra's composition costs about half a second, and a sweep or the robustness step
    composes the same override lists again and again, or lists that differ only in values.
    So Hydra composes a list's group overrides only (:func:`~.overrides.composition_layers`)
    and its value overrides are applied to that, as Hydra applies them; a composition is
    kept on disk for other processes (:mod:`.kept`) and remembered here per override list,
    state of ``conf_dir`` (every file's path, size and modification time, so an edited YAML
    file is read afresh) and of Hydra's ConfigStore (a schema stored anew or removed
    composes afresh), and each caller gets its own deep copy.
    A failed composition is not remembered. Raises :class:`ConfigError` for a wrong type,
    unknown key or missing value.
    """
    conf_dir = require_conf_dir(conf_dir)
    register()
    key = (tuple(overrides), str(conf_dir.resolve()), _tree_state(conf_dir), store_state())
    cfg = _recalled(key)
    if cfg is None:
        cfg = _layered(list(overrides), conf_dir, *key[2:])
        missing = sorted(OmegaConf.missing_keys(cfg))
        if missing:
            raise ConfigError(f"config values missing: {', '.join(missing)} (set them in conf/)")
        _remember(key, cfg)
    return copy.deepcopy(cfg)


def _recalled(key: tuple) -> DictConfig | None:
    """The remembered composition of ``key`` (now the most recently used), or None."""
    cfg = _composed.pop(key, None)
    if cfg is not None:
        _composed[key] = cfg
    return cfg


def _remember(key: tuple, cfg: DictConfig) -> None:
    if len(_composed) >= COMPOSED_KEPT:
        del _composed[next(iter(_composed))]
    _composed[key] = cfg


def _layered(overrides: list[str], conf_dir: Path, tree: tuple, store: tuple) -> DictConfig:
    """Hydra's composition of the group overrides (remembered) with the value overrides
    applied as Hydra applies them (``OmegaConf.update`` with merging, the root in struct
    mode); a list that cannot be split, or whose values do not apply, is composed whole by
    Hydra (whose error then names what is wrong)."""
    layers = composition_layers(overrides, _group_names(conf_dir, tree, store))
    if layers is not None:
        groups, values = layers
        # a tuple inside: never the key of an override list (a tuple of strings)
        base_key = (("groups", tuple(groups)), str(conf_dir.resolve()), tree, store)
        try:
            base = _recalled(base_key)
            if base is None:
                base = _kept_or_composed(groups, conf_dir, tree, store)
                _remember(base_key, base)
            cfg = copy.deepcopy(base)
            for override in values:
                OmegaConf.update(cfg, override.key_or_group, override.value(), merge=True)
            return cfg
        except (ConfigError, OmegaConfBaseException):
            pass
    return _kept_or_composed(overrides, conf_dir, tree, store)


def _group_names(conf_dir: Path, tree: tuple, store: tuple) -> set[str]:
    """Every config group Hydra can find: each folder under ``conf_dir`` (linked or empty
    ones included) and of the ConfigStore, with the folders holding it (``scene`` and
    ``scene/support``). Groups of a ``hydra.searchpath`` entry are not seen (this tree has
    none): a choice of one would be taken for a value."""
    key = (str(conf_dir), tree, store)
    if key not in _groups:
        folders = [
            str(Path(root).relative_to(conf_dir))
            for root, _, _ in os.walk(conf_dir, followlinks=True)
        ]
        folders += [path.rpartition("/")[0] for path, _ in store_entries()]
        names = set()
        for folder in folders:
            parts = [] if folder in ("", ".") else folder.split("/")
            names.update("/".join(parts[: n + 1]) for n in range(len(parts)))
        _groups[key] = names
    return _groups[key]


def _kept_or_composed(overrides: list[str], conf_dir: Path, tree: tuple, store: tuple):
    """The composition another process kept on disk (:mod:`.kept`), or Hydra's, then kept."""
    name = kept.key(overrides, conf_dir, tree, store) if kept.enabled() else None
    cfg = kept.load(name) if name else None
    if cfg is None:
        cfg = _compose(overrides, conf_dir)
        if name:
            kept.keep(name, cfg)
    return cfg


def _tree_state(conf_dir: Path) -> tuple:
    """(path, size, mtime) of every file under ``conf_dir``: its state, cheaply."""
    stats = ((p, p.stat()) for p in sorted(conf_dir.rglob("*")) if p.is_file())
    return tuple((str(p), stat.st_size, stat.st_mtime_ns) for p, stat in stats)


def _compose(overrides: list[str], conf_dir: Path) -> DictConfig:
    """Hydra's composition of ``conf_dir`` with ``overrides``, its global state cleared
    before and after (a notebook cell can run it again)."""
    register()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(conf_dir), version_base="1.3"):
            return compose(config_name="config", overrides=overrides)
    except (HydraException, OmegaConfBaseException) as error:
        raise ConfigError(_explain(error, overrides)) from None
    finally:
        GlobalHydra.instance().clear()


def _explain(error: Exception, overrides: list[str]) -> str:
    """One line: what Hydra or OmegaConf said (its first line and its deepest cause's), the
    overrides given and the fix."""
    text = str(error).strip()
    parts = [text.splitlines()[0]]
    options = re.search(r"Available options in '([^']+)':\n((?:\t.*\n?)+)", text)
    if options:  # the group's choices, without the internal *_schema entries of the store
        names = [n.strip() for n in options.group(2).splitlines()]
        internal = {name for group, name, _ in schema_entries() if group == options.group(1)}
        shown = [n for n in names if n and n not in internal]
        parts.append(f"options for {options.group(1)}= are {', '.join(shown)}")
    cause = error.__cause__
    while cause is not None:  # Hydra wraps OmegaConf's precise message ("Key 'foo' not in")
        parts.append(str(cause).strip().splitlines()[0])
        cause = cause.__cause__
    given = " ".join(overrides) or "(none)"
    return (
        f"invalid config: {': '.join(dict.fromkeys(parts))} (overrides given: {given}; fix: "
        "use a key and type from conf/, `pushpath config` prints the composed config)"
    )


def load_config(
    overrides: list[str] | tuple[str, ...] = (), conf_dir: Path = CONF_DIR
) -> PushPathConfig:
    """Compose ``conf/`` with Hydra override strings and validate every value.

    Returns the typed dataclass tree. Raises :class:`ConfigError` naming the
    key and its allowed range before any work is done.
    """
    return to_validated(compose_config(overrides, conf_dir))


def to_validated(cfg: DictConfig) -> PushPathConfig:
    """Dataclass tree of a composed config, range-checked (raises ConfigError)."""
    _reject_unknown_keys(cfg)
    try:
        obj = OmegaConf.to_object(cfg)
    except OmegaConfBaseException as error:
        raise ConfigError(f"invalid config: {error}") from None
    validate(obj)
    return obj


def _reject_unknown_keys(node: DictConfig, prefix: str = "") -> None:
    """Fail on keys a schema does not declare (Hydra's ``+key=`` appends bypass struct mode)."""
    schema = OmegaConf.get_type(node)
    known = (
        {f.name for f in dataclasses.fields(schema)} if dataclasses.is_dataclass(schema) else None
    )
    for key in node.keys():
        if known is not None and key not in known:
            raise ConfigError(
                f"unknown config key {prefix}{key}: {schema.__name__} has only "
                f"{', '.join(sorted(known))}"
            )
        child = node._get_node(key)
        if isinstance(child, DictConfig):
            _reject_unknown_keys(child, f"{prefix}{key}.")


def config_hash(section: Any) -> str:
    """sha256 of a config (or a section of it) as sorted, resolved YAML."""
    node = OmegaConf.structured(section) if not isinstance(section, DictConfig) else section
    text = OmegaConf.to_yaml(node, resolve=True, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()
