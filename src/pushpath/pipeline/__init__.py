"""The notebook pipeline: steps, manifests, the runner and the results check."""

from .check import Drift, check_results
from .runner import PipelineError, reproduce
from .steps import STEPS, Step

__all__ = ["STEPS", "Drift", "PipelineError", "Step", "check_results", "reproduce"]
