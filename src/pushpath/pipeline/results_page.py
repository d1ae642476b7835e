"""``docs/results.md``: the record's answers as a page, generated from ``results/``, never typed.

Every number on the page is read from the run's tables and metrics files; a section whose
files the run did not write (``--only``, a run folder) says so instead of guessing.
:func:`write_results_page` is called at the end of every ``pushpath reproduce``: the
canonical run writes ``docs/results.md`` (and the README's numbers), a run folder its own
``results.md``.
``pushpath results-page`` regenerates the canonical one by hand.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path

import pandas as pd

from ..files import write_text_atomic
from ..metrics.stats import VERDICTS
from ..runs import COMMITTED_RESULTS, REPO_ROOT
from ..vocabulary import PRIMARY_CRITERION
from .fair_section import fair_section
from .markdown import MissingResults, markdown_table, p_text, read_record

RESULTS_PAGE = REPO_ROOT / "docs" / "results.md"
"""Where the canonical run's page lives (committed)."""


def _table(results: Path, name: str) -> pd.DataFrame:
    return read_record(results, f"tables/{name}")


def _metrics(results: Path, name: str) -> dict:
    path = results / "metrics" / name
    if not path.is_file():
        raise MissingResults(f"metrics/{name}")
    return json.loads(path.read_text())


def _median(row, side: str) -> str:
    value = row[f"median_{side}"]
    if row[f"median_censored_{side}"]:
        return f"censored at {int(row['horizon'])}"
    return f"{value:.0f} [{row[f'ci_low_{side}']:.0f}, {row[f'ci_high_{side}']:.0f}]"


def _labels(results: Path) -> dict[tuple[str, str], str]:
    """How the run's tables name each (agent, condition): ``'NAC visual-haptic'``."""
    summary = _table(results, "comparison_summary.csv")
    return dict(zip(zip(summary.agent, summary.condition, strict=True), summary.label, strict=True))


def _primary(results: Path) -> str:
    summary = _table(results, "comparison_summary.csv")
    summary = summary[summary.criterion == PRIMARY_CRITERION]
    aggregates = _table(results, "comparison_aggregates.csv")
    iqm = aggregates[(aggregates.statistic == "IQM") & (aggregates.measure == "final_outcome")]
    iqm = iqm.set_index(["agent", "condition"])
    rows = []
    for row in summary.itertuples():
        estimate = iqm.loc[(row.agent, row.condition)]
        censored = row.median >= row.budget
        rows.append(
            {
                "learner": row.label,
                "seeds": row.seeds,
                "learned": f"{row.learned:.0%}",
                "median episodes before learned": (
                    f"censored at {row.budget}" if censored else f"{row.median:.0f}"
                ),
                "IQM final task outcome [95% CI]": (
                    f"{estimate.estimate:.2f} [{estimate.low:.2f}, {estimate.high:.2f}]"
                ),
            }
        )
    optimum = _metrics(results, "comparison.json")["optimum_visual_outcome_deg"]
    return (
        "The tables as printed (the pipeline's defaults: the agents' tables, returns in deg; "
        '`docs/design.md`, "Open choices"), criterion: the task outcome, '
        "normalised between the initial policy mean (0) and the CEM optimum (1), which turns the "
        f"box {optimum:.2f} deg (`tables/comparison_summary.csv`, "
        "`tables/comparison_aggregates.csv`).\n\n" + markdown_table(pd.DataFrame(rows))
    )


def _figures(results: Path, figures: dict[str, str], figures_link: str) -> str:
    """Those of ``figures`` (file name: caption) that the run drew, as Markdown images."""
    return "\n".join(
        f"![{caption}]({figures_link}/{name})"
        for name, caption in figures.items()
        if (results / "figures" / name).is_file()
    )


def _claims(results: Path) -> str:
    tests = _table(results, "comparison_tests.csv")
    blocks = []
    for criterion, group in tests.groupby("criterion", sort=False):
        rows = pd.DataFrame(
            {
                "claim": group.claim,
                "stratum": group.stratum,
                "a: median [CI]": [_median(row, "a") for _, row in group.iterrows()],
                "b: median [CI]": [_median(row, "b") for _, row in group.iterrows()],
                "test": group.test,
                "Holm p": group.p_holm.map(p_text),
                "verdict": group.verdict,
            }
        )
        primary = " (primary)" if criterion == PRIMARY_CRITERION else ""
        blocks.append(f"Criterion `{criterion}`{primary}:\n\n" + markdown_table(rows))
    return (
        "Each claim compares a (the claim's faster side) with b: agents by the log-rank test, "
        "an agent's two rewards (same seeds) by an exact sign test, Holm's correction over the "
        "family (`tables/comparison_tests.csv`).\n\n" + "\n\n".join(blocks)
    )


def _verdict_counts(frame: pd.DataFrame, by: str) -> str:
    classes = frame.verdict.str.split(":").str[0]  # 'not testable: X never learns'
    counts = frame.assign(verdict=classes).groupby([by, "verdict"]).size().unstack(fill_value=0)
    counts = counts.reindex(columns=list(VERDICTS), fill_value=0).reset_index()
    return markdown_table(counts.astype(str))


def _sweep(results: Path) -> str:
    path = results / "sweep" / "tables" / "sweep_verdicts.csv"
    if not path.is_file():
        raise MissingResults("sweep/tables/sweep_verdicts.csv")
    from ..readings.report import READING_COLUMNS

    verdicts = pd.read_csv(path)
    sizes = ", ".join(
        f"{axis} {sorted(map(str, verdicts[axis].unique()))}" for axis in READING_COLUMNS
    )
    return (
        f"Every reading of the open choices (`pushpath sweep`; {sizes}): verdict cells per "
        "claim (`sweep/tables/sweep_verdicts.csv`).\n\n" + _verdict_counts(verdicts, "claim")
    )


def _transfer(results: Path) -> str:
    transfer = _table(results, "comparison_transfer.csv")
    rows = (
        transfer.groupby(["agent", "condition"], sort=False)
        .agg(
            paths=("seed", "size"),
            predicted=("predicted_r_stepV", "median"),
            achieved=("achieved_r_stepV", "median"),
            straight_along_end=("end_straight_r_stepV", "median"),
        )
        .reset_index()
    )
    labels = _labels(results)
    rows.insert(0, "learner", [labels[key] for key in zip(rows.agent, rows.condition, strict=True)])
    rows = rows.drop(columns=["agent", "condition"])
    for column in ("predicted", "achieved", "straight_along_end"):
        rows[column] = rows[column].map(lambda v: f"{v:.2f}")
    rows = rows.rename(
        columns={
            "predicted": "simulator's r_stepV (median, deg)",
            "achieved": "physics r_stepV (median, deg)",
            "straight_along_end": "straight push to the same end, physics (deg)",
        }
    )
    best = ""
    if "continuous_r_stepV" in transfer:
        best = (
            " The best continuous straight push in physics turns it "
            f"{transfer.continuous_r_stepV.iloc[0]:.2f} deg."
        )
    return (
        "Learned paths executed in the pybullet scene (`tables/comparison_transfer.csv`)."
        f"{best}\n\n" + markdown_table(rows)
    )


def _robustness(results: Path) -> str:
    verdicts = _table(results, "robustness_verdicts.csv")
    simulators = _table(results, "robustness_simulators.csv")
    sims = pd.DataFrame(
        {
            "simulator": simulators.simulator,
            "off-grid yaw RMSE (deg)": simulators.offgrid_rmse_yaw_deg.map(lambda v: f"{v:.3f}"),
            "its peak: predicted (deg)": simulators.peak_predicted_r_stepV_deg.map(
                lambda v: f"{v:.2f}"
            ),
            "its peak: physics (deg)": simulators.peak_physics_r_stepV_deg.map(
                lambda v: f"{v:.2f}"
            ),
            "learned paths in physics (deg)": simulators.path_physics_r_stepV_deg.map(
                lambda v: f"{v:.2f}"
            ),
        }
    )
    return (
        "The tuned comparison's reading (`robustness.reading_arms`: NAC at its table's step, "
        "REINFORCE at its tuned step) rerun on scene variants (stiffness, support model, "
        "object; `tables/robustness_verdicts.csv`): verdict cells per claim over the "
        "variants.\n\n"
        + _verdict_counts(verdicts, "claim")
        + "\n\nThe simulators on fresh off-grid physics pushes "
        "(`tables/robustness_simulators.csv`):\n\n" + markdown_table(sims)
    )


def _paths(results: Path) -> str:
    """Notebook 08's answers, from ``metrics/paths_in_physics.json`` and the path study's
    record it read (``pushpath paths``)."""
    from ..results import Results
    from ..steps import paths

    _metrics(results, f"{paths.METRICS_NAME}.json")  # MissingResults when step 08 did not run
    try:
        result = paths.load_written(Results(results, results))
    except paths.MissingPathStudy as missing:
        raise MissingResults(str(missing)) from None
    return (
        "Does the push path matter in the pybullet scene, and can RL find a better path "
        "than a straight push? (`pushpath paths`, `paths/tables/`; notebook 08.)\n\n"
        + paths.answers(result)
    )


def _refinement(results: Path) -> str:
    """Notebook 09's answer, from the refinement record it read (``pushpath refine``)."""
    from ..results import Results
    from ..steps import refinement

    _metrics(results, f"{refinement.METRICS_NAME}.json")  # MissingResults when 09 did not run
    try:
        result = refinement.load(Results(results, results))
    except refinement.MissingRefinement as missing:
        raise MissingResults(str(missing)) from None
    return (
        "The simulator refitted with physics pushes where the learners go, against as many "
        "pushes spent blindly (`pushpath refine`, `refinement/tables/`; notebook 09).\n\n"
        + refinement.answers(result)
    )


def _data(results: Path) -> str:
    density = _metrics(results, "density_push.json")
    rbfn = _metrics(results, "rbfn.json")
    evolution = _metrics(results, "evolution.json")
    fits = ", ".join(
        f"{name} {rbfn[f'{name}_rmse']:.3g}"
        for name in ("roll_deg", "pitch_deg", "yaw_deg", "pk1", "pk2", "pk4")
        if f"{name}_rmse" in rbfn
    )
    return (
        f"- Support model chosen by notebook 01: `{evolution['recommended_support']}` "
        f"({evolution['pushes_per_model']} pushes per model).\n"
        f"- Density push grid: {density['valid']} of {density['pushes']} pushes valid; yaw "
        f"from {density['yaw_min_deg']:.2f} to {density['yaw_max_deg']:.2f} deg.\n"
        f"- RBFN simulator, held-out RMSE (deg; PDC counts for pk): {fits}."
    )


PRIMARY_FIGURES = {
    "comparison_episodes_before_learned.png": "Episodes before learned, primary criterion",
    "comparison_not_yet_learned.png": "Kaplan-Meier: share not yet learned",
}

SECTIONS: tuple[tuple[str, Callable[[Path], str], dict[str, str]], ...] = (
    ("The primary comparison", _primary, PRIMARY_FIGURES),
    ("The claims", _claims, {}),
    (
        "A fair comparison: each learner at its own step size",
        fair_section,
        {
            "../sensitivity/figures/sensitivity.png": "Step-size sensitivity",
            "../sensitivity/figures/haptic_weight.png": "Claim 2 along the haptic weight",
        },
    ),
    ("In physics", _transfer, {"comparison_straight_pushes.png": "Straight pushes in physics"}),
    (
        "Paths in physics",
        _paths,
        {
            "paths_search.png": "CMA-ES path search in physics",
            "paths_learning.png": "Learning in physics",
        },
    ),
    (
        "Refining the simulator where the learners go",
        _refinement,
        {"../refinement/figures/refinement_outcome.png": "Refinement loop against blind pushes"},
    ),
    ("Across the open choices", _sweep, {}),
    ("How far it carries", _robustness, {"robustness_transfer_matrix.png": "Transfer matrix"}),
    ("Data and simulator", _data, {}),
)
"""The page's sections in order: a title, the function that renders it from a results
dir, and the figures (file name under ``figures/``: caption) shown after it."""


def results_page(results: Path = COMMITTED_RESULTS, figures_link: str = "figures") -> str:
    """The page's Markdown for the run in ``results``; images link to ``figures_link``
    (the run's ``figures/`` as seen from where the page is written)."""
    parts = [
        "# Results",
        "",
        "Generated by `pushpath reproduce` from this run's `results/` (tables and metrics); "
        "do not edit: the next run rewrites it. Paths are relative to `results/`.",
    ]
    for title, render, figures in SECTIONS:
        try:
            body = render(results)
        except MissingResults as missing:
            body = f"Not in this run ({missing} was not written)."
        parts += ["", f"## {title}", "", body]
        if images := _figures(results, figures, figures_link):
            parts += ["", images]
    return "\n".join(parts) + "\n"


def write_results_page(results: Path, out: Path) -> Path:
    """Write :func:`results_page` of ``results`` to ``out`` (write, then rename); the
    canonical page (``out`` is :data:`RESULTS_PAGE`) rewrites the README's numbers with it
    (:mod:`.readme_numbers`)."""
    figures_link = Path(os.path.relpath(results / "figures", out.parent)).as_posix()
    write_text_atomic(out, results_page(results, figures_link))
    if out.resolve() == RESULTS_PAGE.resolve():
        from .readme_numbers import write_readme_numbers

        write_readme_numbers(results)
    return out
