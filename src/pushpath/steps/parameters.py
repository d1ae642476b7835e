"""Notebook 00: the study's parameter tables beside the values Hydra composes."""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from ..config import ConfigFamily
from ..results import Results
from ..study import AGENT_TABLES, GRID, REWARD_WEIGHTS


@dataclass(frozen=True)
class ParametersResult:
    """What notebook 00 shows: the table and its rows that differ from the study."""

    table: pd.DataFrame
    """One row per study parameter (columns of :func:`parameter_table`)."""

    @property
    def differing(self) -> pd.DataFrame:
        """The rows whose composed value is not the study's."""
        return self.table[~self.table.matches]

    def verdict(self) -> str:
        """One line when all match; else the count and the differing keys, one per line."""
        differing = self.differing
        if differing.empty:
            return f"All {len(self.table)} parameters equal the study's values."
        rows = differing[["config_key", "study", "composed"]].to_string(index=False)
        return f"{len(differing)} of {len(self.table)} parameters differ from the study:\n{rows}"


def compose_agents(family: ConfigFamily) -> dict[str, object]:
    """The composed agent config of each of the study's agents (the family's agent variants)."""
    return {name: family.variant(agent=name).agent for name in AGENT_TABLES}


def parameter_table(family: ConfigFamily) -> pd.DataFrame:
    """One row per study parameter: the slide's value, the composed value, whether they match.

    Columns: ``table, parameter, notation, config_key, study, composed, matches``.
    """
    rows = []
    for name, agent in compose_agents(family).items():
        for row in AGENT_TABLES[name]:
            rows.append(
                dict(
                    table=name,
                    parameter=row.parameter,
                    notation=row.notation,
                    config_key=f"agent.{row.config_key}",
                    study=row.value,
                    composed=getattr(agent, row.config_key),
                )
            )
    for reward, weights in REWARD_WEIGHTS.items():
        composed = family.variant(reward=reward).reward.k
        for index, weight in enumerate(weights):
            rows.append(
                dict(
                    table=f"reward {reward}",
                    parameter=f"weight k[{index}]",
                    notation=f"k_{index + 1}",
                    config_key=f"reward.k[{index}]",
                    study=weight,
                    composed=composed[index],
                )
            )
    grid = family.cfg.grid
    for axis in ("theta", "alpha"):
        for part, study_value in zip(("min", "max", "step"), GRID[f"{axis}_deg"], strict=True):
            key = f"{axis}_{part}_deg"
            rows.append(
                dict(
                    table="density push grid",
                    parameter=f"{axis} {part}",
                    notation=axis,
                    config_key=f"grid.{key}",
                    study=study_value,
                    composed=getattr(grid, key),
                )
            )
    rows.append(
        dict(
            table="density push grid",
            parameter="push lengths",
            notation="P_l",
            config_key="grid.lengths_mm",
            study=" ".join(f"{v:g}" for v in GRID["lengths_mm"]),
            composed=" ".join(f"{v:g}" for v in grid.lengths_mm),
        )
    )
    table = pd.DataFrame(rows)
    table["matches"] = [
        str(s) == str(c) if isinstance(s, str) else float(s) == float(c)
        for s, c in zip(table.study, table.composed, strict=True)
    ]
    return table


def run(family: ConfigFamily, out: Results) -> ParametersResult:
    """Write ``tables/parameters.csv`` and return it."""
    table = parameter_table(family)
    out.table(table, "parameters")
    return ParametersResult(table)


def figures(out: Results) -> dict:
    """Notebook 00 draws no figure."""
    return {}
