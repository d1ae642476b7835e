"""Registers the structured-config schemas in Hydra's ConfigStore."""

from __future__ import annotations

import os

from hydra.core.config_store import ConfigStore
from omegaconf import OmegaConf

from .schema import GROUP_SCHEMAS, PushPathConfig

ROOT_SCHEMA = "pushpath_schema"


def register() -> None:
    """Store the root schema and every group's schema (idempotent); register the
    ``${repo_root:}`` (the repo's folder, whatever the current directory) and ``${pid:}``
    resolvers."""
    from .loader import REPO_ROOT

    OmegaConf.register_new_resolver("repo_root", lambda: str(REPO_ROOT), replace=True)
    OmegaConf.register_new_resolver("pid", os.getpid, replace=True)
    store = ConfigStore.instance()
    store.store(name=ROOT_SCHEMA, node=PushPathConfig)
    for group, name, node in GROUP_SCHEMAS:
        store.store(group=group, name=name, node=node)
