"""The one rule for variant configs: other group choices (agent, reward, support, object) or
other field values (a sweep point), derived from the user's overrides.

A notebook composes once (:class:`ConfigFamily`) and asks it for variants; each distinct
variant is composed and validated once, then reused.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from .loader import load_config
from .schema import PushPathConfig

GROUP_ALIASES = {"support": "scene/support", "obj": "scene/object"}
"""Short keyword names of config groups whose names are not identifiers."""


def _key(override: str) -> str:
    return override.lstrip("+~").split("=", 1)[0]


def variant_overrides(
    overrides: Sequence[str],
    choices: Mapping[str, str] = {},  # noqa: B006 (read only)
    values: Mapping[str, object] = {},  # noqa: B006 (read only)
    *,
    selected_agent: str | None = None,
) -> list[str]:
    """The user's ``overrides`` with group ``choices`` and field ``values`` replaced.

    - A choice ``group=option`` replaces the user's own choice of that group; every other
      override (e.g. ``reward.end_factor=5``, a physics value) applies to every variant.
    - ``agent.<field>`` overrides target the agent the user selected (``selected_agent``,
      the composed ``agent.name``): a variant with another agent drops them.
    - A value ``key=v`` replaces the user's override of ``key``.
    """
    keep = list(overrides)
    for group, option in choices.items():
        group = GROUP_ALIASES.get(group, group)
        keep = [o for o in keep if _key(o) != group]
        if group == "agent" and option != selected_agent:
            keep = [o for o in keep if not _key(o).startswith("agent.")]
        keep.append(f"{group}={option}")
    for key, value in values.items():
        keep = [o for o in keep if _key(o) != key]
        keep.append(f"{key}={value}")
    return keep


class ConfigFamily:
    """The user's config, composed and validated once, and its variants.

    >>> family = ConfigFamily(["agent=nac", "agent.sigma=0.3"])
    >>> family.variant(agent="reinforce").agent.sigma  # the study's 0.4: agent.* targets nac
    0.4
    """

    def __init__(self, overrides: Sequence[str] = ()) -> None:
        self.overrides = tuple(overrides)
        self.cfg: PushPathConfig = load_config(self.overrides)
        self._composed: dict[tuple[str, ...], PushPathConfig] = {self.overrides: self.cfg}

    def _selected(self, group: str) -> str | None:
        """The option the user's config selected for a group (None: not a named group)."""
        cfg, group = self.cfg, GROUP_ALIASES.get(group, group)
        node = {"agent": cfg.agent, "reward": cfg.reward}.get(group)
        if group.startswith("scene/"):
            node = getattr(cfg.scene, group.removeprefix("scene/"), None)
        return getattr(node, "name", None)

    def variant_overrides(
        self,
        choices: Mapping[str, str] = {},  # noqa: B006 (read only)
        values: Mapping[str, object] = {},  # noqa: B006 (read only)
    ) -> list[str]:
        """The override strings of a variant (for a subprocess or a papermill run)."""
        return variant_overrides(
            self.overrides, choices, values, selected_agent=self.cfg.agent.name
        )

    def variant(
        self,
        values: Mapping[str, object] = {},  # noqa: B006 (read only)
        **choices: str,
    ) -> PushPathConfig:
        """The composed config with group ``choices`` (``agent=``, ``reward=``, ``support=``,
        ``obj=``) and field ``values`` (``{"agent.learning_rate": 5e-4}``) replaced."""
        if not values and all(self._selected(g) == o for g, o in choices.items()):
            return self.cfg  # the user's own config: no compose
        key = tuple(self.variant_overrides(choices, values))
        if key not in self._composed:
            self._composed[key] = load_config(key)
        return self._composed[key]
