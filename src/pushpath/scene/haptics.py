"""BioTac-like static pressure (PDC) per fingertip.

    PDC = clip(baseline + gain * F_n + noise, 0, saturation)

with ``F_n`` the summed normal contact force on the fingertip (N), ``gain`` in
counts/N, optional Gaussian noise (counts, seeded), and the ADC saturation.
``pK = [pk1, pk2, pk4]`` are the pusher, fixed support and spring support
(the study's BioTac indices 1, 2, 4); ``pK'`` is ``pK`` of the settled grasp.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Sequence

import numpy as np

from ..config.sensors import SensorsConfig


def noise_rng(sensors: SensorsConfig, key: Sequence[float]) -> np.random.Generator:
    """Generator seeded by ``noise_seed`` and a key (e.g. the push parameters): order-free."""
    digest = zlib.crc32(struct.pack(f"<{len(key)}d", *[float(k) for k in key]))
    return np.random.default_rng([int(sensors.noise_seed), digest])


def pdc(
    forces_n: np.ndarray, sensors: SensorsConfig, rng: np.random.Generator | None = None
) -> np.ndarray:
    """PDC counts of each fingertip from its summed normal force (N)."""
    forces = np.asarray(forces_n, dtype=float)
    value = sensors.haptic_baseline_counts + sensors.haptic_gain_counts_per_n * forces
    if sensors.haptic_noise_counts > 0 and rng is not None:
        value = value + rng.normal(0.0, sensors.haptic_noise_counts, size=value.shape)
    return np.clip(value, 0.0, sensors.haptic_saturation_counts)


def haptic_reward(pk: np.ndarray, pk_initial: np.ndarray) -> float:
    """R_H = -||pK - pK'|| (PDC counts)."""
    return -float(np.linalg.norm(np.asarray(pk) - np.asarray(pk_initial)))
