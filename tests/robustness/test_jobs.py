"""The worker jobs: cached only when finished, deterministic in any process."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from joblib import Parallel, delayed

from pushpath.config import ConfigFamily
from pushpath.robustness import jobs
from pushpath.robustness.variants import Variant

TINY = ["profile=smoke", "grid.lengths_mm=[4.0]", "robustness.n_seeds=1"]


def test_cached_computes_once_and_ignores_a_partial_file(tmp_path):
    calls = []

    def compute():
        calls.append(1)
        return {"value": 1}

    assert jobs.cached(tmp_path, "job", {"a": 1}, compute) == {"value": 1}
    assert jobs.cached(tmp_path, "job", {"a": 1}, compute) == {"value": 1}
    assert len(calls) == 1
    jobs.cached(tmp_path, "job", {"a": 2}, compute)  # other inputs: computed
    assert len(calls) == 2
    for path in tmp_path.glob("*.joblib"):  # an interrupted write leaves only a .partial
        path.rename(path.with_suffix(".123.partial"))
    jobs.cached(tmp_path, "job", {"a": 1}, compute)
    assert len(calls) == 3


def test_run_cache_depends_on_the_overrides():
    assert jobs.run_cache(["a=1"]) != jobs.run_cache(["a=2"])
    assert jobs.run_cache(["a=1"]) == jobs.run_cache(["a=1"])


def test_offgrid_pushes_are_seeded_and_inside_the_grid():
    grid = ConfigFamily().cfg.grid
    pushes = np.array(jobs.offgrid_pushes(grid, 200, 12))
    assert np.array_equal(pushes, np.array(jobs.offgrid_pushes(grid, 200, 12)))
    assert not np.array_equal(pushes, np.array(jobs.offgrid_pushes(grid, 200, 13)))
    assert pushes[:, :2].min() >= -60.0 and pushes[:, :2].max() <= 60.0
    assert pushes[:, 2].min() >= 2.0 and pushes[:, 2].max() <= 10.0
    nodes = np.arange(-60.0, 61.0, 15.0)
    assert not np.isin(pushes[:, 0], nodes).any()


@pytest.fixture(scope="module")
def tiny_variant():
    family = ConfigFamily(TINY)
    variant = Variant("fixed_spring", "box", 1000.0, reading=True)
    return variant, variant.overrides(family)


@pytest.mark.slow
def test_a_variant_job_gives_the_same_numbers_in_a_worker_process(tmp_path, tiny_variant):
    variant, overrides = tiny_variant
    here = jobs.measure_variant(tmp_path / "here", variant, overrides, None)
    [there] = Parallel(n_jobs=2)(
        [delayed(jobs.measure_variant)(tmp_path / "there", variant, overrides, None)]
    )
    pd.testing.assert_frame_equal(here.frame, there.frame)
    pd.testing.assert_frame_equal(here.learned, there.learned)
    assert here.optimum_deg == there.optimum_deg
    assert np.array_equal(here.paths.directions_deg, there.paths.directions_deg)
    # the reading: both arms, both conditions, both criteria, one learner each
    assert set(here.learned.arm) == set(ConfigFamily(overrides).cfg.robustness.reading_arms)
    assert len(here.learned) == 2 * 2 * 2
    # a stiffer mount: the grid is pushed with it (the variant's own data set)
    assert len(here.frame) == 9 and here.frame.valid.all()


def test_executed_paths_repeat_exactly(tmp_path, tiny_variant):
    variant, overrides = tiny_variant
    paths = jobs.LearnedPaths(
        seeds=np.array([0, 1]),
        directions_deg=np.array([[[0.0, 0.0]] * 4, [[30.0, -10.0]] * 4]),
        step_mm=1.0,
        predicted_r_stepV_deg=np.zeros(2),
    )
    first = jobs.execute_paths(tmp_path / "a", overrides, {"box": paths}, [0, 0, -1])
    second = jobs.execute_paths(tmp_path / "b", overrides, {"box": paths}, [0, 0, -1])
    pd.testing.assert_frame_equal(first, second)
    assert list(first.seed) == [0, 1] and first.valid.all()
    assert np.allclose(first.r_stepV, -first.yaw_deg)  # V_r' = -z


def test_job_inputs_follow_the_composed_config_not_the_override_strings():
    default = jobs.job_inputs([])
    assert jobs.job_inputs(["robustness.n_seeds=10"]) == default  # the default value
    assert jobs.job_inputs(["robustness.n_seeds=3"]) != default
    assert jobs.job_inputs([], extra=1) != default


def test_transfer_averages_only_the_executions_that_kept_the_grasp():
    from pushpath.steps.robustness import transfer_frames
    from pushpath.steps.robustness.tables import own_and_other

    def executions(values, valid):
        return pd.DataFrame({"source": ["a", "a", "b"], "r_stepV": values, "valid": valid})

    grid = pd.DataFrame(
        {
            "theta_deg": [0.0],
            "alpha_deg": [0.0],
            "length_mm": [10.0],
            "roll_deg": [0.0],
            "pitch_deg": [0.0],
            "yaw_deg": [-1.0],
            "valid": [True],
            "reason": [""],
        }
    )
    objects = {
        name: jobs.VariantResult(Variant("hybrid", name, 300.0), grid, 0.0, optimum_deg=2.0)
        for name in ("a", "b")
    }
    paths_on = {
        "a": executions([1.0, 9.0, 2.0], [True, False, True]),
        "b": executions([3.0, 5.0, 4.0], [True, True, False]),
    }
    best_on = {"a": {"r_stepV": 2.0}, "b": {"r_stepV": 4.0}}
    transfer = transfer_frames(paths_on, best_on, objects, [0.0, 0.0, -1.0], 0.5)
    matrix = transfer.matrix.set_index("learned on")
    assert matrix.loc["a", "a"] == 1.0  # the invalid 9.0 is not averaged
    assert matrix.loc["a", "b"] == 4.0
    assert np.isnan(matrix.loc["b", "b"])  # no valid execution
    valid = transfer.valid.set_index("learned on")
    assert valid.loc["a", "a"] == 1 and valid.loc["b", "b"] == 0
    assert transfer.fraction.set_index("learned on").loc["a", "b"] == 1.0
    assert list(matrix.loc["best straight push (grid node)"]) == [1.0, 1.0]

    # a cell enters the own/other averages only with at least half its executions valid:
    # a on a keeps 1 of 2 (its share 0.5 counts), b on b none
    averaged = transfer.averaged.set_index("learned on")
    assert averaged.to_dict("index") == {
        "a": {"a": True, "b": True},
        "b": {"a": True, "b": False},
    }
    fraction = transfer.fraction.set_index("learned on")
    assert own_and_other(fraction, averaged) == (0.5, 1.0)
    stricter = transfer_frames(paths_on, best_on, objects, [0.0, 0.0, -1.0], 0.75)
    averaged = stricter.averaged.set_index("learned on")
    assert not averaged.loc["a", "a"]  # its 0.5 is still in the matrix, not in the mean
    assert fraction.loc["a", "a"] == 0.5
    own, other = own_and_other(fraction, averaged)
    assert np.isnan(own) and other == 1.0


@pytest.mark.slow
def test_a_users_agent_choice_does_not_turn_the_other_arm_into_its_agent():
    """``pushpath reproduce agent=nac agent.sigma=0.3`` (a README example) once made step 07's
    REINFORCE arm a NAC learner, so no REINFORCE paths were learned and the step crashed."""
    from pushpath.surrogate import fit_surrogate
    from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

    overrides = [*TINY, "agent=nac", "agent.sigma=0.3", "lobe=minor"]
    simulator = fit_surrogate(synthetic_frame(), PK_REF, ConfigFamily(TINY).cfg.rbfn)[0]
    learned, _, paths = jobs.train_reading(
        overrides,
        simulator,
        ("nac_standard", "reinforce_lr_5e-3"),
        n_seeds=1,
        transfer=("reinforce", "visual"),
    )
    assert paths is not None and len(paths.seeds) == 1  # REINFORCE learned its paths
    assert dict(zip(learned.arm, learned.agent, strict=True)) == {
        "nac_standard": "nac",
        "reinforce_lr_5e-3": "reinforce",
    }
