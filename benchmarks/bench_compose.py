"""Composing override lists that differ only in values: layered (Hydra composes the group
overrides once, the values are applied to a copy) against Hydra composing each whole list.

The lists are a sensitivity-style sweep: ``agent=nac`` and ``profile=smoke`` with each of
``--values`` learning rates, and ``agent=reinforce`` with as many seeds. Each side starts
with an empty memo and the disk cache off (``PUSHPATH_COMPOSE_CACHE=0``), so the layered
side pays for its two Hydra compositions. ``same_config``: every list's YAML was the same
both ways. Run from the repo root:

    .venv/bin/python benchmarks/bench_compose.py [--values 10] [--rounds 3]

Last line: one JSON object.
"""

from __future__ import annotations

import pushpath  # noqa: F401  (first: its numerical pins act when numpy and torch load)

# isort: split
import argparse
import json
import os
import statistics
import time

from omegaconf import OmegaConf

from pushpath.config import loader

os.environ["PUSHPATH_COMPOSE_CACHE"] = "0"


def override_lists(values: int) -> list[list[str]]:
    rates = [f"agent.learning_rate={0.1 * (i + 1):g}" for i in range(values)]
    seeds = [f"seed={i}" for i in range(values)]
    return [["agent=nac", "profile=smoke", r] for r in rates] + [
        ["agent=reinforce", s] for s in seeds
    ]


def layered(lists: list[list[str]]) -> tuple[float, list[str]]:
    loader._composed.clear()
    start = time.perf_counter()
    texts = [OmegaConf.to_yaml(loader.compose_config(o)) for o in lists]
    return time.perf_counter() - start, texts


def whole(lists: list[list[str]]) -> tuple[float, list[str]]:
    start = time.perf_counter()
    texts = [OmegaConf.to_yaml(loader._compose(o, loader.CONF_DIR)) for o in lists]
    return time.perf_counter() - start, texts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", type=int, default=10, help="values per sweep (two sweeps)")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (median)")
    args = parser.parse_args()
    lists = override_lists(args.values)
    whole(lists[:1])  # Hydra's first composition in a process loads its plugins
    seconds = {"layered_s": [], "whole_s": []}
    same = True
    for _ in range(args.rounds):
        fast, a = layered(lists)
        slow, b = whole(lists)
        seconds["layered_s"].append(fast)
        seconds["whole_s"].append(slow)
        same = same and a == b
    medians = {k: statistics.median(v) for k, v in seconds.items()}
    print(
        json.dumps(
            {
                "lists": len(lists),
                "layered_s": round(medians["layered_s"], 2),
                "whole_s": round(medians["whole_s"], 2),
                "whole_per_list_s": round(medians["whole_s"] / len(lists), 3),
                "layered_per_list_s": round(medians["layered_s"] / len(lists), 3),
                "speedup": round(medians["whole_s"] / medians["layered_s"], 1),
                "same_config": same,
                "rounds": args.rounds,
            }
        )
    )


if __name__ == "__main__":
    main()
