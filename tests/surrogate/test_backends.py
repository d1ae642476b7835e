"""The simulator choice: GP and thin-plate backends, the task on each, the config group."""

from __future__ import annotations

import pickle
import warnings

import numpy as np
import pytest
import torch
from scipy.interpolate import RBFInterpolator
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

from pushpath.config import ConfigError, load_config
from pushpath.density import DatasetError, save_dataset
from pushpath.study import HAPTIC
from pushpath.surrogate import (
    RBFNPushTask,
    RegressorSimulator,
    Surrogate,
    fit_simulator,
    fit_surrogate,
    load_simulator,
)
from pushpath.surrogate.backends import gp_mean
from pushpath.surrogate.baselines import normaliser
from pushpath.surrogate.model import APPROXIMATORS, INPUTS, anchor_rows
from pushpath.surrogate.simulator import FusedApproximators
from pushpath.surrogate.synthetic import PK_REF, as_dataset

KINDS = ("gp", "thin_plate")


def config(kind: str, *more: str):
    return load_config(["profile=smoke", f"surrogate={kind}", *more])


@pytest.fixture(scope="module")
def simulators(coarse):
    return {kind: fit_simulator(config(kind), coarse, PK_REF, "synthetic") for kind in KINDS}


def random_states(simulator, n: int = 64) -> torch.Tensor:
    generator = torch.Generator().manual_seed(3)
    unit = torch.rand(n, 3, generator=generator, dtype=torch.float64)
    return torch.as_tensor(simulator.low) + unit * torch.as_tensor(simulator.high - simulator.low)


def training_rows(frame):
    """Inputs (N, 3) and outputs (N, 6) of the valid pushes and the zero-push anchors."""
    rows = np.vstack(
        [
            frame[list(INPUTS) + ["roll_deg", "pitch_deg", "yaw_deg", *HAPTIC]].to_numpy(float),
            anchor_rows(frame, PK_REF)[
                list(INPUTS) + ["roll_deg", "pitch_deg", "yaw_deg", *HAPTIC]
            ].to_numpy(float),
        ]
    )
    return rows[:, :3], rows[:, 3:]


@pytest.mark.parametrize("kind", KINDS)
def test_predictions_are_the_librarys_own(simulators, coarse, kind):
    simulator = simulators[kind]
    assert isinstance(simulator, RegressorSimulator) and simulator.kind == kind
    x, y = training_rows(coarse)
    normalise = normaliser(simulator.low, simulator.high)
    states = random_states(simulator)
    z = normalise(states.numpy())
    outcomes = simulator.outcomes(states)
    assert outcomes.dtype == torch.float64 and outcomes.shape == (64, 6)
    column = 0
    for name, columns in APPROXIMATORS.items():
        width = len(columns)
        targets = y[:, column : column + width]
        if kind == "gp":  # conf/surrogate/gp.yaml's values, which are notebook 03's baseline
            kernel = ConstantKernel(1.0) * RBF([0.5, 0.5, 0.5]) + WhiteKernel(1e-2)
            model = GaussianProcessRegressor(kernel, normalize_y=True, random_state=0)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ConvergenceWarning)
                expected = model.fit(normalise(x), targets).predict(z)
        else:
            smoothing = simulator.card["fitted"][name]["smoothing"]
            model = RBFInterpolator(
                normalise(x), targets, smoothing=smoothing, kernel="thin_plate_spline"
            )
            expected = model(z)
        expected = expected.reshape(len(z), -1)
        assert np.array_equal(simulator.predict(name, states.numpy()), expected), name
        column += width
    # the groups in one pass are these predictions to rounding: tests/surrogate/test_one_pass.py
    assert torch.equal(outcomes, torch.cat([simulator.visual(states), simulator.haptic(states)], 1))


def test_the_gp_mean_is_scikit_learns_predict(simulators, coarse):
    simulator = simulators["gp"]
    x, _ = training_rows(coarse)
    normalise = normaliser(simulator.low, simulator.high)
    for z in (normalise(random_states(simulator).numpy()), normalise(x)):  # off and on data
        for model in simulator.models.values():
            expected = model.predict(z).reshape(len(z), -1)  # (B,) for one output
            assert np.array_equal(gp_mean(model, z), expected)


def test_thin_plate_with_zero_smoothing_interpolates_the_training_rows(coarse):
    simulator = fit_simulator(
        config("thin_plate", "surrogate.smoothings=[0.0]"), coarse, PK_REF, "synthetic"
    )
    assert {s["smoothing"] for s in simulator.card["fitted"].values()} == {0.0}
    x, y = training_rows(coarse)
    predicted = simulator.outcomes(torch.as_tensor(x)).numpy()
    assert np.allclose(predicted, y, rtol=0, atol=1e-8)


@pytest.mark.parametrize("kind", KINDS)
def test_two_fits_predict_identically(simulators, coarse, kind):
    again = fit_simulator(config(kind), coarse, PK_REF, "synthetic")
    states = random_states(again)
    assert torch.equal(again.outcomes(states), simulators[kind].outcomes(states))
    assert again.card == simulators[kind].card


@pytest.mark.parametrize("kind", KINDS)
def test_a_simulator_pickles_for_worker_processes(simulators, kind):
    again = pickle.loads(pickle.dumps(simulators[kind]))
    states = random_states(again)
    assert torch.equal(again.outcomes(states), simulators[kind].outcomes(states))


@pytest.mark.parametrize("kind", KINDS)
def test_the_task_runs_an_episode_rewarded_by_the_backends_outcomes(simulators, kind):
    simulator = simulators[kind]
    task = RBFNPushTask.from_config(simulator, config(kind))
    generator = torch.Generator().manual_seed(0)
    states = task.reset(torch.randn(8, 3, generator=generator, dtype=torch.float64))
    for _ in range(task.horizon):
        actions = 0.5 * torch.randn(8, 2, generator=generator, dtype=torch.float64)
        states, rewards = task.step(states, actions)
        outcomes = simulator.outcomes(states)
        visual = outcomes[:, :3] @ task.desired
        haptic = -(outcomes[:, 3:] - torch.as_tensor(PK_REF)).norm(dim=-1)
        assert torch.equal(rewards, torch.stack([visual, haptic], dim=-1))
    assert (states[:, 2] > 0).all() and torch.isfinite(rewards).all()


def test_the_rbfn_keeps_its_fused_path(coarse):
    cfg = config("rbfn")
    simulator = fit_simulator(cfg, coarse, PK_REF, "synthetic")
    assert isinstance(simulator, Surrogate)
    task = RBFNPushTask.from_config(simulator, cfg)
    assert isinstance(task.approximators, FusedApproximators)
    states = random_states(simulator)
    fused = FusedApproximators(fit_surrogate(coarse, PK_REF, cfg.rbfn, "synthetic")[0])(states)
    assert torch.equal(task.approximators(states), fused)


def test_a_bad_kind_names_the_choices():
    with pytest.raises(ConfigError, match="options for surrogate= are gp, rbfn, thin_plate"):
        load_config(["surrogate=foo"])
    with pytest.raises(ConfigError, match="surrogate.kind='gp' is not allowed"):
        load_config(["surrogate.kind=gp"])


@pytest.fixture
def saved_data(tmp_path, coarse):
    """The coarse frame as a data set of the smoke config."""
    save_dataset(as_dataset(coarse), tmp_path, config("gp"))
    return tmp_path


def test_load_simulator_refits_from_the_validated_data(saved_data, simulators):
    loaded = load_simulator(config("gp"), saved_data / "no_rbfn_here", saved_data)
    states = random_states(loaded)
    assert torch.equal(loaded.outcomes(states), simulators["gp"].outcomes(states))


def test_load_simulator_refuses_stale_data(saved_data):
    with pytest.raises(DatasetError, match="stale data"):
        load_simulator(config("gp", "scene/object=bottle"), saved_data, saved_data)


def test_load_simulator_of_the_rbfn_names_the_missing_fit(tmp_path):
    with pytest.raises(FileNotFoundError, match="pushpath reproduce --only 03"):
        load_simulator(config("rbfn"), tmp_path, tmp_path)
