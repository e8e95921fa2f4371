"""The table-following closure: a pinch of an object a centimetre thick lets the wrist sink as
the fingers curl, and is used only where the fixed wrist fails a criterion."""

import numpy as np
import pybullet as p
import pytest

from graspkit.sim import TrialSpec, run_trial
from graspkit.sim.approach import TABLE_CLEARANCE_M, matrix
from graspkit.sim.contacts import ClosureSamples
from graspkit.sim.follow import following_wrist_z
from graspkit.sim.hands import get_hand
from graspkit.sim.planning import closure_samples, plan_approach, plan_dims
from graspkit.taxonomy import split

# a cassette: 8.5 x 5 x 1 cm, lying flat
CASSETTE = dict(object_id="cassette", dims_cm=(8.5, 5.0, 1.0), mass_g=55.0, material="plastic")


def _plans(spec):
    """(the plan a trial uses, the fixed-wrist plan, the closure samples), from a fresh client."""
    hand = get_hand(spec.hand)
    closure = hand.plan(spec.grasp_class, plan_dims(spec))
    gc = split(spec.grasp_class)
    cid = p.connect(p.DIRECT)
    try:
        loaded = hand.load(cid, np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 0.0, 1.0]))
        used = plan_approach(cid, spec, gc, hand, loaded, closure)
        fixed = plan_approach(cid, spec, gc, hand, loaded, closure, follow=False)
        samples = closure_samples(cid, loaded, closure)
    finally:
        p.disconnect(physicsClientId=cid)
    return used, fixed, samples


def test_a_flat_object_a_centimetre_thick_is_pinched_with_the_wrist_following_the_table():
    spec = TrialSpec(grasp_class="rp.b", seed=0, keep_trace=True, **CASSETTE)
    used, fixed, samples = _plans(spec)
    assert not fixed.score.holds and fixed.wrist_z_m is None  # with the wrist fixed, the pads pass over it
    assert used.wrist_z_m is not None and used.score.holds
    # at every completion the hand's lowest sphere is just over the table
    rot_hand = matrix(used.wrist.orientation_xyzw)
    lowest = (samples.points @ rot_hand[2] - samples.radii).min(axis=1) + np.array(used.wrist_z_m)
    assert np.allclose(lowest, TABLE_CLEARANCE_M)
    assert used.wrist.grasp_position_m[2] == pytest.approx(used.wrist_z_at(used.pre_alpha))
    out = run_trial(spec)
    assert "following the table" in out.approach
    assert out.outcome == "success", out.detail
    close = out.trace.phase == 2
    z = out.trace.wrist_pos_m[close, 2]
    # the trial drives the wrist from the furthest moving finger's completion
    closure = get_hand(spec.hand).plan(spec.grasp_class, plan_dims(spec))
    moving = [i for i, f in enumerate(out.trace.fingers) if f in (closure.moving_fingers or closure.active_fingers)]
    lead = out.trace.alpha[close][:, moving].max(axis=1)
    planned = np.array([used.wrist_z_at(a) for a in lead])
    assert np.ptp(z) > 0.002  # the wrist moved while the fingers curled ...
    assert np.abs(z - planned).max() < 0.001  # ... along its plan


def test_a_plan_that_passes_with_the_wrist_fixed_is_unchanged():
    spec = TrialSpec(grasp_class="rp.b", seed=0, object_id="block", dims_cm=(8.0, 5.0, 4.0), mass_g=100.0,
                     material="wood")
    used, fixed, _ = _plans(spec)
    assert fixed.score[:4] == (True, True, True, 0.0)
    assert used.wrist_z_m is None and used.score == fixed.score
    assert np.allclose(used.wrist.grasp_position_m, fixed.wrist.grasp_position_m)
    assert used.wrist_z_at(0.7) == pytest.approx(used.wrist.grasp_position_m[2])


def test_power_grasps_never_follow_the_table():
    used, fixed, _ = _plans(TrialSpec(grasp_class="wp.bc", seed=0, **CASSETTE))
    assert fixed.score[:4] != (True, True, True, 0.0)  # it fails, yet keeps the fixed wrist
    assert used.wrist_z_m is None


def test_the_following_height_puts_the_lowest_sphere_at_the_clearance():
    # two spheres: one sinks 2 cm as alpha grows, the other stays; the hand is not turned
    points = np.array([[[0.0, 0.0, -0.05], [0.0, 0.02, -0.03]],
                       [[0.0, 0.0, -0.03], [0.0, 0.02, -0.04]],
                       [[0.0, 0.0, -0.01], [0.0, 0.02, -0.04]]])
    samples = ClosureSamples(alphas=np.array([0.0, 0.5, 1.0]), points=points, radii=np.array([0.005, 0.008]),
                             finger=np.array([0, 1]), pad=np.array([True, True]), fingers=("thumb", "index"))
    z = following_wrist_z(samples, np.eye(3))
    assert z == pytest.approx(TABLE_CLEARANCE_M + np.array([0.055, 0.048, 0.048]))
