"""Batched episodic push tasks: the protocol the learners train on, and the study's return."""

from .protocol import DTYPE, BatchedTask
from .returns import ReturnTerms, StudyReturn, return_weights

__all__ = ["DTYPE", "BatchedTask", "ReturnTerms", "StudyReturn", "return_weights"]
