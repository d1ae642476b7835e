"""``pushpath check``: exact-tier drifts beyond round-off are named; statistical-tier
conclusions must reproduce while per-seed values may differ."""

from __future__ import annotations

import subprocess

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
    row = table.index[(table.agent == "reinforce") & table.learned][0]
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
    arm = (table.agent == "reinforce") & (table.condition == "visual")
    assert table.loc[arm & (table.criterion == "task_outcome"), "learned"].mean() > 0.5
    table.loc[arm, "learned"] = False
    table.loc[arm, "episodes_before_learned"] = table.loc[arm, "budget"]
    table.loc[arm, "final_outcome"] *= 0.5
    table.to_csv(tmp_path / LEARNED, index=False)
    report = report_for(tmp_path, LEARNED)
    assert not report.ok and not report.exact
    failed = {d.where for d in report.statistical}
    task = "{'agent': 'reinforce', 'criterion': 'task_outcome', 'condition': 'visual'}"
    assert {f"{task} share learned", f"{task} median episodes_before_learned"} <= failed
    assert f"{task} median final_outcome" in failed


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
