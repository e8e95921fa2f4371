"""graspkit.hand.head_on: the head-on finish of rp closures on objects narrower than a pad."""

import numpy as np
import pytest

from graspkit.hand import HandError, plan_closure
from graspkit.hand.head_on import HEAD_ON_BELOW_MM, contact_distance_mm
from graspkit.hand.kinematics import fk
from graspkit.hand.model import FINGERS, LOWER_RAD, UPPER_RAD
from graspkit.hand.presets import class_preset

ROD = (30.0, 1.25, 1.25)  # a 12.5 mm rod: rp.b closes across b
KNIFE = (19.8, 2.0, 1.4)  # a knife blade on its edge: rp.c closes across c


def test_chosen_for_rp_classes_on_objects_narrower_than_a_pad():
    assert HEAD_ON_BELOW_MM == 15.0
    assert plan_closure("rp.b", ROD, steps=12).approach == "head-on"
    assert plan_closure("rp.c", KNIFE, steps=12).approach == "head-on"
    assert plan_closure("rp.b", (8.0, 4.0, 1.5), steps=12).approach == "shape"  # 40 mm across b
    assert plan_closure("rc.bc", (6.0, 1.0, 1.0), steps=12).approach == "shape"  # not a prismatic pinch
    assert plan_closure("rp.b", ROD, steps=12, head_on=False).approach == "shape"
    assert plan_closure("rp.b", (8.0, 4.0, 1.5), steps=12, head_on=True).approach == "head-on"
    assert plan_closure("rp.b", ROD, steps=4).approach == "shape"  # too few samples: the paper's closure
    with pytest.raises(HandError, match="at least 6 steps"):
        plan_closure("rp.b", ROD, steps=4, head_on=True)
    with pytest.raises(HandError, match="middle phalanges"):  # d_vf is not between fingertips there
        plan_closure("wt.c", (6.0, 4.0, 0.6), steps=12, head_on=True)


@pytest.mark.parametrize("grasp_class, dims", [("rp.b", ROD), ("rp.c", KNIFE)])
def test_closes_monotonically_to_face_on_pads_and_presses_on(grasp_class, dims):
    traj = plan_closure(grasp_class, dims, steps=12)
    preset = class_preset(grasp_class)
    assert traj.angles_rad.shape == (12, 10) and np.allclose(traj.angles_rad[0], preset.topology.start_rad)
    assert np.all((traj.angles_rad >= LOWER_RAD - 1e-9) & (traj.angles_rad <= UPPER_RAD + 1e-9))
    d = traj.d_vf_achieved_mm
    assert np.all(np.diff(d) <= 1.0)  # the pads never back off
    assert traj.d_vf_contact_mm == pytest.approx(contact_distance_mm(traj.d_o_mm))
    assert d[-1] == pytest.approx(traj.d_vf_target_mm, abs=1.0) and traj.d_vf_target_mm == traj.d_vf_contact_mm - 4.0
    assert np.abs(d - traj.d_vf_mm).max() <= 2.0 and traj.ik_residual_mm <= 2.0
    from graspkit.hand.vf import d_vf_mm
    assert traj.press_rad is not None and d_vf_mm(preset, traj.press_rad) < d[-1]
    assert traj.to_dict()["approach"] == "head-on"


def _opposing_approach_cos(traj, grasp_class, last=3):
    """cos of the angle between each opposing tip's motion over the last samples and the
    closing axis (toward the thumb)."""
    opposing = [FINGERS.index(f) for f in class_preset(grasp_class).opposing]
    tips = [fk(q).points_mm[:, 3] for q in traj.angles_rad]
    u = tips[-1][opposing].mean(axis=0) - tips[-1][0]
    u /= np.linalg.norm(u)
    moves = [tips[-1][c] - tips[-1 - last][c] for c in opposing]
    return np.array([-(m @ u) / np.linalg.norm(m) for m in moves])


@pytest.mark.parametrize("grasp_class, dims", [("rp.b", ROD), ("rp.c", KNIFE)])
def test_the_opposing_pads_finish_along_the_closing_axis(grasp_class, dims):
    head_on = _opposing_approach_cos(plan_closure(grasp_class, dims, steps=12), grasp_class)
    paper = _opposing_approach_cos(plan_closure(grasp_class, dims, steps=12, head_on=False), grasp_class)
    assert np.all(head_on >= 0.95)  # measured 0.96-0.99 over the last three samples
    assert np.all(paper < 0.9)  # the curl arcs sweep across the axis (0.76-0.83 on the knife)


def _axis_offsets_mm(grasp_class, dims, head_on=None):
    """Per sample of the closure with the pads within 15 mm of face-on contact: the
    largest distance [mm] of a fingertip from its place on the closing axis of the paper's
    contact pose (the thumb tip on the axis, each opposing tip at its contact offset from the
    opposing centroid)."""
    paper = plan_closure(grasp_class, dims, steps=12, head_on=False)
    hit = np.flatnonzero(paper.d_vf_achieved_mm <= paper.d_vf_contact_mm)
    tips = fk(paper.angles_rad[hit[0] if hit.size else -1]).points_mm[:, 3]
    opposing = [FINGERS.index(f) for f in class_preset(grasp_class).opposing]
    centroid = tips[opposing].mean(axis=0)
    u = (centroid - tips[0]) / np.linalg.norm(centroid - tips[0])
    ref = {0: tips[0], **{c: tips[c] - centroid + tips[0] for c in opposing}}  # points on the thumb's axis line

    def off(p, c):
        v = p - ref[c]
        return float(np.linalg.norm(v - (v @ u) * u))

    traj = plan_closure(grasp_class, dims, steps=12, head_on=head_on)
    near = traj.d_vf_mm <= contact_distance_mm(traj.d_o_mm) + 2 * 15.0 + 1e-6  # the documented 15 mm
    return [max(off(fk(q).points_mm[c, 3], c) for c in ref) for q in traj.angles_rad[near]]


@pytest.mark.parametrize("grasp_class, dims", [("rp.b", ROD), ("rp.c", KNIFE)])
def test_the_pads_close_on_the_closing_axis(grasp_class, dims):
    offsets = np.array(_axis_offsets_mm(grasp_class, dims))
    paper = np.array(_axis_offsets_mm(grasp_class, dims, head_on=False))  # 0 at its own contact sample
    assert len(offsets) >= 4  # the last TRAVEL_MM take several samples
    assert np.all(np.diff(offsets) <= 0.5) and offsets[-1] <= 3.0  # measured: 11 -> 2 mm (rod), 7 -> 0.7 (knife)
    assert offsets[:-1].mean() < 0.6 * paper[:-1].mean()  # the paper's arcs: 44 -> 19 mm (rod), 13 -> 4 (knife)


def _distance_to_path(q, path):
    """Joint-space distance of q from the piecewise-linear path through the samples."""
    best = np.inf
    for a, b in zip(path[:-1], path[1:]):
        d = b - a
        t = 0.0 if not d.any() else float(np.clip((q - a) @ d / (d @ d), 0.0, 1.0))
        best = min(best, float(np.linalg.norm(q - (a + t * d))))
    return best


@pytest.mark.parametrize("grasp_class, dims", [("rp.b", ROD), ("rp.c", KNIFE)])
def test_the_paper_closure_is_kept_until_the_pads_near_the_object(grasp_class, dims):
    traj = plan_closure(grasp_class, dims, steps=12)
    paper = plan_closure(grasp_class, dims, steps=12, head_on=False)
    far = traj.d_vf_achieved_mm > contact_distance_mm(traj.d_o_mm) + 2 * 15.0 + 5.0
    assert far.sum() >= 3
    assert max(_distance_to_path(q, paper.angles_rad) for q in traj.angles_rad[far]) < 1e-6


def test_deterministic():
    a, b = plan_closure("rp.b", ROD, steps=12), plan_closure("rp.b", ROD, steps=12)
    assert np.array_equal(a.angles_rad, b.angles_rad) and np.array_equal(a.press_rad, b.press_rad)
