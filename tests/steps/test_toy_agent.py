"""Adding an agent touches no file outside this test: a registry entry and a ConfigStore
entry make a toy agent that trains in the app, the learning step and the comparison."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import pytest
from hydra.core.config_store import ConfigStore

from pushpath.agents import app
from pushpath.agents.policies import LinearGaussianPolicy
from pushpath.agents.registry import AgentSpec, agent_spec, known_agents, register, unregister
from pushpath.agents.reinforce import train_reinforce
from pushpath.config import AgentConfig, ConfigError, ConfigFamily, param
from pushpath.metrics.stats import Claim, comparison_table
from pushpath.steps import comparison, learning
from pushpath.tasks.lqr import LinearQuadraticTask

from .conftest import SMOKE


@dataclass
class ToyConfig(AgentConfig):
    """REINFORCE on a linear policy of the raw state, under its own name."""

    name: str = param("agent", default="toy", choices=("toy",))
    state_dim: int = param("state dimensions", default=3)
    action_dim: int = param("action dimensions", default=2)
    learning_rate: float = param("learning rate", default=1e-4, gt=0.0)
    gamma: float = param("discount", default=0.8)
    sigma: float = param("policy std", default=0.3, gt=0.0)
    horizon: int = param("steps", default=12)
    max_episodes: int = param("episodes", default=40, ge=1)
    max_param_norm: float = param("divergence bound", default=1e3)


def toy_policy(task, cfg):
    return LinearGaussianPolicy(task.state_dim, task.action_dim, cfg.sigma)


def train_toy(task, cfg, learners, **kwargs):
    result = train_reinforce(task, cfg, learners, **kwargs)
    return dataclasses.replace(result, agent="toy", log=result.log.assign(agent="toy"))


@pytest.fixture
def toy():
    spec = register(AgentSpec("toy", ToyConfig, toy_policy, train_toy, "Toy"))
    ConfigStore.instance().store(group="agent", name="toy", node=ToyConfig())  # agent=toy
    yield spec
    unregister("toy")
    ConfigStore.instance().repo["agent"].pop("toy.yaml")


def test_the_toy_agent_is_registered_and_composes(toy):
    assert agent_spec("toy") is toy and known_agents()[-1] == "toy"
    cfg = ConfigFamily(SMOKE).variant(agent="toy")
    assert isinstance(cfg.agent, ToyConfig) and cfg.agent.max_episodes == 20  # the profile's


def test_the_app_trains_the_toy_agent(toy):
    cfg = ConfigFamily([*SMOKE, "agent=toy", "task=lqr"]).cfg
    result = app.train(cfg, LinearQuadraticTask.default())
    assert result.agent == "toy" and set(result.log.agent) == {"toy"}
    assert isinstance(result.policy, LinearGaussianPolicy)
    assert len(result.log) == cfg.n_seeds * cfg.agent.max_episodes


@pytest.mark.slow
def test_the_comparison_trains_and_tests_the_toy_agent(toy, surrogate):
    family = ConfigFamily([*SMOKE, "lobe=minor"])  # the synthetic simulator's lobe
    measured = comparison.train_all(family, surrogate, agents=("nac", "toy"), n_jobs=1)
    assert {"nac", "toy"} <= set(measured.log.agent)
    assert {"nac", "toy"} <= set(measured.references.agent)
    assert {"nac", "toy"} <= set(measured.evaluations.agent)
    claim = Claim("NAC faster than the toy", "agent", "nac", "toy", "condition")
    tests = comparison_table(measured.learned, claims=[claim])
    assert list(tests.stratum) == ["condition=visual", "condition=visual_haptic"] * 2
    assert set(tests.criterion) == {"task_outcome", "return"}
    assert comparison.label("toy", "visual") == "Toy visual"


@pytest.mark.slow
def test_the_learning_step_runs_the_toy_agent(toy, results):
    step = learning.run(ConfigFamily(SMOKE), results, "toy")
    assert step.sweeps == {}  # no extra runs were defined for it
    assert (results.root / "tables" / "toy_final.csv").is_file()
    assert set(learning.figures(results, "toy")) == {"toy_learning_curves", "toy_paths"}


def test_an_unregistered_agent_is_a_config_error_naming_the_known_ones():
    with pytest.raises(ConfigError, match=r"agent 'toy' is not registered: known agents are "):
        agent_spec("toy")
