"""Batched episodic push tasks: the protocol the learners train on, and the study's return."""

from .protocol import BatchedTask
from .returns import return_weights, study_return

__all__ = ["BatchedTask", "return_weights", "study_return"]
