"""The kernel manager papermill starts notebooks with: CurveZMQ transport encryption.

ipykernel warns at every start when its TCP transport is not encrypted; the ``pushpath``
kernel spec declares ``supported_encryption: curve``, so ``auto`` provisions keys for it
(and falls back to plain TCP for a kernel that declares none).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from jupyter_client.manager import AsyncKernelManager
from traitlets import default


class EncryptedKernelManager(AsyncKernelManager):
    """``AsyncKernelManager`` with ``transport_encryption = "auto"``."""

    @default("transport_encryption")
    def _encrypt_when_supported(self) -> str:
        return "auto"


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
