"""Notebook 07: how far the conclusions carry — pusher compliance, the hybrid model, the five
objects, the simulator's fit (issue 12).

:func:`run` measures every scene variant of ``robustness`` (:mod:`pushpath.robustness`) in
worker processes: its density grid, and where asked its RBFN simulator and the tuned
comparison's reading (``robustness.reading_arms``, ``robustness.n_seeds`` learners per arm
and condition, the task-outcome criterion). Then it executes each object's learned paths
on every object (the transfer matrix) and scores the simulators on fresh off-grid physics
pushes. :func:`figures` draws every figure from the files ``run`` wrote.

The step's parts, one module each:

- :mod:`.step`: :func:`run`, the compute-and-write the pipeline calls (named parallel jobs:
  a dict of calls in, a dict of results out);
- :mod:`.tables`: the tables built from the jobs' results, and ``metrics/robustness.json``;
- :mod:`.text`: :func:`answers`, the generated text;
- :mod:`.plots`: :func:`figures`, every figure from the written files.
"""

from .plots import figures
from .step import parallel, run
from .tables import (
    GRID_BEST,
    PHYSICS_BEST,
    REFERENCES,
    SIMULATOR_BEST,
    RobustnessResult,
    Transfer,
    transfer_frames,
)
from .text import answers

__all__ = [
    "GRID_BEST",
    "PHYSICS_BEST",
    "REFERENCES",
    "SIMULATOR_BEST",
    "RobustnessResult",
    "Transfer",
    "answers",
    "figures",
    "parallel",
    "run",
    "transfer_frames",
]
