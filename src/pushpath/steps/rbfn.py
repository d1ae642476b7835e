"""Notebook 03: fit the RBFN simulator and report on it.

:func:`run` fits the four approximators on the density push data of notebook 02 (saved to
``surrogate/``), compares them with two standard regressors on the same folds, evaluates
the regression surfaces, the reward landscape of straight pushes and the scales of the
return's terms under a random policy, and writes ``metrics/rbfn.json``. :func:`figures`
draws every figure from the data files ``run`` wrote.
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
import torch

from ..cache import PACKAGE, cached, libraries_and_pins
from ..config import ConfigFamily, config_hash
from ..config.paths import cache_dir
from ..density import load_dataset
from ..density.grid import axis_values
from ..files import tree_sha256
from ..metrics.optimum import open_loop_rollout, visual_outcome_optimum
from ..plotting import direction_maps, parity
from ..results import Results
from ..surrogate import RBFNPushTask, fit_surrogate
from ..surrogate.model import FitReport, Surrogate
from ..surrogate.report import compare_regressors, reward_landscape, surface
from ..tasks import StudyReturn
from ..tasks.returns import VISUAL_UNITS

SURFACES = {"yaw_deg": ("yaw (deg)", "vlag"), "pk1": ("pk1 (PDC)", "rocket")}
"""Output -> (colour-bar label, colour map) of the regression-surface figures."""
LANDSCAPE = {"r_stepV": ("deg", "vlag"), "r_stepH": ("PDC", "mako")}
"""Step reward -> (unit, colour map) of the reward-landscape figures."""


@dataclass(frozen=True)
class RBFNResult:
    """What notebook 03 shows.

    ``meta``: the density data set's metadata; ``surrogate``/``report``: the fit and its
    cross-validation; ``hyper``: the chosen
    hyper-parameters per approximator; ``comparison``: held-out RMSE and R^2 of the RBFN and
    the baselines (:func:`~pushpath.surrogate.report.compare_regressors`); ``landscape``:
    step rewards of straight pushes to ``P_max``; ``terms``: the return's terms per random
    episode; ``metrics``: what ``metrics/rbfn.json`` holds.
    """

    meta: dict
    surrogate: Surrogate
    report: FitReport
    hyper: dict[str, dict]
    comparison: pd.DataFrame
    landscape: pd.DataFrame
    terms: pd.DataFrame
    scales: pd.DataFrame
    """Mean and std of the visual-haptic return's terms in rad and deg, under a random policy
    and along the task optimum (:func:`term_scales`)."""
    rmse_ratio_goal: float
    term_scale_range: tuple[float, float]
    metrics: dict

    def data_line(self) -> str:
        """The data set fitted: valid pushes and pK' of the initial grasp (PDC)."""
        pk_ref = np.array(self.meta["pk_ref"]).round(1)
        return f"{self.meta['n_valid']} valid of {self.meta['n_rows']} pushes; pK' = {pk_ref}"

    @property
    def ratios(self) -> pd.Series:
        """RBFN RMSE / best baseline RMSE per output."""
        return rmse_ratios(self.comparison)

    def ratio_lines(self) -> list[str]:
        """One line per output: the ratio and whether it meets the goal."""
        return [
            f"{output}: RBFN RMSE / best baseline RMSE = {ratio:.2f} "
            f"({'within' if ratio <= self.rmse_ratio_goal else 'NOT within'} "
            f"{self.rmse_ratio_goal - 1:.0%} of the best)"
            for output, ratio in self.ratios.items()
        ]

    def best_push_line(self) -> str:
        """The straight push with the largest r_stepV."""
        best = self.landscape.loc[self.landscape.r_stepV.idxmax()]
        return (
            f"best straight push for the desired rotation: theta={best.theta_deg:g}, "
            f"alpha={best.alpha_deg:g} deg -> r_stepV={best.r_stepV:.2f} deg"
        )

    def scale_lines(self) -> list[str]:
        """The haptic-over-visual ratio of the terms and whether the scales are comparable."""
        ratio = self.metrics["haptic_over_visual_random"]
        low, high = self.term_scale_range
        return [
            f"mean |haptic term| / mean |visual terms| = {ratio:.2f} under a random policy",
            "comparable scales" if low <= ratio <= high else "NOT comparable: one term dominates",
        ]


def cv_curves(report: FitReport) -> pd.DataFrame:
    """Held-out RMSE per (centres, beta) at each approximator's best ridge, stacked with an
    ``approximator`` column."""
    return pd.concat(
        [
            s.table[s.table.ridge == s.best.ridge].assign(approximator=name)
            for name, s in report.searches.items()
        ],
        ignore_index=True,
    )


def rmse_ratios(comparison: pd.DataFrame) -> pd.Series:
    """``rbfn_vs_best`` per output (one value per output in ``comparison``)."""
    return comparison.drop_duplicates("output").set_index("output").rbfn_vs_best


def surfaces(surrogate: Surrogate, output: str, depths_mm, thetas, alphas) -> pd.DataFrame:
    """:func:`~pushpath.surrogate.report.surface` of ``output`` at each depth, stacked."""
    return pd.concat(
        [surface(surrogate, output, d, thetas, alphas) for d in depths_mm], ignore_index=True
    )


def haptic_over_visual(terms: pd.DataFrame) -> float:
    """mean |haptic_steps| / (mean |visual_steps| + mean |end|) over the episodes."""
    scale = terms.abs().mean()
    return float(scale.haptic_steps / (scale.visual_steps + scale.end))


def random_policy_step_rewards(task: RBFNPushTask, episodes: int, seed: int) -> torch.Tensor:
    """Step rewards ``(episodes, H, 2)`` (deg, PDC) of uniformly random push directions from
    noisy starts: the start of learning."""
    generator = torch.Generator().manual_seed(seed)
    states = task.reset(torch.randn(episodes, 3, generator=generator, dtype=torch.float64))
    rewards = []
    for _ in range(task.horizon):
        unit = torch.rand(episodes, 2, generator=generator, dtype=torch.float64)
        actions = task.action_low + unit * (task.action_high - task.action_low)
        states, step = task.step(states, actions)
        rewards.append(step)
    return torch.stack(rewards, dim=1)


def optimum_step_rewards(
    task: RBFNPushTask, actions: torch.Tensor, episodes: int, seed: int
) -> torch.Tensor:
    """Step rewards ``(episodes, H, 2)`` of one open-loop sequence ``(H, A)`` (the task's
    optimum) from noisy starts."""
    generator = torch.Generator().manual_seed(seed)
    noise = torch.randn(episodes, 3, generator=generator, dtype=torch.float64)
    _, rewards = open_loop_rollout(task, actions.expand(episodes, *actions.shape), noise)
    return rewards


def terms_frame(study_return: StudyReturn, step_rewards: torch.Tensor) -> pd.DataFrame:
    """The return's terms per episode: ``visual_steps`` (sum_k gamma^(H-k) k_V r_stepV),
    ``haptic_steps`` (sum_k gamma^(H-k) k_H r_stepH), ``end`` (end_factor r_stepV(x_H)), in
    the return's unit; ``step_rewards`` ``(episodes, H, 2)``."""
    terms = study_return.terms(step_rewards)
    return pd.DataFrame(
        {
            "visual_steps": terms.visual.numpy(),
            "haptic_steps": terms.haptic.numpy(),
            "end": terms.end.numpy(),
        }
    )


def term_scales(returns: dict[str, StudyReturn], policies: dict[str, torch.Tensor]) -> pd.DataFrame:
    """Mean and std of each term per return unit (``returns``: unit -> return) and policy
    (``policies``: name -> its step rewards ``(episodes, H, 2)``). Columns: unit, policy,
    term, mean, std."""
    rows = []
    for unit, study_return in returns.items():
        for policy, step_rewards in policies.items():
            terms = terms_frame(study_return, step_rewards)
            for term in terms.columns:
                values = terms[term]
                rows.append(
                    {
                        "unit": unit,
                        "policy": policy,
                        "term": term,
                        "mean": float(values.mean()),
                        "std": float(values.std(ddof=1)),
                    }
                )
    return pd.DataFrame(rows)


def rbfn_metrics(report: FitReport, comparison: pd.DataFrame, terms: pd.DataFrame) -> dict:
    """R^2 and RMSE per output, the worst RMSE ratio to the baselines, the terms' ratio."""
    metrics = {f"{row.output}_r2": float(row.r2) for row in report.scores.itertuples()}
    metrics.update({f"{row.output}_rmse": float(row.rmse) for row in report.scores.itertuples()})
    metrics["rbfn_vs_best_max"] = float(rmse_ratios(comparison).max())
    metrics["haptic_over_visual_random"] = haptic_over_visual(terms)
    return metrics


def fit_and_compare(
    family: ConfigFamily, frame: pd.DataFrame, meta: dict
) -> tuple[Surrogate, FitReport, pd.DataFrame]:
    """The RBFN fitted on the data set (``frame``, its ``meta``) and compared with the two
    baselines on the same folds (:func:`~pushpath.surrogate.report.compare_regressors`).

    Kept in ``.cache/surrogate`` (:mod:`pushpath.cache`) by the data set's content, the
    ``rbfn`` section, the GP baseline's settings, the package's code and the libraries:
    the step reruns when the agent's gamma or horizon or the reward changes (its landscape
    and the return's terms read them), but the fit, which reads neither, is then loaded."""
    cfg = family.cfg
    gp_cfg = family.variant(surrogate="gp").surrogate  # the GP simulator's settings
    pk_ref = np.array(meta["pk_ref"])

    def compute() -> tuple[Surrogate, FitReport, pd.DataFrame]:
        surrogate, report = fit_surrogate(frame, pk_ref, cfg.rbfn, meta["content_sha256"])
        return surrogate, report, compare_regressors(frame, pk_ref, cfg.rbfn, report, gp_cfg)

    inputs = {
        "data": meta["content_sha256"],
        "rbfn": config_hash(cfg.rbfn),
        "gp": config_hash(gp_cfg),
        "code": tree_sha256(PACKAGE),
        "versions": libraries_and_pins(),
    }
    return cached(cache_dir() / "surrogate", "fit", inputs, compute)


def run(family: ConfigFamily, out: Results) -> RBFNResult:
    """Fit on ``out.input("data")`` (refuses stale data) and write every output of notebook 03.

    The return's terms use the visual-haptic variant's reward (``k[1]``, ``end_factor``), so
    a ``reward.k`` override reaches them.
    """
    cfg = family.cfg
    frame, meta = load_dataset(out.input("data"), cfg)
    surrogate, report, comparison = fit_and_compare(family, frame, meta)
    surrogate.save(out.root / "surrogate")
    out.data(cv_curves(report), "rbfn_cv_curves")
    out.table(comparison, "rbfn_vs_baselines")
    out.data(report.held_out, "rbfn_parity")
    step = cfg.rbfn.surface_step_deg
    thetas = axis_values(cfg.grid.theta_min_deg, cfg.grid.theta_max_deg, step)
    alphas = axis_values(cfg.grid.alpha_min_deg, cfg.grid.alpha_max_deg, step)
    for output in SURFACES:
        values = surfaces(surrogate, output, cfg.rbfn.surface_depths_mm, thetas, alphas)
        out.data(values, f"rbfn_surface_{output.removesuffix('_deg')}")
    task = RBFNPushTask.from_config(surrogate, cfg)
    landscape = reward_landscape(task, thetas, alphas, task.p_max_mm)
    out.data(landscape, "rbfn_reward_landscape")
    reward = family.variant(reward="visual_haptic").reward
    episodes, gamma = cfg.rbfn.term_episodes, cfg.agent.gamma
    random_rewards = random_policy_step_rewards(task, episodes, cfg.seed)
    terms = terms_frame(StudyReturn.of_reward(reward, gamma), random_rewards)
    out.data(terms.describe().reset_index(), "rbfn_return_terms_random_policy")
    optimum = visual_outcome_optimum(task, cfg.metrics)
    units = {
        unit: StudyReturn.of_reward(
            family.variant(reward="visual_haptic", values={"reward.visual_unit": unit}).reward,
            gamma,
        )
        for unit in VISUAL_UNITS
    }
    policies = {
        "random": random_rewards,
        "task optimum": optimum_step_rewards(task, optimum.actions, episodes, cfg.seed),
    }
    scales = term_scales(units, policies)
    out.table(scales, "rbfn_return_term_scales")
    metrics = rbfn_metrics(report, comparison, terms)
    out.metrics(metrics, "rbfn")
    return RBFNResult(
        meta,
        surrogate,
        report,
        {name: vars(s.best) for name, s in report.searches.items()},
        comparison,
        landscape,
        terms,
        scales,
        cfg.rbfn.rmse_ratio_goal,
        tuple(cfg.rbfn.term_scale_range),
        metrics,
    )


APPROXIMATOR_LABELS = {
    "visual": "visual: roll, pitch, yaw (deg)",
    "pk1": "pk1, pusher (PDC)",
    "pk2": "pk2, support s1 (PDC)",
    "pk4": "pk4, support s2 (PDC)",
}
"""Each approximator's panel title: what it predicts, in its outputs' unit."""


def cv_figure(curves: pd.DataFrame) -> plt.Figure:
    """Held-out RMSE against centres (log, ticks at the centre counts searched), one line per
    beta, one panel per approximator titled with its outputs' unit."""
    named = curves.assign(approximator=curves.approximator.map(APPROXIMATOR_LABELS))
    named = named.rename(columns={"beta": "beta in exp(-beta |z - c|^2)"})
    grid = sns.relplot(
        data=named,
        x="n_centres",
        y="cv_rmse",
        hue="beta in exp(-beta |z - c|^2)",
        col="approximator",
        col_order=[APPROXIMATOR_LABELS[a] for a in curves.approximator.unique()],
        kind="line",
        marker="o",
        facet_kws={"sharey": False},
        height=2.8,
        palette="viridis",
    )
    grid.set(xscale="log")
    counts = sorted(curves.n_centres.unique())
    for ax in grid.axes.flat:
        ax.set_xticks(counts, labels=[str(c) for c in counts])
        ax.minorticks_off()
    grid.set_titles("{col_name}")
    grid.set_axis_labels("RBF centres", "held-out RMSE (panel's unit)")
    return grid.figure


def figures(out: Results) -> dict[str, plt.Figure]:
    """CV curves, parity, the yaw and pk1 surfaces and the two reward landscapes."""
    data = out.root / "data"
    figs = {
        "rbfn_cv_curves": cv_figure(pd.read_csv(data / "rbfn_cv_curves.csv")),
        "rbfn_parity": parity(pd.read_csv(data / "rbfn_parity.csv")),
    }
    for output, (label, cmap) in SURFACES.items():
        name = f"rbfn_surface_{output.removesuffix('_deg')}"
        values = pd.read_csv(data / f"{name}.csv")
        figs[name] = direction_maps(values, "value", "depth_mm", label, cmap, "extrapolated")
    landscape = pd.read_csv(data / "rbfn_reward_landscape.csv")
    for reward, (unit, cmap) in LANDSCAPE.items():
        part = landscape.rename(columns={"length_mm": "P_l"})
        figs[f"rbfn_reward_landscape_{reward}"] = direction_maps(
            part, reward, "P_l", f"{reward} ({unit})", cmap
        )
    return figs
