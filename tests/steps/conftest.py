"""Fixtures of the step tests: a tiny density push run (density and RBFN steps); the synthetic
RBFN simulator (learning and comparison steps) is tests/conftest.py's ``surrogate``."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigFamily, load_config
from pushpath.results import Results

SMOKE = ["profile=smoke"]
TINY_GRID = ["profile=smoke", "grid.lengths_mm=[4.0,10.0]", "grid.n_workers=1"]
"""The smoke grid (3 x 3 directions) at two lengths, pushed in this process."""


@pytest.fixture(scope="session")
def density_run(tmp_path_factory):
    """``(cfg, out, result)`` of the density step on the tiny grid."""
    from pushpath.steps import density

    cfg = load_config(TINY_GRID)
    root = tmp_path_factory.mktemp("density")
    out = Results(root, root)
    return cfg, out, density.run(cfg, out, progress=False)


@pytest.fixture(scope="session")
def smoke_family():
    return ConfigFamily(SMOKE)


@pytest.fixture
def results(tmp_path, surrogate):
    """A results folder whose inputs hold the synthetic simulator (as notebook 03 writes it)."""
    inputs = tmp_path / "inputs"
    surrogate.save(inputs / "surrogate")
    return Results.at(tmp_path / "run", inputs)
