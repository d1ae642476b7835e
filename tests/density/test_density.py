"""The density push grid: order, worker independence, resume, and the validating loader."""

from __future__ import annotations

import json

import pytest

from pushpath.config import load_config
from pushpath.density import DatasetError, grid_pushes, load_dataset, run_grid, save_dataset
from pushpath.density.dataset import CSV_NAME, META_NAME, to_csv_text


@pytest.fixture(scope="module")
def cfg():
    return load_config(["profile=smoke"])


@pytest.fixture(scope="module")
def frame(cfg, tmp_path_factory):
    return run_grid(
        cfg, n_workers=1, partial_path=tmp_path_factory.mktemp("p") / "a.jsonl", progress=False
    )


def test_full_grid_is_the_studys_405_pushes_in_its_order():
    pushes = grid_pushes(load_config().grid)
    assert len(pushes) == 405
    first = pushes[:3]
    assert [(p.length_mm, p.theta_deg, p.alpha_deg) for p in first] == [
        (2.0, -60.0, -60.0),
        (2.0, -60.0, -45.0),
        (2.0, -60.0, -30.0),
    ]
    assert (pushes[-1].length_mm, pushes[-1].theta_deg, pushes[-1].alpha_deg) == (10, 60, 60)
    assert len(grid_pushes(load_config(["grid.repeats=3"]).grid)) == 3 * 405


@pytest.mark.slow
def test_rows_in_push_order_with_features(frame, cfg):
    assert len(frame) == len(grid_pushes(cfg.grid)) == 18
    assert list(frame.push_index) == list(range(18))
    assert frame[["roll_deg", "pitch_deg", "yaw_deg", "pk1", "pk2", "pk4"]].notna().all().all()


@pytest.mark.slow
def test_same_table_for_one_and_two_workers_and_across_runs(frame, cfg, tmp_path):
    two = run_grid(cfg, n_workers=2, partial_path=tmp_path / "b.jsonl", progress=False)
    assert to_csv_text(two) == to_csv_text(frame)
    again = run_grid(cfg, n_workers=1, partial_path=tmp_path / "c.jsonl", progress=False)
    assert to_csv_text(again) == to_csv_text(frame)


@pytest.mark.slow
def test_interrupted_run_resumes_without_redoing(frame, cfg, tmp_path):
    partial = tmp_path / "resume.jsonl"
    kept = frame.iloc[:5].to_dict(orient="records")
    kept[2]["yaw_deg"] = 123.0  # a marker: only a kept row, never a recomputed one, carries it
    lines = [json.dumps(row, default=lambda v: v.item()) for row in kept]
    partial.write_text("\n".join(lines) + '\n{"push_index": 5, "yaw')  # torn last line
    resumed = run_grid(cfg, n_workers=1, partial_path=partial, progress=False)
    assert resumed.loc[2, "yaw_deg"] == 123.0
    assert to_csv_text(resumed.drop(index=2)) == to_csv_text(frame.drop(index=2))
    assert not partial.exists()


@pytest.mark.slow
def test_save_then_load_round_trips(frame, cfg, tmp_path):
    meta = save_dataset(frame, tmp_path, cfg)
    loaded, loaded_meta = load_dataset(tmp_path, cfg)
    assert loaded_meta == meta and meta["n_rows"] == 18
    assert to_csv_text(loaded) == to_csv_text(frame)
    assert len(meta["pk_ref"]) == 3


@pytest.mark.slow
def test_truncated_edited_stale_or_missing_data_is_refused(frame, cfg, tmp_path):
    save_dataset(frame, tmp_path, cfg)
    csv = tmp_path / CSV_NAME
    text = csv.read_text()
    csv.write_text(text[: len(text) // 2])
    with pytest.raises(DatasetError, match="truncated or edited.*pushpath reproduce --only 02"):
        load_dataset(tmp_path, cfg)
    csv.write_text(text.replace(",", ";", 1))
    with pytest.raises(DatasetError, match="edited by hand"):
        load_dataset(tmp_path, cfg)
    csv.write_text(text)
    with pytest.raises(DatasetError, match="another scene/sensors/grid config"):
        load_dataset(tmp_path, load_config(["profile=smoke", "scene/object=bottle"]))
    assert load_dataset(tmp_path, load_config(["profile=smoke", "grid.n_workers=1"]))
    (tmp_path / META_NAME).write_text("{not json")
    with pytest.raises(DatasetError, match="not valid JSON"):
        load_dataset(tmp_path, cfg)
    csv.unlink()
    with pytest.raises(DatasetError, match="missing"):
        load_dataset(tmp_path, cfg)
