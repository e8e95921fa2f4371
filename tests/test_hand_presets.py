import numpy as np
import pytest

from graspkit.hand.contact import object_clearance
from graspkit.hand.kinematics import fk
from graspkit.hand.model import LOWER_RAD, UPPER_RAD, HandError
from graspkit.hand.presets import CLASS_PRESETS, TYPE_TOPOLOGIES, class_preset, pose
from graspkit.taxonomy import CLASSES, TYPES, split


def test_six_types_and_nine_classes():
    assert tuple(TYPE_TOPOLOGIES) == TYPES and tuple(CLASS_PRESETS) == CLASSES
    for c, preset in CLASS_PRESETS.items():
        assert preset.topology is TYPE_TOPOLOGIES[split(c).type]
        assert preset.dimension == split(c).dimension
        assert "thumb" in preset.moving_fingers
        for q in (preset.topology.start_rad, preset.topology.close_rad):
            assert np.all((np.array(q) >= LOWER_RAD) & (np.array(q) <= UPPER_RAD))


def test_completion_scale():
    top = TYPE_TOPOLOGIES["rp"]
    assert np.allclose(pose(top, 0.0), top.start_rad) and np.allclose(pose(top, 1.0), top.close_rad)
    half = pose(top, [1.0, 0.0, 0.5, 0.5, 0.5])  # thumb closed, index open, the rest half way
    assert np.allclose(half[:2], top.close_rad[:2]) and np.allclose(half[8:], top.start_rad[8:])
    with pytest.raises(HandError):
        pose(top, 1.5)
    with pytest.raises(HandError):
        pose(top, [0.5, 0.5])


@pytest.mark.parametrize("grasp_class", CLASSES)
def test_canonical_object_fits_the_open_hand(grasp_class):
    preset = class_preset(grasp_class)
    obj = preset.canonical_object()
    assert obj.shape == preset.shape
    start = fk(np.array(preset.topology.start_rad))
    assert object_clearance(start, obj).min() > -0.3
    lo, hi = preset.size_range_mm
    assert lo <= preset.grasp_size_mm(preset.canonical_cm) <= hi


def test_grasp_size_and_errors():
    assert class_preset("wh.bc").grasp_size_mm((20, 6, 4)) == pytest.approx(50.0)
    assert class_preset("rp.c").grasp_size_mm((20, 6, 0.8)) == pytest.approx(8.0)
    with pytest.raises(HandError, match="need positive"):
        class_preset("wc.abc").grasp_size_mm((7, None, 7))
    with pytest.raises(HandError, match="unknown grasp class"):
        class_preset("wx.q")
    for dims in ((7, 7), (7, -1, 7), (float("nan"),) * 3, ("seven", 7, 7)):
        with pytest.raises(HandError, match="three"):
            class_preset("wc.abc").place(dims)
    with pytest.raises(HandError, match="three"):
        class_preset("wc.abc").grasp_size_mm((7, 7))


def test_a_topology_outside_the_joint_limits_is_refused():
    from graspkit.hand.presets import Topology

    with pytest.raises(HandError):
        Topology("bad", (9.0,) * 10, (0.5,) * 10)
