"""Presentation and wrist planning: the 24 resting orientations, and the planned grasp of a
flat object puts the thumb and an opposing pad on its sides above the table."""

import numpy as np
import pytest

from graspkit.sim import TrialSpec, run_trial
from graspkit.sim.approach import ORIENTATIONS, matrix


def test_orientations_are_the_24_proper_axis_rotations():
    assert len(ORIENTATIONS) == 24
    mats = {tuple(m.ravel()) for m in ORIENTATIONS}
    assert len(mats) == 24
    for m in ORIENTATIONS:
        assert np.allclose(m @ m.T, np.eye(3)) and np.linalg.det(m) == pytest.approx(1.0)


@pytest.mark.parametrize("cls", ["rp.b", "rc.ab"])
def test_a_flat_object_rests_on_its_largest_face(cls):
    captured = {}

    def observe(event, client, hand, obj):
        if event == "approach":
            import pybullet as p

            captured["orn"] = p.getBasePositionAndOrientation(obj, physicsClientId=client)[1]

    spec = TrialSpec(object_id="card", dims_cm=(8.0, 5.0, 1.2), mass_g=40.0, grasp_class=cls, material="plastic",
                     hand="parallel", seed=0)
    out = run_trial(spec, observer=observe)
    up = matrix(captured["orn"]).T @ np.array([0.0, 0.0, 1.0])
    assert abs(up[2]) > 0.99  # the c axis (1.2 cm) is vertical: it lies flat
    assert out.outcome == "success", (out.detail, out.approach)
