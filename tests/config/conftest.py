"""The config tests' shared fixture: Hydra's compositions counted."""

from __future__ import annotations

import pytest

from pushpath.config import loader


@pytest.fixture
def hydra_compositions(monkeypatch) -> list[list[str]]:
    """Every override list Hydra composes from here on, in order; the loader's memo empty."""
    monkeypatch.setattr(loader, "_composed", {})
    made = []
    compose = loader._compose

    def counted(overrides, conf_dir):
        made.append(list(overrides))
        return compose(overrides, conf_dir)

    monkeypatch.setattr(loader, "_compose", counted)
    return made
