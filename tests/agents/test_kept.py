"""Training kept on disk (:mod:`pushpath.agents.kept`): a task's fingerprint names its
numbers, and the same learners on the same task are trained once and loaded after."""

from __future__ import annotations

import copy
import dataclasses
import types

import pandas as pd
import pytest
import torch

from pushpath.agents import Learners
from pushpath.agents.curves import train_reporting_divergence
from pushpath.agents.kept import train_kept, training_inputs
from pushpath.agents.registry import agent_spec
from pushpath.config import load_config
from pushpath.surrogate import RBFNPushTask

SMOKE_MINOR = ["profile=smoke", "lobe=minor"]  # the synthetic simulator's lobe


@pytest.fixture
def kept_here(tmp_path, monkeypatch):
    """This test's own cache folder: the entries it finds are the ones it made."""
    monkeypatch.setenv("PUSHPATH_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache" / "training"


def test_a_task_fingerprint_changes_with_every_number_the_task_steps_by(surrogate):
    cfg = load_config(SMOKE_MINOR)
    fingerprint = RBFNPushTask.from_config(surrogate, cfg).fingerprint()
    assert RBFNPushTask.from_config(copy.deepcopy(surrogate), cfg).fingerprint() == fingerprint
    nudged = copy.deepcopy(surrogate)
    with torch.no_grad():  # one weight, one unit in the last place
        weights = nudged.models["pk2"].weights
        weights[0, 0] = torch.nextafter(weights[0, 0], weights[0, 0] + 1.0)
    moved_grasp = copy.deepcopy(surrogate)
    moved_grasp.pk_ref = moved_grasp.pk_ref + 1.0
    others = [RBFNPushTask.from_config(nudged, cfg), RBFNPushTask.from_config(moved_grasp, cfg)]
    others += [
        RBFNPushTask.from_config(surrogate, load_config(overrides))
        for overrides in (
            ["profile=smoke"],  # V_r' of the main lobe
            [*SMOKE_MINOR, "agent.horizon=6"],
            [*SMOKE_MINOR, "rbfn.initial_noise_mm=0.5"],
            [*SMOKE_MINOR, "rbfn.initial_noise_deg=0.5"],
        )
    ]
    assert len({fingerprint, *(task.fingerprint() for task in others)}) == 1 + len(others)


def test_a_simulator_other_than_the_rbfn_has_no_fingerprint(surrogate):
    other = types.SimpleNamespace(
        low=surrogate.low, high=surrogate.high, pk_ref=surrogate.pk_ref, outcomes=None
    )
    assert RBFNPushTask.from_config(other, load_config(SMOKE_MINOR)).fingerprint() is None


def _learners(rewards, seeds=(0, 1)) -> Learners:
    return Learners.grid(list(seeds), rewards)


def test_kept_learners_are_loaded_the_second_time_as_they_were_trained(
    rbfn_task, rewards, kept_here
):
    cfg = load_config(SMOKE_MINOR).agent
    first = train_kept(rbfn_task, cfg, _learners(rewards), eval_every=5)
    again = train_kept(rbfn_task, cfg, _learners(rewards), eval_every=5)
    assert (first.loaded, again.loaded) == (False, True)
    assert len(list(kept_here.glob("reinforce-*.joblib"))) == 1
    assert again.seconds == first.seconds  # the training's time, not the loading's
    fresh, diverged = train_reporting_divergence(
        agent_spec("reinforce").train, rbfn_task, cfg, _learners(rewards), eval_every=5
    )
    pd.testing.assert_frame_equal(again.result.log, fresh.log)
    assert torch.equal(again.result.params, fresh.params)
    assert len(again.diverged) == len(diverged) == 0


def test_other_inputs_are_another_entry(rbfn_task, surrogate, rewards, kept_here):
    cfg = load_config(SMOKE_MINOR).agent
    main_lobe = RBFNPushTask.from_config(surrogate, load_config(["profile=smoke"]))
    other_sigma = load_config([*SMOKE_MINOR, "agent.sigma=0.3"]).agent
    learners = _learners(rewards)
    k = learners.reward_weights  # changed alone below, as is the end factor
    runs = [
        train_kept(rbfn_task, cfg, learners, eval_every=5),
        train_kept(rbfn_task, cfg, learners, eval_every=10),
        train_kept(rbfn_task, cfg, _learners(rewards, seeds=(0, 2)), eval_every=5),
        train_kept(rbfn_task, cfg, _learners(rewards[:1]), eval_every=5),
        train_kept(rbfn_task, other_sigma, learners, eval_every=5),
        train_kept(main_lobe, cfg, learners, eval_every=5),
        train_kept(
            rbfn_task, cfg, dataclasses.replace(learners, reward_weights=2 * k), eval_every=5
        ),
        train_kept(rbfn_task, cfg, dataclasses.replace(learners, end_factor=0.5), eval_every=5),
    ]
    assert not any(run.loaded for run in runs)
    assert len(list(kept_here.glob("reinforce-*.joblib"))) == len(runs)


def test_what_it_cannot_name_by_value_is_trained_afresh(rbfn_task, rewards, kept_here):
    cfg = load_config(SMOKE_MINOR).agent
    learners = _learners(rewards)
    initial = torch.zeros(len(learners), 1)
    assert training_inputs(rbfn_task, cfg, learners, {"initial_params": initial}) is None
    no_fingerprint = types.SimpleNamespace(fingerprint=lambda: None)
    assert training_inputs(no_fingerprint, cfg, learners, {"eval_every": 5}) is None
    assert training_inputs(rbfn_task, cfg, learners, {"eval_every": 5}) is not None


def test_keep_false_trains_afresh_and_keeps_nothing(rbfn_task, rewards, kept_here):
    cfg = load_config(SMOKE_MINOR).agent
    runs = [train_kept(rbfn_task, cfg, _learners(rewards), False, eval_every=5) for _ in "ab"]
    assert not any(run.loaded for run in runs) and not kept_here.exists()
    pd.testing.assert_frame_equal(runs[0].result.log, runs[1].result.log)


def test_an_agent_registered_from_outside_the_package_is_trained_afresh(
    rbfn_task, rewards, monkeypatch
):
    """The key's code hash reads only the package: a trainer elsewhere could change unseen."""
    from pushpath.agents import kept
    from pushpath.agents.registry import AgentSpec

    spec = agent_spec("reinforce")

    def outside_trainer(*args, **kwargs):  # this test module is outside the package
        return spec.trainer(*args, **kwargs)

    cfg, learners = load_config(SMOKE_MINOR).agent, _learners(rewards)
    assert training_inputs(rbfn_task, cfg, learners, {"eval_every": 5}) is not None
    outside = AgentSpec("reinforce", type(cfg), spec.policy, outside_trainer)
    monkeypatch.setattr(kept, "agent_spec", lambda name: outside)  # not in the config store
    assert training_inputs(rbfn_task, cfg, learners, {"eval_every": 5}) is None
