"""The kernel manager papermill starts notebooks with: CurveZMQ transport encryption.

ipykernel warns at every start when its TCP transport is not encrypted; the ``pushpath``
kernel spec declares ``supported_encryption: curve``, so ``auto`` provisions keys for it
(and falls back to plain TCP for a kernel that declares none).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
from pathlib import Path

from jupyter_client.manager import AsyncKernelManager
from traitlets import default


class EncryptedKernelManager(AsyncKernelManager):
    """``AsyncKernelManager`` with ``transport_encryption = "auto"``."""

    @default("transport_encryption")
    def _encrypt_when_supported(self) -> str:
        return "auto"


RUNNING: set[EncryptedKernelManager] = set()
"""The step kernels running now (:func:`with_environment`'s managers), for
:func:`interrupt_kernels`."""


def with_environment(env: dict[str, str], niceness: int = 0) -> type[EncryptedKernelManager]:
    """:class:`EncryptedKernelManager` whose kernels start with ``env`` over this process's
    environment: one step's settings reach its own kernel, not through ``os.environ``, which
    steps running at once share. Its kernels are in :data:`RUNNING` while they run.

    ``niceness > 0``: the kernel starts under ``nice`` (the worker processes it starts
    inherit it), so that steps running at the same time share the cores unequally; where
    there is no ``nice`` command it starts at the usual priority."""
    nice = shutil.which("nice") if niceness > 0 else None

    class StepKernelManager(EncryptedKernelManager):
        async def _async_pre_start_kernel(self, **kw):
            kw["env"] = {**(kw.get("env") or os.environ), **env}
            return await super()._async_pre_start_kernel(**kw)

        def format_kernel_cmd(self, extra_arguments=None) -> list[str]:
            command = super().format_kernel_cmd(extra_arguments)
            return [nice, "-n", str(niceness), *command] if nice else command

        async def _async_post_start_kernel(self, **kw) -> None:
            await super()._async_post_start_kernel(**kw)
            RUNNING.add(self)

        async def _async_shutdown_kernel(self, *args, **kw) -> None:
            RUNNING.discard(self)
            await super()._async_shutdown_kernel(*args, **kw)

    return StepKernelManager


def interrupt_kernels(signum: int = signal.SIGINT) -> int:
    """Send ``signum`` to every running step kernel's process group (the kernel and its
    worker processes; Jupyter starts each kernel in a session of its own, so a Ctrl-C at the
    terminal reaches only the pipeline). Returns how many were signalled."""
    signalled = 0
    for manager in list(RUNNING):
        pgid = getattr(manager.provisioner, "pgid", None)
        if pgid:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(pgid, signum)
                signalled += 1
    return signalled


PINNED_LAUNCHER = "pushpath.kernel"
"""The module the ``pushpath`` kernel starts: ipykernel under :mod:`pushpath.numerics`' pins."""


def pin_kernel_spec(name: str = "pushpath") -> Path:
    """Make the installed kernel spec ``name`` start ipykernel through the pins (its
    ``argv`` runs ``-m pushpath.kernel`` where ipykernel wrote ``-m ipykernel_launcher``)."""
    from jupyter_client.kernelspec import KernelSpecManager

    spec_file = Path(KernelSpecManager().get_kernel_spec(name).resource_dir) / "kernel.json"
    spec = json.loads(spec_file.read_text())
    argv = spec["argv"]
    argv[argv.index("-m") + 1] = PINNED_LAUNCHER  # was ipykernel_launcher
    part = spec_file.with_suffix(".json.part")
    part.write_text(json.dumps(spec, indent=1) + "\n")
    os.replace(part, spec_file)
    return spec_file


def kernel_is_pinned(name: str = "pushpath") -> bool:
    """The installed kernel spec ``name`` starts through :data:`PINNED_LAUNCHER`."""
    from jupyter_client.kernelspec import KernelSpecManager

    return PINNED_LAUNCHER in KernelSpecManager().get_kernel_spec(name).argv


if __name__ == "__main__":  # python -m pushpath.pipeline.kernel: after `ipykernel install`
    print(f"kernel spec started under the numerical pins: {pin_kernel_spec()}")
