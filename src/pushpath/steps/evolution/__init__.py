"""Notebook 01: the study's model evolution, measured and read.

:func:`run` gives every support model of ``evolution.supports`` the same straight pushes
(each model a config variant of the family, ``family.variant(support=...)``), measures the
pusher fingertip's actual travel along each of them against the commanded ``P_l``
(:mod:`pushpath.scene.travel`), sweeps the push-and-roll model over alpha, sets the enhanced
hybrid model beside its reference (push by push and one push traced step by step), runs the
hybrid and its reference on every object, measures the AprilTag error, and reads the numbers
into a :class:`Conclusion`: which model the density push experiment should use. The pushes
themselves are :mod:`pushpath.scene.evolution`'s. :func:`figures` draws every figure from the
files ``run`` wrote (tables, data and the two scene images, stored losslessly as PNG under
``data/``).

The step's parts, one module each:

- :mod:`.tables`: the pushes in the scene per config variant and their summaries;
- :mod:`.reading`: the tables read into a :class:`Conclusion` and ``metrics/evolution.json``;
- :mod:`.text`: the generated sentences (the conclusion's, the hybrid's difference line);
- :mod:`.step`: :func:`run`, the compute-and-write the pipeline calls;
- :mod:`.plots`: :func:`figures`, every figure from the written files.
"""

from .plots import _read_png as _read_png  # the tests read the stored scene images
from .plots import figures, tag_figure, travel_figure
from .reading import Conclusion, ModelReading, conclude, evolution_metrics
from .step import EvolutionResult, run, scene_setup
from .tables import (
    SUPPORT_METRICS,
    TRAVEL_KEYS,
    compare_objects,
    compare_supports,
    paired_difference,
    recommend,
    summarize,
    summary_plot_data,
    tag_errors,
    tag_summary,
    trace_models,
    travel_by_support,
)
from .text import conclusion_lines, difference_line

__all__ = [
    "SUPPORT_METRICS",
    "TRAVEL_KEYS",
    "Conclusion",
    "EvolutionResult",
    "ModelReading",
    "compare_objects",
    "compare_supports",
    "conclude",
    "conclusion_lines",
    "difference_line",
    "evolution_metrics",
    "figures",
    "paired_difference",
    "recommend",
    "run",
    "scene_setup",
    "summarize",
    "summary_plot_data",
    "tag_errors",
    "tag_figure",
    "tag_summary",
    "trace_models",
    "travel_by_support",
    "travel_figure",
]
