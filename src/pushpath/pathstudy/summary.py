"""The path study's numbers, from its jobs' results: per learner, per arm, the search's best.

Units: r_stepV in deg (along V_r'), episodes are physics episodes. Intervals are
percentile-bootstrap CIs of the median (``metrics.confidence``, ``bootstrap_resamples``,
seeded), the share learned's a Clopper-Pearson interval, the median episodes to learn
Kaplan-Meier's (censored learners count as not yet learned at their budget).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from ..metrics.learned import task_outcome_learned
from ..metrics.paired import paired_median_difference_ci
from ..metrics.stats import median_ci
from ..metrics.survival import kaplan_meier
from .search import best_paths

LEARNER_COLUMNS = {
    "arm": "conf/arm name, or cmaes",
    "agent": "the arm's agent",
    "condition": "reward condition",
    "seed": "the learner's seed",
    "physics_path_in_physics": "r_stepV (deg) in physics of the physics-trained final mean path",
    "simulator_path_in_physics": "r_stepV (deg) in physics of the simulator-trained path "
    "(NaN: the grasp was lost)",
    "physics_path_on_simulator": "the simulator's r_stepV (deg) of the physics-trained path",
    "simulator_path_on_simulator": "the simulator's r_stepV (deg) of its own learner's path",
    "transfer_gap": "physics_path_in_physics - simulator_path_in_physics (deg): what training "
    "in physics gains over training on the simulator, read in physics",
    "reverse_gap": "simulator_path_on_simulator - physics_path_on_simulator (deg): the same, "
    "read on the simulator",
    "diverged": "a run (physics or simulator) diverged",
    "episodes": "physics episodes the job ran (training, evaluations, references)",
    "lost_episodes": "of them, episodes that lost the grasp",
}


def learner_table(learners) -> pd.DataFrame:
    """One row per learner (:data:`LEARNER_COLUMNS`), from :class:`~.learning.LearnerInPhysics`."""
    rows = [
        {
            "arm": r.arm,
            "agent": r.agent,
            "condition": r.condition,
            "seed": r.seed,
            "physics_path_in_physics": r.physics_path_in_physics,
            "simulator_path_in_physics": r.simulator_path_in_physics,
            "physics_path_on_simulator": r.physics_path_on_simulator,
            "simulator_path_on_simulator": r.simulator_path_on_simulator,
            "diverged": r.diverged,
            "episodes": r.episodes,
            "lost_episodes": r.lost_episodes,
        }
        for r in learners
    ]
    table = pd.DataFrame(rows)
    table["transfer_gap"] = table["physics_path_in_physics"] - table["simulator_path_in_physics"]
    table["reverse_gap"] = table["simulator_path_on_simulator"] - table["physics_path_on_simulator"]
    return table[list(LEARNER_COLUMNS)].sort_values(["arm", "condition", "seed"], ignore_index=True)


def learned_table(evaluations: pd.DataFrame, straight_deg: float, metrics) -> pd.DataFrame:
    """The primary criterion in physics per learner: normalised between its initial mean
    path's outcome and the best straight push found in physics (``straight_deg``)."""
    table = task_outcome_learned(
        evaluations,
        float(straight_deg),
        metrics.learned_threshold,
        metrics.eval_keep,
        horizon=metrics.outcome_horizon,
    )
    return table[["agent", "condition", "seed", "learned", "episodes_before_learned", "budget"]]


def km_median(episodes: np.ndarray, learned: np.ndarray) -> float:
    """Kaplan-Meier median episodes to learn; NaN when under half the learners learned."""
    curve = kaplan_meier(episodes, learned)
    below = curve[curve["not_yet_learned"] <= 0.5]
    return float(below["episode"].iloc[0]) if len(below) else float("nan")


def arm_summary(per_learner: pd.DataFrame, straight_deg: float, metrics, seed: int) -> pd.DataFrame:
    """Per arm and condition: share learned, median episodes to learn, the physics outcome
    against the best straight push and against the simulator-trained learners, with CIs."""
    options = dict(confidence=metrics.confidence, n_resamples=metrics.bootstrap_resamples)
    rows = []
    for (arm, condition), group in per_learner.groupby(["arm", "condition"], sort=True):
        ok = group[~group["diverged"]]
        n, k = len(group), int(group["learned"].fillna(False).sum())
        share = stats.binomtest(k, n).proportion_ci(metrics.confidence) if n else None
        physics = ok["physics_path_in_physics"].to_numpy(float)
        paired = ok.dropna(subset=["simulator_path_in_physics"])
        row = {
            "arm": arm,
            "agent": group["agent"].iloc[0],
            "condition": condition,
            "learners": n,
            "diverged": int(group["diverged"].sum()),
            "learned": k,
            "share_learned": k / n if n else np.nan,
            "share_low": share.low if share else np.nan,
            "share_high": share.high if share else np.nan,
            "median_episodes_to_learn": km_median(
                group["episodes_before_learned"].to_numpy(float),
                group["learned"].fillna(False).to_numpy(bool),
            ),
            "budget": int(group["budget"].max()),
            "best_straight_r_stepV": float(straight_deg),
        }
        for name, values in (
            ("physics", physics),
            ("minus_straight", physics - float(straight_deg)),
            ("simulator_trained", paired["simulator_path_in_physics"].to_numpy(float)),
        ):
            median, low, high = (
                median_ci(values, seed=seed, **options)
                if len(values) > 1
                else ((float(np.median(values)), np.nan, np.nan) if len(values) else (np.nan,) * 3)
            )
            row.update({name: median, f"{name}_low": low, f"{name}_high": high})
        if len(paired) > 1:
            median, low, high = paired_median_difference_ci(
                paired["physics_path_in_physics"].to_numpy(float),
                paired["simulator_path_in_physics"].to_numpy(float),
                seed=seed,
                **options,
            )
        else:
            median, low, high = np.nan, np.nan, np.nan
        row.update({"transfer_gap": median, "transfer_gap_low": low, "transfer_gap_high": high})
        row["lost_episodes"] = int(group["lost_episodes"].sum())
        row["episodes"] = int(group["episodes"].sum())
        rows.append(row)
    return pd.DataFrame(rows)


def search_best(log: pd.DataFrame) -> pd.DataFrame:
    """Per family and start: its best valid path's r_stepV and episode, episodes spent."""
    best = best_paths(log)
    return best[["family", "start", "run", "episode", "r_stepV", "episodes"]].rename(
        columns={"episode": "best_episode", "r_stepV": "best_r_stepV"}
    )


def headline(straight: dict, arms: pd.DataFrame, best: pd.DataFrame, per_learner, log) -> dict:
    """The numbers the README and notebook 08 quote (``metrics/paths.json``)."""
    top = best.loc[best["best_r_stepV"].idxmax()]
    return {
        "best_straight_r_stepV_deg": float(straight["r_stepV"]),
        "best_straight_theta_deg": float(straight["theta_deg"]),
        "best_straight_alpha_deg": float(straight["alpha_deg"]),
        "straight_search_pushes": int(straight["pushes"]),
        "search_episodes": int(len(log)),
        "search_best_r_stepV_deg": float(top["best_r_stepV"]),
        "search_best_family": str(top["family"]),
        "search_best_start": str(top["start"]),
        "search_best_minus_straight_deg": float(top["best_r_stepV"] - straight["r_stepV"]),
        "learning_physics_episodes": int(per_learner["episodes"].sum()),
        "learning_lost_episodes": int(per_learner["lost_episodes"].sum()),
        "arms": arms[
            ["arm", "condition", "share_learned", "median_episodes_to_learn", "physics"]
        ].to_dict(orient="records"),
    }
