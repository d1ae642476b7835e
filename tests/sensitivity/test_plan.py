"""The sweeps' plan: the step grid and its unit images, the rounds' jobs, a job's overrides."""

from __future__ import annotations

import math

import pytest

from pushpath.config import ConfigError, load_config
from pushpath.sensitivity.plan import (
    LEARNERS,
    UNIT_RATIO,
    Job,
    Settings,
    alpha_factor,
    curves_round,
    haptic_settings,
    haptic_tune_round,
    job_overrides,
    tuned_round,
)


def test_steps_two_apart_are_the_unit_change():
    assert alpha_factor(0.0) == 1.0
    assert alpha_factor(2.0) == pytest.approx(180.0 / math.pi, rel=1e-15)
    assert alpha_factor(-2.0) == pytest.approx(math.pi / 180.0, rel=1e-15)
    default = Settings()
    span = math.log10(alpha_factor(max(default.steps)) / alpha_factor(min(default.steps)))
    assert span >= 4.0  # the floor: at least 4 decades around the table's value
    assert {-2.0, 0.0, 2.0} <= set(default.steps)  # the table's value and both unit images


def test_each_learner_composes_to_its_update_rule():
    rules = {name: load_config(list(overrides)).agent for name, overrides in LEARNERS.items()}
    assert rules["reinforce"].name == "reinforce"
    assert {rules[n].update for n in LEARNERS if n != "reinforce"} == {
        "standard",
        "scale_free",
        "literal",
    }


def test_the_curves_round_is_every_learner_at_every_step_on_tuning_seeds():
    settings = Settings()
    jobs = curves_round(settings)
    assert len(jobs) == len(settings.learners) * len(settings.steps) == len(set(jobs))
    assert {j.seeds for j in jobs} == {"tuning"}
    assert {j.conditions for j in jobs} == {("visual", "visual_haptic")}


def test_the_tuned_round_shares_a_job_only_when_both_conditions_share_the_step():
    best = {("reinforce", "visual"): 1.0, ("reinforce", "visual_haptic"): 1.0}
    best |= {("nac_standard", "visual"): -1.0, ("nac_standard", "visual_haptic"): 0.0}
    jobs = tuned_round(best)
    assert [(j.learner, j.step, j.conditions) for j in jobs] == [
        ("reinforce", 1.0, ("visual", "visual_haptic")),
        ("nac_standard", -1.0, ("visual",)),
        ("nac_standard", 0.0, ("visual_haptic",)),
    ]
    assert {j.seeds for j in jobs} == {"evaluation"}


def test_the_haptic_weights_hold_both_images_of_one_hundredth_and_zero_once():
    settings = Settings()
    pairs = haptic_settings(settings, 0.01)
    weights = sorted({w for w, _ in pairs})
    assert weights[0] == 0.0 and len(weights) >= 5
    assert 0.01 in weights and pytest.approx(0.01 * UNIT_RATIO) in weights
    assert [r for w, r in pairs if w == 0.0] == ["initial"]  # no haptic term: one reference
    jobs = haptic_tune_round(settings, {"reinforce": 1.0, "nac_standard": 2.0}, 0.01)
    assert len(jobs) == len(pairs) * len(settings.haptic_learners) * len(settings.retune_offsets)
    assert {j.step for j in jobs if j.learner == "nac_standard"} == {1.0, 2.0, 3.0}


def test_a_job_sets_alpha_unit_seeds_and_the_haptic_weight_in_either_unit():
    job = Job("haptic_tune", "reinforce", 2.0, "tuning", ("visual_haptic",), 0.01, "optimum")
    overrides = job_overrides(job, Settings())
    cfg = load_config(overrides)
    assert cfg.agent.learning_rate == pytest.approx(0.005 * UNIT_RATIO, rel=1e-15)
    assert (cfg.seed, cfg.reward.name, cfg.reward.visual_unit) == (1000, "visual_haptic", "deg")
    assert cfg.reward.k == [1.0, 0.01]
    in_rad = load_config(job_overrides(job, Settings(visual_unit="rad"))).reward
    assert in_rad.k[1] / (in_rad.k[0] * math.pi / 180.0) == pytest.approx(
        0.01
    )  # w is k_H/k_V in deg
    evaluation = load_config(
        job_overrides(Job("tuned", "nac_literal", 0.0, "evaluation", ("visual",)), Settings())
    )
    assert (evaluation.seed, evaluation.agent.update, evaluation.agent.learning_rate) == (
        0,
        "literal",
        0.5,
    )


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"learner": "ppo"}, "learner='ppo'"),
        ({"seeds": "test"}, "seeds='test'"),
        ({"conditions": ("tactile",)}, "conditions"),
        ({"haptic_reference": "final"}, "haptic_reference"),
        ({"haptic_weight": 0.1}, "visual_haptic condition alone"),
        ({"round": "extra"}, "round='extra'"),
    ],
)
def test_a_bad_job_names_its_field(changes, message):
    values = {"round": "curves", "learner": "reinforce", "step": 0.0, "seeds": "tuning"}
    with pytest.raises(ConfigError, match=message):
        Job.from_dict({**values, **changes})
    with pytest.raises(ConfigError, match="unknown keys"):
        Job.from_dict({**values, "alpha": 1.0})


def test_bad_settings_name_the_fix():
    with pytest.raises(ConfigError, match="learner 'sac'"):
        Settings(learners=["sac"]).check()
    with pytest.raises(ConfigError, match="haptic_learners must be among learners"):
        Settings(learners=["reinforce"]).check()
    with pytest.raises(ConfigError, match="haptic_references"):
        Settings(haptic_references=["desired"]).check()
