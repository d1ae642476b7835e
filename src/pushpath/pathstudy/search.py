"""A search in physics for a push path that beats the best straight push (issue 21).

CMA-ES (``cma``) maximises the task outcome ``r_stepV(x_H)`` (deg, after the settle) of
open-loop paths executed in the pybullet scene (:class:`~.task.PhysicsPushTask`, noise-free
start), over two families, both in normalised coordinates ``z`` bounded to ``[-1, 1]``
(cma's ``bounds``) and mapped linearly onto the action box, ``angle = mid + half * u``:

- ``sequence``: the 12 directions themselves, ``u = z`` (24 numbers; the CMA-ES baseline's
  search space, :mod:`pushpath.baselines.blackbox`);
- ``smooth``: each angle a quadratic in the path's progress ``s_k = (k + 1/2) / H``, ``u_k =
  clip(z_0 + z_1 P_1(s_k) + z_2 P_2(s_k), -1, 1)`` with the shifted Legendre polynomials
  ``P_1 = 2s - 1`` and ``P_2 = 6s^2 - 6s + 1`` (6 numbers: curves, not zig-zags).

Each family starts once from the best straight push (a straight path: ``z`` its direction
repeated, or ``z_0`` its direction and ``z_1 = z_2 = 0``) and from ``random_starts`` seeded
uniform points. A path that loses the grasp scores :data:`INVALID_OUTCOME` and is logged as
invalid. Every episode is logged (:func:`search_paths`'s frame).
"""

from __future__ import annotations

import cma
import numpy as np
import pandas as pd
import torch

from ..metrics.optimum import open_loop_rollout
from ..tasks import DTYPE
from .task import PhysicsPushTask

FAMILIES = ("sequence", "smooth")
INVALID_OUTCOME = -1e3
"""The outcome (deg) CMA-ES is told for a path that lost the grasp: below any real one."""


def legendre_basis(horizon: int) -> np.ndarray:
    """``(H, 3)``: 1, P_1(s_k), P_2(s_k) at the segments' progress ``s_k = (k + 1/2) / H``."""
    s = (np.arange(horizon) + 0.5) / horizon
    return np.stack([np.ones_like(s), 2 * s - 1, 6 * s**2 - 6 * s + 1], axis=1)


def family_units(family: str, z: np.ndarray, horizon: int) -> np.ndarray:
    """Normalised directions ``u`` ``(N, H, 2)`` in ``[-1, 1]`` of points ``z`` ``(N, D)``."""
    z = np.atleast_2d(np.asarray(z, float))
    if family == "sequence":
        return z.reshape(len(z), horizon, 2)
    if family == "smooth":
        coefficients = z.reshape(len(z), 2, 3)  # (N, angle, basis)
        return np.clip(np.einsum("kb,nab->nka", legendre_basis(horizon), coefficients), -1, 1)
    raise ValueError(f"unknown path family {family!r}: choose from {FAMILIES}")


def straight_point(family: str, units: np.ndarray, horizon: int) -> np.ndarray:
    """The point ``(D,)`` of the straight path along normalised direction ``units`` ``(2,)``."""
    if family == "sequence":
        return np.tile(units, horizon)
    return np.array([units[0], 0.0, 0.0, units[1], 0.0, 0.0])


def directions_deg(task: PhysicsPushTask, units: np.ndarray) -> np.ndarray:
    """``(N, H, 2)`` deg of normalised directions ``(N, H, 2)`` on the task's action box."""
    low, high = np.rad2deg(task.action_low.numpy()), np.rad2deg(task.action_high.numpy())
    return (low + high) / 2 + units * (high - low) / 2


def path_outcomes(task: PhysicsPushTask, paths_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``r_stepV(x_H)`` ``(N,)`` deg of open-loop paths ``(N, H, 2)`` deg, and valid ``(N,)``."""
    outcomes, valid = [], []
    for i in range(0, len(paths_deg), task.max_scenes):
        actions = torch.deg2rad(torch.as_tensor(paths_deg[i : i + task.max_scenes], dtype=DTYPE))
        _, rewards = open_loop_rollout(task, actions)
        outcomes.append(rewards[:, -1, 0].numpy())
        valid.append(~task.lost_rows)
    return np.concatenate(outcomes), np.concatenate(valid)


def search_run(
    task: PhysicsPushTask,
    family: str,
    start: np.ndarray,
    sigma0: float,
    episodes: int,
    seed: int,
) -> pd.DataFrame:
    """One CMA-ES run of ``episodes`` physics episodes from point ``start`` ``(D,)``.

    Rows: ``episode`` (1-based), ``generation``, ``r_stepV`` (deg), ``valid``, and the path's
    ``theta_<k>`` / ``alpha_<k>`` (deg). A last partial generation is run and logged, not told.
    """
    rng = np.random.default_rng(seed)
    options = {
        "bounds": [-1.0, 1.0],
        "randn": lambda *shape: rng.standard_normal(shape),
        "seed": np.nan,  # never seed or read numpy's global RNG
        "verbose": -9,
        "verb_disp": 0,
        "verb_log": 0,
    }
    strategy = cma.CMAEvolutionStrategy(np.asarray(start, float), float(sigma0), options)
    rows, done, generation = [], 0, 0
    while done < episodes:
        generation += 1
        asked = strategy.ask()
        n = min(len(asked), episodes - done)
        paths = directions_deg(task, family_units(family, np.stack(asked[:n]), task.horizon))
        outcome, valid = path_outcomes(task, paths)
        for j in range(n):
            rows.append(
                {
                    "episode": done + j + 1,
                    "generation": generation,
                    "r_stepV": float(outcome[j]),
                    "valid": bool(valid[j]),
                    **{f"theta_{k}": float(paths[j, k, 0]) for k in range(task.horizon)},
                    **{f"alpha_{k}": float(paths[j, k, 1]) for k in range(task.horizon)},
                }
            )
        if n == len(asked):
            told = np.where(valid, outcome, INVALID_OUTCOME)
            strategy.tell(asked, (-told).tolist())
        done += n
    return pd.DataFrame(rows)


def search_paths(
    task: PhysicsPushTask,
    straight_deg: tuple[float, float],
    random_starts: int,
    sigma0: float,
    episodes: int,
    seed: int,
) -> pd.DataFrame:
    """Every family's runs (from the straight push ``(theta, alpha)`` deg, then random starts),
    one frame: :func:`search_run`'s rows with ``family``, ``start`` ('straight' or
    'random_<i>') and ``run`` (its seed)."""
    low, high = np.rad2deg(task.action_low.numpy()), np.rad2deg(task.action_high.numpy())
    straight_units = (np.asarray(straight_deg, float) - (low + high) / 2) / ((high - low) / 2)
    rng = np.random.default_rng(seed)
    frames = []
    for f, family in enumerate(FAMILIES):
        dim = task.horizon * 2 if family == "sequence" else 6
        starts = {"straight": straight_point(family, straight_units, task.horizon)}
        for i in range(random_starts):
            starts[f"random_{i}"] = rng.uniform(-1, 1, dim)
        for s, (name, start) in enumerate(starts.items()):
            run_seed = seed + 100 * f + s
            frame = search_run(task, family, start, sigma0, episodes, run_seed)
            frames.append(frame.assign(family=family, start=name, run=run_seed))
    return pd.concat(frames, ignore_index=True)


def best_paths(log: pd.DataFrame) -> pd.DataFrame:
    """Per family and start: the best valid episode (its row) and the episodes spent."""
    valid = log[log["valid"]]
    best = valid.loc[valid.groupby(["family", "start"])["r_stepV"].idxmax()]
    spent = log.groupby(["family", "start"]).size().rename("episodes")
    return best.merge(spent, on=["family", "start"]).reset_index(drop=True)
