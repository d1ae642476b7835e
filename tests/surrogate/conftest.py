"""Fixtures: the synthetic density-push data set with a known response, a small RBFN search."""

from __future__ import annotations

import pytest

from pushpath.surrogate.synthetic import synthetic_frame


@pytest.fixture(scope="session")
def frame():
    return synthetic_frame()


@pytest.fixture(scope="session")
def coarse(frame):
    """Every other grid point (30 deg): a small data set, so the GP fits in a second."""
    angles = [-60.0, -30.0, 0.0, 30.0, 60.0]
    keep = frame.theta_deg.isin(angles) & frame.alpha_deg.isin(angles)
    return frame[keep].reset_index(drop=True)


@pytest.fixture(scope="session")
def smoke_rbfn():
    """A small search that can still resolve the known response (noise-free)."""
    from pushpath.config import load_config

    overrides = [
        "profile=smoke",
        "rbfn.centre_counts=[64,128]",
        "rbfn.betas=[0.5,1.0]",
        "rbfn.ridges=[1e-6,1e-4]",
    ]
    return load_config(overrides).rbfn
