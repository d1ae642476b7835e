"""The initial grasp: stable, with forces that follow the mount springs."""

from __future__ import annotations

import numpy as np
import pytest

from pushpath.config.scene import OBJECTS, SUPPORT_MODELS
from pushpath.scene import rotvec_deg


@pytest.mark.parametrize("obj", OBJECTS)
def test_initial_grasp_is_stable_for_every_object(make_scene, obj):
    scene = make_scene(f"scene/object={obj}")
    scene.reset()
    scene.step(int(round(2.0 / scene.dt)))  # no push, 2 s
    pos, quat = scene.object_pose()
    moved_mm = float(np.linalg.norm(pos - scene.pos0)) * 1e3
    turned_deg = float(np.linalg.norm(rotvec_deg(scene.quat0, quat)))
    assert moved_mm < 0.5, f"{obj}: object drifted {moved_mm:.3f} mm in 2 s"
    assert turned_deg < 0.5, f"{obj}: object turned {turned_deg:.3f} deg in 2 s"
    assert np.all(scene.contacts().object_force_n[1:] > 0.05), "supports must hold the object"


@pytest.mark.parametrize("support", SUPPORT_MODELS)
def test_contact_forces_follow_the_mount_springs(make_scene, support):
    """At the preload depth the normal force is k * deflection (no motor cap); penetration small."""
    scene = make_scene(f"scene/support={support}")
    scene.reset()
    contacts = scene.contacts()
    for i, name in enumerate(("pusher", "s1", "s2")):
        mount = scene.mounts.get(name)
        if mount is None:
            continue
        spring_n = float(mount.spring_force() @ mount.finger.approach)  # k * deflection
        deflection_mm = float((mount.setpoint - mount.q) @ mount.finger.approach) * 1e3
        assert deflection_mm > 0, f"{name}: set-point not inside the face"
        assert spring_n == pytest.approx(mount.k * deflection_mm * 1e-3)
        contact_n = float(contacts.object_force_n[i])
        assert contact_n == pytest.approx(spring_n, rel=0.05, abs=0.02), (
            f"{support}/{name}: contact {contact_n:.3f} N vs spring {spring_n:.3f} N "
            f"(k={mount.k} N/m, deflection {deflection_mm:.3f} mm)"
        )
    assert float(np.max(contacts.penetration_mm)) < 0.5


def test_spring_support_carries_load_and_forces_scale_with_stiffness(make_scene):
    """Ks comparable to the pusher: the spring support's force is Ks * its deflection (N)."""
    soft = make_scene()
    stiff = make_scene("scene.support.spring_stiffness_n_per_m=600")
    f_soft = soft.contacts0.object_force_n[2]
    f_stiff = stiff.contacts0.object_force_n[2]
    assert f_soft > 1.0  # the preload grip is carried by the spring
    assert f_stiff / f_soft == pytest.approx(2.0 * (1 + 300 / 3000) / (1 + 600 / 3000), rel=0.05)


def test_pushing_force_is_not_capped(make_scene):
    """The pusher force keeps growing with the set-point travel (a servo cap would flatten it)."""
    scene = make_scene("scene/support=fixed")
    forces = [scene.push(0.0, 0.0, length).object_force_n[0] for length in (4.0, 8.0, 16.0)]
    assert forces[0] < forces[1] < forces[2]
    assert forces[2] > 4.0
