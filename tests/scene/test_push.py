"""Push execution: zero pushes, monotone response, sensible yaw, flags and bad input."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pushpath.config import ConfigError, load_config
from pushpath.scene import PushScene, direction, push_params


def test_direction_convention():
    assert np.allclose(direction(0, 0), [1, 0, 0])
    assert np.allclose(direction(90, 0), [0, 1, 0])
    assert np.allclose(direction(0, 90), [0, 0, -1])  # alpha > 0 pushes down into the palm
    for theta, alpha, length in ((30, -15, 4), (-60, 60, 10), (0, 0, 2)):
        back = push_params(direction(theta, alpha) * length)
        assert np.allclose(back, (theta, alpha, length))


def test_zero_length_push_changes_nothing(make_scene):
    scene = make_scene()
    r = scene.push(30.0, 15.0, 0.0)
    assert r.valid
    assert r.rotation_deg < 0.05
    assert float(np.linalg.norm(r.displacement_mm)) < 0.05
    assert np.allclose(r.haptic_pdc, r.haptic_pdc_initial, atol=5.0)


@pytest.mark.parametrize("theta,alpha", [(30, 0), (60, 0), (0, -30), (0, 0)])
def test_pushing_further_rotates_more(make_scene, theta, alpha):
    scene = make_scene()
    angles = []
    for length in (0.0, 2.0, 4.0, 6.0, 8.0, 10.0):
        r = scene.push(theta, alpha, length)
        if not r.valid:
            break
        angles.append(r.rotation_deg)
    assert len(angles) >= 4
    assert all(b > a for a, b in zip(angles, angles[1:], strict=False)), angles


def test_yaw_spans_degrees_and_changes_sign_with_theta(make_scene):
    scene = make_scene()
    yaws = {theta: scene.push(theta, 0.0, 10.0).yaw_deg for theta in (-60, -30, 0, 30, 60)}
    assert max(yaws.values()) - min(yaws.values()) > 4.0, yaws
    assert yaws[-60] > 0 > yaws[30], yaws  # the lever arm of the sideways push sets the sign
    # two stiff supports: mirror-symmetric in theta
    sym = make_scene("scene/support=two_fixed")
    left, right = sym.push(-30, 0, 10).yaw_deg, sym.push(30, 0, 10).yaw_deg
    assert left > 1.0 and right < -1.0 and left == pytest.approx(-right, rel=0.2, abs=0.2)


def test_push_and_roll_alpha_trades_down_against_forward(make_scene):
    """Fixed support opposite the pusher: pushing up rolls the object (pitch), down sinks it."""
    scene = make_scene("scene/support=fixed")
    up, flat, down = (scene.push(0.0, a, 10.0) for a in (-60.0, 0.0, 60.0))
    assert up.true_rotvec_deg[1] > 3.0  # the -x end lifts: positive pitch
    assert abs(flat.true_rotvec_deg[1]) < 0.5
    assert down.palm_sink_mm > flat.palm_sink_mm  # pressed into the elastic palm


def test_push_path_matches_straight_push_and_records_segments(make_scene):
    scene = make_scene()
    straight = scene.push(30.0, 0.0, 6.0)
    path = scene.push_path([(30.0, 0.0)] * 3, step_mm=2.0)
    assert path.segment_rotvec_deg.shape == (3, 3)
    assert path.length_mm == pytest.approx(6.0)
    assert path.true_rotvec_deg == pytest.approx(straight.true_rotvec_deg, abs=1e-6)
    bent = scene.push_path([(0.0, 0.0), (45.0, 0.0), (-45.0, 15.0)], step_mm=3.0)
    assert bent.valid and bent.path_deg[1] == (45.0, 0.0)


def test_broken_grasp_is_flagged_not_raised(make_scene):
    scene = make_scene("scene/object=bottle")
    r = scene.push(0.0, 0.0, 20.0)
    assert not r.valid
    assert "lost_contact" in r.reason or "displacement" in r.reason
    tight = make_scene("scene.physics.max_displacement_mm=0.5")
    r = tight.push(0.0, 0.0, 10.0)
    assert not r.valid and "displacement" in r.reason


@pytest.mark.parametrize(
    "theta,alpha,length,match",
    [
        (61.0, 0.0, 5.0, r"theta_deg=61.0 is outside the configured range \[-60.0, 60.0\]"),
        (0.0, -75.0, 5.0, r"alpha_deg=-75.0 is outside the configured range \[-60.0, 60.0\]"),
        (0.0, 0.0, -1.0, r"length_mm=-1.0 is outside the allowed range \[0, 20.0\]"),
        (0.0, 0.0, float("nan"), r"length_mm=nan must be a finite number"),
    ],
)
def test_bad_push_input_names_the_allowed_range(make_scene, theta, alpha, length, match):
    with pytest.raises(ValueError, match=match):
        make_scene().push(theta, alpha, length)


def test_bad_path_input(make_scene):
    scene = make_scene()
    with pytest.raises(ValueError, match="at least one direction"):
        scene.push_path([], 2.0)
    with pytest.raises(ValueError, match="exceeds physics.max_length_mm"):
        scene.push_path([(0.0, 0.0)] * 11, 2.0)


@pytest.mark.parametrize(
    "override,allowed",
    [
        ("scene/object=cube", "box"),
        ("scene/support=magnet", "fixed_spring"),
        ("sensors.visual_source=lidar", "apriltag"),
    ],
)
def test_unknown_names_in_config_list_the_allowed_values(override, allowed):
    with pytest.raises(ConfigError, match=allowed):
        load_config([override])


def test_unknown_names_in_dataclasses_list_the_allowed_values():
    cfg = load_config([])
    bad = dataclasses.replace(cfg.scene, object=dataclasses.replace(cfg.scene.object, name="cube"))
    with pytest.raises(ValueError, match="allowed box, bottle, remote, coffee_pack, foam"):
        PushScene(bad, cfg.sensors)
    bad = dataclasses.replace(
        cfg.scene, support=dataclasses.replace(cfg.scene.support, name="magnet")
    )
    with pytest.raises(ValueError, match="allowed fixed, fixed_spring, two_fixed, hybrid"):
        PushScene(bad, cfg.sensors)


@pytest.mark.parametrize(
    "override,match",
    [
        ("scene.physics.timestep_s=0.02", "timestep_s"),
        ("scene.support.s1_stiffness_n_per_m=20000", "dt\\*sqrt"),
        ("scene.object.grasp_height_mm=40", "grasp_height_mm"),
        ("scene.support.s2_face=-x", "pusher sits on the -x face"),
        ("scene.physics.theta_range_deg=[10,-10]", "min must not exceed max"),
    ],
)
def test_bad_scene_values_fail_at_load(override, match):
    with pytest.raises(ConfigError, match=match):
        load_config([override])


def test_haptics_follow_forces(make_scene):
    scene = make_scene()
    r = scene.push(0.0, 0.0, 8.0)
    cfg = scene.sensors
    expected = cfg.haptic_baseline_counts + cfg.haptic_gain_counts_per_n * r.object_force_n
    assert r.haptic_pdc == pytest.approx(expected, abs=1e-6)  # no other contacts, no noise
    assert r.haptic_pdc[0] > r.haptic_pdc_initial[0]  # the pusher presses harder
    noisy = make_scene("sensors.haptic_noise_counts=5.0")
    a, b = noisy.push(0.0, 0.0, 8.0), noisy.push(0.0, 0.0, 8.0)
    assert np.array_equal(a.haptic_pdc, b.haptic_pdc)  # seeded: the same push, the same noise
    assert not np.allclose(a.haptic_pdc, r.haptic_pdc)
