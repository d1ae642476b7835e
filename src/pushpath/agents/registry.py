"""The agent registry: one place maps an agent's name to its config schema, policy and trainer.

Adding an agent is one module and one YAML file: the module defines the agent's config
dataclass (a :class:`~pushpath.config.AgentConfig` subclass: the shared fields plus what its
trainer reads), its policy and its trainer, and calls :func:`register`;
``conf/agent/<name>.yaml`` starts with ``defaults: [<name>_schema, _self_]``. Everything that
trains "an agent" (the training app, notebooks 04/05, the comparison) looks the agent up
here, so an unknown name is a :class:`~pushpath.config.ConfigError` listing the known ones.

A trainer is ``train(task, cfg, learners, *, policy=None, initial_params=None,
progress=False, eval_every=0) -> TrainingResult``, ``cfg`` its agent's config (as
:func:`~.reinforce.train_reinforce`; ``eval_every`` keeps parameter snapshots for the
task-outcome criterion, :mod:`.evaluation`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..config import AgentConfig, ConfigError, NACConfig, ReinforceConfig
from ..config.agent import register_agent_schema, unregister_agent_schema
from ..tasks import BatchedTask
from .enac import enac_policy, train_enac
from .learners import Learners, TrainingResult
from .policies import GaussianPolicy
from .reinforce import reinforce_policy, train_reinforce


@dataclass(frozen=True)
class AgentSpec:
    """An agent: its name (``agent.name``), config schema, policy and trainer."""

    name: str
    schema: type[AgentConfig]
    """The dataclass ``conf/agent/<name>.yaml`` is checked against (Hydra's ``<name>_schema``)."""
    policy: Callable[[BatchedTask, AgentConfig], GaussianPolicy]
    """``policy(task, agent_cfg)``: the agent's policy on the task."""
    trainer: Callable[..., TrainingResult]
    """``trainer(task, agent_cfg, learners, *, policy, initial_params, progress)``."""
    label: str = ""
    """How figures and tables name it (default: the name)."""

    def train(
        self,
        task: BatchedTask,
        cfg: AgentConfig,
        learners: Learners,
        progress: bool = False,
        **kwargs,
    ) -> TrainingResult:
        """Train ``learners`` on ``task`` with this agent's policy and trainer."""
        policy = kwargs.pop("policy", None) or self.policy(task, cfg)
        return self.trainer(task, cfg, learners, policy=policy, progress=progress, **kwargs)


_AGENTS: dict[str, AgentSpec] = {}


def register(spec: AgentSpec) -> AgentSpec:
    """Add ``spec`` to the registry and its schema to the config's agent schemas
    (:func:`~pushpath.config.agent.register_agent_schema`: Hydra's ``agent/<name>_schema``)."""
    register_agent_schema(spec.name, spec.schema)
    _AGENTS[spec.name] = spec
    return spec


def unregister(name: str) -> None:
    """Remove an agent and its schema (tests register toy agents and remove them again)."""
    _AGENTS.pop(name, None)
    unregister_agent_schema(name)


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
