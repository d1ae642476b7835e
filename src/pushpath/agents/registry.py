"""The agent registry: one place maps an agent's name to its config schema, policy and trainer.

Adding an agent is one module and one YAML file: the module defines the agent's
config dataclass (``name`` plus what its trainer reads), its policy and its
trainer, and calls :func:`register`; ``conf/agent/<name>.yaml`` starts with
``defaults: [<name>_schema, _self_]``. Everything that trains "an agent" (the
training app, notebooks 04/05, the comparison) looks the agent up here, so an
unknown name is a :class:`~pushpath.config.ConfigError` listing the known ones.

A trainer is ``train(task, cfg, learners, *, policy=None, initial_params=None,
progress=False, eval_every=0) -> TrainingResult`` (as :func:`~.reinforce.train_reinforce`;
``eval_every`` keeps parameter snapshots for the task-outcome criterion, :mod:`.evaluation`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from hydra.core.config_store import ConfigStore

from ..config import ConfigError
from ..config.schema import NACConfig, ReinforceConfig
from ..tasks import BatchedTask
from .enac import enac_policy, train_enac
from .learners import Learners, TrainingResult
from .policies import GaussianPolicy
from .reinforce import reinforce_policy, train_reinforce


@dataclass(frozen=True)
class AgentSpec:
    """An agent: its name (``agent.name``), config schema, policy and trainer."""

    name: str
    schema: type
    """The dataclass ``conf/agent/<name>.yaml`` is checked against (Hydra's ``<name>_schema``)."""
    policy: Callable[[BatchedTask, object], GaussianPolicy]
    """``policy(task, agent_cfg)``: the agent's policy on the task."""
    trainer: Callable[..., TrainingResult]
    """``trainer(task, agent_cfg, learners, *, policy, initial_params, progress)``."""
    label: str = ""
    """How figures and tables name it (default: the name)."""

    def train(
        self, task: BatchedTask, cfg, learners: Learners, progress: bool = False, **kwargs
    ) -> TrainingResult:
        """Train ``learners`` on ``task`` with this agent's policy and trainer."""
        policy = kwargs.pop("policy", None) or self.policy(task, cfg)
        return self.trainer(task, cfg, learners, policy=policy, progress=progress, **kwargs)


_AGENTS: dict[str, AgentSpec] = {}


def register(spec: AgentSpec) -> AgentSpec:
    """Add ``spec`` to the registry and its schema to Hydra's ConfigStore (group ``agent``)."""
    _AGENTS[spec.name] = spec
    ConfigStore.instance().store(group="agent", name=f"{spec.name}_schema", node=spec.schema)
    return spec


def unregister(name: str) -> None:
    """Remove an agent (tests register toy agents and remove them again)."""
    _AGENTS.pop(name, None)


def known_agents() -> tuple[str, ...]:
    """The registered agents' names, in registration order."""
    return tuple(_AGENTS)


def agent_spec(name: str) -> AgentSpec:
    """The registered agent ``name``; a :class:`ConfigError` naming the known ones otherwise."""
    try:
        return _AGENTS[name]
    except KeyError:
        known = ", ".join(repr(n) for n in _AGENTS)
        raise ConfigError(
            f"agent {name!r} is not registered: known agents are {known} "
            "(an agent is registered by pushpath.agents.registry.register)"
        ) from None


register(AgentSpec("reinforce", ReinforceConfig, reinforce_policy, train_reinforce, "REINFORCE"))
register(AgentSpec("nac", NACConfig, enac_policy, train_enac, "NAC"))
