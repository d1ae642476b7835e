"""The kernel manager papermill starts notebooks with: CurveZMQ transport encryption.

ipykernel warns at every start when its TCP transport is not encrypted; the ``pushpath``
kernel spec declares ``supported_encryption: curve``, so ``auto`` provisions keys for it
(and falls back to plain TCP for a kernel that declares none).
"""

from __future__ import annotations

from jupyter_client.manager import AsyncKernelManager
from traitlets import default


class EncryptedKernelManager(AsyncKernelManager):
    """``AsyncKernelManager`` with ``transport_encryption = "auto"``."""

    @default("transport_encryption")
    def _encrypt_when_supported(self) -> str:
        return "auto"
