import json

import numpy as np
import pytest

from graspkit.hand import HandError, Trajectory, plan_closure
from graspkit.hand.model import LOWER_RAD, UPPER_RAD, servo_to_angles
from graspkit.hand.presets import class_preset
from graspkit.hand.vf import vf_model
from graspkit.taxonomy import CLASSES


@pytest.mark.parametrize("grasp_class", CLASSES)
def test_plan_on_the_canonical_object(grasp_class):
    preset = class_preset(grasp_class)
    traj = plan_closure(grasp_class, preset.canonical_cm, steps=12, head_on=False)  # the paper's closure
    assert isinstance(traj, Trajectory) and traj.angles_rad.shape == (12, 10) and traj.servo_targets.shape == (12, 10)
    assert np.all((traj.angles_rad >= LOWER_RAD - 1e-9) & (traj.angles_rad <= UPPER_RAD + 1e-9))
    assert np.all((traj.servo_targets >= 4500) & (traj.servo_targets <= 8000))
    assert np.allclose(servo_to_angles(traj.servo_targets), traj.angles_rad, atol=1.3 / 3500)
    assert np.allclose(traj.angles_rad[0], preset.topology.start_rad)
    assert traj.alpha[0] == 0 and traj.alpha[-1] == 1 and np.all(np.diff(traj.alpha) > 0)
    # the straight-line closure d(alpha) = d_start + alpha (d_vf - d_start), met by the IK
    d = traj.d_vf_mm
    assert np.allclose(d, d[0] + traj.alpha * (traj.d_vf_target_mm - d[0]))
    assert np.abs(traj.d_vf_achieved_mm - d).max() <= 2.0 and traj.ik_residual_mm <= 2.0
    m = vf_model(grasp_class)
    assert traj.d_vf_contact_mm == pytest.approx(m.w1 * traj.d_o_mm + m.w0_mm)
    assert np.all((traj.finger_alpha >= 0) & (traj.finger_alpha <= 1))
    assert json.loads(json.dumps(traj.to_dict()))["grasp_class"] == grasp_class


def test_deterministic_and_sized_by_the_object():
    a = plan_closure("wh.bc", (15, 4, 4))
    b = plan_closure("wh.bc", (15, 4, 4))
    big = plan_closure("wh.bc", (15, 7, 7))
    assert np.array_equal(a.angles_rad, b.angles_rad)
    assert big.d_vf_target_mm > a.d_vf_target_mm
    assert big.finger_alpha[-1, 1:].mean() < a.finger_alpha[-1, 1:].mean()  # opens wider


def test_bad_requests():
    with pytest.raises(HandError, match="unknown grasp class"):
        plan_closure("xx.a", (1, 1, 1))
    for steps in (float("nan"), float("inf"), "12", 1):
        with pytest.raises(HandError, match="steps"):
            plan_closure("rp.c", (5, 3, 1), steps=steps)
    for squeeze in (float("nan"), -50.0):
        with pytest.raises(HandError, match="squeeze_mm"):
            plan_closure("rp.c", (5, 3, 1), squeeze_mm=squeeze)
    with pytest.raises(HandError, match="closes past"):
        plan_closure("rp.c", (5, 3, 1), squeeze_mm=500.0)
    with pytest.raises(HandError, match="no precision-prismatic"):  # a head-on finish is a two-pad pinch's
        plan_closure("wh.bc", (15, 4, 4), head_on=True)
    with pytest.raises(HandError, match="positive"):
        plan_closure("rp.c", (5, 3, -1))
    with pytest.raises(HandError, match="three"):
        plan_closure("rp.c", "large")
    with pytest.raises(HandError, match="up to"):
        plan_closure("wc.abc", (1000, 1000, 1000))
    with pytest.raises(HandError, match="steps"):
        plan_closure("rp.c", (5, 3, 1), steps=1)
    tiny = plan_closure("rp.b", (5, 0.5, 0.4), head_on=False)  # below the usable range: close all the way
    assert tiny.clamped and np.allclose(tiny.final_angles_rad, class_preset("rp.b").topology.close_rad, atol=1e-3)
    hi = vf_model("rp.b").d_o_range_mm[1]
    wide = plan_closure("rp.b", (10, 1.1 * hi / 10, 1.0))  # a little above: the model is extrapolated
    assert wide.clamped and wide.d_vf_contact_mm == pytest.approx(vf_model("rp.b").d_vf_mm(1.1 * hi))


def test_first_deployable_skips_classes_that_cannot_size_the_object():
    from graspkit.hand import first_deployable

    # a 5 cm thick box: too thick for the lateral pinch (wt.c), fine for a heavy wrap across b, c
    chosen, traj, reasons = first_deployable(["wt.c", "wh.bc"], (15.0, 6.0, 5.0))
    assert chosen == "wh.bc" and traj is not None and len(reasons) == 1 and reasons[0].startswith("wt.c")
    assert first_deployable(["wt.c"], (15.0, 6.0, 5.0))[0] is None
