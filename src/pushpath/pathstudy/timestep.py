"""Time-step convergence of the push scene (issue 21, item 5).

The scene runs a fixed, seeded subset of grid pushes and the best straight push at several
time steps ``dt``; each push's ``r_stepV`` (deg) and ``pK = [pk1, pk2, pk4]`` (PDC counts) are
compared with those at the finest ``dt``, and the largest ``dt`` whose ``r_stepV`` error stays
below a tolerance (the AprilTag noise, 0.2 deg) is chosen.

A ``dt`` the config refuses (the explicit mount springs need ``dt * sqrt(k/m) <= 1``,
:class:`~pushpath.config.scene.SceneConfig`) is a row with ``ran=False`` and the refusal;
it is recorded, never run with the check relaxed.

Solver iterations: kept at the config's count (50) at every ``dt``. :func:`write_study`
reruns every ``dt`` with them scaled so that ``iterations * dt`` stays constant
(:func:`scaled_iterations`: 100 at 1 ms, 200 at 0.5 ms) and records the largest change of
``r_stepV`` it makes (``solver_check_max_abs_deg``). Measured on 41 pushes of the default
scene: zero at 1 and 0.5 ms (bit-identical: the solver has converged before 50 iterations),
and at 2 ms 25 iterations already agree with 50 to 4e-5 deg (15: 0.03 deg; from 30 on
bit-identical), so the iterations need not grow as ``dt`` shrinks.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..config import ConfigError, GridConfig, load_config, variant_overrides
from ..density.grid import grid_pushes
from ..scene import PushScene
from ..study import HAPTIC

QUANTITIES: tuple[str, ...] = ("r_stepV", *HAPTIC)
"""The compared quantities: ``r_stepV`` in deg, then the three pK in PDC counts."""

TABLE_COLUMNS: tuple[str, ...] = (
    *("timestep_s", "solver_iterations", "ran", "not_run_reason", "mount_omega_dt"),
    *("build_cpu_s", "push", "label", "theta_deg", "alpha_deg", "length_mm", "r_stepV"),
    *("rotvec_x_deg", "rotvec_y_deg", "rotvec_z_deg", *HAPTIC, "valid", "reason", "cpu_s"),
)
"""The columns of :func:`timestep_table`, in order."""

TIMESTEP_KEY = "scene.physics.timestep_s"
ITERATIONS_KEY = "scene.physics.solver_iterations"


@dataclass(frozen=True)
class TimestepPush:
    """One push of the study: ``label`` is ``grid`` or ``optimum``; angles deg, length mm."""

    label: str
    theta_deg: float
    alpha_deg: float
    length_mm: float


def timestep_pushes(
    grid: GridConfig, n: int, seed: int, optimum: TimestepPush | None = None
) -> list[TimestepPush]:
    """``n`` grid pushes drawn without replacement (seeded), in grid order, then ``optimum``.

    ``grid``: the composed config's ``cfg.grid`` (its repeats are ignored: the physics is
    deterministic). ``n`` is capped at the grid's size.
    """
    points = [push for push in grid_pushes(grid) if push.repeat == 0]
    rng = np.random.default_rng(seed)
    chosen = sorted(rng.choice(len(points), size=min(n, len(points)), replace=False))
    pushes = [
        TimestepPush("grid", points[i].theta_deg, points[i].alpha_deg, points[i].length_mm)
        for i in chosen
    ]
    return pushes + ([optimum] if optimum is not None else [])


def scaled_iterations(iterations: int, timestep_s: float) -> Callable[[float], int]:
    """``dt -> iterations * timestep_s / dt`` (rounded, at least 1): constant iterations per
    simulated second, e.g. ``scaled_iterations(50, 0.002)(0.0005) == 200``."""
    return lambda dt: max(1, round(iterations * timestep_s / dt))


def mount_omega_dt(cfg, timestep_s: float) -> float:
    """``dt * sqrt(k/m)`` of the stiffest mount (pusher, s1, spring support) at ``timestep_s``.

    ``cfg``: a composed :class:`~pushpath.config.PushPathConfig`; above 1 the config refuses
    the time step (the explicit mount springs are unstable).
    """
    physics, support = cfg.scene.physics, cfg.scene.support
    stiffest = max(
        physics.pusher_stiffness_n_per_m,
        support.s1_stiffness_n_per_m,
        support.spring_stiffness_n_per_m,
    )
    return timestep_s * math.sqrt(stiffest / (physics.finger_mass_g * 1e-3))


def _desired(cfg) -> np.ndarray:
    desired = np.asarray(cfg.reward.desired_rotation, float)
    return desired / np.linalg.norm(desired)


def _push_row(index: int, push: TimestepPush, result, desired: np.ndarray) -> dict:
    """One push's columns of :func:`timestep_table` (``result``: its PushResult)."""
    rotvec = np.asarray(result.visual_rotvec_deg, float)
    row = {"push": index, "label": push.label, "theta_deg": push.theta_deg}
    row |= {"alpha_deg": push.alpha_deg, "length_mm": push.length_mm}
    row["r_stepV"] = float(rotvec @ desired)
    row |= {f"rotvec_{axis}_deg": float(v) for axis, v in zip("xyz", rotvec, strict=True)}
    row |= {name: float(v) for name, v in zip(HAPTIC, result.haptic_pdc, strict=True)}
    return row | {"valid": bool(result.valid), "reason": result.reason}


def timestep_table(
    overrides: Sequence[str],
    timesteps_s: Sequence[float],
    pushes: Sequence[TimestepPush],
    solver_iterations: int | Callable[[float], int] | None = None,
) -> pd.DataFrame:
    """Run ``pushes`` in the scene at each time step of ``timesteps_s`` (s).

    ``overrides``: the config's overrides (the time step and the iterations are replaced);
    ``solver_iterations``: None keeps the config's count at every ``dt``, an int sets it, a
    callable maps ``dt`` to it (:func:`scaled_iterations`).

    One row per (``dt``, push), or one row with ``ran=False`` for a ``dt`` the config refuses
    (``not_run_reason`` is its message). Columns (:data:`TABLE_COLUMNS`): ``timestep_s``,
    ``solver_iterations``, ``ran``, ``not_run_reason``, ``mount_omega_dt``, ``build_cpu_s``
    (CPU s building and settling the grasp), ``push`` (index into ``pushes``), ``label``,
    ``theta_deg``, ``alpha_deg``, ``length_mm``, ``r_stepV`` (deg, ``V_r`` along the
    normalised desired rotation), ``rotvec_{x,y,z}_deg``, ``pk1``, ``pk2``, ``pk4`` (PDC
    counts), ``valid``, ``reason``, ``cpu_s`` (CPU seconds of the push).
    """
    base = load_config(list(overrides))
    rows: list[dict] = []
    for dt in timesteps_s:
        values: dict[str, object] = {TIMESTEP_KEY: dt}
        if callable(solver_iterations):
            values[ITERATIONS_KEY] = solver_iterations(dt)
        elif solver_iterations is not None:
            values[ITERATIONS_KEY] = solver_iterations
        head = {"timestep_s": float(dt), "mount_omega_dt": mount_omega_dt(base, dt)}
        try:
            cfg = load_config(variant_overrides(overrides, values=values))
        except ConfigError as refused:
            iterations = values.get(ITERATIONS_KEY, base.scene.physics.solver_iterations)
            head |= {"solver_iterations": iterations, "ran": False, "not_run_reason": str(refused)}
            rows.append(head)
            continue
        head |= {
            "solver_iterations": cfg.scene.physics.solver_iterations,
            "ran": True,
            "not_run_reason": "",
        }
        desired = _desired(cfg)
        started = time.process_time()
        with PushScene(cfg.scene, cfg.sensors) as scene:
            head["build_cpu_s"] = time.process_time() - started
            for index, push in enumerate(pushes):
                started = time.process_time()
                result = scene.push(push.theta_deg, push.alpha_deg, push.length_mm)
                cpu_s = time.process_time() - started
                rows.append(head | _push_row(index, push, result, desired) | {"cpu_s": cpu_s})
    table = pd.DataFrame(rows, columns=list(TABLE_COLUMNS))
    table["push"] = table["push"].astype("Int64")  # a refused dt's row has none
    return table


@dataclass(frozen=True)
class Convergence:
    """The comparison with the finest time step.

    ``errors``: one row per (``timestep_s``, ``push``, ``quantity``) with ``value``, ``finest``
    (the value at the finest ``dt``), ``error`` (``value - finest``: deg for ``r_stepV``,
    counts for pK), ``both_valid`` and ``order`` (observed order from this ``dt`` and the next
    two finer ones, NaN without them). ``summary``: one row per ``dt`` (see :func:`convergence`).
    """

    errors: pd.DataFrame
    summary: pd.DataFrame


def observed_order(coarse: float, middle: float, fine: float, ratio: float) -> float:
    """Richardson's observed order ``p = log(|x(r^2 h) - x(r h)| / |x(r h) - x(h)|) / log r``
    from values at ``dt = r^2 h, r h, h`` (``ratio = r > 1``); NaN if a difference is zero."""
    upper, lower = abs(coarse - middle), abs(middle - fine)
    if upper == 0.0 or lower == 0.0 or not math.isfinite(upper / lower):
        return math.nan
    return math.log(upper / lower) / math.log(ratio)


def _orders(values: pd.Series) -> dict[float, float]:
    """Observed order at each ``dt`` of ``values`` (indexed by ``dt``) with two finer ones in
    a constant ratio."""
    steps = sorted(values.index, reverse=True)
    orders = {dt: math.nan for dt in steps}
    for coarse, middle, fine in zip(steps, steps[1:], steps[2:], strict=False):
        ratio = coarse / middle
        if math.isclose(ratio, middle / fine, rel_tol=1e-6):
            orders[coarse] = observed_order(values[coarse], values[middle], values[fine], ratio)
    return orders


def _rmse(errors: pd.Series) -> float:
    return float(np.sqrt(np.mean(np.square(errors)))) if len(errors) else math.nan


def _max_abs(errors: pd.Series) -> float:
    return float(errors.abs().max()) if len(errors) else math.nan


def convergence(table: pd.DataFrame) -> Convergence:
    """Errors of every run ``dt`` against the finest run ``dt`` (plain differences), per push
    and quantity, with Richardson's observed order where three ``dt`` in a constant ratio exist.

    The summary's errors are the plain differences: the per-push orders scatter widely (from
    negative to above 5 on the default scene), so they describe the convergence rather than
    feed an extrapolation.

    ``table``: :func:`timestep_table`'s. Errors of the summary count only pushes valid at both
    ``dt`` and the finest. Summary columns per ``dt``: ``timestep_s``, ``solver_iterations``,
    ``ran``, ``not_run_reason``, ``mount_omega_dt``, ``pushes_run``, ``pushes_valid``,
    ``validity_changes`` (pushes whose ``valid`` differs from the finest's),
    ``r_stepV_rmse_deg``, ``r_stepV_max_abs_deg``, ``pk_rmse_counts``, ``pk_max_abs_counts``
    (the three pK pooled), ``r_stepV_order``, ``pk_order`` (medians of the per-push orders),
    ``cpu_s_per_push``, ``build_cpu_s``, ``optimum_r_stepV`` and ``optimum_error_deg`` (the
    ``optimum`` push, NaN without one).
    """
    ran = table[table["ran"]]
    finest = float(ran["timestep_s"].min())
    reference = ran[ran["timestep_s"] == finest].set_index("push")
    errors = []
    for push, runs in ran.groupby("push"):
        runs = runs.set_index("timestep_s")
        for quantity in QUANTITIES:
            orders = _orders(runs[quantity])
            for dt, row in runs.iterrows():
                errors.append(
                    {
                        "timestep_s": dt,
                        "push": push,
                        "label": row["label"],
                        "quantity": quantity,
                        "value": row[quantity],
                        "finest": reference.at[push, quantity],
                        "error": row[quantity] - reference.at[push, quantity],
                        "both_valid": bool(row["valid"] and reference.at[push, "valid"]),
                        "order": orders[dt],
                    }
                )
    errors = pd.DataFrame(errors)
    summary = []
    for dt, runs in table.groupby("timestep_s", sort=False):
        first = runs.iloc[0]
        row = {key: first[key] for key in ("timestep_s", "solver_iterations", "ran")}
        row |= {
            "not_run_reason": first["not_run_reason"],
            "mount_omega_dt": first["mount_omega_dt"],
        }
        if first["ran"]:
            row |= _summary_of_dt(dt, runs, errors, reference)
        summary.append(row)
    return Convergence(errors, pd.DataFrame(summary))


def _summary_of_dt(
    dt: float, runs: pd.DataFrame, errors: pd.DataFrame, reference: pd.DataFrame
) -> dict:
    mine = errors[(errors["timestep_s"] == dt) & errors["both_valid"]]
    r_step = mine[mine["quantity"] == "r_stepV"]
    pk = mine[mine["quantity"].isin(HAPTIC)]
    valid = runs.set_index("push")["valid"]
    optimum = runs[runs["label"] == "optimum"]
    optimum_value = float(optimum["r_stepV"].iloc[0]) if len(optimum) else math.nan
    optimum_push = int(optimum["push"].iloc[0]) if len(optimum) else None
    return {
        "pushes_run": len(runs),
        "pushes_valid": int(runs["valid"].sum()),
        "validity_changes": int((valid != reference["valid"].reindex(valid.index)).sum()),
        "r_stepV_rmse_deg": _rmse(r_step["error"]),
        "r_stepV_max_abs_deg": _max_abs(r_step["error"]),
        "pk_rmse_counts": _rmse(pk["error"]),
        "pk_max_abs_counts": _max_abs(pk["error"]),
        "r_stepV_order": float(r_step["order"].median()),
        "pk_order": float(pk["order"].median()),
        "cpu_s_per_push": float(runs["cpu_s"].mean()),
        "build_cpu_s": float(runs["build_cpu_s"].iloc[0]),
        "optimum_r_stepV": optimum_value,
        "optimum_error_deg": (
            optimum_value - float(reference.at[optimum_push, "r_stepV"])
            if optimum_push is not None
            else math.nan
        ),
    }


def chosen_timestep(
    summary: pd.DataFrame, tolerance_deg: float, statistic: str = "max"
) -> float | None:
    """The largest ``dt`` (s) whose ``r_stepV`` error against the finest is below
    ``tolerance_deg`` and whose pushes are valid exactly where the finest's are; None if only
    the finest itself qualifies (its error is zero by construction, not measured).

    ``statistic``: ``max`` (default) or ``rmse`` of the error over the pushes. The maximum is
    the default: the chosen ``dt`` should hold for every push of the set, the optimum among
    them, where the learners end up; an RMSE below the noise can hide pushes well above it.
    """
    column = {"max": "r_stepV_max_abs_deg", "rmse": "r_stepV_rmse_deg"}[statistic]
    ran = summary[summary["ran"]]
    finest = ran["timestep_s"].min()
    passing = ran[
        (ran["timestep_s"] > finest)
        & (ran[column] < tolerance_deg)
        & (ran["validity_changes"] == 0)
    ]
    return float(passing["timestep_s"].max()) if len(passing) else None


def solver_check(table: pd.DataFrame, scaled: pd.DataFrame) -> dict[float, float]:
    """Per ``dt`` (s) that ran: the largest ``|r_stepV|`` change (deg) between ``table`` and
    ``scaled``, the same pushes with other solver iterations (:func:`scaled_iterations`)."""
    checks = {}
    for dt, runs in scaled[scaled["ran"]].groupby("timestep_s"):
        fixed = table[table["timestep_s"] == dt].set_index("push")["r_stepV"]
        checks[float(dt)] = float((runs.set_index("push")["r_stepV"] - fixed).abs().max())
    return checks
