"""Rigid-body kinematics of the scene's geometry helpers against known motions."""

from __future__ import annotations

import numpy as np
import pytest

from pushpath.scene.geometry import point_velocity


@pytest.mark.parametrize(
    ("angular", "offset", "expected"),
    [
        ((0.0, 0.0, 2.0), (0.1, 0.0, 0.0), (0.0, 0.2, 0.0)),  # spin about z: x moves along +y
        ((0.0, 0.0, 2.0), (0.0, 0.1, 0.0), (-0.2, 0.0, 0.0)),
        ((3.0, 0.0, 0.0), (0.0, 0.0, 0.5), (0.0, -1.5, 0.0)),  # about x: z moves along -y
        ((1.0, 1.0, 1.0), (2.0, 2.0, 2.0), (0.0, 0.0, 0.0)),  # a point on the axis stays
    ],
)
def test_a_point_of_a_spinning_body_moves_as_w_cross_r(angular, offset, expected):
    linear = (0.01, -0.02, 0.03)
    velocity = point_velocity(linear, angular, np.array(offset))
    np.testing.assert_allclose(velocity, np.add(linear, expected), rtol=0, atol=1e-15)


def test_it_is_numpys_cross_product():
    rng = np.random.default_rng(0)
    for _ in range(200):
        linear, angular, offset = rng.normal(size=(3, 3)) * 10.0 ** rng.uniform(-4, 2, (3, 1))
        expected = linear + np.cross(angular, offset)
        np.testing.assert_allclose(
            point_velocity(linear, tuple(angular), offset), expected, rtol=1e-15, atol=0
        )
