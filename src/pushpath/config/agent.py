"""The agent contract: :class:`AgentConfig`, the fields every agent's trainer reads, and the
study's two agents' configs (group ``agent``: ``conf/agent/<name>.yaml``).

An agent's config subclasses :class:`AgentConfig` with what its own trainer reads on top;
its schema is registered once, by :func:`register_agent_schema` (which
:func:`pushpath.agents.registry.register` calls for every agent it registers), and reaches
Hydra's ConfigStore as ``agent/<name>_schema`` (the name the YAML's defaults list gives)
from :data:`AGENT_SCHEMAS` at every compose (:func:`pushpath.config.store.register`). The
two built-in schemas are registered here, so ``conf/`` composes without importing the agents.
"""

from __future__ import annotations

from dataclasses import dataclass

from .fields import SchemaTable, param


@dataclass
class AgentConfig:
    """What every agent's trainer reads: the rows the study's parameter tables share."""

    name: str = param("agent: its registry name and conf/agent/<name>.yaml")
    state_dim: int = param("state dimensions n_s (the task's; a config check holds it)", ge=1)
    action_dim: int = param("action dimensions n_u (the task's; a config check holds it)", ge=1)
    learning_rate: float = param("learning rate alpha", gt=0.0)
    gamma: float = param("discount factor gamma", gt=0.0, le=1.0)
    sigma: float = param("fixed policy standard deviation sigma, in action units", gt=0.0)
    horizon: int = param("steps in one episode (H; NAC's table calls it n_step)", ge=1)
    max_episodes: int = param("maximum episode number n_ep", ge=1)
    max_param_norm: float = param(
        "divergence bound: a learner stops with an error when ||theta|| exceeds this", gt=0.0
    )


@dataclass
class ReinforceConfig(AgentConfig):
    """Williams' episodic REINFORCE: the study's parameter table."""

    name: str = param("agent", choices=("reinforce",))
    hidden_units: int = param("hidden layer units n_h of the tanh MLP mean", ge=1)


@dataclass
class NACConfig(AgentConfig):
    """Peters' episodic Natural Actor-Critic: the study's parameter table."""

    name: str = param("agent", choices=("nac",))
    feature_dim: int = param("state feature dimensions n_sf (normalised Gaussian RBFs)", ge=1)
    update: str = param(
        "'standard': theta += alpha g_n; 'scale_free': theta += alpha g_n / ||g_n||; "
        "'literal': (1 - alpha/n) theta + (alpha/n) g_n",
        choices=("standard", "scale_free", "literal"),
    )
    batch_size: int = param("episodes m per eNAC batch (one natural-gradient update each)", ge=1)
    ridge: float = param("ridge lambda added to the mean Fisher <psi psi^T> in the solves", ge=0.0)


AGENT_SCHEMAS = SchemaTable("agent", AgentConfig, {"reinforce": ReinforceConfig, "nac": NACConfig})
"""Agent name -> its config schema (Hydra's ``agent/<name>_schema``)."""

register_agent_schema = AGENT_SCHEMAS.register
"""Make a schema the config schema of an agent (:meth:`SchemaTable.register`)."""
unregister_agent_schema = AGENT_SCHEMAS.unregister
"""Forget an agent's schema (:meth:`SchemaTable.unregister`)."""
