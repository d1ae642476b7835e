"""Per-step manifests: what a step's outputs were made from, and their hashes."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

from ..files import file_sha256

MANIFEST_DIR = "manifests"


@dataclass
class Manifest:
    """``results/manifests/NN.json``: written after the step's outputs are in place."""

    step: str
    notebook: str
    fingerprint: dict
    """Hashes of the notebook, its config sections, the source and its inputs."""
    outputs: dict[str, str]
    """sha256 of every file the step wrote, by path relative to results/."""
    overrides: list[str] = field(default_factory=list)
    profile: str | None = None
    package_version: str = ""
    wall_s: float = 0.0

    def path(self, results_dir: Path) -> Path:
        return Path(results_dir) / MANIFEST_DIR / f"{self.step}.json"

    def to_json(self) -> dict:
        return asdict(self)

    def data_outputs(self) -> dict[str, str]:
        """Outputs that later steps may read (executed notebooks excluded)."""
        return {p: h for p, h in self.outputs.items() if not p.startswith("notebooks/")}

    def outputs_intact(self, results_dir: Path) -> bool:
        """Every recorded output exists with its recorded hash."""
        for relative, digest in self.outputs.items():
            path = Path(results_dir) / relative
            if not path.is_file() or file_sha256(path) != digest:
                return False
        return True


def read_manifest(results_dir: Path, number: str, in_subfolder: bool = True) -> Manifest | None:
    """The manifest of step ``number`` (in ``results_dir/manifests/``, or in ``results_dir``
    itself when not ``in_subfolder``), or None when it has not run (or is unreadable)."""
    folder = Path(results_dir) / MANIFEST_DIR if in_subfolder else Path(results_dir)
    path = folder / f"{number}.json"
    try:
        return Manifest(**json.loads(path.read_text()))
    except (FileNotFoundError, json.JSONDecodeError, TypeError):
        return None
