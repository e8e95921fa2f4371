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


def test_antipodal_contacts_need_the_line_between_them_inside_both_friction_cones():
    from graspkit.sim.placement import _antipodal

    cos_cone = np.cos(np.radians(20.0))
    thumb, out_thumb = np.array([0.0, -0.01, 0.0]), np.array([0.0, -1.0, 0.0])  # outward normals
    finger, out_finger = np.array([0.0, 0.01, 0.0]), np.array([0.0, 1.0, 0.0])
    assert _antipodal(thumb, out_thumb, finger, out_finger, cos_cone)
    # the same faces, the finger 1 cm along the object: the squeeze line tilts 27 deg, out of the cone
    assert not _antipodal(thumb, out_thumb, finger + np.array([0.01, 0.0, 0.0]), out_finger, cos_cone)
    # 5 mm along stays inside a 20 deg cone (14 deg)
    assert _antipodal(thumb, out_thumb, finger + np.array([0.005, 0.0, 0.0]), out_finger, cos_cone)
    assert not _antipodal(thumb, out_thumb, thumb, out_finger, cos_cone)  # one point is no pinch


@pytest.mark.parametrize("offset_m, holds", [(0.0, True), (0.002, True), (0.02, False)])
def test_a_pinch_with_pads_offset_along_the_object_is_predicted_not_to_hold(offset_m, holds):
    from graspkit.sim.objects import make_object
    from graspkit.sim.placement import ClosureSamples, _contacts
    from graspkit.taxonomy import split

    bar = make_object({"a_cm": 8.0, "b_cm": 2.0, "c_cm": 2.0, "mass_g": 50.0, "material": "plastic"})
    alphas = np.linspace(0.0, 1.0, 5)
    y = np.linspace(0.04, 0.011, 5)  # two pads closing on the 2 cm faces from either side
    points = np.stack([np.array([[0.0, -v, 0.0], [offset_m, v, 0.0]]) for v in y])
    samples = ClosureSamples(alphas=alphas, points=points, radii=np.full(2, 0.002), finger=np.array([0, 1]),
                             pad=np.array([True, True]), fingers=("thumb", "index"))
    got = _contacts(split("rp.b"), bar, samples, np.zeros(3), np.eye(3), 1)
    assert got.holds is holds
