"""A synthetic density-push data set with a known smooth response, for tests and benchmarks.

The response mimics the study's shape (yaw odd in theta and growing with the
push length; pressures rising from pK' with the push) but is an analytic
function, so a fit can be checked against exact values.
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd

PK_REF = np.array([300.0, 420.0, 380.0])


def known_response(theta, alpha, length):
    """A smooth, non-trivial response: yaw odd in theta, growing with the push length."""
    t, a = np.radians(theta), np.radians(alpha)
    yaw = 1.2 * length * np.sin(t) * np.cos(a)
    pitch = 0.4 * length * np.sin(a)
    roll = 0.1 * length * np.sin(t) * np.sin(a)
    pk1 = PK_REF[0] + 9.0 * length * np.cos(a) ** 2
    pk2 = PK_REF[1] + 6.0 * length * (1 + 0.5 * np.sin(t))
    pk4 = PK_REF[2] + 6.0 * length * (1 - 0.5 * np.sin(t))
    return roll, pitch, yaw, pk1, pk2, pk4


def synthetic_frame(
    noise: float = 0.0, repeats: int = 1, seed: int = 0, step: float = 15.0
) -> pd.DataFrame:
    """The study's grid with the known response (plus seeded noise), density-push columns."""
    rng = np.random.default_rng(seed)
    rows = []
    angles = np.arange(-60.0, 60.0 + 1e-9, step)
    for length, theta, alpha, repeat in itertools.product(
        [2.0, 4.0, 6.0, 8.0, 10.0], angles, angles, range(repeats)
    ):
        values = np.array(known_response(theta, alpha, length))
        values = values + noise * rng.standard_normal(6) * np.array([0.2, 0.2, 0.2, 5, 5, 5])
        rows.append(
            dict(
                theta_deg=theta,
                alpha_deg=alpha,
                length_mm=length,
                repeat=repeat,
                valid=True,
                roll_deg=values[0],
                pitch_deg=values[1],
                yaw_deg=values[2],
                pk1=values[3],
                pk2=values[4],
                pk4=values[5],
            )
        )
    return pd.DataFrame(rows)


def as_dataset(frame: pd.DataFrame, pk_ref: np.ndarray = PK_REF) -> pd.DataFrame:
    """``frame`` with every column the validating loader requires: pK' as measured
    (``pk*_initial``) and placeholders (0, ``'synthetic'``, ``''``) for the sensor columns
    no simulator reads; for :func:`~pushpath.density.save_dataset`."""
    from ..density.dataset import REQUIRED_COLUMNS
    from ..study import HAPTIC

    frame = frame.assign(
        push_index=range(len(frame)),
        visual_source="synthetic",
        reason="",
        **{f"{name}_initial": float(v) for name, v in zip(HAPTIC, pk_ref, strict=True)},
    )
    return frame.assign(**{c: 0.0 for c in REQUIRED_COLUMNS if c not in frame})
