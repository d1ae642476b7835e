"""One numerical code path on every x86-64 CPU: the pins every pushpath process runs under.

Learning amplifies round-off: a last-bit difference in the simulator's fit becomes another
learning trajectory a few hundred episodes later. The math libraries pick their kernels by
CPU (and split sums by thread count), so two machines of the same kind give different bits
unless those choices are pinned. ``import pushpath`` applies the pins to ``os.environ``
before torch or numpy load their libraries, so the process and every process it starts
(notebook kernels, worker processes, Hydra jobs) run the same kernels:

| variable | pinned to | what it fixes |
|---|---|---|
| ``MKL_CBWR`` | ``COMPATIBLE`` | MKL's kernel branch (torch's BLAS, LAPACK) |
| ``ATEN_CPU_CAPABILITY`` | ``avx2`` (1) | ATen's vectorised kernels (``exp``, ``tanh``, sums) |
| ``OPENBLAS_CORETYPE`` | ``Haswell`` (2) | numpy's and scipy's OpenBLAS kernels |
| ``NPY_DISABLE_CPU_FEATURES`` | numpy's targets above AVX2 (4) | numpy's loops (``exp``, ``log``) |
| ``OMP_NUM_THREADS`` and (3) | ``1`` | threads split a sum: another order of additions |

(1) ``default`` on a CPU without AVX2 and FMA. (2) Only on a CPU with AVX2 and FMA, and
never over a value the machine sets. (3) ``MKL_NUM_THREADS``, ``OPENBLAS_NUM_THREADS``.
(4) :data:`NUMPY_ABOVE_AVX2`, only on a CPU with AVX-512, added to the names a machine
disables itself, and not where it sets ``NPY_ENABLE_CPU_FEATURES`` (numpy refuses both):
numpy picks its ufunc loops at import, and its AVX-512 ``exp`` and ``log`` differ from its
AVX2 ones in the last bit, which moved scikit-learn's GP, scipy's interpolator and CMA-ES
(numpy) while torch's learners, under the ATen pin, stayed identical. A numpy built with
AVX-512 as its baseline refuses to import under this pin: run it with
``PUSHPATH_NUMERICS=native``.

``PUSHPATH_NUMERICS=native`` turns the pins off (the libraries' own choices, for speed
experiments); results then compare with the record only statistically.

The machine's own ``OPENBLAS_CORETYPE`` (and ``OPENBLAS_L2_SIZE``) are never overridden:
where they are set they guard against wrong results of older OpenBLAS builds on some CPUs.
"""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import MutableMapping
from pathlib import Path

SWITCH = "PUSHPATH_NUMERICS"
"""``native`` turns the pins off; unset or ``pinned``: pinned."""
THREAD_VARIABLES = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")
NUMPY_DISABLE = "NPY_DISABLE_CPU_FEATURES"
NUMPY_ABOVE_AVX2 = "X86_V4 AVX512_ICL AVX512_SPR"
"""numpy's runtime dispatch targets above AVX2 (``X86_V3``), by numpy 2.4's names: its
``__cpu_dispatch__`` less ``X86_V3``. numpy only warns (an ``ImportWarning``, hidden by
default) about a name it does not know and keeps that target's loops, so
``tests/test_numerics.py`` checks the names against numpy's own list and that every kind of
process runs ``X86_V3`` (:func:`in_force`'s ``numpy_dispatch``)."""
MACHINE_OWNED = ("OPENBLAS_CORETYPE",)
"""Variables a machine may set itself: a pin never replaces them."""


def cpu_flags(cpuinfo: Path = Path("/proc/cpuinfo")) -> frozenset[str]:
    """The CPU's feature flags (empty where /proc/cpuinfo is unreadable or has none)."""
    try:
        text = cpuinfo.read_text()
    except OSError:
        return frozenset()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "flags":
            return frozenset(value.split())
    return frozenset()


def pins(flags: frozenset[str] | None = None) -> dict[str, str]:
    """The pinned value of every variable on a CPU with these flags (default: this CPU's)."""
    flags = cpu_flags() if flags is None else flags
    avx2 = {"avx2", "fma"} <= flags
    pinned = {"MKL_CBWR": "COMPATIBLE", "ATEN_CPU_CAPABILITY": "avx2" if avx2 else "default"}
    if avx2:
        pinned["OPENBLAS_CORETYPE"] = "Haswell"
    if avx2 and "avx512f" in flags:
        pinned[NUMPY_DISABLE] = NUMPY_ABOVE_AVX2
    pinned.update(dict.fromkeys(THREAD_VARIABLES, "1"))
    return pinned


def apply_pins(environ: MutableMapping[str, str] = os.environ) -> dict[str, str]:
    """Write the pins into ``environ`` (unless ``PUSHPATH_NUMERICS=native``); the values that
    were set. Warns when torch or numpy was loaded before, since they read some at load."""
    if environ.get(SWITCH, "pinned") == "native":
        return {}
    if environ.get(SWITCH, "pinned") != "pinned":
        raise ValueError(f"{SWITCH}={environ[SWITCH]!r}: use 'pinned' (default) or 'native'")
    applied = {}
    for name, value in pins().items():
        if name in MACHINE_OWNED and name in environ:
            continue  # the machine's guard stays
        if name == NUMPY_DISABLE:
            if "NPY_ENABLE_CPU_FEATURES" in environ:
                continue  # numpy refuses both: the machine's choice stays
            names = environ.get(name, "").split()  # disabling more is harmless: add ours
            value = " ".join([*names, *(n for n in value.split() if n not in names)])
        if environ.get(name) != value:
            environ[name] = applied[name] = value
    if applied and environ is os.environ:
        late = [module for module in ("torch", "numpy") if module in sys.modules]
        if late:
            warnings.warn(
                f"pushpath was imported after {' and '.join(late)}: their kernels may not "
                f"follow the pins {sorted(applied)} in this process (import pushpath first, "
                "or use the 'Python (pushpath)' kernel)",
                RuntimeWarning,
                stacklevel=3,
            )
    return applied


def in_force() -> dict[str, str | None]:
    """What this process runs under: the pinned variables, the switch, (when torch is
    loaded) ATen's capability and torch's thread count, and (when numpy is) the dispatch
    targets numpy's loops use, for manifests and reports."""
    names = (SWITCH, "MKL_CBWR", "ATEN_CPU_CAPABILITY", *MACHINE_OWNED, NUMPY_DISABLE)
    names += THREAD_VARIABLES
    state: dict[str, str | None] = {name: os.environ.get(name) for name in names}
    if "numpy" in sys.modules:
        state["numpy_dispatch"] = _numpy_dispatch()
    torch = sys.modules.get("torch")
    if torch is not None:
        state["torch_cpu_capability"] = torch.backends.cpu.get_cpu_capability()
        state["torch_threads"] = str(torch.get_num_threads())
    return state


def _numpy_dispatch() -> str | None:
    """The dispatch targets numpy's loops use in this process (None for a numpy without
    runtime dispatch information, such as numpy 1.x)."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:
        return None
    return " ".join(t for t in __cpu_dispatch__ if __cpu_features__.get(t))
