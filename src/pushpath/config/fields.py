"""Documented, range-checked dataclass fields for the structured configs.

Every config field is declared with :func:`param`, which carries a one-line
doc and the allowed range in the field's metadata. :func:`validate` walks a
config tree (dataclass instances, as built by ``OmegaConf.to_object``) and
raises :class:`ConfigError` naming the dotted key and its allowed range.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

from omegaconf import MISSING


class ConfigError(ValueError):
    """A config value is of the wrong type, unknown, or out of its range."""


def param(
    doc: str,
    *,
    default: Any = MISSING,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    choices: Sequence[Any] | None = None,
    min_len: int | None = None,
    length: int | None = None,
) -> Any:
    """A dataclass field with a one-line doc and an allowed range.

    The default is MISSING: values live in ``conf/`` (the single source of
    truth); the dataclass is the schema. Bounds apply to each item of a list.
    """
    meta = {
        "doc": doc,
        "gt": gt,
        "ge": ge,
        "lt": lt,
        "le": le,
        "choices": choices,
        "min_len": min_len,
        "length": length,
    }
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def doc_of(cls: type, name: str) -> str:
    """The one-line doc of field ``name`` of dataclass ``cls``."""
    return {f.name: f.metadata.get("doc", "") for f in dataclasses.fields(cls)}[name]


def describe_range(meta: dict[str, Any]) -> str:
    """Human-readable allowed range from a field's metadata, e.g. ``(0, 1]``."""
    if meta.get("choices") is not None:
        return "one of " + ", ".join(repr(c) for c in meta["choices"])
    low = meta.get("gt") if meta.get("gt") is not None else meta.get("ge")
    high = meta.get("lt") if meta.get("lt") is not None else meta.get("le")
    if low is None and high is None:
        return "any value"
    left = "(" if meta.get("gt") is not None or low is None else "["
    right = ")" if meta.get("lt") is not None or high is None else "]"
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    return f"{left}{lo}, {hi}{right}"


def _in_range(value: float, meta: dict[str, Any]) -> bool:
    if isinstance(value, float) and not math.isfinite(value):
        return False
    checks = [
        (meta.get("gt"), lambda b: value > b),
        (meta.get("ge"), lambda b: value >= b),
        (meta.get("lt"), lambda b: value < b),
        (meta.get("le"), lambda b: value <= b),
    ]
    return all(bound is None or ok(bound) for bound, ok in checks)


def _check_field(key: str, value: Any, meta: dict[str, Any]) -> None:
    items = list(value) if isinstance(value, (list, tuple)) else [value]
    if isinstance(value, (list, tuple)):
        if meta.get("length") is not None and len(items) != meta["length"]:
            raise ConfigError(f"{key}={value!r}: expected exactly {meta['length']} items")
        if meta.get("min_len") is not None and len(items) < meta["min_len"]:
            raise ConfigError(f"{key}={value!r}: expected at least {meta['min_len']} items")
    for item in items:
        if meta.get("choices") is not None and item not in meta["choices"]:
            raise ConfigError(f"{key}={item!r} is not allowed: {describe_range(meta)}")
        if isinstance(item, (int, float)) and not isinstance(item, bool):
            if not _in_range(item, meta):
                raise ConfigError(f"{key}={item!r} is out of range: allowed {describe_range(meta)}")


def validate(node: Any, prefix: str = "") -> None:
    """Check every field of a config tree against its declared range.

    Dataclasses may add cross-field checks in a ``check()`` method that raises
    :class:`ConfigError`; it is called after the field checks, with the prefix.
    """
    if not dataclasses.is_dataclass(node):
        return
    for f in dataclasses.fields(node):
        key = f"{prefix}{f.name}"
        value = getattr(node, f.name)
        if dataclasses.is_dataclass(value):
            validate(value, key + ".")
        else:
            _check_field(key, value, dict(f.metadata))
    check = getattr(node, "check", None)
    if callable(check):
        check(prefix)


class SchemaTable(dict):
    """Option name -> config schema of a group whose options register themselves (agents,
    simulators); :func:`pushpath.config.store.register` stores each in Hydra's ConfigStore
    as ``<group>/<name>_schema``. The built-in options cannot be unregistered."""

    def __init__(self, what: str, base: type, builtin: dict[str, type]) -> None:
        super().__init__()
        self.what, self.base = what, base
        for name, schema in builtin.items():
            self.register(name, schema)
        self.builtin = frozenset(builtin)

    def register(self, name: str, schema: type) -> None:
        """Make ``schema`` the config schema of ``name`` (idempotent for the same schema).

        Raises ConfigError when ``schema`` is no subclass of the base or ``name`` has another.
        """
        if not (isinstance(schema, type) and issubclass(schema, self.base)):
            raise ConfigError(
                f"{self.what} {name!r}: its config schema {schema!r} must subclass "
                f"{self.base.__module__}.{self.base.__qualname__}"
            )
        known = self.get(name)
        if known is not None and known is not schema:
            raise ConfigError(
                f"{self.what} {name!r} already has the schema {known.__name__}, not "
                f"{schema.__name__} (fix: another name, or unregister it first)"
            )
        self[name] = schema

    def unregister(self, name: str) -> None:
        """Forget ``name``'s schema (tests add toy options and remove them again)."""
        if name not in getattr(self, "builtin", ()):
            self.pop(name, None)
