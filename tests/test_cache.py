"""Computations kept on disk: an entry is loaded only under the inputs it was computed from,
the numerical pins included."""

from __future__ import annotations

import pytest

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
