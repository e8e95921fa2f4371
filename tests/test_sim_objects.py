"""Simulated objects: primitive choice from the KB's shape and name, friction table, and
impossible objects rejected with a clear error."""

import math

import pytest

from graspkit.exceptions import GraspkitError
from graspkit.sim.objects import (
    FRICTION_BY_MATERIAL,
    TEXTURE_FACTOR,
    InvalidObjectError,
    friction_for,
    make_object,
    primitive_for,
)


def feats(a, b, c, **kw):
    return {"a_cm": a, "b_cm": b, "c_cm": c, "mass_g": kw.pop("mass_g", 50.0), **kw}


@pytest.mark.parametrize("dims, shape, name, expected", [
    ((6.4, 6.4, 6.4), "radial", "tennis ball", ("sphere", "")),
    ((21.5, 7.2, 7.2), "prism", "metal water bottle", ("cylinder", "a")),
    ((7.2, 7.2, 2.0), "compact", "wood disk", ("cylinder", "c")),
    ((3.0, 3.0, 3.0), "compact", "mini Rubik's cube", ("box", "")),
    ((15.4, 7.9, 1.5), "thin", "calculator", ("box", "")),
    ((15.0, 10.0, 5.0), "prism", "cardboard box", ("box", "")),
])
def test_primitive_choice(dims, shape, name, expected):
    assert primitive_for(dims, shape, name) == expected


def test_extents_follow_the_primitive():
    rod = make_object(feats(21.5, 7.2, 7.0, name="bottle"))
    assert rod.kind == "cylinder" and rod.axis == "a" and rod.dims_cm == (21.5, 7.1, 7.1)
    ball = make_object(feats(6.0, 6.4, 6.5, shape="radial"))
    assert ball.kind == "sphere" and ball.dims_cm == pytest.approx((6.3, 6.3, 6.3))
    box = make_object(feats(1.5, 15.4, 7.9))  # unsorted input is sorted
    assert box.dims_cm == (15.4, 7.9, 1.5) and box.half_extents_m == pytest.approx((0.077, 0.0395, 0.0075))


def test_friction_table_is_documented_and_bounded():
    assert set(FRICTION_BY_MATERIAL) == {"fabric", "glass", "metal", "paper", "plastic", "rubber", "wood", "other"}
    for mat, mu in FRICTION_BY_MATERIAL.items():
        for tex, k in TEXTURE_FACTOR.items():
            lat, spin, roll = friction_for(mat, tex)
            assert lat == pytest.approx(mu * k) and 0.15 < lat < 1.1, (mat, tex)
            assert 0 < spin < 0.005 and 0 < roll < 0.001
    assert friction_for(None, None) == friction_for("other", "medium")
    assert friction_for("rubber", "rough")[0] > friction_for("glass", "smooth")[0]


@pytest.mark.parametrize("bad", [
    feats(0.0, 2.0, 1.0), feats(1000.0, 2.0, 1.0), feats(math.nan, 2.0, 1.0), feats("big", 2.0, 1.0),
    feats(5.0, 2.0, 1.0, mass_g=0.0), feats(5.0, 2.0, 1.0, mass_g=-3),
    feats(5.0, 2.0, 1.0, mass_g=True), feats(True, 2.0, 1.0),  # float(True) would be 1
])
def test_impossible_objects_raise_a_clear_error(bad):
    with pytest.raises(InvalidObjectError, match="cm|g|number") as err:
        make_object(bad)
    assert isinstance(err.value, GraspkitError)


def test_explicit_kind():
    assert make_object(feats(5, 4, 3), kind="cylinder").kind == "cylinder"
    with pytest.raises(InvalidObjectError, match="kind"):
        make_object(feats(5, 4, 3), kind="torus")
