"""The agent registry: the study's agents, their schemas, and unknown names."""

from __future__ import annotations

import pytest

from pushpath.agents.enac import enac_policy, train_enac
from pushpath.agents.registry import agent_spec, known_agents
from pushpath.agents.reinforce import reinforce_policy, train_reinforce
from pushpath.config import ConfigError, NACConfig, ReinforceConfig, load_config


def test_the_study_agents_are_registered_with_schema_policy_and_trainer():
    assert known_agents()[:2] == ("reinforce", "nac")
    reinforce, nac = agent_spec("reinforce"), agent_spec("nac")
    assert (reinforce.schema, reinforce.policy, reinforce.trainer) == (
        ReinforceConfig,
        reinforce_policy,
        train_reinforce,
    )
    assert (nac.schema, nac.policy, nac.trainer) == (NACConfig, enac_policy, train_enac)
    assert isinstance(load_config(["agent=nac"]).agent, nac.schema)


def test_an_unknown_agent_names_the_known_ones():
    with pytest.raises(ConfigError, match=r"agent 'sarsa' is not registered.*'reinforce', 'nac'"):
        agent_spec("sarsa")


@pytest.mark.parametrize("key", ["state_dim", "action_dim"])
def test_derived_sizes_are_checked_against_the_task_at_load(key):
    with pytest.raises(ConfigError, match=rf"agent.{key}=7, but the 'rbfn' task has {key}="):
        load_config([f"agent.{key}=7"])
    with pytest.raises(ConfigError, match=rf"agent.{key}=7, but the 'lqr' task"):
        load_config(["agent=nac", "task=lqr", f"agent.{key}=7"])
