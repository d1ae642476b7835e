"""Notebook 06's names: how tables and figures name an agent and condition, in one order."""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from ...agents.registry import agent_spec, known_agents
from ...vocabulary import CONDITIONS, STUDY_AGENTS

BASELINES = {"ppo": "PPO", "cmaes": "CMA-ES"}
"""The baselines a user would pick instead, and how tables name them."""


def label(agent: str, condition: str) -> str:
    """How tables and figures name a condition: ``'NAC visual-haptic'`` (one line)."""
    name = BASELINES.get(agent) or agent_spec(agent).label or agent
    return f"{name} {condition.replace('_', '-')}"


def labelled(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` with a ``label`` column from its ``agent`` and ``condition`` columns."""
    return table.assign(
        label=[label(a, c) for a, c in zip(table.agent, table.condition, strict=True)]
    )


def in_label_order(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` (with a ``label`` column) sorted stably by :func:`label_order`, so that
    every figure draws the conditions in one order and colour."""
    rank = {name: i for i, name in enumerate(label_order(table.label))}
    return table.iloc[table.label.map(rank).argsort(kind="stable")].reset_index(drop=True)


def label_order(labels: Sequence[str]) -> list[str]:
    """Condition labels in display order: the study's agents, other agents, the baselines."""
    agents = [*STUDY_AGENTS, *(a for a in known_agents() if a not in STUDY_AGENTS), *BASELINES]
    present = set(labels)
    return [name for a in agents for c in CONDITIONS if (name := label(a, c)) in present]
