import numpy as np
import pytest

from graspkit.hand.contact import close_on
from graspkit.hand.model import HandError
from graspkit.hand.presets import class_preset
from graspkit.hand.vf import alpha_for_object, d_vf_mm, finger_alpha, vf_model
from graspkit.taxonomy import CLASSES


@pytest.mark.parametrize("grasp_class", CLASSES)
def test_linear_fit_per_class(grasp_class):
    m = vf_model(grasp_class)
    assert m.r2 >= 0.95, f"{grasp_class}: R2 = {m.r2:.3f}"
    assert m.n_fit >= 0.8 * m.n_swept and m.w1 > 0
    # the line predicts a closure it was not fitted on: a size between two sweep sizes
    lo, hi = m.d_o_range_mm
    d_o = lo + 0.37 * (hi - lo)
    preset = class_preset(grasp_class)
    res = close_on(preset.canonical_object(d_o), preset.topology.start_rad, preset.topology.close_rad, steps=40)
    assert float(d_vf_mm(grasp_class, res.angles_rad)) == pytest.approx(m.d_vf_mm(d_o), abs=max(3 * m.rmse_mm, 1.0))
    # the points are what the sweep measured, not the line
    pts = [p for p in m.points if p.usable]
    assert all(d_vf_mm(grasp_class, np.array(p.angles_rad)) == pytest.approx(p.d_vf_mm) for p in pts)
    assert np.all(np.diff([p.d_vf_mm for p in pts]) > -1.0)  # d_vf grows with the object


def test_inverse_from_object_to_alpha():
    alpha, d = alpha_for_object("rp.b", (10, 4, 1.5))
    small, d_small = alpha_for_object("rp.b", (10, 2.5, 1.5))
    assert alpha.shape == (5,) and np.all((alpha >= 0) & (alpha <= 1))
    assert d_small < d and small[0] > alpha[0]  # a smaller object: the thumb closes further
    with pytest.raises(HandError, match="closes on b sizes 20-70 mm"):  # the pose would be the range end's
        alpha_for_object("rp.b", (100, 100, 1.5))
    preset = class_preset("rp.b")
    assert np.allclose(finger_alpha(preset, preset.topology.close_rad)[:3], 1.0)
    assert np.allclose(finger_alpha(preset, preset.topology.start_rad), 0.0)
