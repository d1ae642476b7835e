"""The study's own numbers, transcribed from the slides (docs/study.md), for comparison.

These are data, not config: notebook 00 sets them beside the values Hydra
composes from ``conf/``, and the tests assert the defaults equal them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TableRow:
    """One row of a parameter table on the slides."""

    parameter: str
    notation: str
    value: float
    config_key: str  # dotted key in the composed config, relative to the agent group


FINGERS: tuple[str, str, str] = ("pusher", "s1", "s2")
"""The fingertips: the pusher (index finger), the fixed support s1 (thumb) and the spring
support s2 (ring finger)."""

HAPTIC: tuple[str, str, str] = ("pk1", "pk2", "pk4")
"""``pK = [pk1, pk2, pk4]``: the BioTac pressures of FINGERS, in that order (the study's BioTac
indices 1, 2 and 4)."""

REINFORCE_TABLE: tuple[TableRow, ...] = (
    TableRow("State dimensions", "n_s", 3, "state_dim"),
    TableRow("Action dimensions", "n_u", 2, "action_dim"),
    TableRow("Hidden layers units", "n_h", 8, "hidden_units"),
    TableRow("Learning rate", "alpha", 0.005, "learning_rate"),
    TableRow("Discount factor", "gamma", 0.8, "gamma"),
    TableRow("Policy standard deviation", "sigma", 0.4, "sigma"),
    TableRow("Steps in one episode", "H", 12, "horizon"),
    TableRow("Maximum episode number", "n_ep", 2000, "max_episodes"),
)
"""Williams' Episodic REINFORCE Algorithm: Learning Parameters."""

NAC_TABLE: tuple[TableRow, ...] = (
    TableRow("State dimensions", "n_s", 3, "state_dim"),
    TableRow("State feature dimensions", "n_sf", 10, "feature_dim"),
    TableRow("Action dimensions", "n_u", 2, "action_dim"),
    TableRow("Learning rate", "alpha", 0.5, "learning_rate"),
    TableRow("Discount factor", "gamma", 0.8, "gamma"),
    TableRow("Policy standard deviation", "sigma", 0.2, "sigma"),
    TableRow("Steps in one episode", "n_step", 12, "horizon"),
    TableRow("Maximum episode number", "n_ep", 1000, "max_episodes"),
)
"""Peters' Episodic Natural Actor-Critic: Learning Parameters."""

AGENT_TABLES: dict[str, tuple[TableRow, ...]] = {"reinforce": REINFORCE_TABLE, "nac": NAC_TABLE}

REWARD_WEIGHTS: dict[str, tuple[float, float]] = {
    "visual": (1.0, 0.0),
    "visual_haptic": (1.0, 0.01),
}
"""k = [1 0]^T (visual only) and k = [1 1/100]^T (visual-haptic)."""

GRID = {
    "lengths_mm": (2.0, 4.0, 6.0, 8.0, 10.0),
    "theta_deg": (-60.0, 60.0, 15.0),
    "alpha_deg": (-60.0, 60.0, 15.0),
    "valid_pushes": 380,
}
"""The density push experiment: P_l = 2..10 mm, theta, alpha = -60..60 deg by 15 deg; 380 kept."""

EPISODES_BEFORE_LEARNED_RANGE = (250.0, 400.0)
"""The study's "Episode Number before Learned" bars lie roughly in this range. The figure
itself is not in the text we have (only its two conclusions: NAC a little faster than
REINFORCE; visual-haptic faster than visual-only), so no per-condition value is claimed."""
