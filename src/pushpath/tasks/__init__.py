"""Batched episodic push tasks: the protocol the learners train on, and the study's return."""

from .protocol import BatchedTask
from .returns import ReturnTerms, StudyReturn, return_weights

__all__ = ["BatchedTask", "ReturnTerms", "StudyReturn", "return_weights"]
