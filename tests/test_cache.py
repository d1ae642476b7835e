"""Computations kept on disk: an entry is loaded only under the inputs it was computed from,
the numerical pins included."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import torch

from pushpath.cache import cached, libraries_and_pins


@pytest.mark.parametrize(
    ("variable", "value"),
    [("PUSHPATH_NUMERICS", "native"), ("MKL_CBWR", "AVX2"), ("NPY_DISABLE_CPU_FEATURES", "")],
)
def test_an_entry_computed_under_other_pins_is_not_loaded(tmp_path, monkeypatch, variable, value):
    calls = []

    def compute() -> int:
        calls.append(variable)
        return len(calls)

    def key() -> dict:
        return {"versions": libraries_and_pins()}

    assert cached(tmp_path, "fit", key(), compute) == 1
    assert cached(tmp_path, "fit", key(), compute) == 1  # the same pins: loaded
    monkeypatch.setenv(variable, value)
    assert cached(tmp_path, "fit", key(), compute) == 2  # other kernels: computed again
    assert len(list(tmp_path.glob("fit-*.joblib"))) == 2


def test_the_key_ignores_torch_s_thread_count_and_the_default_spelled_out(monkeypatch):
    key = libraries_and_pins()
    threads = torch.get_num_threads()
    try:
        torch.set_num_threads(threads + 1)  # a job sets one thread after its key is made
        assert libraries_and_pins() == key
    finally:
        torch.set_num_threads(threads)
    monkeypatch.setenv("PUSHPATH_NUMERICS", "pinned")
    assert libraries_and_pins() == key


@pytest.mark.slow  # a subprocess
def test_a_fresh_process_makes_the_same_key():
    code = "import json, pushpath.cache as c; print(json.dumps(c.libraries_and_pins()))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) == libraries_and_pins()


def test_an_unreadable_entry_is_computed_again_and_replaced(tmp_path):
    calls = []

    def compute() -> list[int]:
        calls.append(1)
        return [len(calls)]

    assert cached(tmp_path, "fit", {"x": 1}, compute) == [1]
    (entry,) = tmp_path.glob("fit-*.joblib")
    entry.write_bytes(entry.read_bytes()[:10])  # truncated, as by a full disk
    with pytest.warns(UserWarning, match="unreadable.*computing it again"):
        assert cached(tmp_path, "fit", {"x": 1}, compute) == [2]
    assert cached(tmp_path, "fit", {"x": 1}, compute) == [2]  # the replacement: loaded
    assert list(tmp_path.glob("fit-*")) == [entry]
