"""The density push data set: one row per push, a metadata sidecar, a validating loader.

``density_push.csv`` holds one row per push (and repeat), in the study's push
order. Columns (units in the names): the push ``theta_deg, alpha_deg,
length_mm, repeat``; the visual feature ``roll_deg, pitch_deg, yaw_deg``
(rotation vector since the push start, from ``visual_source``) and the
ground truth ``true_rotvec_{x,y,z}_deg``; the haptic feature ``pk1, pk2, pk4``
(PDC counts) and pK' ``pk{1,2,4}_initial``; per-finger normal forces
``force_{pusher,s1,s2}_n`` and mount forces; the object's translation
``displacement_{x,y,z}_mm``; ``valid`` and ``reason``.

``density_push.meta.json`` holds the config hash, the pybullet and package
versions, the row count and the sha256 of the CSV's bytes: the loader refuses
a file whose bytes, shape or config do not match.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from .. import __version__
from ..files import write_json_atomic, write_text_atomic
from ..study import HAPTIC

CSV_NAME = "density_push.csv"
META_NAME = "density_push.meta.json"
REGENERATE = "regenerate it with `pushpath reproduce --only 02 --force`"

KEY_COLUMNS = ("theta_deg", "alpha_deg", "length_mm", "repeat")
FEATURE_COLUMNS = ("roll_deg", "pitch_deg", "yaw_deg", *HAPTIC)
REQUIRED_COLUMNS = (
    "push_index",
    *KEY_COLUMNS,
    "visual_source",
    "visual_detected",
    *FEATURE_COLUMNS,
    "true_rotvec_x_deg",
    "true_rotvec_y_deg",
    "true_rotvec_z_deg",
    "pk1_initial",
    "pk2_initial",
    "pk4_initial",
    "force_pusher_n",
    "force_s1_n",
    "force_s2_n",
    "displacement_x_mm",
    "displacement_y_mm",
    "displacement_z_mm",
    "valid",
    "reason",
)
VISUAL_RENAME = {
    "visual_rotvec_x_deg": "roll_deg",
    "visual_rotvec_y_deg": "pitch_deg",
    "visual_rotvec_z_deg": "yaw_deg",
}


class DatasetError(ValueError):
    """The data file is missing, corrupt, hand-edited or made from another config."""


def dataset_config_hash(cfg) -> str:
    """sha256 of what the data depend on: scene, sensors, and the grid without n_workers."""
    grid = OmegaConf.to_container(OmegaConf.structured(cfg.grid))
    grid.pop("n_workers")
    parts = {
        "scene": OmegaConf.to_container(OmegaConf.structured(cfg.scene)),
        "sensors": OmegaConf.to_container(OmegaConf.structured(cfg.sensors)),
        "grid": grid,
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()


def to_csv_text(frame: pd.DataFrame) -> str:
    """The canonical CSV text (floats round-trip exactly)."""
    return frame.to_csv(index=False, float_format=None, lineterminator="\n")


def pk_reference(frame: pd.DataFrame) -> np.ndarray:
    """pK' of the initial grasp ``(3,)`` (pk1, pk2, pk4; PDC), as the data set records it."""
    return np.array([float(frame[f"{name}_initial"].iloc[0]) for name in HAPTIC])


def save_dataset(frame: pd.DataFrame, directory: Path, cfg) -> dict:
    """Write the CSV, then its metadata, each atomically; returns the metadata."""
    import pybullet

    text = to_csv_text(frame)
    meta = {
        "config_hash": dataset_config_hash(cfg),
        "content_sha256": hashlib.sha256(text.encode()).hexdigest(),
        "n_rows": len(frame),
        "n_valid": int(frame["valid"].sum()),
        "columns": list(frame.columns),
        "pk_ref": pk_reference(frame).tolist(),
        "visual_source": cfg.sensors.visual_source,
        "pybullet_api_version": int(pybullet.getAPIVersion()),
        "package_version": __version__,
    }
    write_text_atomic(Path(directory) / CSV_NAME, text)
    write_json_atomic(Path(directory) / META_NAME, meta)
    return meta


def load_dataset(directory: Path, cfg=None) -> tuple[pd.DataFrame, dict]:
    """The data set and its metadata, validated; with ``cfg``, also against that config.

    Raises :class:`DatasetError` naming the problem and the command that fixes it.
    """
    directory = Path(directory)
    csv_path, meta_path = directory / CSV_NAME, directory / META_NAME
    for path in (csv_path, meta_path):
        if not path.is_file():
            raise DatasetError(f"{path} is missing: {REGENERATE}")
    try:
        meta = json.loads(meta_path.read_text())
    except json.JSONDecodeError as error:
        raise DatasetError(f"{meta_path} is not valid JSON ({error}): {REGENERATE}") from None
    data = csv_path.read_bytes()
    if hashlib.sha256(data).hexdigest() != meta.get("content_sha256"):
        raise DatasetError(
            f"{csv_path} does not match the sha256 in {meta_path.name}: it was "
            f"truncated or edited by hand; {REGENERATE}"
        )
    frame = pd.read_csv(csv_path, keep_default_na=False, na_values=["NaN", "nan"])
    missing = [c for c in REQUIRED_COLUMNS if c not in frame.columns]
    if missing or len(frame) != meta["n_rows"]:
        raise DatasetError(f"{csv_path} lacks columns {missing} or rows: {REGENERATE}")
    numeric = frame[[c for c in REQUIRED_COLUMNS if c not in ("visual_source", "reason")]]
    if not all(pd.api.types.is_numeric_dtype(t) for t in numeric.dtypes):
        raise DatasetError(f"{csv_path} has non-numeric values in numeric columns: {REGENERATE}")
    if cfg is not None and meta["config_hash"] != dataset_config_hash(cfg):
        raise DatasetError(
            f"{csv_path} was made from another scene/sensors/grid config than "
            f"the one asked for (stale data): {REGENERATE} under the same overrides"
        )
    return frame, meta


def result_row(push, result) -> dict:
    """One data-set row from a :class:`~.grid.GridPush` and its PushResult."""
    row = {"push_index": push.index, "repeat": push.repeat}
    for key, value in result.as_row().items():
        row[VISUAL_RENAME.get(key, key)] = value
    return row
