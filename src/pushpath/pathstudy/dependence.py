"""How much the physics outcome of a push depends on its path (issue 21, item 4).

The study's simulators (:mod:`pushpath.surrogate`) predict a push's outcome from its
cumulative end point ``[theta deg, alpha deg, P_l mm]`` alone, so in them every path to the
same end point has the same outcome. The pybullet scene need not. Here random ``H``-step
paths (:func:`random_paths`) are executed in the scene beside the straight push to each
path's executed end point (:func:`path_dependence_table`); the difference is path
dependence, which no end-point simulator can fit. Each simulator's error on the paths splits
into its fit error at the end points and that path dependence (:func:`dependence_summary`),
and :func:`dependence_map` shows where over the end points the dependence is large.

All rotations are ``r_stepV = V_r . V_r'`` in deg, ``V_r'`` the unit desired rotation.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
import torch

from ..scene import PushScene

VALUE_COLUMNS = ("path_r_stepV", "straight_r_stepV", "path_minus_straight")
"""The physics columns of :func:`path_dependence_table` (deg)."""


def end_points(directions_deg: np.ndarray, step_mm: float) -> np.ndarray:
    """Cumulative end points ``(n, 3)`` [theta deg, alpha deg, P_l mm] of paths ``(n, H, 2)``
    deg of ``step_mm`` mm segments: the scene's ``push_params`` of the summed displacement."""
    theta, alpha = np.deg2rad(np.asarray(directions_deg, float)).transpose(2, 0, 1)
    unit = np.stack(
        [np.cos(alpha) * np.cos(theta), np.cos(alpha) * np.sin(theta), -np.sin(alpha)], -1
    )
    x, y, z = (unit.sum(axis=1) * step_mm).T
    length = np.sqrt(x**2 + y**2 + z**2)
    tilt = np.arcsin(np.clip(-z / np.maximum(length, 1e-300), -1.0, 1.0))
    return np.stack([np.rad2deg(np.arctan2(y, x)), np.rad2deg(tilt), length], -1)


def grid_box(grid) -> np.ndarray:
    """The simulators' state box ``(3, 2)``: [low, high] of theta deg, alpha deg, P_l mm."""
    return np.array(
        [
            [grid.theta_min_deg, grid.theta_max_deg],
            [grid.alpha_min_deg, grid.alpha_max_deg],
            [min(grid.lengths_mm), max(grid.lengths_mm)],
        ],
        float,
    )


def in_box(points: np.ndarray, box: np.ndarray, tolerance: float = 1e-9) -> np.ndarray:
    """Whether each end point ``(n, 3)`` lies in ``box`` ``(3, 2)`` (:func:`grid_box`): ``(n,)``."""
    points = np.asarray(points, float).reshape(-1, 3)
    return np.all((points >= box[:, 0] - tolerance) & (points <= box[:, 1] + tolerance), axis=1)


def _deviations(rng: np.random.Generator, shape: tuple, spread_deg: float, smooth: bool):
    """Per-segment deviations ``shape = (m, H, 2)`` deg from a path's end direction."""
    if not smooth:
        return rng.uniform(-spread_deg, spread_deg, shape)
    walk = np.cumsum(rng.standard_normal(shape), axis=1)
    walk -= walk.mean(axis=1, keepdims=True)
    largest = np.abs(walk).max(axis=1, keepdims=True)
    return spread_deg * walk / np.where(largest > 0, largest, 1.0)


def random_paths(
    grid,
    physics,
    horizon: int,
    p_max_mm: float,
    n: int,
    seed: int,
    spread_deg: float,
    *,
    smooth: bool = True,
) -> np.ndarray:
    """``n`` seeded random ``horizon``-step paths whose end points cover the grid box.

    Each path draws an end direction (theta_e, alpha_e) deg uniform in the grid's bounds
    and follows it plus a deviation per segment and angle, clipped to the physics ranges
    (``physics.theta_range_deg`` / ``alpha_range_deg``). ``smooth`` (default): each
    angle's deviation is a random walk over the segments, centred on its mean and scaled so
    its largest magnitude is ``spread_deg`` -- paths that turn gradually, as a policy's
    state-dependent directions do, and that stray from the straight line farther than
    i.i.d. turns of the same size (those average out); ``smooth=False``: i.i.d. uniform in
    ``+-spread_deg``. Segments are ``p_max_mm / horizon`` mm. Only paths whose cumulative
    end point (:func:`end_points`) lies in the grid box (:func:`grid_box`) are kept (the
    simulators cannot be scored outside it; clipping and tilted sums can leave it near the
    edges): draws repeat until ``n`` are kept, so the end points are uniform only up to
    that rejection. Returns directions ``(n, horizon, 2)`` deg, (theta, alpha) per segment.
    """
    rng = np.random.default_rng(seed)
    box = grid_box(grid)
    low = np.array([physics.theta_range_deg[0], physics.alpha_range_deg[0]], float)
    high = np.array([physics.theta_range_deg[1], physics.alpha_range_deg[1]], float)
    kept: list[np.ndarray] = []
    count = 0
    while count < n:
        batch = max(n - count, 16)
        ends = rng.uniform(box[:2, 0], box[:2, 1], (batch, 1, 2))
        deviations = _deviations(rng, (batch, horizon, 2), spread_deg, smooth)
        paths = np.clip(ends + deviations, low, high)
        paths = paths[in_box(end_points(paths, p_max_mm / horizon), box)]
        kept.append(paths)
        count += len(paths)
    return np.concatenate(kept)[:n]


def _angle_from_end_deg(directions_deg: np.ndarray, end_deg: tuple[float, float]) -> float:
    """The largest angle deg between a path's segment directions ``(H, 2)`` and its end's."""
    theta, alpha = np.deg2rad(directions_deg).T
    unit = np.stack([np.cos(alpha) * np.cos(theta), np.cos(alpha) * np.sin(theta), -np.sin(alpha)])
    t, a = np.deg2rad(end_deg)
    end = np.array([np.cos(a) * np.cos(t), np.cos(a) * np.sin(t), -np.sin(a)])
    return float(np.rad2deg(np.arccos(np.clip(end @ unit, -1.0, 1.0))).max())


def path_dependence_table(
    scene: PushScene,
    paths_deg: np.ndarray,
    step_mm: float,
    desired: Sequence[float],
    simulators: Mapping[str, object],
    *,
    grid,
) -> pd.DataFrame:
    """One row per path: the path and the straight push to its end point in physics, and
    each simulator's prediction there.

    ``paths_deg`` ``(n, H, 2)`` deg, segments of ``step_mm`` mm; ``desired``: ``V_r'``
    ``(3,)`` (normalised here); ``simulators``: name -> an object with ``visual(states)``
    (V_r ``(B, 3)`` deg of states ``(B, 3)`` [theta deg, alpha deg, P_l mm], float64
    tensors); ``grid``: the grid config whose box (:func:`grid_box`) the simulators know.
    Columns: ``end_theta_deg``, ``end_alpha_deg``, ``end_length_mm`` (the path's executed
    cumulative end point), ``path_spread_deg`` (largest angle of a segment from the end
    direction), ``path_r_stepV``, ``straight_r_stepV``, ``path_minus_straight`` (deg); per
    simulator ``<name>_r_stepV`` (at the end point clipped to the box, as the learners'
    task clips), ``<name>_minus_path``, ``<name>_minus_straight`` (deg); ``path_valid``,
    ``straight_valid`` (grasp kept), ``in_box``, ``valid`` (all three), ``path_reason``,
    ``straight_reason``. No row is dropped: a straight push whose direction is outside the
    scene's push range is not executed (NaN, ``straight_reason`` says so).
    """
    desired = np.asarray(desired, float) / np.linalg.norm(desired)
    physics = scene.cfg.physics
    box = grid_box(grid)
    rows = []
    for directions in np.asarray(paths_deg, float):
        pushed = scene.push_path([(float(t), float(a)) for t, a in directions], step_mm)
        end = (pushed.theta_deg, pushed.alpha_deg, pushed.length_mm)
        pushable = (
            physics.theta_range_deg[0] <= end[0] <= physics.theta_range_deg[1]
            and physics.alpha_range_deg[0] <= end[1] <= physics.alpha_range_deg[1]
        )
        straight = scene.push(*end) if pushable else None
        rows.append(
            {
                "end_theta_deg": end[0],
                "end_alpha_deg": end[1],
                "end_length_mm": end[2],
                "path_spread_deg": _angle_from_end_deg(directions, end[:2]),
                "path_r_stepV": float(np.asarray(pushed.visual_rotvec_deg, float) @ desired),
                "straight_r_stepV": (
                    float(np.asarray(straight.visual_rotvec_deg, float) @ desired)
                    if straight is not None
                    else np.nan
                ),
                "path_valid": bool(pushed.valid),
                "straight_valid": bool(straight is not None and straight.valid),
                "path_reason": pushed.reason,
                "straight_reason": (
                    straight.reason if straight is not None else "end direction out of push range"
                ),
            }
        )
    table = pd.DataFrame(rows)
    table["path_minus_straight"] = table["path_r_stepV"] - table["straight_r_stepV"]
    points = table[["end_theta_deg", "end_alpha_deg", "end_length_mm"]].to_numpy(float)
    table["in_box"] = in_box(points, box)
    table["valid"] = table["path_valid"] & table["straight_valid"] & table["in_box"]
    states = torch.as_tensor(np.clip(points, box[:, 0], box[:, 1]), dtype=torch.float64)
    for name, simulator in simulators.items():
        predicted = simulator.visual(states).detach().numpy() @ desired
        table[f"{name}_r_stepV"] = predicted
        table[f"{name}_minus_path"] = predicted - table["path_r_stepV"]
        table[f"{name}_minus_straight"] = predicted - table["straight_r_stepV"]
    return table


def simulator_names(table: pd.DataFrame) -> list[str]:
    """The simulators of a :func:`path_dependence_table`, in column order."""
    return [c.removesuffix("_minus_path") for c in table.columns if c.endswith("_minus_path")]


def _rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(values)))) if len(values) else np.nan


def dependence_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Path dependence and each simulator's error on the paths, over the valid rows.

    One row per simulator (one row with ``simulator`` None if the table has none); the
    path-dependence columns repeat on every row: ``n_paths``, ``n_valid``,
    ``path_minus_straight_mean_deg``, ``_rmse_deg``, ``_max_abs_deg``. Per simulator, with
    ``e_path = sim - path``, ``e_fit = sim - straight`` (its fit error at the same end
    points) and ``d = straight - path`` (path dependence), ``e_path = e_fit + d`` exactly, so

        mean(e_path^2) = mean(e_fit^2) + mean(d^2) + 2 mean(e_fit d)

    ``rmse_vs_path_deg``, ``rmse_vs_straight_deg``; ``mse_vs_path_deg2`` splits into
    ``mse_fit_deg2`` + ``mse_dependence_deg2`` + ``mse_cross_deg2`` (deg^2; the cross term
    is negative when the simulator's error leans towards the path's outcome), and
    ``share_fit``, ``share_dependence``, ``share_cross`` of ``mse_vs_path_deg2`` (sum 1).
    """
    valid = table[table["valid"].astype(bool)]
    dependence = (valid["straight_r_stepV"] - valid["path_r_stepV"]).to_numpy(float)
    shared = {
        "n_paths": len(table),
        "n_valid": len(valid),
        "path_minus_straight_mean_deg": float(-dependence.mean()) if len(valid) else np.nan,
        "path_minus_straight_rmse_deg": _rms(dependence),
        "path_minus_straight_max_abs_deg": float(np.abs(dependence).max())
        if len(valid)
        else np.nan,
    }
    rows = []
    for name in simulator_names(table) or [None]:
        row = {"simulator": name, **shared}
        if name is not None:
            fit = valid[f"{name}_minus_straight"].to_numpy(float)
            on_paths = valid[f"{name}_minus_path"].to_numpy(float)
            terms = {
                "mse_fit_deg2": float(np.mean(fit**2)),
                "mse_dependence_deg2": float(np.mean(dependence**2)),
                "mse_cross_deg2": float(2.0 * np.mean(fit * dependence)),
            }
            total = float(np.mean(on_paths**2))
            row.update(
                rmse_vs_path_deg=_rms(on_paths),
                rmse_vs_straight_deg=_rms(fit),
                mse_vs_path_deg2=total,
                **terms,
                **{f"share_{k[4:-5]}": v / total for k, v in terms.items()},
            )
        rows.append(row)
    return pd.DataFrame(rows)


def grid_bins(grid) -> tuple[np.ndarray, np.ndarray]:
    """Bin edges deg (theta, alpha) centred on the grid's nodes: one bin per node, as wide as
    the grid's step (the study grid: nine 15 deg bins from -67.5 to 67.5 deg per angle)."""
    edges = []
    for low, high, step in (
        (grid.theta_min_deg, grid.theta_max_deg, grid.theta_step_deg),
        (grid.alpha_min_deg, grid.alpha_max_deg, grid.alpha_step_deg),
    ):
        edges.append(np.arange(low - step / 2, high + step / 2 + 1e-9, step))
    return edges[0], edges[1]


def _bin_index(values: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Bin of each value (``[e_i, e_i+1)``, the last bin closed; -1 outside the edges)."""
    index = np.searchsorted(edges, values, side="right") - 1
    index[values == edges[-1]] = len(edges) - 2
    index[(values < edges[0]) | (values > edges[-1])] = -1
    return index


def dependence_map(
    table: pd.DataFrame, bins: tuple[Sequence[float], Sequence[float]]
) -> pd.DataFrame:
    """Path dependence binned over the end points' (theta, alpha), valid rows only.

    ``bins``: (theta edges, alpha edges) deg (:func:`grid_bins`); bins ``[low, high)``, the
    last closed; rows outside the edges fall in no bin. One row per bin, empty bins too:
    ``theta_low_deg``, ``theta_high_deg``, ``alpha_low_deg``, ``alpha_high_deg``,
    ``theta_centre_deg``, ``alpha_centre_deg``, ``count``, ``rmse_deg`` and ``max_abs_deg``
    of path minus straight (NaN when empty), per simulator ``<name>_rmse_vs_path_deg`` and
    ``<name>_rmse_vs_straight_deg``.
    """
    theta_edges, alpha_edges = (np.asarray(b, float) for b in bins)
    valid = table[table["valid"].astype(bool)]
    theta_bin = _bin_index(valid["end_theta_deg"].to_numpy(float), theta_edges)
    alpha_bin = _bin_index(valid["end_alpha_deg"].to_numpy(float), alpha_edges)
    names = simulator_names(table)
    rows = []
    for i in range(len(theta_edges) - 1):
        for j in range(len(alpha_edges) - 1):
            cell = valid[(theta_bin == i) & (alpha_bin == j)]
            difference = cell["path_minus_straight"].to_numpy(float)
            row = {
                "theta_low_deg": theta_edges[i],
                "theta_high_deg": theta_edges[i + 1],
                "alpha_low_deg": alpha_edges[j],
                "alpha_high_deg": alpha_edges[j + 1],
                "theta_centre_deg": (theta_edges[i] + theta_edges[i + 1]) / 2,
                "alpha_centre_deg": (alpha_edges[j] + alpha_edges[j + 1]) / 2,
                "count": len(cell),
                "rmse_deg": _rms(difference),
                "max_abs_deg": float(np.abs(difference).max()) if len(cell) else np.nan,
            }
            for name in names:
                row[f"{name}_rmse_vs_path_deg"] = _rms(cell[f"{name}_minus_path"].to_numpy())
                row[f"{name}_rmse_vs_straight_deg"] = _rms(
                    cell[f"{name}_minus_straight"].to_numpy()
                )
            rows.append(row)
    return pd.DataFrame(rows)


def map_labels(value: str) -> tuple[str, str]:
    """(title, colour-bar label) in words of a :func:`dependence_map` column."""
    for suffix, what in (("_rmse_vs_path_deg", "path"), ("_rmse_vs_straight_deg", "straight push")):
        if value.endswith(suffix):
            name = value.removesuffix(suffix).replace("_", " ")
            error = "error on the paths" if what == "path" else "fit error at their end points"
            return f"The {name} simulator's {error}", f"RMSE of {name} minus {what} (deg)"
    if value == "max_abs_deg":
        return "Largest change of r_stepV by the path", "max |path minus straight push| (deg)"
    return "How much the push path changes r_stepV", "RMSE of path minus straight push (deg)"


def plot_dependence_map(
    binned: pd.DataFrame,
    ax: plt.Axes | None = None,
    value: str = "rmse_deg",
    vmax: float | None = None,
) -> plt.Figure:
    """Heat map of ``value`` of :func:`dependence_map` (default: path dependence's RMSE;
    or ``<name>_rmse_vs_path_deg`` ...) over the end points' theta and alpha (deg; alpha
    up), each cell annotated with its value in deg; empty bins blank; ``vmax``: the top of
    the colour scale (deg; default the largest value)."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 6), layout="constrained")
    grid = binned.pivot(index="alpha_centre_deg", columns="theta_centre_deg", values=value)
    grid = grid.sort_index(ascending=False)
    title, label = map_labels(value)
    sns.heatmap(
        grid,
        ax=ax,
        annot=True,
        fmt=".2f",
        cmap="rocket_r",
        vmin=0.0,
        vmax=vmax,
        cbar_kws={"label": label},
        xticklabels=[f"{v:g}" for v in grid.columns],
        yticklabels=[f"{v:g}" for v in grid.index],
    )
    ax.set_xlabel("end point's direction theta (deg)")
    ax.set_ylabel("end point's tilt alpha (deg)")
    ax.set_title(f"{title}, by end point")
    return ax.figure


def plot_beside_simulators(binned: pd.DataFrame, names: Sequence[str]) -> plt.Figure:
    """Path dependence's map beside each simulator's error on the same paths (RMSE deg per
    bin, one colour scale): :func:`plot_dependence_map` panels in a row."""
    values = ["rmse_deg", *(f"{name}_rmse_vs_path_deg" for name in names)]
    fig, axes = plt.subplots(
        1, len(values), figsize=(7.0 * len(values), 6), squeeze=False, layout="constrained"
    )
    top = float(binned[values].max().max())
    for ax, value in zip(axes[0], values, strict=True):
        plot_dependence_map(binned, ax=ax, value=value, vmax=top)
    return fig


def study_simulators(overrides: Sequence[str] = ()) -> dict[str, object]:
    """The study's simulators on the committed data: the saved RBFN (results/surrogate) and
    the GP and thin-plate spline fitted on results/data (tens of seconds)."""
    from ..config import load_config
    from ..surrogate import configured_simulator

    return {
        kind: configured_simulator(load_config([*overrides, f"surrogate={kind}"]))
        for kind in ("rbfn", "gp", "thin_plate")
    }
