"""Structured configs: schema, validation, and loading from ``conf/``."""

from .fields import ConfigError, doc_of, param, validate
from .loader import (
    CONF_DIR,
    REPO_ROOT,
    compose_config,
    config_hash,
    load_config,
    to_validated,
)
from .schema import (
    GridConfig,
    MetricsConfig,
    NACConfig,
    ProfileConfig,
    PushPathConfig,
    RBFNConfig,
    ReinforceConfig,
    RewardConfig,
)
from .variants import (
    ConfigFamily,
    variant_overrides,
)

__all__ = [
    "CONF_DIR",
    "ConfigFamily",
    "REPO_ROOT",
    "ConfigError",
    "GridConfig",
    "MetricsConfig",
    "NACConfig",
    "ProfileConfig",
    "PushPathConfig",
    "RBFNConfig",
    "ReinforceConfig",
    "RewardConfig",
    "compose_config",
    "config_hash",
    "doc_of",
    "load_config",
    "param",
    "to_validated",
    "validate",
    "variant_overrides",
]
