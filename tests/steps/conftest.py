from __future__ import annotations

import pytest

from pushpath.config import ConfigFamily, load_config
from pushpath.results import Results
from pushpath.surrogate import fit_surrogate
from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

SMOKE = ["profile=smoke"]


@pytest.fixture(scope="session")
def surrogate():
    """A small RBFN simulator fitted on the synthetic push data (seconds, no physics)."""
    return fit_surrogate(synthetic_frame(), PK_REF, load_config(SMOKE).rbfn)[0]


@pytest.fixture(scope="session")
def smoke_family():
    return ConfigFamily(SMOKE)


@pytest.fixture
def results(tmp_path, surrogate):
    """A results folder whose inputs hold the synthetic simulator (as notebook 03 writes it)."""
    inputs = tmp_path / "inputs"
    surrogate.save(inputs / "surrogate")
    return Results.at(tmp_path / "run", inputs)
