"""Notebook 08: does the push path matter in physics? (``pushpath paths``' record, shown).

The computation is ``pushpath paths`` (:mod:`pushpath.pathstudy`, ~25 min on 2 cores: its
own command, like the sweeps), which writes ``results/paths/``. :func:`run` reads that
record (a run folder's own ``paths/`` first, if it has one) and the AprilTag's measured error
from step 01, and writes ``metrics/paths_in_physics.json``; :func:`figures` draws the
figures from the record and that file; :func:`answers` writes the answers in words.
Units: deg, physics episodes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from ..config import ConfigFamily
from ..pathstudy import dependence
from ..pathstudy.settings import ARM_LABELS, ARM_SHORT
from ..plotting import THEME
from ..results import Results
from ..runs import COMMITTED_RESULTS
from ..vocabulary import CONDITION_LABELS

RECORD = "paths"
"""The folder ``pushpath paths`` writes under ``results/``."""
METRICS_NAME = "paths_in_physics"
"""``metrics/paths_in_physics.json``, which :func:`run` writes."""


class MissingPathStudy(FileNotFoundError):
    """No ``paths/`` record: ``pushpath paths`` writes it."""


@dataclass(frozen=True)
class PathsResult:
    """The path study's record (``pushpath paths``) and the yardsticks it is read against."""

    folder: Path
    headline: dict
    learning: pd.DataFrame
    learners: pd.DataFrame
    evaluations: pd.DataFrame
    search_best: pd.DataFrame
    search_log: pd.DataFrame
    dependence_summary: pd.DataFrame
    dependence_map: pd.DataFrame
    timestep: pd.DataFrame
    apriltag_mean_deg: float
    apriltag_max_deg: float
    timestep_s: float
    """The scene's time step (s) the record ran at."""

    @property
    def straight_deg(self) -> float:
        return float(self.headline["best_straight_r_stepV_deg"])

    @property
    def timestep_error_deg(self) -> float:
        """The scene's own dt error at the best straight push: the default dt against the
        finest (deg; :mod:`pushpath.pathstudy.timestep`)."""
        rows = self.timestep[
            self.timestep["ran"] & np.isclose(self.timestep["timestep_s"], self.timestep_s)
        ]
        return float(abs(rows["optimum_error_deg"].iloc[0])) if len(rows) else np.nan


def record_folder(out: Results) -> Path:
    """The run's own ``paths/`` if it holds one, else the committed ``results/paths/``."""
    for folder in (out.input(RECORD), COMMITTED_RESULTS / RECORD):
        if (folder / "metrics" / "paths.json").is_file():
            return folder
    raise MissingPathStudy(
        f"no path study in {out.input(RECORD)} or {COMMITTED_RESULTS / RECORD}: run "
        "`pushpath paths` (or git checkout -- results/paths)"
    )


def apriltag_error(out: Results, object_name: str) -> tuple[float, float]:
    """Mean and max AprilTag rotation error (deg) on ``object_name``, from step 01's
    ``data/evolution_apriltag_errors.csv``."""
    tags = pd.read_csv(out.input("data", "evolution_apriltag_errors.csv"))
    tags = tags[(tags["object"] == object_name) & tags["detected"]]
    return float(tags["error_deg"].mean()), float(tags["error_deg"].max())


def load(out: Results, apriltag_deg: tuple[float, float], timestep_s: float) -> PathsResult:
    """The record (:func:`record_folder`) with the yardsticks: the AprilTag's mean and max
    error (deg, :func:`apriltag_error`) and the scene's time step (s)."""
    folder = record_folder(out)
    return PathsResult(
        folder=folder,
        headline=json.loads((folder / "metrics" / "paths.json").read_text()),
        learning=pd.read_csv(folder / "tables" / "paths_learning.csv"),
        learners=pd.read_csv(folder / "tables" / "paths_learners.csv"),
        evaluations=pd.read_csv(folder / "data" / "paths_evaluations.csv"),
        search_best=pd.read_csv(folder / "tables" / "paths_search_best.csv"),
        search_log=pd.read_csv(folder / "data" / "paths_search_log.csv.gz"),
        dependence_summary=pd.read_csv(folder / "tables" / "paths_dependence_summary.csv"),
        dependence_map=pd.read_csv(folder / "tables" / "paths_dependence_map.csv"),
        timestep=pd.read_csv(folder / "tables" / "paths_timestep.csv"),
        apriltag_mean_deg=float(apriltag_deg[0]),
        apriltag_max_deg=float(apriltag_deg[1]),
        timestep_s=float(timestep_s),
    )


def run(family: ConfigFamily, out: Results) -> PathsResult:
    """Read the record; write ``metrics/paths_in_physics.json`` (its headline numbers and
    the yardsticks, which :func:`figures` reads back)."""
    cfg = family.cfg
    tags = apriltag_error(out, cfg.scene.object.name)
    result = load(out, tags, cfg.scene.physics.timestep_s)
    out.metrics(
        {
            **{k: v for k, v in result.headline.items() if k != "arms"},
            "object": cfg.scene.object.name,
            "timestep_s": result.timestep_s,
            "apriltag_mean_error_deg": result.apriltag_mean_deg,
            "apriltag_max_error_deg": result.apriltag_max_deg,
            "timestep_error_at_straight_deg": result.timestep_error_deg,
            "path_dependence_rmse_deg": float(
                result.dependence_summary["path_minus_straight_rmse_deg"].iloc[0]
            ),
        },
        METRICS_NAME,
    )
    return result


def _yardsticks(ax: plt.Axes, result: PathsResult) -> None:
    """The best straight push, and a band of the AprilTag's mean error around it."""
    straight, tag = result.straight_deg, result.apriltag_mean_deg
    ax.axhline(straight, color="black", lw=1.2, label="best straight push (physics)")
    ax.axhspan(straight - tag, straight + tag, color="grey", alpha=0.2, label="+- AprilTag error")


def plot_learning(result: PathsResult) -> plt.Figure:
    """Per arm and condition: each learner's final path in physics, trained in physics and
    trained on the simulator; and the median learning curve in physics."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(14, 5), layout="constrained")
    groups = result.learners.groupby(["arm", "condition"], sort=True)
    jitter = np.random.default_rng(0)  # seeded: the figure's bytes are reproducible
    for x, (_, group) in enumerate(groups):
        for offset, column, colour, label in (
            (-0.18, "physics_path_in_physics", "tab:blue", "trained in physics"),
            (0.18, "simulator_path_in_physics", "tab:orange", "trained on the simulator"),
        ):
            values = group[column].to_numpy(float)
            spread = jitter.uniform(-0.08, 0.08, len(values))
            left.scatter(
                x + offset + spread, values, s=14, color=colour, label=label if x == 0 else None
            )
    ticks = [f"{ARM_SHORT.get(a, a)}\n{CONDITION_LABELS[c]}" for a, c in groups.groups.keys()]
    left.set_xticks(range(len(ticks)), ticks)
    _yardsticks(left, result)
    left.set_ylabel("final path's r_stepV in physics (deg)")
    left.set_xlabel("")
    left.set_title("Learned paths executed in physics")
    left.tick_params(axis="x", labelsize=8)
    left.legend(fontsize=8, loc="lower left")
    curves = result.evaluations.groupby(["arm", "condition", "episode"], as_index=False)[
        "visual_outcome"
    ].median()
    curves["learner"] = [
        f"{ARM_LABELS.get(a, a)}, {CONDITION_LABELS[c]}"
        for a, c in zip(curves["arm"], curves["condition"], strict=True)
    ]
    sns.lineplot(curves, x="episode", y="visual_outcome", hue="learner", ax=right)
    _yardsticks(right, result)
    right.set_xlabel("physics episodes")
    right.set_ylabel("median r_stepV of the mean path (deg)")
    right.set_title("Learning in physics (median over seeds)")
    right.legend(fontsize=8, loc="lower right")
    return fig


def plot_search(result: PathsResult) -> plt.Figure:
    """The best path of each search run in (theta, alpha), and the best outcome so far per
    episode, against the best straight push and the yardsticks."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(14, 5.5), layout="constrained")
    log = result.search_log
    horizon = sum(1 for c in log.columns if c.startswith("theta_"))
    for _, best in result.search_best.iterrows():
        run = log[(log["family"] == best["family"]) & (log["start"] == best["start"])]
        row = run[run["episode"] == best["best_episode"]].iloc[0]
        theta = [row[f"theta_{k}"] for k in range(horizon)]
        alpha = [row[f"alpha_{k}"] for k in range(horizon)]
        label = f"{best['family']} from {best['start']}: {best['best_r_stepV']:.2f} deg"
        left.plot(theta, alpha, marker="o", ms=3, label=label)
    straight = result.headline
    left.plot(
        straight["best_straight_theta_deg"],
        straight["best_straight_alpha_deg"],
        "k*",
        ms=14,
        label=f"best straight push: {result.straight_deg:.2f} deg",
    )
    left.set_xlabel("segment direction theta (deg)")
    left.set_ylabel("segment tilt alpha (deg)")
    left.set_title("Best path of each search (12 segments in order)")
    left.legend(fontsize=8)
    for (family, start), run in log.groupby(["family", "start"]):
        best_so_far = run["r_stepV"].where(run["valid"]).cummax()
        right.plot(run["episode"], best_so_far, label=f"{family} from {start}")
    _yardsticks(right, result)
    error = result.timestep_error_deg
    if np.isfinite(error):
        right.axhline(result.straight_deg + error, color="tab:red", ls=":", label="+ dt error")
    right.set_ylim(result.straight_deg - 2.0, result.straight_deg + 0.6)
    right.set_xlabel("physics episodes of the run")
    right.set_ylabel("best r_stepV so far (deg)")
    right.set_title("CMA-ES path search in physics")
    right.legend(fontsize=7, loc="lower right", ncol=2)
    return fig


def plot_timestep(result: PathsResult) -> plt.Figure:
    """The r_stepV error against the finest time step, RMSE and max over the pushes."""
    ran = result.timestep[result.timestep["ran"]]
    ran = ran[ran["timestep_s"] > ran["timestep_s"].min()]
    fig, ax = plt.subplots(figsize=(6.5, 4.5), layout="constrained")
    ms = ran["timestep_s"] * 1e3
    ax.plot(ms, ran["r_stepV_rmse_deg"], "o-", label="RMSE over the pushes")
    ax.plot(ms, ran["r_stepV_max_abs_deg"], "s-", label="max over the pushes")
    ax.plot(ms, ran["optimum_error_deg"].abs(), "^-", label="at the best straight push")
    ax.axhline(result.apriltag_mean_deg, color="grey", ls="--", label="AprilTag mean error")
    ax.axhline(result.apriltag_max_deg, color="grey", ls=":", label="AprilTag max error")
    ax.set_xlabel("time step (ms)")
    ax.set_ylabel("|r_stepV - finest time step's| (deg)")
    ax.set_title("Time-step convergence of the scene")
    ax.legend(fontsize=8)
    return fig


def _written_tags(written: dict) -> tuple[float, float]:
    return written["apriltag_mean_error_deg"], written["apriltag_max_error_deg"]


def load_written(out: Results) -> PathsResult:
    """The record with the yardsticks :func:`run` wrote under ``out.root``."""
    written = json.loads((out.root / "metrics" / f"{METRICS_NAME}.json").read_text())
    return load(out, _written_tags(written), written["timestep_s"])


def figures(out: Results) -> dict[str, plt.Figure]:
    """Every figure of notebook 08, by file name, from the record and the yardsticks
    :func:`run` wrote (``metrics/paths_in_physics.json`` under ``out.root``)."""
    sns.set_theme(**THEME)  # as notebooks 01 and 07: the layout does not depend on what ran before
    result = load_written(out)
    names = dependence.simulator_names(pd.read_csv(result.folder / "data" / "paths_dependence.csv"))
    return {
        "paths_learning": plot_learning(result),
        "paths_search": plot_search(result),
        "paths_dependence": dependence.plot_beside_simulators(result.dependence_map, names),
        "paths_timestep": plot_timestep(result),
    }


def _arm_line(row) -> str:
    arm = ARM_LABELS.get(row["arm"], row["arm"])
    learned = f"{int(row['learned'])}/{int(row['learners'])} learned"
    median = row["median_episodes_to_learn"]
    when = f"median {median:.0f} episodes" if np.isfinite(median) else "median not reached"
    return (
        f"- {arm}, {CONDITION_LABELS[row['condition']]}: {learned} ({when}, budget "
        f"{int(row['budget'])}); final path {row['physics']:.2f} deg in physics "
        f"[{row['physics_low']:.2f}, {row['physics_high']:.2f}], "
        f"{row['minus_straight']:+.2f} deg from the best straight push; trained on the "
        f"simulator and executed in physics {row['simulator_trained']:.2f} deg; physics-trained "
        f"minus simulator-trained {row['transfer_gap']:+.2f} deg "
        f"[{row['transfer_gap_low']:+.2f}, {row['transfer_gap_high']:+.2f}]"
    )


def answers(result: PathsResult) -> str:
    """The study's path question answered from the record, in words (markdown)."""
    head, dep = result.headline, result.dependence_summary.iloc[0]
    tag, dt_error = result.apriltag_mean_deg, result.timestep_error_deg
    yardstick = max(tag, dt_error if np.isfinite(dt_error) else 0.0)
    binned = result.dependence_map.dropna(subset=["rmse_deg"])
    worst = binned.loc[binned["rmse_deg"].idxmax()]
    gain = head["search_best_minus_straight_deg"]
    if gain > yardstick:
        verdict = f"yes: {gain:+.2f} deg, beyond both yardsticks"
    elif gain > 0:
        verdict = f"not measurably: {gain:+.2f} deg, inside the yardsticks"
    else:
        verdict = f"no: its best path is {gain:+.2f} deg from the best straight push"
    shares = ", ".join(
        f"{r.simulator} {r.share_dependence:.0%}" for r in result.dependence_summary.itertuples()
    )
    rmse = dep["path_minus_straight_rmse_deg"]
    matters = (
        "A little, within the AprilTag's mean error"
        if rmse < tag
        else "Yes, beyond the AprilTag's mean error"
    )
    lines = [
        f"**Does the path matter in this scene?** {matters}. On "
        f"{int(dep['n_valid'])} random 12-step paths the outcome differs from a straight push "
        f"to the same end point by {dep['path_minus_straight_rmse_deg']:.2f} deg RMSE (max "
        f"{dep['path_minus_straight_max_abs_deg']:.2f} deg), largest near theta "
        f"{worst['theta_centre_deg']:g}, alpha {worst['alpha_centre_deg']:g} deg "
        f"({worst['rmse_deg']:.2f} deg). Yardsticks: the AprilTag's mean error {tag:.2f} deg "
        f"(max {result.apriltag_max_deg:.2f}), the scene's own time-step error at the best "
        f"straight push {dt_error:.2f} deg ({result.timestep_s * 1e3:g} ms against the finest). "
        f"Of each simulator's squared error on those paths, path dependence is {shares}.",
        "",
        "**Can RL find a better path than a straight push on the simulator?** No, by "
        "construction: its state is the cumulative push, so a path's outcome is its end "
        "point's, and the best a learner can do is the best straight push within P_max.",
        "",
        f"**In physics?** A CMA-ES search of {head['search_episodes']} physics episodes "
        f"(12-direction sequences and smooth 6-D curves, from the best straight push and from "
        f"random starts) found a best path of {head['search_best_r_stepV_deg']:.2f} deg "
        f"({head['search_best_family']}, from {head['search_best_start']}) against the best "
        f"straight push's {result.straight_deg:.2f} deg: {verdict}. The learners trained "
        "directly in physics (primary criterion: the mean path's outcome at 90% of the way "
        "from its start to the best straight push):",
        *(_arm_line(row) for _, row in result.learning.iterrows()),
        f"({head['learning_physics_episodes']} physics episodes in all, "
        f"{head['learning_lost_episodes']} lost the grasp.)",
    ]
    return "\n".join(lines)
