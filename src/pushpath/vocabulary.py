"""The study's vocabulary, defined once: reward conditions, criteria, the primary reading
and the study's agents.

Every module that names one of these imports it from here; what can be read from ``conf/``
(the sweep's arms and axes, :mod:`pushpath.readings`) or from the agent registry (every
registered agent, :func:`pushpath.agents.registry.known_agents`) is read there, not
written again. ``docs/configuration.md`` has the glossary.
"""

from __future__ import annotations

CONDITIONS: tuple[str, ...] = ("visual", "visual_haptic")
"""The reward conditions (``conf/reward/<name>.yaml``), in display order: the visual
return alone and the visual-haptic one."""

CRITERIA: tuple[str, ...] = ("task_outcome", "return")
"""The criteria of "episodes before learned" every learner is measured under: the task
outcome of the noise-free policy mean (primary) and the study's normalised return."""

PRIMARY_CRITERION: str = CRITERIA[0]
"""The criterion the claims are decided under (:mod:`pushpath.metrics.learned`)."""

RETURN_CRITERION: str = CRITERIA[1]
"""The study's own criterion: the normalised return's moving average."""

STUDY_AGENTS: tuple[str, ...] = ("reinforce", "nac")
"""The study's agents (registered names, :mod:`pushpath.agents.registry`), in the order
tables and figures show them; other registered agents follow them."""

PRIMARY_READING: dict[str, object] = {
    "visual_unit": "rad",
    "lobe": "main",
    "nac_update": "standard",
    "reinforce_lr": 0.005,
    "criterion": PRIMARY_CRITERION,
}
"""The primary reading of the sweep (:mod:`pushpath.readings.report`): the slides' evidence
(the return in rad, the main lobe), the agents' tables and the primary criterion."""
