"""The worker jobs of notebook 07: each deterministic, each cached on disk when it finishes.

A job runs in a worker process (:func:`pushpath.jobs.run_jobs`) on one torch thread, so its
numbers do not depend on how many workers ran or in which order (tested). A finished job's
result is kept in the run's cache folder (:func:`run_cache`), keyed by the job's arguments:
a step interrupted and started again reruns only the jobs that had not finished (the step
removes the cache when it has written its results); the density grids also resume push by
push (:func:`pushpath.density.run_grid`).
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import torch

from ..cache import PACKAGE, libraries_and_pins
from ..cache import cached as kept
from ..config import ConfigError, ConfigFamily, config_hash, variant_overrides
from ..config.paths import cache_dir
from ..density import load_dataset, run_grid
from ..density.dataset import pk_reference, result_row
from ..density.grid import GridPush
from ..files import tree_sha256
from ..metrics.transfer import VISUAL
from ..readings import ARMS
from ..readings.cell import run_cell
from ..scene import PushScene
from ..surrogate import fit_simulator, load_simulator
from ..transfer import best_continuous_straight_push, learned_directions
from ..vocabulary import CONDITIONS
from .variants import Variant


@dataclass
class LearnedPaths:
    """The noise-free mean paths of one arm and condition's learners, to execute in physics."""

    seeds: np.ndarray
    """``(L,)``"""
    directions_deg: np.ndarray
    """``(L, H, 2)``: (theta, alpha) of each segment, deg, clipped to the action box."""
    step_mm: float
    """Length of every segment, mm (``P_max / H``)."""
    predicted_r_stepV_deg: np.ndarray
    """``(L,)``: the simulator's r_stepV at each path's final state."""


@dataclass
class VariantResult:
    """One variant's grid, and its simulator and reading if it has them."""

    variant: Variant
    frame: pd.DataFrame
    """Its density-push data set."""
    seconds: float
    simulator: object | None = None
    learned: pd.DataFrame | None = None
    """:data:`pushpath.readings.cell.LEARNED_COLUMNS` of every arm of the reading."""
    optimum_deg: float | None = None
    """The CEM optimum of r_stepV(x_H) on its simulator (deg)."""
    paths: LearnedPaths | None = None


def run_cache(overrides: Sequence[str]) -> Path:
    """The cache folder of one step run: per user overrides and package code, under
    ``$PUSHPATH_CACHE/robustness`` (default ``.cache/robustness``). The step removes it when
    it has written its results."""
    root = cache_dir() / "robustness"
    key = json.dumps(list(overrides)) + tree_sha256(PACKAGE)
    return root / hashlib.sha256(key.encode()).hexdigest()[:16]


def job_inputs(overrides: Sequence[str], **more) -> dict:
    """What a job's result depends on: the composed config of ``overrides`` (every value,
    so an edited conf file misses the cache), the libraries that compute it, and ``more``."""
    return {
        "config": config_hash(ConfigFamily(overrides).cfg),
        "versions": libraries_and_pins(),
        **more,
    }


def cached(cache: Path, name: str, inputs: dict, compute: Callable[[], object]) -> object:
    """:func:`pushpath.cache.cached` on one torch thread (the job's numbers must not depend
    on its worker), in the run's cache folder (:func:`run_cache`, per package code)."""

    def on_one_thread() -> object:
        torch.set_num_threads(1)
        return compute()

    return kept(cache, name, inputs, on_one_thread)


def transfer_arm(rb) -> str:
    """The reading arm that trains ``rb.transfer_agent``: the one a simulator without a
    reading trains, for its learned paths."""
    for arm in rb.reading_arms:
        if ARMS[arm][0] == rb.transfer_agent:
            return arm
    raise ConfigError(
        f"robustness.reading_arms={list(rb.reading_arms)} has no arm of "
        f"robustness.transfer_agent={rb.transfer_agent}: add one (conf/arm names)"
    )


def learned_paths(cell, agent: str, condition: str) -> LearnedPaths:
    """The mean paths of ``cell``'s learners of ``condition`` (``cell`` trained ``agent``)."""
    result = cell.result
    index = [i for i, c in enumerate(result.learners.conditions) if c == condition]
    directions, finals = learned_directions(cell.task, result.policy, result.params[index])
    predicted = cell.task.surrogate.visual(torch.as_tensor(finals, dtype=torch.float64))
    return LearnedPaths(
        seeds=np.array([result.learners.seeds[i] for i in index]),
        directions_deg=directions,
        step_mm=float(cell.task.step_mm),
        predicted_r_stepV_deg=(predicted @ cell.task.desired).numpy(),
    )


def train_reading(
    overrides: Sequence[str],
    simulator,
    arms: Sequence[str],
    n_seeds: int,
    transfer: tuple,
    conditions: Sequence[str] = CONDITIONS,
) -> tuple[pd.DataFrame, float, LearnedPaths | None]:
    """Every arm under both conditions (or only ``conditions``) on ``simulator``: the learned
    rows, the CEM optimum of r_stepV(x_H) (deg) and the learned paths of
    ``transfer = (agent, condition)``.

    The arms share the task, rewards and gamma, so the CEM optima are found once."""
    frames, shared, paths = [], None, None
    selected_agent = ConfigFamily(overrides).cfg.agent.name
    for arm in arms:
        # the arm's agent replaces the user's choice (agent=nac must not turn a REINFORCE arm
        # into NAC), and the user's agent.* overrides follow the agent they selected
        arm_overrides = variant_overrides(
            overrides, {"agent": ARMS[arm][0]}, selected_agent=selected_agent
        )
        family = ConfigFamily([*arm_overrides, f"+arm={arm}", f"n_seeds={n_seeds}"])
        gamma = family.cfg.agent.gamma
        optima = shared[1] if shared and shared[0] == gamma else None
        cell = run_cell(family, simulator, optima, conditions)
        shared = (gamma, (cell.visual_optimum, cell.return_optima))
        frames.append(cell.learned)
        if family.cfg.agent.name == transfer[0] and cell.result is not None:
            paths = learned_paths(cell, *transfer)
    return pd.concat(frames, ignore_index=True), float(shared[1][0].visual_outcome), paths


def measure_variant(
    cache: Path,
    variant: Variant,
    overrides: Sequence[str],
    canonical_inputs: tuple[Path, Path] | None,
) -> VariantResult:
    """Run (or, canonical, load) the variant's grid; fit its simulator (the configured
    ``surrogate``) and train its reading (a simulator without a reading: the transfer arm).

    ``overrides``: the variant's config (:meth:`Variant.overrides`); ``canonical_inputs``:
    steps 02's data and 03's simulator folders, used for the canonical variant.
    """
    inputs = job_inputs(overrides, variant=asdict(variant))
    if variant.canonical:
        data_dir, surrogate_dir = canonical_inputs
        inputs["data"] = json.loads((Path(data_dir) / "density_push.meta.json").read_text())
        card = Path(surrogate_dir) / "rbfn_card.json"
        inputs["simulator"] = json.loads(card.read_text()) if card.is_file() else None

    def compute() -> VariantResult:
        start = time.perf_counter()
        family = ConfigFamily(overrides)
        cfg, rb = family.cfg, family.cfg.robustness
        if variant.canonical:
            frame, _ = load_dataset(canonical_inputs[0], cfg)
        else:
            frame = run_grid(cfg, n_workers=1, progress=False)
        result = VariantResult(variant, frame, 0.0)
        if variant.simulator:
            if variant.canonical:
                data_dir, surrogate_dir = canonical_inputs
                result.simulator = load_simulator(cfg, surrogate_dir, data_dir)
            else:
                result.simulator = fit_simulator(cfg, frame, pk_reference(frame))
        if variant.simulator:
            transfer = (rb.transfer_agent, rb.transfer_condition)
            # a simulator without a reading trains only what is transferred
            arms = rb.reading_arms if variant.reading else [transfer_arm(rb)]
            conditions = CONDITIONS if variant.reading else (rb.transfer_condition,)
            result.learned, result.optimum_deg, result.paths = train_reading(
                overrides, result.simulator, arms, rb.n_seeds, transfer, conditions
            )
        result.seconds = time.perf_counter() - start
        return result

    return cached(cache, f"variant-{variant.name}", inputs, compute)


def measure_simulator(
    cache: Path, kind: str, overrides: Sequence[str], data_dir: Path, variant: Variant
) -> VariantResult:
    """The ``kind`` of simulator (``overrides`` choose it: another ``surrogate`` than the
    user's) fitted on the canonical data set, and the transfer arm trained on it."""
    inputs = job_inputs(
        overrides,
        kind=kind,
        variant=asdict(variant),
        data=json.loads((Path(data_dir) / "density_push.meta.json").read_text()),
    )

    def compute() -> VariantResult:
        start = time.perf_counter()
        family = ConfigFamily(overrides)
        cfg, rb = family.cfg, family.cfg.robustness
        frame, meta = load_dataset(data_dir, cfg)
        simulator = fit_simulator(cfg, frame, pk_reference(frame), meta["content_sha256"])
        transfer = (rb.transfer_agent, rb.transfer_condition)
        learned, optimum, paths = train_reading(
            overrides, simulator, [transfer_arm(rb)], rb.n_seeds, transfer, transfer[1:]
        )
        seconds = time.perf_counter() - start
        return VariantResult(variant, frame, seconds, simulator, learned, optimum, paths)

    return cached(cache, f"simulator-{kind}", inputs, compute)


def push_rows(
    cache: Path, overrides: Sequence[str], pushes: Sequence[tuple[float, float, float]]
) -> pd.DataFrame:
    """Straight pushes ``(theta deg, alpha deg, P_l mm)`` on the scene of ``overrides``, from the
    saved grasp: one data-set row each (:func:`pushpath.density.dataset.result_row`)."""

    def compute() -> pd.DataFrame:
        cfg = ConfigFamily(overrides).cfg
        with PushScene(cfg.scene, cfg.sensors) as scene:
            rows = [
                result_row(GridPush(i, *push, 0), scene.push(*push))
                for i, push in enumerate(pushes)
            ]
        return pd.DataFrame(rows)

    inputs = job_inputs(overrides, pushes=[list(map(float, p)) for p in pushes])
    return cached(cache, "pushes", inputs, compute)


def execute_paths(
    cache: Path,
    overrides: Sequence[str],
    sources: dict[str, LearnedPaths],
    desired: Sequence[float],
) -> pd.DataFrame:
    """Every learned path of every source executed on the scene of ``overrides``: one row
    per path (source, seed, the achieved V_r and r_stepV deg, valid and the reasons)."""
    desired = np.asarray(desired, float) / np.linalg.norm(desired)

    def compute() -> pd.DataFrame:
        cfg = ConfigFamily(overrides).cfg
        rows = []
        with PushScene(cfg.scene, cfg.sensors) as scene:
            for source, paths in sources.items():
                for seed, directions in zip(paths.seeds, paths.directions_deg, strict=True):
                    pushed = scene.push_path([tuple(d) for d in directions], paths.step_mm)
                    rotation = np.asarray(pushed.visual_rotvec_deg, float)
                    rows.append(
                        {
                            "source": source,
                            "seed": int(seed),
                            **{v: float(rotation[j]) for j, v in enumerate(VISUAL)},
                            "r_stepV": float(rotation @ desired),
                            "valid": bool(pushed.valid),
                            "reason": pushed.reason,
                        }
                    )
        return pd.DataFrame(rows)

    inputs = job_inputs(
        overrides,
        desired=desired.tolist(),
        sources={
            name: [p.seeds.tolist(), p.directions_deg.tolist(), p.step_mm]
            for name, p in sources.items()
        },
    )
    return cached(cache, "paths", inputs, compute)


def best_physics_straight_push(
    cache: Path, overrides: Sequence[str], frame: pd.DataFrame, desired: Sequence[float]
) -> dict:
    """The best straight push at ``P_max`` found in the physics of ``overrides``
    (:func:`pushpath.transfer.best_continuous_straight_push`, started from the best
    node of its grid ``frame``): theta, alpha, V_r, r_stepV (deg) and the pushes it took."""

    def compute() -> dict:
        cfg = ConfigFamily(overrides).cfg
        grid = cfg.grid
        bounds = (
            (grid.theta_min_deg, grid.theta_max_deg),
            (grid.alpha_min_deg, grid.alpha_max_deg),
        )
        with PushScene(cfg.scene, cfg.sensors) as scene:
            search = best_continuous_straight_push(
                scene, desired, float(max(grid.lengths_mm)), bounds, frame, cfg.metrics
            )
        return {**search.best, "pushes": len(search.evaluations)}

    inputs = job_inputs(overrides, desired=list(map(float, desired)))
    return cached(cache, "straight", inputs, compute)


def offgrid_pushes(grid, n: int, seed: int) -> list[tuple[float, float, float]]:
    """``n`` seeded pushes, uniform in the grid's theta and alpha bounds (deg) and between its
    shortest and longest ``P_l`` (mm): almost surely off every grid node."""
    rng = np.random.default_rng(seed)
    theta = rng.uniform(grid.theta_min_deg, grid.theta_max_deg, n)
    alpha = rng.uniform(grid.alpha_min_deg, grid.alpha_max_deg, n)
    length = rng.uniform(min(grid.lengths_mm), max(grid.lengths_mm), n)
    return [(float(t), float(a), float(p)) for t, a, p in zip(theta, alpha, length, strict=True)]
