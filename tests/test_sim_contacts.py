"""The kinematic replay of a closure: which contacts hold an object (the antipodal test, pads
offset along it), and the batched replay gives each placement's judgement exactly."""

import numpy as np
import pytest

from graspkit.sim import contacts
from graspkit.sim.contacts import ClosureSamples, antipodal, replay, replay_many
from graspkit.sim.objects import make_object
from graspkit.taxonomy import split


def test_antipodal_contacts_need_the_line_between_them_inside_both_friction_cones():
    cos_cone = np.cos(np.radians(20.0))
    thumb, out_thumb = np.array([0.0, -0.01, 0.0]), np.array([0.0, -1.0, 0.0])  # outward normals
    finger, out_finger = np.array([0.0, 0.01, 0.0]), np.array([0.0, 1.0, 0.0])
    assert antipodal(thumb, out_thumb, finger, out_finger, cos_cone)
    # the same faces, the finger 1 cm along the object: the squeeze line tilts 27 deg, out of the cone
    assert not antipodal(thumb, out_thumb, finger + np.array([0.01, 0.0, 0.0]), out_finger, cos_cone)
    # 5 mm along stays inside a 20 deg cone (14 deg)
    assert antipodal(thumb, out_thumb, finger + np.array([0.005, 0.0, 0.0]), out_finger, cos_cone)
    assert not antipodal(thumb, out_thumb, thumb, out_finger, cos_cone)  # one point is no pinch


@pytest.mark.parametrize("offset_m, holds", [(0.0, True), (0.002, True), (0.02, False)])
def test_a_pinch_with_pads_offset_along_the_object_is_predicted_not_to_hold(offset_m, holds):
    bar = make_object({"a_cm": 8.0, "b_cm": 2.0, "c_cm": 2.0, "mass_g": 50.0, "material": "plastic"})
    alphas = np.linspace(0.0, 1.0, 5)
    y = np.linspace(0.04, 0.011, 5)  # two pads closing on the 2 cm faces from either side
    points = np.stack([np.array([[0.0, -v, 0.0], [offset_m, v, 0.0]]) for v in y])
    samples = ClosureSamples(alphas=alphas, points=points, radii=np.full(2, 0.002), finger=np.array([0, 1]),
                             pad=np.array([True, True]), fingers=("thumb", "index"))
    got = replay(split("rp.b"), bar, samples, np.zeros(3), np.eye(3), 1)
    assert got.holds is holds


def _two_pads(offset_m: float) -> ClosureSamples:
    alphas = np.linspace(0.0, 1.0, 5)
    y = np.linspace(0.04, 0.011, 5)
    points = np.stack([np.array([[0.0, -v, 0.0], [offset_m, v, 0.0], [0.0, 0.0, 0.05]]) for v in y])
    return ClosureSamples(alphas=alphas, points=points, radii=np.array([0.002, 0.002, 0.004]),
                          finger=np.array([0, 1, -1]), pad=np.array([True, True, False]), fingers=("thumb", "index"))


@pytest.mark.parametrize("kind", [{"shape": "box"}, {"shape": "cylinder"}, {"shape": "sphere"}])
def test_the_batched_replay_judges_every_placement_as_a_single_replay(monkeypatch, kind):
    obj = make_object({"a_cm": 8.0, "b_cm": 2.0, "c_cm": 2.0, "mass_g": 50.0, "material": "plastic", **kind})
    samples = _two_pads(0.003)
    rng = np.random.default_rng(0)
    placements = []
    for _ in range(7):
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        placements.append((rng.normal(scale=0.01, size=3), q * np.sign(np.linalg.det(q))))
    placements.append((rng.normal(scale=0.01, size=(5, 1, 3)), np.eye(3)))  # a centre per closure sample
    single = [replay(split("rp.b"), obj, samples, c, r, 1) for c, r in placements]
    monkeypatch.setattr(contacts, "BATCH_POINTS", 3 * 5 * 3)  # chunks of three placements, the last one short
    batched = replay_many(split("rp.b"), obj, samples, placements, 1)
    assert len(batched) == len(placements)
    for one, many in zip(single, batched):
        assert (one.holds, one.alignment, one.first) == (many.holds, many.alignment, many.first)
        assert np.array_equal(one.stop, many.stop)
    assert len({c.first for c in single}) > 1  # placements differ in where the closure meets the bar


@pytest.mark.parametrize("kind, axis, dims", [("box", "", (8.0, 3.0, 1.0)), ("cylinder", "a", (8.0, 2.0, 2.0)),
                                              ("cylinder", "c", (6.0, 2.0, 1.5)), ("sphere", "", (4.0, 1.0, 1.0))])
def test_the_gaps_are_exact_wherever_a_sphere_may_touch(kind, axis, dims):
    from graspkit.sim.approach import object_sdf
    from graspkit.sim.objects import SimObject

    # dims the primitive's own extents need not match (a cylinder wider than its second extent)
    obj = SimObject(kind=kind, dims_cm=dims, mass_g=50.0, lateral_friction=0.5, spinning_friction=0.0,
                    rolling_friction=0.0, axis=axis)
    rng = np.random.default_rng(1)
    local = rng.uniform(-0.06, 0.06, size=(3, 4, 50, 3))
    samples = ClosureSamples(alphas=np.zeros(4), points=np.zeros((4, 50, 3)), radii=rng.uniform(0.0, 0.01, 50),
                             finger=np.zeros(50, int), pad=np.ones(50, bool), fingers=("thumb",))
    exact = object_sdf(obj, local.reshape(-1, 3)).reshape(3, 4, 50) - samples.radii
    got = contacts._gaps(obj, samples, local)
    finite = np.isfinite(got)
    assert np.array_equal(got[finite], exact[finite])
    assert (exact[~finite] > 0).all() and (~finite).any() and (exact <= 0).any()
