"""Atomic writes: a failed write leaves the old file and no partial file."""

from __future__ import annotations

import hashlib

import pandas as pd
import pytest

from pushpath.files import file_sha256, tree_sha256, write_csv_atomic, write_text_atomic


class Exploding:
    def to_csv(self, **_):
        raise RuntimeError("interrupted mid-write")


def test_failed_write_keeps_old_file(tmp_path):
    target = tmp_path / "table.csv"
    write_csv_atomic(target, pd.DataFrame({"a": [1, 2]}))
    before = target.read_bytes()
    with pytest.raises(RuntimeError):
        write_csv_atomic(target, Exploding())
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]


def test_hashes_follow_content(tmp_path):
    write_text_atomic(tmp_path / "a" / "x.py", "x = 1\n")
    first = tree_sha256(tmp_path)
    assert tree_sha256(tmp_path) == first
    write_text_atomic(tmp_path / "a" / "x.py", "x = 2\n")
    assert tree_sha256(tmp_path) != first
    path = tmp_path / "a" / "x.py"
    assert file_sha256(path) == hashlib.sha256(path.read_bytes()).hexdigest()
