"""The numerical pins: their values per CPU, and that every kind of process the pipeline
starts (a worker, a notebook kernel, a subprocess) runs under them."""

from __future__ import annotations

import json
import platform
import subprocess
import sys

import joblib
import pytest

from pushpath import numerics
from pushpath.jobs import run_jobs
from pushpath.numerics import (
    MACHINE_OWNED,
    NUMPY_ABOVE_AVX2,
    THREAD_VARIABLES,
    apply_pins,
    in_force,
    pins,
)

AVX2 = frozenset({"sse4_2", "avx", "avx2", "fma"})
AVX512 = AVX2 | {"avx512f", "avx512dq", "avx512bw", "avx512vl"}


def test_the_pins_follow_the_cpu():
    assert pins(AVX2) == {
        "MKL_CBWR": "COMPATIBLE",
        "ATEN_CPU_CAPABILITY": "avx2",
        "OPENBLAS_CORETYPE": "Haswell",
        **dict.fromkeys(THREAD_VARIABLES, "1"),
    }
    older = pins(frozenset({"sse4_2", "avx"}))  # no AVX2: no kernel it cannot run
    assert older["ATEN_CPU_CAPABILITY"] == "default" and "OPENBLAS_CORETYPE" not in older
    assert pins(AVX512) == pins(AVX2) | {"NPY_DISABLE_CPU_FEATURES": NUMPY_ABOVE_AVX2}


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86-64 targets")
def test_numpy_is_held_to_its_avx2_loops_by_its_own_names():
    """The pin names every numpy dispatch target above AVX2 (numpy only warns about a name it
    does not know, and keeps its loops): a numpy with other names fails here."""
    from numpy._core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__

    assert set(NUMPY_ABOVE_AVX2.split()) == set(__cpu_dispatch__) - {"X86_V3"}
    assert "X86_V3" in __cpu_dispatch__ and "X86_V3" not in __cpu_baseline__


def test_cpu_flags_are_read_from_cpuinfo(tmp_path):
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text("processor\t: 0\nflags\t\t: fpu sse avx2 fma\n\nprocessor\t: 1\n")
    assert numerics.cpu_flags(cpuinfo) == {"fpu", "sse", "avx2", "fma"}
    assert numerics.cpu_flags(tmp_path / "absent") == frozenset()


def test_pins_replace_other_values_but_not_the_machine_s_core_type(monkeypatch):
    monkeypatch.setattr(numerics, "cpu_flags", lambda: AVX2)
    environ = {"OMP_NUM_THREADS": "8", "OPENBLAS_CORETYPE": "Sandybridge"}
    applied = apply_pins(environ)
    assert environ["OMP_NUM_THREADS"] == "1" and environ["MKL_CBWR"] == "COMPATIBLE"
    assert environ["OPENBLAS_CORETYPE"] == "Sandybridge"  # the machine's guard stays
    assert "OPENBLAS_CORETYPE" not in applied and applied["OMP_NUM_THREADS"] == "1"
    assert apply_pins(environ) == {}  # already pinned: nothing to do


def test_numpy_s_pin_adds_to_the_machine_s_names_and_yields_to_an_enable_list(monkeypatch):
    monkeypatch.setattr(numerics, "cpu_flags", lambda: AVX512)
    environ = {"NPY_DISABLE_CPU_FEATURES": "AVX512_SPR X86_V3"}
    apply_pins(environ)
    assert environ["NPY_DISABLE_CPU_FEATURES"] == "AVX512_SPR X86_V3 X86_V4 AVX512_ICL"
    assert apply_pins(environ) == {}  # already pinned: nothing to do
    environ = {"NPY_ENABLE_CPU_FEATURES": "X86_V3"}  # numpy refuses both at once
    apply_pins(environ)
    assert "NPY_DISABLE_CPU_FEATURES" not in environ and environ["MKL_CBWR"] == "COMPATIBLE"


def test_native_turns_the_pins_off_and_a_typo_is_an_error():
    environ = {"PUSHPATH_NUMERICS": "native", "OMP_NUM_THREADS": "8"}
    assert apply_pins(environ) == {} and environ["OMP_NUM_THREADS"] == "8"
    with pytest.raises(ValueError, match="'pinned' \\(default\\) or 'native'"):
        apply_pins({"PUSHPATH_NUMERICS": "nativ"})


def _expected() -> dict[str, str]:
    import torch

    expected = {name: value for name, value in pins().items() if name not in MACHINE_OWNED}
    if pins()["ATEN_CPU_CAPABILITY"] == "avx2":  # numpy's AVX2 loops, on AVX-512 CPUs too
        expected["numpy_dispatch"] = "X86_V3"
    return expected | {
        "torch_cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "torch_threads": "1",
    }


def _pinned_part(state: dict) -> dict:
    return {key: state[key] for key in _expected()}


def test_this_process_runs_pinned():
    import torch  # noqa: F401  (loaded: in_force reports torch's capability and threads)

    assert _pinned_part(in_force()) == _expected()


def _worker_state() -> dict:
    import torch  # noqa: F401  (loaded: in_force reports torch's capability and threads)

    from pushpath.numerics import in_force

    return in_force()


@pytest.mark.slow  # worker processes
@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_a_worker_process_runs_pinned(method):
    (state,) = run_jobs([joblib.delayed(_worker_state)()], 2, method=method)
    assert _pinned_part(state) == _expected()


@pytest.mark.slow  # a subprocess
def test_a_subprocess_importing_numpy_first_runs_pinned():
    """A fresh interpreter that imports pushpath after numpy: the variables it inherits pin
    it all the same (as for a Hydra job or a worker started by a pushpath process)."""
    code = "import numpy, json, torch, pushpath.numerics as n; print(json.dumps(n.in_force()))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert _pinned_part(json.loads(out.stdout)) == _expected()


@pytest.mark.slow  # a Jupyter kernel
def test_the_pushpath_kernel_runs_pinned(monkeypatch):
    """The notebook kernel, started without pushpath's variables (as Jupyter Lab starts it),
    applies the pins before its first cell loads numpy."""
    from jupyter_client.manager import start_new_kernel

    for name in (*pins(), "PUSHPATH_NUMERICS"):
        monkeypatch.delenv(name, raising=False)
    manager, client = start_new_kernel(kernel_name="pushpath")
    try:
        outputs = []
        client.execute_interactive(
            "import numpy, torch, json\nfrom pushpath.numerics import in_force\n"
            "print(json.dumps(in_force()))",
            output_hook=lambda msg: outputs.append(msg["content"].get("text", "")),
            timeout=120,
        )
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=True)
    assert _pinned_part(json.loads("".join(outputs))) == _expected()
