"""The arms at tuned steps (``conf/arm/reinforce_tuned.yaml``, and the NAC table's step that
tuning kept) are the committed sensitivity run's choices, so a rerun of ``pushpath
sensitivity`` that picks another step makes this fail until the arms follow it."""

from __future__ import annotations

import pandas as pd
import pytest

from pushpath.config import load_config
from pushpath.runs import COMMITTED_RESULTS

BEST = COMMITTED_RESULTS / "sensitivity" / "tables" / "sensitivity_best.csv"


@pytest.mark.parametrize(
    ("arm", "learner"), [("reinforce_tuned", "reinforce"), ("nac_standard", "nac_standard")]
)
def test_an_arm_runs_the_step_the_sensitivity_run_chose(arm, learner):
    best = pd.read_csv(BEST)
    chosen = best[(best["round"] == "curves") & (best.learner == learner)]
    assert set(chosen.condition) == {"visual", "visual_haptic"}
    agent = load_config([f"+arm={arm}"]).agent
    # deg is what the sweep tuned in; the arm is only that step in the default unit
    assert load_config().reward.visual_unit == "deg"
    for rate in chosen.learning_rate:
        assert agent.learning_rate == pytest.approx(rate, rel=1e-12)
