"""The trial state machine, on the two-jaw reference gripper (fast) and the AR10: a held object
really rises with the hand, results are deterministic for a seed, and every failure is a
recorded outcome with its reason."""

import numpy as np
import pybullet as p
import pytest

from graspkit.sim import FAILURE_REASONS, PHASES, TrialParams, TrialSpec, run_trial


def block(**kw):
    base = dict(object_id="block", dims_cm=(6.0, 4.0, 3.0), mass_g=80.0, grasp_class="rp.b", material="wood",
                texture="medium", hand="parallel", seed=1)
    return TrialSpec(**{**base, **kw})


@pytest.fixture(scope="module")
def held():
    return run_trial(block())


def test_a_block_is_lifted_and_held_by_contacts(held):
    assert held.outcome == "success", held.detail
    assert held.lift_cm >= 10.0 and held.slip_cm < 3.0 and held.stopped_by_fsr
    tr = held.trace
    phases = set(tr.phase.tolist())
    assert {PHASES.index(p) for p in ("approach", "close", "lift", "hold", "place")} <= phases
    hold = tr.phase == PHASES.index("hold")
    # during the hold the object is >= 10 cm up, pressed by both jaws, and moves with the wrist
    assert np.all(tr.object_pos_m[hold, 2] - tr.object_pos_m[0, 2] > 0.10)
    assert np.all(tr.fsr_n[hold] > 1.0)
    rel = tr.object_pos_m[hold] - tr.wrist_pos_m[hold]
    assert np.ptp(rel, axis=0).max() < 0.01
    # the hold lasts 2 s and the trial places the object back
    assert hold.sum() * 8 / 240 == pytest.approx(2.0, abs=0.05)
    assert tr.object_pos_m[-1, 2] < 0.03


def test_same_seed_same_outcome_and_trace(held):
    again = run_trial(block())
    assert again.same_as(held)
    other = run_trial(block(seed=2))
    assert not np.array_equal(other.trace.object_pos_m, held.trace.object_pos_m)


def test_heavy_object_is_not_held():
    out = run_trial(block(mass_g=5000.0, material="glass", texture="smooth"))
    assert out.outcome in ("drop", "slip"), out.detail
    assert out.trace is not None and out.lift_cm < 10.0


@pytest.mark.parametrize("spec, reason", [
    (block(dims_cm=(0.0, 4.0, 3.0)), "invalid_object"),
    (block(dims_cm=(1000.0, 4.0, 3.0)), "invalid_object"),
    (block(mass_g=float("nan")), "invalid_object"),
    (block(dims_cm=(6.0, 4.0)), "invalid_object"),
    (TrialSpec.from_features("x", {"a_cm": 5.0, "b_cm": 4.0, "c_cm": 3.0, "mass_g": None}, "rp.b", hand="parallel"),
     "invalid_object"),  # what ObjectFeatures.to_dict() gives for a missing mass
    (TrialSpec.from_features("x", {"a_cm": "abc", "b_cm": 4.0, "c_cm": 3.0, "mass_g": 5.0}, "rp.b", hand="parallel"),
     "invalid_object"),
    (block(grasp_class="xx.y"), "ik_failed"),
    (block(hand="no-such-hand"), "ik_failed"),
    (block(dims_cm=(20.0, 15.0, 3.0)), "ik_failed"),  # wider than the jaws open
    (block(dims_cm=(12.0, 8.0, 0.5), plan_dims_cm=(12.0, 8.0, 8.0)), "no_contact"),  # believed 8 cm tall
    (block(plan_dims_cm=(None, 4.0, 3.0)), "ik_failed"),  # the planner's belief is no object: not a bug
    (block(plan_dims_cm=(6.0, 4.0)), "ik_failed"),
    (block(params=TrialParams(max_speed_m_s=1e-4)), "physics_instability"),
    (block(params=TrialParams(wrist_tolerance_m=0.0)), "timeout"),
])
def test_failures_are_recorded_outcomes(spec, reason):
    out = run_trial(spec)
    assert out.outcome == reason, out.detail
    assert out.outcome in FAILURE_REASONS and not out.success and out.detail


def test_ar10_holds_a_paper_object():
    from graspkit.kb import load_kb

    row = load_kb().set_index("id").loc["paper-wood-piece"]
    spec = TrialSpec.from_features("paper-wood-piece", row, "rc.bc", seed=0)
    out = run_trial(spec)
    assert out.outcome == "success", (out.detail, out.approach)
    assert "thumb_distal" in out.held_by and out.lift_cm >= 10.0
    assert out.trace.fingers == ("thumb", "index", "middle", "ring", "little")
    assert len(out.grasp_angles_rad) == 10 and len(out.object_in_hand) == 7
    assert 0.02 < out.object_in_hand[1] < 0.15  # in front of the palm (+y), between the fingers
    assert run_trial(spec).same_as(out)


def test_leadscrew_ratchet_is_deterministic_and_keeps_the_grip():
    """The non-back-drivable actuator option (TrialParams.back_drivable=False) holds what the
    plain motors hold on the AR10, and gives the same result for a seed."""
    plain = run_trial(block(hand="ar10"))
    spec = block(hand="ar10", params=TrialParams(back_drivable=False))
    out = run_trial(spec)
    assert plain.outcome == out.outcome == "success", (plain.detail, out.detail)
    assert run_trial(spec).same_as(out)
    # a different actuator model, not a no-op: the fingers end elsewhere (the specs differ too,
    # so same_as alone could not tell)
    assert out.grasp_angles_rad != plain.grasp_angles_rad and not out.trace.equals(plain.trace)


def test_an_unexpected_error_is_a_recorded_outcome_not_a_crash(monkeypatch):
    from graspkit.sim import trial

    def broken(*args, **kwargs):
        raise RuntimeError("a bug in the state machine")

    monkeypatch.setattr(trial, "_execute", broken)
    out = run_trial(block())
    assert out.outcome == "internal_error" and not out.success
    assert "RuntimeError: a bug in the state machine" in out.detail and out.outcome in FAILURE_REASONS


def test_a_pybullet_api_error_is_an_internal_error_not_physics(monkeypatch):
    from graspkit.sim import trial

    def broken(*args, **kwargs):
        raise p.error("GetJointInfo failed.")

    monkeypatch.setattr(trial, "_link_names", broken)
    out = run_trial(block())
    assert out.outcome == "internal_error" and "GetJointInfo failed" in out.detail


def test_the_determinism_check_takes_nan_and_arrays_in_the_spec():
    """A KB row with a missing value gives a spec holding NaN; a copy from a worker process holds
    another NaN object, and dimensions may come as an array: neither may break same_as."""
    import pickle

    spec = TrialSpec.from_features("x", {"a_cm": 5.0, "b_cm": 4.0, "c_cm": float("nan"), "mass_g": 50.0}, "rp.b",
                                   hand="parallel")
    out = run_trial(spec)
    assert out.outcome == "invalid_object"
    assert pickle.loads(pickle.dumps(out)).same_as(out)
    as_array = block(dims_cm=np.array([6.0, 4.0, 3.0]), keep_trace=False)
    assert as_array.dims_cm == (6.0, 4.0, 3.0) and hash(as_array) == hash(block(keep_trace=False))
    assert run_trial(as_array).same_as(run_trial(block(keep_trace=False)))


def test_believed_dimensions_that_are_no_three_numbers_are_named():
    out = run_trial(block(plan_dims_cm=(None, 4.0, 3.0)))
    assert "plan_dims_cm must be 3 numbers" in out.detail and "None" in out.detail


def test_a_failed_trial_reports_its_sim_time_from_the_step_count():
    out = run_trial(block(params=TrialParams(wrist_tolerance_m=0.0), keep_trace=False))  # the wrist never gets there
    assert out.outcome == "timeout"
    steps = round(out.sim_time_s * 240)
    assert out.sim_time_s == steps * (1.0 / 240.0)


def test_sensor_and_trace_periods_need_not_divide_each_other():
    out = run_trial(block(params=TrialParams(sensor_period_steps=10, trace_period_steps=3)))
    assert out.outcome in ("success", "slip", "drop"), out.detail
    assert out.trace is not None and np.all(np.isfinite(out.trace.object_pos_m))


@pytest.mark.parametrize("field, value", [("sensor_period_steps", 0), ("trace_period_steps", 2.5)])
def test_periods_must_be_whole_positive_steps(field, value):
    with pytest.raises(ValueError, match=field):
        TrialParams(**{field: value})


def test_the_observers_own_error_reaches_the_caller():
    def broken_camera(event, client, hand, obj):
        raise KeyError("no camera")

    with pytest.raises(KeyError, match="no camera"):
        run_trial(block(), observer=broken_camera)


def test_an_object_pushed_off_the_table_is_a_drop_not_a_physics_failure():
    def shove(event, client, hand, obj):  # as if a finger had rolled it over the edge
        if event == "close":
            p.resetBasePositionAndOrientation(obj, [0.0, 1.2, 0.05], [0, 0, 0, 1], physicsClientId=client)

    out = run_trial(block(), observer=shove)
    assert out.outcome == "drop" and "fell off the table in phase close" in out.detail


def test_an_object_through_the_table_is_a_physics_failure():
    def sink(event, client, hand, obj):  # below the top, inside the table's edges
        if event == "close":
            p.resetBasePositionAndOrientation(obj, [0.0, 0.0, -0.6], [0, 0, 0, 1], physicsClientId=client)

    out = run_trial(block(), observer=sink)
    assert out.outcome == "physics_instability" and "through the table" in out.detail


def test_numpy_whole_numbers_are_periods():
    assert TrialParams(sensor_period_steps=np.int64(4)).sensor_period_steps == 4


def test_placement_error_is_drawn_per_seed_and_object():
    prm = TrialParams()
    errors = {(oid, s): block(object_id=oid, seed=s).placement_error() for oid in ("block", "cup") for s in (0, 1)}
    assert errors[("block", 0)] == block(object_id="block", seed=0, grasp_class="wh.bc").placement_error()
    assert len(set(errors.values())) == 4  # neither the seed nor the object alone decides the draw
    for dx, dy, yaw in errors.values():
        assert max(abs(dx), abs(dy)) <= 2 * prm.position_noise_m and abs(yaw) <= 2 * prm.yaw_noise_rad


def test_the_object_is_placed_with_its_drawn_error(held):
    dx, dy, _ = block().placement_error()
    first = held.trace.object_pos_m[0]
    assert np.allclose(first[:2], (dx, dy), atol=5e-4)  # where the settle phase starts


@pytest.mark.parametrize("seed", [-1, 1.5, None, True])
def test_a_seed_must_be_a_whole_number_from_zero(seed):
    with pytest.raises(ValueError, match="TrialSpec.seed must be a whole number >= 0"):
        block(seed=seed)
    assert block(seed=np.int64(3)).placement_error() == block(seed=3).placement_error()


def test_a_knife_edge_is_held_by_the_head_on_pinch_and_not_by_the_curl_arcs(monkeypatch):
    """The fork (c = 1.4 cm, narrower than a pad) pinched across c: with the wrist fixed, the
    pads' curl arcs land on its edge and it slips out during the lift; the head-on finish holds
    it. (Without the head-on finish the plan fails the check and the wrist would follow the
    table instead, `graspkit.sim.follow`: kept out here.)"""
    from graspkit.kb import load_kb
    from graspkit.sim import ar10, planning

    row = load_kb().set_index("id").loc["ycb-030-fork"]
    spec = TrialSpec.from_features("ycb-030-fork", row, "rp.c", seed=0, keep_trace=False)
    held = run_trial(spec)
    assert held.outcome == "success", held.detail
    monkeypatch.setattr(ar10, "HEAD_ON", False)
    monkeypatch.setattr(planning, "plan_following", lambda *args: None)
    assert run_trial(spec).outcome == "drop"
