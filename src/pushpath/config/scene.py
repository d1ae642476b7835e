"""Scene schema (placeholder until the push scene lands): support model and object choice."""

from __future__ import annotations

from dataclasses import dataclass, field

from .fields import param

SUPPORT_MODELS = ("fixed", "fixed_spring", "two_fixed", "hybrid")
OBJECTS = ("box", "bottle", "remote", "coffee_pack", "foam")


@dataclass
class SupportConfig:
    """Which support fingers hold the object."""

    name: str = param("support model", choices=SUPPORT_MODELS)


@dataclass
class ObjectConfig:
    """The grasped object."""

    name: str = param("object", choices=OBJECTS)


@dataclass
class SceneConfig:
    """The in-hand push scene."""

    support: SupportConfig = field(default_factory=SupportConfig)
    object: ObjectConfig = field(default_factory=ObjectConfig)


GROUP_SCHEMAS = [
    ("scene/support", "schema", SupportConfig),
    ("scene/object", "schema", ObjectConfig),
]
