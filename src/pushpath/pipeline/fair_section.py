"""The section "A fair comparison" of ``docs/results.md``: ``pushpath sensitivity``'s tables
(``results/sensitivity/tables/``) as the tables as printed in words, the step-size
sensitivity, the tuned comparison, the claims and the haptic-weight ratios."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..sensitivity.plan import printed_step
from ..sensitivity.report import LEARNER_LABELS, baseline_rows
from .markdown import markdown_table, p_text, read_record


def _sensitivity_table(results: Path, name: str) -> pd.DataFrame:
    return read_record(results, f"sensitivity/tables/{name}", "pushpath sensitivity")


def _episodes(row) -> str:
    """A median episodes-before-learned with its CI, or that it is censored."""
    if row.median_censored:
        return f"censored at {int(row.budget)}"
    return f"{row.median_episodes:.0f} [{row.ci_low:.0f}, {row.ci_high:.0f}]"


def fair_section(results: Path) -> str:
    """The section "A fair comparison" of ``results/sensitivity/tables/``."""
    labels = {**LEARNER_LABELS, "ppo": "PPO", "cmaes": "CMA-ES"}
    best = _sensitivity_table(results, "sensitivity_best.csv")
    settings = _sensitivity_table(results, "sensitivity_settings.csv")
    curves = settings[settings["round"] == "curves"].set_index(["learner", "condition", "step"])

    def share(row, unit: str) -> str:
        """Share learned with the table's alpha and returns in ``unit`` ('-': not on the grid)."""
        step = printed_step(row.learner, row.condition, unit)
        key = (row.learner, row.condition, step)
        return f"{curves.loc[key, 'learned']:.0%}" if key in curves.index else "-"

    sensitivity = pd.DataFrame(
        {
            "learner": best.learner.map(labels),
            "condition": best.condition,
            "best alpha": best.learning_rate.map(lambda v: f"{v:.3g}"),
            "step": best.step.map(lambda v: f"{v:+g}"),
            "learned": best.learned.map(lambda v: f"{v:.0%}"),
            "median [CI]": [_episodes(r) for r in best.itertuples()],
            "decades with >= half learned": [
                "none"
                if pd.isna(r.width_decades)
                else f"{'>= ' if r.width_at_edge else ''}{r.width_decades:.1f}"
                for r in best.itertuples()
            ],
            "learned as printed, returns in deg": [share(r, "deg") for r in best.itertuples()],
            "learned as printed, returns in rad": [share(r, "rad") for r in best.itertuples()],
        }
    )
    tuned = _sensitivity_table(results, "tuned_comparison.csv")
    pipeline = results / "data" / "comparison_episodes_before_learned.csv"
    if pipeline.is_file():  # PPO and CMA-ES beside the tuned learners, at the same horizon
        from ..config import load_config

        cfg, horizon = load_config(), int(tuned.budget.min())
        rows = baseline_rows(
            pd.read_csv(pipeline), horizon, cfg.seed, cfg.metrics.bootstrap_resamples
        )
        tuned = pd.concat([tuned, rows], ignore_index=True)
    comparison = pd.DataFrame(
        {
            "learner": tuned.learner.map(labels),
            "condition": tuned.condition,
            "alpha": tuned.learning_rate.map(lambda v: "-" if pd.isna(v) else f"{v:.3g}"),
            "learned": tuned.learned.map(lambda v: f"{v:.0%}"),
            "median [CI]": [_episodes(r) for r in tuned.itertuples()],
            "note": tuned.note,
        }
    )
    claims = _sensitivity_table(results, "sensitivity_claims.csv")
    claims = claims.assign(
        setting=[
            r.condition
            if isinstance(r.condition, str) and r.condition
            else f"w = {r.haptic_weight:.3g}, pK' {r.haptic_reference}"
            for r in claims.itertuples()
        ]
    )
    tests = pd.DataFrame(
        {
            "claim": claims.claim,
            "a": claims.a.map(labels),
            "setting": claims.setting,
            "learned a / b": [
                f"{r.learned_a:.0%} / {r.learned_b:.0%}" for r in claims.itertuples()
            ],
            "median a / b": [f"{r.median_a:.0f} / {r.median_b:.0f}" for r in claims.itertuples()],
            "Holm p": claims.p_holm.map(p_text),
            "verdict": claims.verdict,
        }
    )
    return (
        _as_printed(best, curves, labels) + "\n\n"
        f"Each learner at its own step size (`pushpath sensitivity`): a log grid of alpha "
        f"around the table's value on {best.n.max()} tuning seeds, returns in deg (on the "
        "visual reward, returns in rad train exactly as step -2 for REINFORCE and eNAC alpha "
        "g_n), every learner censored at the common horizon (eNAC's budget), task-outcome "
        "criterion; the best step per condition is then run on "
        f"{tuned.n.max()} fresh evaluation seeds (`sensitivity/tables/`). The visual-haptic "
        "reward here is the slides' k_H = 1/100 with returns in deg (w = 0.01); its rad "
        "reading (w = 0.573) is a point of the haptic-weight table below.\n\n"
        "Step-size sensitivity (tuning seeds):\n\n"
        + markdown_table(sensitivity)
        + "\n\nThe tuned comparison (evaluation seeds):\n\n"
        + markdown_table(comparison)
        + "\n\nThe claims on the tuned runs (one row per distinct comparison, Holm over all; "
        "a test runs only where both arms learn in at least half the seeds):\n\n"
        + markdown_table(tests)
        + "\n\nClaim 2 along the haptic weight w = k_H / k_V (r_stepV in deg; the slides' "
        "1/100 is w = 0.01 read in deg, 0.573 read in rad), each learner re-tuned per weight; "
        "below 1 the visual-haptic reward learns faster:\n\n"
        + markdown_table(_haptic(results, labels))
    )


def _as_printed(best: pd.DataFrame, curves: pd.DataFrame, labels: dict[str, str]) -> str:
    """The tables as printed, in words: per learner, the visual reward's share learned with
    the table's alpha on returns in deg and in rad (:func:`_printed_step`), and its best."""
    lines = []
    horizon = int(best.budget.max())
    for row in best[best.condition == "visual"].itertuples():
        shares = []
        for unit in ("deg", "rad"):
            key = (row.learner, "visual", printed_step(row.learner, "visual", unit))
            if key in curves.index:
                shares.append(f"on returns in {unit} {curves.loc[key, 'learned']:.0%}")
        alpha = curves.loc[(row.learner, "visual", 0.0), "learning_rate"]
        lines.append(
            f"- {labels[row.learner]}, the table's alpha = {alpha:g}: learned within {horizon} "
            f"episodes {' and '.join(shares)} of the tuning seeds; its best alpha, "
            f"{row.learning_rate:.3g} (step {row.step:+g}), {row.learned:.0%}."
        )
    return (
        "The visual reward with the tables as printed (the return's unit is the open choice):\n\n"
        + "\n".join(lines)
    )


def _haptic(results: Path, labels: dict[str, str]) -> pd.DataFrame:
    ratios = _sensitivity_table(results, "haptic_ratios.csv")
    return pd.DataFrame(
        {
            "learner": ratios.learner.map(labels),
            "w": ratios.haptic_weight.map(lambda v: f"{v:.3g}"),
            "pK'": ratios.haptic_reference,
            "step": ratios.step.map(lambda v: f"{v:+g}"),
            "learned VH / V": [
                f"{r.learned_vh:.0%} / {r.learned_v:.0%}" for r in ratios.itertuples()
            ],
            "median VH / V": [f"{r.median_vh:.0f} / {r.median_v:.0f}" for r in ratios.itertuples()],
            "ratio [CI]": [
                f"{r.ratio:.2f} [{r.ratio_low:.2f}, {r.ratio_high:.2f}]"
                + (" (censored: half or fewer learned)" if r.censored else "")
                for r in ratios.itertuples()
            ],
        }
    )
