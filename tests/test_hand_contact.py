import numpy as np
import pybullet as p
import pytest

from graspkit.hand.bullet import add_primitive, load_pybullet
from graspkit.hand.contact import close_on, object_clearance, self_clearance
from graspkit.hand.kinematics import fk, hand_kinematics
from graspkit.hand.model import FINGERS, LOWER_RAD, UPPER_RAD
from graspkit.hand.shapes import Primitive

OPEN = np.array([1.3, 0.34] + [0.17, 0.52] * 4)
PINCH = np.array([1.3, 1.05, 0.17, 0.52, 0.17, 0.52, 0.8, 1.4, 0.75, 1.4])


@pytest.fixture(scope="module")
def bullet():
    cid = p.connect(p.DIRECT)
    yield cid, load_pybullet(cid)
    p.disconnect(cid)


@pytest.mark.parametrize("obj", [
    Primitive("sphere", (40, 40, 40), (-30, 60, 150)),
    Primitive("box", (80, 20, 30), (-20, 45, 160)),
    Primitive("cylinder", (30, 30, 120), (-15, 35, 130), ((0, 0, 1), (0, 1, 0), (-1, 0, 0))),
])
def test_clearances_agree_with_pybullet(bullet, obj):
    cid, hand = bullet
    body = add_primitive(cid, obj)
    hk = hand_kinematics()
    rng = np.random.default_rng(5)
    checked = 0
    try:
        for q in rng.uniform(LOWER_RAD, UPPER_RAD, size=(6, 10)):
            hand.set_joints(q)
            ours = object_clearance(fk(q), obj)
            for c in range(len(FINGERS)):
                for k in range(3):
                    link = hand.link_index[hk.link_names[c][k]]
                    pts = p.getClosestPoints(hand.body_id, body, 1.0, linkIndexA=link, physicsClientId=cid)
                    theirs = 1000.0 * min(pt[8] for pt in pts)
                    if theirs > -3.0:  # deep overlaps are measured differently (EPA); contact is what counts
                        assert ours[c, k] == pytest.approx(theirs, abs=0.6), (c, k, q)
                        checked += 1
    finally:
        p.removeBody(body, physicsClientId=cid)
    assert checked >= 30


def test_self_clearance_agrees_with_pybullet(bullet):
    _, hand = bullet
    for q in ([1.5, 1.5] + [1.57, 1.74] * 4, [1.2, 1.2] + [0.17, 0.52] * 3 + [1.0, 1.2], list(OPEN)):
        hand.set_joints(q)
        ours = float(self_clearance(fk(np.array(q))).min())
        deepest = min([1000.0 * d for _, _, d in hand.self_contacts(0.0)], default=np.inf)
        if ours < -0.5:
            assert deepest == pytest.approx(ours, abs=0.6)
        else:
            assert deepest > -0.6


def test_pinch_stops_on_both_sides():
    obj = Primitive("sphere", (30, 30, 30), tuple(0.5 * (fk(PINCH).tips_mm[0] + fk(PINCH).tips_mm[1])))
    res = close_on(obj, OPEN, PINCH)
    assert res.touches("thumb") and res.touches("index") and not res.start_blocked
    assert min(res.clearance_mm) > -0.6  # no joint went into the object
    assert np.all(np.abs(res.angles_rad - OPEN) <= np.abs(PINCH - OPEN) + 1e-12)


def test_no_object_in_reach_closes_fully_and_overlap_is_flagged():
    far = Primitive("sphere", (10, 10, 10), (500, 500, 500))
    res = close_on(far, OPEN, PINCH, self_collision=False)
    assert np.allclose(res.angles_rad, PINCH) and not any(res.touching)
    # with self-collision on, thumb and index stop on each other where their tips meet
    res = close_on(far, OPEN, PINCH)
    assert {"thumb", "index"} <= set(res.self_blocked) and not np.allclose(res.angles_rad, PINCH)
    inside = Primitive("sphere", (300, 300, 300), (0, 0, 150))
    assert close_on(inside, OPEN, PINCH).start_blocked


def test_no_link_ends_deeper_than_the_tolerance_on_random_objects():
    """Joints of one chain that stop in the same step (each bisected with the others at their
    old angles) must not end together inside the object: random objects in the way of every
    type's closure."""
    from graspkit.hand.contact import PENETRATION_MM
    from graspkit.hand.presets import TYPE_TOPOLOGIES

    rng = np.random.default_rng(0)
    worst, n = 0.0, 0
    for i in range(60):
        top = list(TYPE_TOPOLOGIES.values())[i % 6]
        s, c = np.array(top.start_rad), np.array(top.close_rad)
        centre = fk(0.5 * (s + c)).tips_mm[rng.integers(5)] + rng.normal(0, 15, 3)
        d = rng.uniform(10, 60)
        shape = ("sphere", "box", "cylinder")[i % 3]
        ext = {"sphere": (d, d, d), "box": tuple(rng.uniform(10, 60, 3)), "cylinder": (d, d, rng.uniform(20, 120))}[shape]
        obj = Primitive(shape, ext, tuple(centre))
        if np.any(object_clearance(fk(s), obj) < 0):
            continue  # overlapping at the start: a tolerated overlap, not this test's case
        res = close_on(obj, s, c, steps=30)
        worst = min(worst, float(object_clearance(fk(res.angles_rad), obj).min()))
        n += 1
    assert n >= 20 and worst >= -PENETRATION_MM - 1e-9, worst
