"""``pushpath figures``: redraw every figure from the data files behind it, without recomputing.

Each step module's ``figures(out)`` draws only from the tables and data its ``run`` wrote,
with the same plotting functions the notebooks use; this calls them on a results folder
(default: the committed ``results/``) and saves the PNGs elsewhere (default:
``runs/figures/figures/``), so a reader can restyle or recolour in seconds. The push
animation is not redrawn: it is rendered from physics.
"""

from __future__ import annotations

import importlib
import time
from pathlib import Path

import matplotlib

from .pipeline.steps import STEPS, Step, step_by_number
from .results import Results


def _draw(step: Step, source: Results) -> dict:
    module = importlib.import_module(f"pushpath.steps.{step.module}")
    return module.figures(source, step.agent) if step.agent else module.figures(source)


def redraw(results_dir: Path, out_dir: Path, only: str | None = None, log=print) -> dict[str, Path]:
    """Redraw the figures of every step (or step ``only``) from ``results_dir``'s files into
    ``out_dir/figures/``; returns the written PNGs by figure name."""
    import matplotlib.pyplot as plt

    matplotlib.use("Agg")
    source, target = (
        Results(Path(results_dir), Path(results_dir)),
        Results(Path(out_dir), Path(results_dir)),
    )
    steps = [step_by_number(only)] if only is not None else [s for s in STEPS if s.module]
    written = {}
    for step in steps:
        if not step.module:
            raise KeyError(f"step {step.number} ({step.name}) draws no figures")
        start = time.perf_counter()
        with matplotlib.rc_context():  # a step's theme (seaborn) does not leak into the next
            matplotlib.rcdefaults()  # each step from matplotlib's defaults, as a fresh kernel
            for name, fig in _draw(step, source).items():
                written[name] = target.figure(fig, name)
                plt.close(fig)
        log(f"{step.name}: redrawn in {time.perf_counter() - start:.1f} s")
    return written
