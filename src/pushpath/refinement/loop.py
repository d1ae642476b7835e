"""The refinement loop: learn on the simulator, push in physics where the learners go, refit.

Round ``k`` (:func:`measure_round`) fits the configured simulator (``surrogate=``, the same
cross-validated :func:`pushpath.surrogate.fit_simulator` as step 03) on the grid and every
push of rounds ``1 .. k``, trains the arms on it (:func:`~.learning.learn_arms`), executes
their mean paths in physics (the round's outcome) and measures the simulator
(:mod:`.measure`). The loop's round then pushes, straight, in physics:

- the simulator's predicted optimum: the end point ``x_H = [theta, alpha, P_l]`` of the CEM
  optimum of r_stepV(x_H) (:func:`pushpath.metrics.optimum.visual_outcome_optimum`);
- its 3 x 3 neighbourhood at P_max (``+-settings.neighbourhood_deg`` and 0 in theta and
  alpha): where the task outcome lives (r_stepV grows with P_l; every learner ends within
  0.1 mm of P_max) and on the scale of the optimum's miss, to give the fit the peak's shape;
- every learned path's cumulative end point (:func:`pushpath.transfer.cumulative_push`;
  the simulator models straight pushes), clipped to the grid's box as the simulator clips.

Pushes already in the data set are not repeated (the scene is deterministic). The rows go
into the data set as round ``k + 1`` (:mod:`.dataset`) and the loop goes on until
:func:`~.measure.stop_reason` says stop. Every round is cached (:func:`round_job`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from ..cache import PACKAGE, cached, libraries_and_pins
from ..config import ConfigFamily, config_hash
from ..config.paths import cache_dir
from ..density import load_dataset
from ..density.dataset import pk_reference
from ..files import tree_sha256
from ..metrics.optimum import single_thread
from ..scene import PushScene
from ..surrogate import data_folder, fit_simulator
from ..transfer import cumulative_push
from . import dataset, measure
from .dataset import LOOP
from .learning import execute_paths, learn_arms
from .settings import Settings

ROUND_SETTINGS = (
    "arms",
    "condition",
    "n_seeds",
    "neighbourhood_deg",
    "blind_lengths",
    "blind_seed",
    "landscape_theta_deg",
    "landscape_alpha_deg",
    "landscape_step_deg",
)
"""The settings a round's result depends on (not the stopping rule's, nor the workers')."""


@dataclass
class PhysicsOptimum:
    """The best straight push in physics (``results/metrics/comparison.json``'s
    ``transfer.continuous_straight``), at P_max."""

    theta_deg: float
    alpha_deg: float
    length_mm: float
    r_stepV: float


@dataclass
class RoundResult:
    """What one round of one design fitted, learned and measured."""

    design: str
    round: int
    pushes_fitted: int
    """Physics pushes beyond the grid the round's simulator was fitted on (cumulative)."""
    learned: pd.DataFrame
    """:data:`pushpath.readings.cell.LEARNED_COLUMNS` of every arm."""
    paths: pd.DataFrame
    """:func:`~.learning.execute_paths`'s rows: each learned path in physics."""
    simulator: dict
    """The simulator's optimum (theta, alpha deg, P_l mm), its predicted and physics r_stepV
    there and their difference; its prediction at the physics optimum and the error there;
    the off-grid RMSEs (deg)."""
    landscape: pd.DataFrame
    """:func:`~.measure.landscape` of the round's simulator."""
    new_rows: pd.DataFrame
    """Data-set rows (with ``source``) of the pushes the round adds (the loop's; blind: none)."""
    seconds: float


def round_inputs(config_overrides: Sequence[str], settings: Settings, **more) -> dict:
    """What a round depends on: config, :data:`ROUND_SETTINGS`, package code,
    library versions, the grid's data set and ``more``."""
    cfg = ConfigFamily(list(config_overrides)).cfg
    _, meta = load_dataset(data_folder(cfg), cfg)
    chosen = {k: v for k, v in asdict(settings).items() if k in ROUND_SETTINGS}
    return {
        "config": config_hash(cfg),
        "code": tree_sha256(PACKAGE),
        "versions": libraries_and_pins(),
        "data": meta["content_sha256"],
        "settings": chosen,
        **more,
    }


def round_job(
    config_overrides: Sequence[str],
    settings: Settings,
    design: str,
    round_index: int,
    added: pd.DataFrame,
    best: PhysicsOptimum,
    offgrid: pd.DataFrame,
) -> RoundResult:
    """:func:`measure_round` on one torch thread, kept in ``.cache/refinement``."""

    def compute() -> RoundResult:
        with single_thread():
            return measure_round(
                config_overrides, settings, design, round_index, added, best, offgrid
            )

    inputs = round_inputs(
        config_overrides,
        settings,
        design=design,
        round=round_index,
        added=dataset.content_sha256(added),
        best=asdict(best),
        offgrid=dataset.content_sha256(offgrid),
    )
    return cached(cache_dir() / "refinement", f"{design}-{round_index}", inputs, compute)


def measure_round(
    config_overrides: Sequence[str],
    settings: Settings,
    design: str,
    round_index: int,
    added: pd.DataFrame,
    best: PhysicsOptimum,
    offgrid: pd.DataFrame,
) -> RoundResult:
    """Fit on the grid plus ``added`` (rows of the refinement data set, with ``round`` and
    ``source``), learn, execute in physics, measure; the loop's design also pushes its next
    round's rows (module docstring)."""
    started = time.perf_counter()
    cfg = ConfigFamily(list(config_overrides)).cfg
    grid_frame, _ = load_dataset(data_folder(cfg), cfg)
    frame = pd.concat([dataset.grid_rounds(grid_frame), added], ignore_index=True)
    simulator = fit_simulator(cfg, frame, pk_reference(frame))
    learned = learn_arms(
        config_overrides, simulator, settings.arms, settings.n_seeds, settings.condition
    )
    desired = measure.unit_desired(cfg.reward.desired_rotation)
    p_max = float(max(cfg.grid.lengths_mm))
    end = dataset.clip_push(learned.optimum.states[-1].numpy(), cfg.grid)
    candidates, sources = [], []
    if design == LOOP:
        candidates, sources = next_pushes(end, learned.paths, settings, cfg.grid)
    with PushScene(cfg.scene, cfg.sensors) as scene:
        paths = execute_paths(scene, learned.paths, desired)
        at_optimum = scene.push(*end)
        kept = dataset.new_pushes(frame, candidates)
        new_rows = dataset.physics_rows(
            scene, [candidates[i] for i in kept], dataset.next_push_index(frame)
        )
    new_rows[dataset.SOURCE] = [sources[i] for i in kept]
    physics_at_optimum = float(np.asarray(at_optimum.visual_rotvec_deg) @ desired)
    physics_point = [best.theta_deg, best.alpha_deg, best.length_mm]
    predicted_at_best = float(measure.predicted_visual(simulator, physics_point)[0] @ desired)
    summary = {
        "optimum_theta_deg": end[0],
        "optimum_alpha_deg": end[1],
        "optimum_length_mm": end[2],
        "optimum_predicted_r_stepV": learned.optimum.visual_outcome,
        "optimum_physics_r_stepV": physics_at_optimum,
        "optimum_physics_valid": bool(at_optimum.valid),
        "error_at_own_optimum_deg": learned.optimum.visual_outcome - physics_at_optimum,
        "predicted_at_physics_optimum": predicted_at_best,
        "error_at_physics_optimum_deg": predicted_at_best - best.r_stepV,
        **measure.offgrid_errors(simulator, offgrid, desired),
    }
    theta_span, alpha_span = settings.landscape_theta_deg, settings.landscape_alpha_deg
    surface = measure.landscape(
        simulator, desired, theta_span, alpha_span, settings.landscape_step_deg, p_max
    )
    return RoundResult(
        design=design,
        round=round_index,
        pushes_fitted=len(added),
        learned=learned.rows,
        paths=paths,
        simulator=summary,
        landscape=surface,
        new_rows=new_rows,
        seconds=time.perf_counter() - started,
    )


def next_pushes(
    optimum_end: tuple[float, float, float], paths: dict, settings: Settings, grid
) -> tuple[list[tuple[float, float, float]], list[str]]:
    """The loop's candidate pushes after a round and why each: the simulator's optimum end
    point, its 3 x 3 neighbourhood at P_max, every learned path's end point (all clipped to
    the grid's box)."""
    p_max = float(max(grid.lengths_mm))
    around = measure.neighbourhood(
        optimum_end[0], optimum_end[1], settings.neighbourhood_deg, p_max
    )
    candidates = [optimum_end, *(dataset.clip_push(p, grid) for p in around)]
    sources = ["optimum", *["neighbourhood"] * len(around)]
    for learned in paths.values():
        for directions in learned.directions_deg:
            candidates.append(dataset.clip_push(cumulative_push(directions, learned.step_mm), grid))
            sources.append("learned_end")
    return candidates, sources


def arm_medians(result: RoundResult, arms: Sequence[str]) -> list[float]:
    """Median physics outcome (deg) of each arm's valid learned paths (NaN: none)."""
    valid = result.paths[result.paths["valid"].astype(bool)] if len(result.paths) else None
    medians = []
    for arm in arms:
        outcomes = [] if valid is None else valid.loc[valid["arm"] == arm, "physics_r_stepV"]
        medians.append(float(np.median(outcomes)) if len(outcomes) else float("nan"))
    return medians


def run_loop(
    config_overrides: Sequence[str],
    settings: Settings,
    best: PhysicsOptimum,
    offgrid: pd.DataFrame,
    log: Callable[[str], None] = print,
) -> tuple[list[RoundResult], pd.DataFrame, str]:
    """Rounds 0, 1, ... until :func:`~.measure.stop_reason`: the rounds, the final data set
    (grid and every push, with ``round`` and ``source``) and why it stopped."""
    cfg = ConfigFamily(list(config_overrides)).cfg
    frame = dataset.grid_rounds(load_dataset(data_folder(cfg), cfg)[0])
    results, reason = [], ""
    while not reason:
        k = len(results)
        added = frame[frame[dataset.ROUND] > 0].reset_index(drop=True)
        result = round_job(config_overrides, settings, LOOP, k, added, best, offgrid)
        results.append(result)
        rows = result.new_rows
        frame = dataset.append_rows(frame, rows, k + 1, rows[dataset.SOURCE].to_list())
        medians = [arm_medians(r, settings.arms) for r in results]
        reason = measure.stop_reason(medians, settings.min_improvement_deg, settings.max_rounds)
        outcome = ", ".join(f"{a} {m:.3f}" for a, m in zip(settings.arms, medians[-1], strict=True))
        log(
            f"pushpath refinement: loop round {k} done ({result.pushes_fitted} pushes fitted; "
            f"median physics outcome {outcome} deg; {result.seconds:.0f} s)"
            + (f"; stops: {reason}" if reason else "")
        )
    return results, frame, reason
