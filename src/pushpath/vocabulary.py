"""The study's vocabulary, defined once: reward conditions, criteria and the study's agents.

Every module that names one of these imports it from here. What ``conf/`` holds is read from
there, not written again: the sweep's arms (``conf/arm``), its axes (``conf/readings.yaml``)
and the primary reading (the config's defaults) are :mod:`pushpath.readings`'
:func:`~pushpath.readings.arms`, :func:`~pushpath.readings.sweep_axes` and
:func:`~pushpath.readings.primary_reading`; every registered agent is
:func:`pushpath.agents.registry.known_agents`.
"""

from __future__ import annotations

CONDITIONS: tuple[str, ...] = ("visual", "visual_haptic")
"""The reward conditions (``conf/reward/<name>.yaml``), in display order: the visual
return alone and the visual-haptic one."""

CONDITION_LABELS: dict[str, str] = {"visual": "visual", "visual_haptic": "visual-haptic"}
"""Each reward condition as figures and text name it."""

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
