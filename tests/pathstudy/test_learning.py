"""Learners in physics and on the simulator: schedules, consistency both ways, seeds."""

from __future__ import annotations

import numpy as np
import pytest

from pushpath.config import load_config
from pushpath.pathstudy.learning import CMAES, arm_family, learn_in_physics
from pushpath.scene import PushScene

pytestmark = pytest.mark.slow  # each learner trains in physics and on the simulator: ~5 s

NAC_SHORT = ["agent=nac", "agent.max_episodes=50"]


@pytest.fixture(scope="module")
def nac():
    return learn_in_physics(NAC_SHORT, "nac_standard", "visual", 5, reference_episodes=13)


def executed(directions_deg: np.ndarray, step_mm: float) -> float:
    cfg = load_config([])
    desired = np.asarray(cfg.reward.desired_rotation, float)
    with PushScene(cfg.scene, cfg.sensors) as scene:
        pushed = scene.push_path([tuple(d) for d in directions_deg], step_mm)
    return float(pushed.visual_rotvec_deg @ (desired / np.linalg.norm(desired)))


def test_the_arm_chooses_the_agent_and_keeps_the_users_agent_fields():
    cfg = arm_family(NAC_SHORT, "nac_standard", 7).cfg
    assert (cfg.agent.name, cfg.agent.max_episodes, cfg.seed, cfg.n_seeds) == ("nac", 50, 7, 1)
    # an agent.* override of another agent does not reach the arm's agent
    assert arm_family(["agent.max_episodes=50"], "nac_standard", 0).cfg.agent.max_episodes == 1000


def test_a_physics_learner_is_evaluated_on_the_schedule_in_physics(nac):
    assert nac.agent == "nac" and not nac.diverged and nac.lost_episodes == 0
    assert nac.evaluations["episode"].tolist() == [0, 25, 50]
    assert nac.physics_path_in_physics == nac.evaluations["visual_outcome"].iloc[-1]
    assert nac.episodes >= 50 + 3  # training, the evaluations, the final mean path
    assert nac.physics_directions_deg.shape == (12, 2)


def test_each_final_path_reads_the_same_when_executed_again(nac):
    assert executed(nac.physics_directions_deg, nac.step_mm) == pytest.approx(
        nac.physics_path_in_physics, abs=1e-6
    )
    assert executed(nac.simulator_directions_deg, nac.step_mm) == pytest.approx(
        nac.simulator_path_in_physics, abs=1e-6
    )
    # trained apart, the two learners took different paths
    assert not np.allclose(nac.physics_directions_deg, nac.simulator_directions_deg)


def test_the_same_learner_gives_the_same_numbers(nac):
    again = learn_in_physics(NAC_SHORT, "nac_standard", "visual", 5, reference_episodes=13)
    assert again.evaluations.equals(nac.evaluations)
    assert np.array_equal(again.physics_directions_deg, nac.physics_directions_deg)
    assert again.simulator_path_in_physics == nac.simulator_path_in_physics


def test_cmaes_learns_in_physics_too():
    run = learn_in_physics(["blackbox.max_episodes=26"], CMAES, "visual_haptic", 0, 13)
    assert run.agent == CMAES and run.evaluations["episode"].tolist() == [0, 25]
    assert set(run.evaluations["condition"]) == {"visual_haptic"}
    assert np.isfinite([run.physics_path_on_simulator, run.simulator_path_in_physics]).all()
