"""The study's parameter tables beside the values Hydra composes (notebook 00)."""

from __future__ import annotations

import pandas as pd

from .config import load_config, overrides_for_agent, overrides_for_reward
from .study import AGENT_TABLES, GRID, REWARD_WEIGHTS


def compose_agents(overrides: list[str]) -> dict[str, object]:
    """The composed agent config for each of the study's agents (see overrides_for_agent)."""
    return {name: load_config(overrides_for_agent(overrides, name)).agent for name in AGENT_TABLES}


def parameter_table(overrides: list[str]) -> pd.DataFrame:
    """One row per study parameter: the slide's value, the composed value, whether they match.

    Columns: ``table, parameter, notation, config_key, study, composed, matches``.
    """
    rows = []
    for name, agent in compose_agents(overrides).items():
        for row in AGENT_TABLES[name]:
            composed = getattr(agent, row.config_key)
            rows.append(
                dict(
                    table=name,
                    parameter=row.parameter,
                    notation=row.notation,
                    config_key=f"agent.{row.config_key}",
                    study=row.value,
                    composed=composed,
                )
            )
    for reward, weights in REWARD_WEIGHTS.items():
        cfg = load_config(overrides_for_reward(overrides, reward))
        for index, weight in enumerate(weights):
            rows.append(
                dict(
                    table=f"reward {reward}",
                    parameter=f"weight k[{index}]",
                    notation=f"k_{index + 1}",
                    config_key=f"reward.k[{index}]",
                    study=weight,
                    composed=cfg.reward.k[index],
                )
            )
    grid = load_config(overrides).grid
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
