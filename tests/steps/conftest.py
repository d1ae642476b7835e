"""Fixtures of the step tests: one tiny density push run shared by the density and RBFN steps."""

from __future__ import annotations

import pytest

from pushpath.config import load_config
from pushpath.results import Results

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
