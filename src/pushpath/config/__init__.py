"""Structured configs: schema, validation, and loading from ``conf/``."""

from .agent import AgentConfig, NACConfig, ReinforceConfig
from .fields import ConfigError, doc_of, param, validate
from .loader import compose_config, config_hash, load_config, to_validated
from .paths import CONF_DIR, REPO_ROOT
from .report import ReportConfig
from .schema import (
    GridConfig,
    MetricsConfig,
    ProfileConfig,
    PushPathConfig,
    RBFNConfig,
    RewardConfig,
)
from .variants import (
    ConfigFamily,
    variant_overrides,
)

__all__ = [
    "AgentConfig",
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
    "ReportConfig",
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
