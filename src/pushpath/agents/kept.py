"""Training kept on disk: the same learners on the same simulator are trained once, whichever
step asks first (steps 04 and 05 train the very learners step 06 compares).

:func:`train_kept` is :func:`~pushpath.agents.curves.train_reporting_divergence` under
:func:`pushpath.cache.cached`, keyed by everything its result depends on: the agent and its
settings, policy and trainer, the learners (seeds, conditions, reward weights), the task's
type and content (:meth:`~pushpath.surrogate.RBFNPushTask.fingerprint`), the keyword
arguments, the package's code and the libraries and pins. The entries live under
``$PUSHPATH_CACHE/training`` (default ``.cache/training``); deleting them costs only the
time to train again. A task with no fingerprint (the GP and thin-plate simulators), a
keyword argument that is not a plain number or string, or an agent registered from outside
the package, is trained afresh every time.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..cache import PACKAGE, cached, libraries_and_pins
from ..config import AgentConfig
from ..config.paths import cache_dir
from ..files import tree_sha256
from ..tasks import BatchedTask
from .curves import train_reporting_divergence
from .learners import Learners, TrainingResult
from .registry import agent_spec


@dataclass
class KeptTraining:
    """:func:`~pushpath.agents.curves.train_reporting_divergence`'s answer and its cost."""

    result: TrainingResult | None
    """The learners that did not diverge (None if all did)."""
    diverged: pd.DataFrame
    seconds: float
    """Wall time of the training, when it ran (not of loading it)."""
    loaded: bool = False
    """Kept by an earlier call with the same inputs (this or another step's)."""


def train_kept(
    task: BatchedTask,
    cfg: AgentConfig,
    learners: Learners,
    keep: bool = True,
    **options: int | float | str,
) -> KeptTraining:
    """Train ``cfg.name``'s learners on ``task`` (``options``: the trainer's keywords, e.g.
    ``eval_every``), or load them where an earlier call had the same inputs (module doc);
    ``keep=False``: train afresh, keep nothing."""
    spec, ran = agent_spec(cfg.name), []

    def train_now() -> KeptTraining:
        ran.append(True)
        start = time.perf_counter()
        result, diverged = train_reporting_divergence(spec.train, task, cfg, learners, **options)
        return KeptTraining(result, diverged, time.perf_counter() - start)

    inputs = training_inputs(task, cfg, learners, options) if keep else None
    if inputs is None:
        return train_now()
    kept = cached(cache_dir() / "training", cfg.name, inputs, train_now)
    return kept if ran else dataclasses.replace(kept, loaded=True)


def training_inputs(
    task: BatchedTask, cfg: AgentConfig, learners: Learners, options: dict
) -> dict | None:
    """What :func:`train_kept`'s result depends on, by value (the cache key); None where
    the task has no fingerprint, an option is not a plain number or string, or the agent's
    policy or trainer is code outside the package (which the key's code hash does not read)."""
    fingerprint = getattr(task, "fingerprint", lambda: None)()
    spec = agent_spec(cfg.name)
    code = [_packaged(spec.policy), _packaged(spec.trainer)]
    plain = all(isinstance(v, int | float | str) for v in options.values())
    if fingerprint is None or None in code or not plain:
        return None
    inputs = {
        "agent": code,
        "task_type": f"{type(task).__module__}.{type(task).__qualname__}",
        "settings": dataclasses.asdict(cfg),
        "learners": {
            "seeds": list(learners.seeds),
            "conditions": list(learners.conditions),
            "reward_weights": learners.reward_weights.tolist(),
            "end_factor": learners.end_factor,
        },
        "task": fingerprint,
        "options": options,
        "code": tree_sha256(PACKAGE),
        "versions": libraries_and_pins(),
    }
    json.dumps(inputs)  # every input by value: a TypeError here, never a key made of a repr
    return inputs


def _packaged(function) -> str | None:
    """``module.qualname`` of a function of the pushpath package; None for one elsewhere."""
    module = sys.modules.get(getattr(function, "__module__", None) or "")
    path = getattr(module, "__file__", None)
    if path is None or PACKAGE not in Path(path).resolve().parents:
        return None
    return f"{function.__module__}.{function.__qualname__}"
