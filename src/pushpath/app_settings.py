"""A command's own settings (``conf/<app>.yaml``'s ``settings``: ``pushpath sensitivity``,
``pushpath paths``), composed with Hydra and validated before any work."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import OmegaConf

from .config import CONF_DIR, ConfigError


def compose_settings(app_config: str, overrides: Sequence[str], what: str) -> Any:
    """``conf/<app_config>.yaml``'s ``settings`` with ``settings.*`` ``overrides``, as its
    schema's dataclass (registered in Hydra's ConfigStore by the caller), after its
    ``check()``. A ConfigError names the bad key (``what``: the command, for the message)."""
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            cfg = compose(config_name=app_config, overrides=list(overrides))
        app = OmegaConf.to_object(cfg)
    except Exception as error:  # Hydra's and OmegaConf's errors: one line naming the key
        first = str(error).strip().splitlines()[0]
        raise ConfigError(
            f"invalid {what} setting: {first} (fields: conf/{app_config}.yaml's settings)"
        ) from None
    finally:
        GlobalHydra.instance().clear()
    app.settings.check()
    return app.settings
