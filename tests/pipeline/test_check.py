"""``pushpath check``: exact-tier drifts beyond round-off are named; statistical-tier
conclusions must reproduce while per-seed values may differ."""

from __future__ import annotations

import subprocess

import numpy as np
import pandas as pd

from pushpath.config import REPO_ROOT
from pushpath.pipeline.check import (
    EXACT,
    STATISTICAL,
    check_report,
    check_results,
    compare_json,
    compare_tables,
    tier_of,
)
from pushpath.pipeline.conclusions import conclusions_of, decide


def test_table_drift_is_named():
    committed = pd.DataFrame({"name": ["a", "b"], "value": [1.0, 2.0]})
    assert compare_tables("tables/x.csv", committed, committed.copy()) == []
    round_off = committed.assign(value=[1.0 + 1e-12, 2.0])
    assert compare_tables("tables/x.csv", committed, round_off) == []
    drifted = committed.assign(value=[1.0, 2.5])
    (drift,) = compare_tables("tables/x.csv", committed, drifted)
    assert drift.where == "row 1, value" and drift.committed == 2.0 and drift.fresh == 2.5
    (shape,) = compare_tables("tables/x.csv", committed, committed.iloc[:1])
    assert shape.where == "shape"


def test_exact_tolerance_for_parameters():
    committed = pd.DataFrame({"composed": [0.4]})
    assert (
        compare_tables("tables/parameters.csv", committed, pd.DataFrame({"composed": [0.4]})) == []
    )
    assert compare_tables(
        "tables/parameters.csv", committed, pd.DataFrame({"composed": [0.4 + 1e-12]})
    )


def test_json_drift_and_missing_keys():
    old = {"median": {"nac": 300.0}, "n": 30}
    assert compare_json("metrics/m.json", old, {"median": {"nac": 300.0}, "n": 30}) == []
    drifts = compare_json("metrics/m.json", old, {"median": {"nac": 250.0}})
    assert {d.where for d in drifts} == {"median.nac", "n"}


def test_wall_times_are_not_compared():
    assert compare_json("metrics/m.json", {"train_seconds": 1.6}, {"train_seconds": 9.0}) == []


def test_check_against_a_commit(tmp_path):
    def git(*args):
        subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True)

    git("init", "-q")
    git("config", "user.email", "t@example.invalid")
    git("config", "user.name", "t")
    (tmp_path / "results" / "tables").mkdir(parents=True)
    table = tmp_path / "results" / "tables" / "t.csv"
    table.write_text("x,y\n1.0,2.0\n")
    (tmp_path / "results" / "notes.txt").write_text("not checked\n")
    git("add", ".")
    git("commit", "-qm", "results")
    assert check_results(repo=tmp_path) == []
    table.write_text("x,y\n1.0,3.0\n")
    (drift,) = check_results(repo=tmp_path)
    assert (drift.file, drift.where, drift.fresh) == ("tables/t.csv", "row 0, y", 3.0)
    table.unlink()
    (missing,) = check_results(repo=tmp_path)
    assert missing.fresh == "missing"


# The two tiers, on copies of the committed record: a rerun on another CPU changes values
# (counted), a changed conclusion fails.

LEARNED = "data/comparison_episodes_before_learned.csv"
VERDICTS = "tables/comparison_tests.csv"
GRID = "data/density_push.csv"


def committed_copy(tmp_path, *files: str):
    """The committed (HEAD) version of each file under ``tmp_path``, as a fresh run's."""
    for relative in files:
        blob = subprocess.run(
            ["git", "show", f"HEAD:results/{relative}"],
            cwd=REPO_ROOT,
            check=True,
            capture_output=True,
        ).stdout
        (tmp_path / relative).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / relative).write_bytes(blob)
    return tmp_path


def report_for(tmp_path, *files: str):
    return check_report(tmp_path, only=files)


def test_files_fall_in_their_tier():
    assert tier_of(GRID).tier == EXACT
    assert tier_of("surrogate/rbfn_card.json").tier == EXACT
    assert tier_of("data/comparison_straight_search.csv").tier == EXACT  # physics only
    assert tier_of(LEARNED).tier == STATISTICAL
    assert tier_of("data/reinforce_log.csv.gz").tier == STATISTICAL
    assert tier_of("metrics/robustness.json").tier == STATISTICAL


def test_the_committed_record_passes_both_tiers(tmp_path):
    committed_copy(tmp_path, LEARNED, VERDICTS, GRID)
    report = report_for(tmp_path, LEARNED, VERDICTS, GRID)
    assert report.ok and report.conclusions > 50
    assert report.tiers == {LEARNED: STATISTICAL, VERDICTS: STATISTICAL, GRID: EXACT}
    assert "0 of" in report.summary()


def test_another_trajectory_of_one_learner_is_counted_not_failed(tmp_path):
    committed_copy(tmp_path, LEARNED)
    table = pd.read_csv(tmp_path / LEARNED)
    row = table.index[(table.agent == "nac") & table.learned][0]
    table.loc[row, ["episodes_before_learned", "learned"]] = [table.loc[row, "budget"], False]
    table.loc[row, "final_outcome"] *= 0.9
    table.to_csv(tmp_path / LEARNED, index=False)
    report = report_for(tmp_path, LEARNED)
    assert report.ok, report.drifts
    assert report.differences[LEARNED] == 3


def test_a_changed_learning_rate_fails_the_statistical_tier(tmp_path):
    """A learner that no longer learns (as a wrong rate would make it) in every seed."""
    committed_copy(tmp_path, LEARNED)
    table = pd.read_csv(tmp_path / LEARNED)
    arm = (table.agent == "nac") & (table.condition == "visual")
    assert table.loc[arm & (table.criterion == "task_outcome"), "learned"].mean() > 0.5
    table.loc[arm, "learned"] = False
    table.loc[arm, "episodes_before_learned"] = table.loc[arm, "budget"]
    table.loc[arm, "final_outcome"] *= 0.5
    table.to_csv(tmp_path / LEARNED, index=False)
    report = report_for(tmp_path, LEARNED)
    assert not report.ok and not report.exact
    failed = {d.where for d in report.statistical}
    task = "{'agent': 'nac', 'criterion': 'task_outcome', 'condition': 'visual'}"
    tested = ("share learned", "episodes_before_learned", "final_outcome")
    assert {f"{task} {name}" for name in tested} <= failed


def test_other_seeds_fail_the_statistical_tier(tmp_path):
    committed_copy(tmp_path, LEARNED)
    table = pd.read_csv(tmp_path / LEARNED)
    table.loc[table.agent == "nac", "seed"] += 1
    table.to_csv(tmp_path / LEARNED, index=False)
    failed = report_for(tmp_path, LEARNED).statistical
    assert failed and all(d.where.endswith("seeds") for d in failed)


def test_a_changed_verdict_fails(tmp_path):
    committed_copy(tmp_path, VERDICTS)
    table = pd.read_csv(tmp_path / VERDICTS)
    table.loc[0, "verdict"] = "supported" if table.loc[0, "verdict"] != "supported" else "x"
    table.to_csv(tmp_path / VERDICTS, index=False)
    (drift,) = report_for(tmp_path, VERDICTS).statistical
    assert drift.where.startswith("verdict") and drift.fresh == table.loc[0, "verdict"]


def test_a_physics_value_beyond_round_off_fails_the_exact_tier(tmp_path):
    committed_copy(tmp_path, GRID)
    table = pd.read_csv(tmp_path / GRID)
    table.loc[7, "yaw_deg"] += 1e-6 * max(1.0, abs(table.loc[7, "yaw_deg"]))
    table.to_csv(tmp_path / GRID, index=False)
    report = report_for(tmp_path, GRID)
    (drift,) = report.exact
    assert drift.where == "row 7, yaw_deg" and not report.statistical


def test_a_rerun_with_other_per_seed_noise_passes(tmp_path):
    """Another CPU is close to other per-seed noise: each learner's outcomes redrawn from its
    group's committed outcomes (a bootstrap sample, seeded) differ value by value and pass."""
    committed_copy(tmp_path, LEARNED)
    table = pd.read_csv(tmp_path / LEARNED)
    rng = np.random.default_rng(0)
    outcome = ["episodes_before_learned", "learned", "final_outcome"]
    for _, group in table.groupby(["agent", "criterion", "condition"]):
        drawn = rng.choice(group.index.to_numpy(), size=len(group), replace=True)
        table.loc[group.index, outcome] = table.loc[drawn, outcome].to_numpy()
    table.to_csv(tmp_path / LEARNED, index=False)
    report = report_for(tmp_path, LEARNED)
    assert report.ok, report.drifts
    assert report.differences[LEARNED] > 100


SENSITIVITY = "tables/comparison_sensitivity.csv"


def test_a_reading_may_move_to_inconclusive_but_not_reverse(tmp_path):
    committed_copy(tmp_path, SENSITIVITY)
    table = pd.read_csv(tmp_path / SENSITIVITY)
    opposite = {"supported": "not reproduced", "not reproduced": "supported"}
    decided = table.index[table.verdict.isin(list(opposite))]
    before = table.loc[decided[0], "verdict"]
    table.loc[decided[0], "verdict"] = "inconclusive: no significant difference"
    table.to_csv(tmp_path / SENSITIVITY, index=False)
    report = report_for(tmp_path, SENSITIVITY)
    assert report.ok and len(report.moved) == 1
    assert "moved" in report.summary().split("\n")[1]

    table.loc[decided[0], "verdict"] = opposite[before]
    table.to_csv(tmp_path / SENSITIVITY, index=False)
    (drift,) = report_for(tmp_path, SENSITIVITY).statistical
    assert drift.fresh == opposite[before] and "reverse" in drift.tolerance


CURVES = "data/comparison_not_yet_learned.csv"


def test_kaplan_meier_rows_follow_the_data_but_curves_must_not_vanish(tmp_path):
    committed_copy(tmp_path, CURVES)
    table = pd.read_csv(tmp_path / CURVES)
    extra = pd.concat([table, table.iloc[[3]].assign(episode=table.episode.iloc[3] + 1)])
    extra.to_csv(tmp_path / CURVES, index=False)
    report = report_for(tmp_path, CURVES)
    assert report.ok and report.differences[CURVES] == 1

    first = table.iloc[0]
    curve = (table.agent == first.agent) & (table.condition == first.condition)
    table[~curve].to_csv(tmp_path / CURVES, index=False)
    (drift,) = report_for(tmp_path, CURVES).statistical
    assert drift.where == "key sets"


AGGREGATES = "tables/comparison_aggregates.csv"


def test_an_estimate_moved_by_many_standard_errors_fails(tmp_path):
    committed_copy(tmp_path, AGGREGATES)
    table = pd.read_csv(tmp_path / AGGREGATES)
    row = table.index[(table.high - table.low) > 0][0]
    width = table.loc[row, "high"] - table.loc[row, "low"]
    for shift, fails in ((0.25 * width, False), (5 * width, True)):
        moved = table.copy()
        moved.loc[row, ["estimate", "low", "high"]] += shift
        moved.to_csv(tmp_path / AGGREGATES, index=False)
        report = report_for(tmp_path, AGGREGATES)
        assert (not report.ok) == fails, report.drifts
        assert report.differences[AGGREGATES] == 3


FIT = "data/rbfn_cv_curves.csv"


def test_the_fit_s_round_off_passes_and_a_changed_fit_fails(tmp_path):
    """The RBFN fit's tolerance (1e-7 relative) holds the measured cross-branch round-off
    (1.8e-8) and fails a change the size of a setting's."""
    committed_copy(tmp_path, FIT)
    table = pd.read_csv(tmp_path / FIT)
    for factor, drifts in ((1 + 2e-8, 0), (1 + 1e-5, 1)):
        moved = table.copy()
        moved.loc[4, "cv_rmse"] *= factor
        moved.to_csv(tmp_path / FIT, index=False)
        assert len(report_for(tmp_path, FIT).exact) == drifts


def test_an_estimate_with_a_zero_width_interval_passes_round_off_only(tmp_path):
    committed = committed_copy(tmp_path / "committed", AGGREGATES) / AGGREGATES
    table = pd.read_csv(committed)
    table.loc[0, ["low", "high"]] = table.loc[0, "estimate"]
    for factor, fails in ((1 + 1e-14, False), (1 + 1e-6, True)):
        fresh = table.copy()
        fresh.loc[0, ["estimate", "low", "high"]] *= factor
        conclusions = conclusions_of(AGGREGATES, table, fresh)
        assert bool(decide(conclusions)) == fails
