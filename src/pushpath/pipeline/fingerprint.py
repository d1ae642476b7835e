"""What a step's outputs depend on, as hashes (its fingerprint), and whether an earlier
run of the step, here or in a reference folder, had the same."""

from __future__ import annotations

import hashlib
from pathlib import Path

from omegaconf import OmegaConf

from ..files import file_sha256, tree_sha256
from ..runs import COMMITTED_RESULTS
from .manifest import Manifest, read_manifest
from .steps import SHARED_SOURCES, Step

SOURCE_DIR = Path(__file__).resolve().parents[1]


class PipelineError(RuntimeError):
    """A step failed or cannot start; the message names the notebook, the cell and the fix."""


def source_hash(step: Step, root: Path = SOURCE_DIR) -> str:
    """sha256 of the ``pushpath`` sources the step depends on (all of them if undeclared)."""
    if step.sources is None:
        return tree_sha256(root)
    digest = hashlib.sha256()
    for name in sorted({*SHARED_SOURCES, *step.sources}):
        path = root / name
        if not path.exists():
            raise PipelineError(f"step {step.number} lists source {name!r}, not in {root}")
        digest.update(name.encode())
        digest.update((tree_sha256(path) if path.is_dir() else file_sha256(path)).encode())
    return digest.hexdigest()


def _config_hash(cfg, key: str) -> str:
    """Hash of ``key`` (top level, or dotted: ``agent.gamma``): a section as is, a scalar
    (``n_seeds``) as ``{key: v}``."""
    from ..config import config_hash

    parent, _, leaf = key.rpartition(".")
    section = OmegaConf.select(cfg, parent) if parent else cfg
    if not OmegaConf.is_config(section) or leaf not in section:
        raise PipelineError(f"a step reads config key {key!r}, which the config does not have")
    value = section[leaf]
    return config_hash(value if OmegaConf.is_config(value) else OmegaConf.create({key: value}))


def config_prints(step: Step, cfg) -> dict[str, str]:
    """The hash of every config key the step reads (:attr:`Step.config_sections`)."""
    return {key: _config_hash(cfg, key) for key in step.config_sections}


def fingerprint(step: Step, cfg, notebooks_dir: Path, results_dir: Path) -> dict:
    """Everything a step's outputs depend on, as hashes.

    ``cfg`` is the config the step's notebook composes (for an agent's step,
    ``variant_overrides(overrides, {"agent": step.agent})``).
    """

    inputs = {}
    for need in step.needs:
        manifest = read_manifest(results_dir, need)
        if manifest is None:
            raise PipelineError(f"step {step.number} needs step {need}, which has not run")
        inputs.update(manifest.data_outputs())
    prints = {
        "notebook": file_sha256(notebooks_dir / step.notebook),
        "config": config_prints(step, cfg),
        "source": source_hash(step),
        "inputs": inputs,
    }
    if step.config_files:
        prints["config_files"] = config_files_hash(step)
    if step.record_inputs:
        prints["record_inputs"] = record_inputs_hash(step)
    return prints


def record_inputs_hash(step: Step, root: Path | None = None) -> dict[str, str]:
    """sha256 of the CSV and PNG files in each of the step's ``record_inputs`` (folders of
    the committed record ``root``, default ``results/``, that other commands write)."""
    root = COMMITTED_RESULTS if root is None else root
    hashes = {}
    for name in step.record_inputs:
        if not (root / name).is_dir():
            raise PipelineError(
                f"step {step.number} shows {root / name}, which is missing: restore the "
                f"committed record (git checkout -- results/{name})"
            )
        parts = (tree_sha256(root / name, pattern) for pattern in ("*.csv", "*.png"))
        hashes[name] = hashlib.sha256("".join(parts).encode()).hexdigest()
    return hashes


def config_files_hash(step: Step, root: Path | None = None) -> dict[str, str]:
    """sha256 of each of the step's ``config_files`` (a folder: every YAML file in it)."""
    from ..config import CONF_DIR

    root = CONF_DIR if root is None else root
    hashes = {}
    for name in step.config_files:
        path = root / name
        if not path.exists():
            raise PipelineError(f"step {step.number} lists config file {name!r}, not in {root}")
        hashes[name] = tree_sha256(path, "*.yaml") if path.is_dir() else file_sha256(path)
    return hashes


def is_current(step: Step, prints: dict, cache_dir: Path, results_dir: Path) -> bool:
    """The step's last run into ``results_dir`` (cached in ``cache_dir``) had these inputs."""
    manifest = read_manifest(cache_dir, step.number, in_subfolder=False)
    return (
        manifest is not None
        and manifest.fingerprint == prints
        and manifest.outputs_intact(results_dir)
    )


def reference_match(step: Step, prints: dict, reference: Path) -> Manifest | None:
    """``reference``'s manifest of the step (the committed record, or an earlier run's
    folder), when it was made from the same inputs and its outputs are intact."""
    manifest = read_manifest(reference, step.number)
    if manifest is not None and manifest.fingerprint == prints:
        if manifest.outputs_intact(reference):
            return manifest
    return None
