"""``pushpath check``: drifts beyond tolerance are named, round-off is not."""

from __future__ import annotations

import subprocess

import pandas as pd

from pushpath.pipeline.check import check_results, compare_json, compare_tables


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
