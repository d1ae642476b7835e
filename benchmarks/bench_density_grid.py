"""Wall time of the full density push grid (405 pushes) with 1 and 2 worker processes.

Ground-truth vision, then the AprilTag pipeline with 2 workers. Each run starts
from an empty partial file, so nothing is resumed. Last line: one JSON object.
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from pushpath.config import load_config
from pushpath.density import run_grid
from pushpath.density.dataset import to_csv_text


def timed_grid(cfg, n_workers: int, folder: Path) -> tuple[float, str]:
    start = time.perf_counter()
    frame = run_grid(
        cfg, n_workers=n_workers, partial_path=folder / f"{n_workers}.jsonl", progress=False
    )
    return time.perf_counter() - start, to_csv_text(frame)


def main() -> None:
    cfg = load_config()
    tag_cfg = load_config(["sensors.visual_source=apriltag"])
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        one, table_one = timed_grid(cfg, 1, folder)
        two, table_two = timed_grid(cfg, 2, folder)
        tag, _ = timed_grid(tag_cfg, 2, folder / "tag")
    print(
        json.dumps(
            {
                "pushes": 405,
                "grid_s_1_worker": round(one, 2),
                "grid_s_2_workers": round(two, 2),
                "ratio": round(one / two, 2),
                "apriltag_grid_s_2_workers": round(tag, 2),
                "same_table_1_vs_2_workers": table_one == table_two,
            }
        )
    )


if __name__ == "__main__":
    main()
