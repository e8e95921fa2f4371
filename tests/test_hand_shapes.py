import numpy as np
import pytest

from graspkit.hand.model import HandError
from graspkit.hand.shapes import Primitive, capsule_distance, segment_distance


def test_signed_distances():
    s = Primitive("sphere", (20, 20, 20), (0, 0, 10))
    assert s.sdf(np.array([[0, 0, 10], [0, 0, 40]])) == pytest.approx([-10, 20])
    b = Primitive("box", (20, 40, 60))
    assert b.sdf(np.array([[0, 0, 0], [15, 0, 0], [15, 25, 0]])) == pytest.approx([-10, 5, np.sqrt(50)])
    c = Primitive("cylinder", (20, 20, 100), rotation=((0, 0, 1), (0, 1, 0), (-1, 0, 0)))  # axis along x
    assert c.sdf(np.array([[40, 0, 0], [0, 0, 25], [60, 0, 0]])) == pytest.approx([-10, 15, 10])


def test_segments_and_capsules():
    a0, a1 = np.array([0.0, 0, 0]), np.array([10.0, 0, 0])
    assert segment_distance(a0, a1, np.array([5.0, 3, 0]), np.array([5.0, 9, 0])) == pytest.approx(3)
    assert segment_distance(a0, a1, np.array([12.0, 0, 4]), np.array([20.0, 0, 4])) == pytest.approx(np.sqrt(20))
    seg = np.array([[[0.0, 0, 30], [0.0, 0, 60]]])
    d = capsule_distance(seg, np.array([5.0]), Primitive("sphere", (20, 20, 20)))
    assert d == pytest.approx([30 - 10 - 5])


@pytest.mark.parametrize("args", [("cone", (1, 1, 1)), ("box", (1, 0, 1)), ("cylinder", (1, 2, 3)),
                                  ("sphere", (1, 1, 2)), ("box", (1, 1, float("nan")))])
def test_bad_primitives(args):
    with pytest.raises(HandError):
        Primitive(*args)


def test_a_mirror_is_no_rotation():
    mirror = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, -1.0))  # orthogonal, det -1
    with pytest.raises(HandError, match="mirror"):
        Primitive("box", (1, 2, 3), (0, 0, 0), mirror)
