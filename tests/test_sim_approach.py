"""Approach geometry: support extents and signed distances of the primitives, rotations."""

import numpy as np
import pybullet as p
import pytest

from graspkit.sim.approach import PRESENTATION, extent_along, matrix, object_sdf, quat_from_matrix
from graspkit.sim.objects import make_object
from graspkit.taxonomy import CLASSES


def obj(a, b, c, **kw):
    return make_object({"a_cm": a, "b_cm": b, "c_cm": c, "mass_g": 50.0, **kw})


def test_every_class_has_a_presentation():
    assert set(PRESENTATION) == set(CLASSES)
    for name, pres in PRESENTATION.items():
        assert pres.closes in "abc" and (pres.palm != "") == name.startswith(("wh", "wp", "wc"))


def test_extent_along_matches_the_primitive():
    box = obj(10, 6, 2)
    assert extent_along(box, np.eye(3), np.array([0, 0, -1.0])) == pytest.approx(0.01)
    assert extent_along(box, np.eye(3), np.array([1.0, 1.0, 0])) == pytest.approx((0.05 + 0.03) / np.sqrt(2))
    rod = obj(20, 4, 4, name="bottle")
    standing = matrix(p.getQuaternionFromEuler([0, -np.pi / 2, 0]))  # its a axis up
    assert extent_along(rod, standing, np.array([0, 0, -1.0])) == pytest.approx(0.10)
    assert extent_along(rod, np.eye(3), np.array([0, 0, -1.0])) == pytest.approx(0.02)
    ball = obj(6, 6, 6, shape="radial")
    assert extent_along(ball, np.eye(3), np.array([0.3, -0.2, 0.9])) == pytest.approx(0.03)


def test_sdf_signs():
    box, disk = obj(10, 6, 2), obj(8, 8, 2, name="disk")
    pts = np.array([[0, 0, 0], [0.06, 0, 0], [0, 0, 0.02], [0.049, 0.0, 0.0]])
    d = object_sdf(box, pts)
    assert d[0] == pytest.approx(-0.01) and d[1] == pytest.approx(0.01) and d[2] == pytest.approx(0.01)
    assert d[3] == pytest.approx(-0.001)
    assert object_sdf(disk, np.array([[0.03, 0.03, 0.0]]))[0] == pytest.approx(np.hypot(0.03, 0.03) - 0.04)


@pytest.mark.parametrize("euler", [(0, 0, 0), (0.3, -1.2, 2.5), (np.pi, 0, 0), (0, np.pi, 0), (0, 0, np.pi)])
def test_quaternion_round_trip(euler):
    m = matrix(p.getQuaternionFromEuler(euler))
    assert np.allclose(matrix(quat_from_matrix(m)), m, atol=1e-9)


def test_raising_a_plan_keeps_its_approach_and_its_clear_path_flag():
    from graspkit.sim.approach import WristPlan, raised

    plan = WristPlan(np.zeros(3), np.array([0.0, 0.0, 0.06]), np.array([0.0, 0.0, 0.0, 1.0]),
                     np.array([0.0, 0.0, -1.0]), clear_path=False)
    up = raised(plan, 0.01)
    assert np.allclose(up.grasp_position_m, [0, 0, 0.01]) and np.allclose(up.pregrasp_position_m, [0, 0, 0.07])
    assert up.clear_path is False and np.allclose(up.approach_dir, plan.approach_dir)
