"""Command-line overrides: the jobs a Hydra command line runs, with Hydra's public parser."""

from __future__ import annotations

import itertools
import shutil

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override
from hydra.errors import HydraException

from .fields import ConfigError


def train_jobs(overrides: list[str]) -> list[list[str]]:
    """The config overrides of every job a ``pushpath train`` command line would run.

    Hydra's own flags (``-m``, ``--multirun``) and ``hydra...`` overrides are left out;
    sweep values (``agent=reinforce,nac``, ``range(...)``) expand to one job each, in the
    order of Hydra's basic sweeper (the cartesian product, the last key fastest).
    """
    strings = [
        o for o in overrides if not o.startswith("-") and not o.lstrip("+~").startswith("hydra")
    ]
    try:
        parsed = OverridesParser.create().parse_overrides(strings)
    except Exception as error:  # Hydra's OverrideParseException and its grammar errors
        first = str(error).strip().splitlines()[0]
        raise ConfigError(f"cannot parse the overrides {strings}: {first}") from None
    return [list(job) for job in itertools.product(*(_choices(o) for o in parsed))]


def _choices(override) -> list[str]:
    """``key=value`` for each value an override takes (one, unless it sweeps)."""
    key = override.get_key_element()
    try:
        if not override.is_sweep_override():
            return [f"{key}={override.get_value_element_as_str()}"]
        if override.is_discrete_sweep():
            return [f"{key}={value}" for value in override.sweep_string_iterator()]
    except HydraException as error:  # e.g. glob(...), which needs the composed config
        raise ConfigError(f"cannot expand {override.input_line}: {error}") from None
    raise ConfigError(
        f"{override.input_line}: an interval sweep has no list of jobs "
        "(fix: list the values, a,b,c, or use range(start,stop,step))"
    )


def composition_layers(
    overrides: list[str], groups: set[str]
) -> tuple[list[str], list[Override]] | None:
    """Hydra's own split of a composition's overrides, or None when an override is not plain.

    Hydra composes the files that the group overrides select (``agent=nac``, ``+arm=x``), then
    applies the value overrides (``agent.sigma=0.3``) to that config, in order. So a list's
    composition is the composition of its group overrides with its value overrides applied,
    and lists that differ only in values share one Hydra composition.

    Returns ``(group_overrides, value_overrides)``: the group choices sorted by group (Hydra
    keeps them in a mapping: order does not matter), then the appends in their order; the
    value overrides parsed, in their order. None (compose the whole list with Hydra) for a
    deletion, a package, a sweep, a dict value, a group chosen twice, Hydra's own ``hydra``
    keys, or a line Hydra's parser rejects. ``groups``: every config group's name
    (``scene/support``), as Hydra's ``group_exists`` would find it.
    """
    try:
        parsed = OverridesParser.create().parse_overrides(list(overrides))
    except Exception:  # Hydra's OverrideParseException: its own composition says why
        return None
    choices: dict[str, str] = {}
    appends: list[str] = []
    values: list[Override] = []
    for override in parsed:
        key = override.key_or_group
        if (
            override.is_delete()
            or override.is_sweep_override()
            or override.package is not None
            or key.startswith("hydra")
            or isinstance(override.value(), dict)
        ):
            return None
        if key not in groups:
            if override.is_add() or override.is_force_add():
                return None  # Hydra checks an append against the composed config
            values.append(override)
        elif override.is_add():
            appends.append(override.input_line)
        elif override.is_force_add() or key in choices:
            return None
        else:
            choices[key] = override.input_line
    return [choices[key] for key in sorted(choices)] + appends, values


LAUNCHER_COMMANDS = {"slurm": "srun", "submitit_slurm": "srun"}
"""Launcher option (``hydra/launcher=<name>``) -> the command it needs on PATH."""


def check_launcher(overrides: list[str]) -> None:
    """A ConfigError naming the fix when the chosen launcher cannot start on this machine
    (SLURM's ``srun`` missing), before any job folder is made."""
    for override in overrides:
        group, _, option = override.lstrip("+~").partition("=")
        needed = LAUNCHER_COMMANDS.get(option) if group == "hydra/launcher" else None
        if needed and shutil.which(needed) is None:
            raise ConfigError(
                f"{override}: this machine has no {needed} on PATH (not a SLURM node); run "
                "from a SLURM login node, or use hydra/launcher=joblib (local processes)"
            )
