"""Command-line overrides: the jobs a Hydra command line runs, with Hydra's public parser."""

from __future__ import annotations

import itertools
import shutil

from hydra.core.override_parser.overrides_parser import OverridesParser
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
