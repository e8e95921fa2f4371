"""The planner's pre-execution check: which grasp classes it predicts to hold, and why not."""

import pytest

from graspkit.sim.feasibility import CRITERIA, check_grasp, first_feasible

CALCULATOR = dict(a_cm=15.4, b_cm=7.9, c_cm=1.5, mass_g=116.0, shape="thin", material="plastic", texture="smooth")


def test_a_pinch_across_a_calculator_is_feasible():
    check = check_grasp(CALCULATOR, "rp.b")
    assert check.feasible and check.reason == "" and check.failures == () and check.planned
    assert check_grasp(CALCULATOR, "rp.b") == check  # deterministic


@pytest.mark.parametrize("features, grasp_class, words", [
    ({**CALCULATOR, "a_cm": 0.0}, "rp.b", "a_cm"),  # an impossible object is not planned
    ({**CALCULATOR, "b_cm": 20.0, "c_cm": 15.0}, "wh.bc", "mm"),  # too wide for the hand's wrap
    (CALCULATOR, "xx.y", "xx.y"),  # no such class
])
def test_infeasible_classes_say_why(features, grasp_class, words):
    check = check_grasp(features, grasp_class)
    assert not check.feasible and words in check.reason
    assert not check.planned and check.failures == ()  # none of these could be planned at all


def test_the_squeeze_comes_from_the_hands_actuator_limits_not_the_urdf():
    """The two-jaw gripper's joints store no effort (jointMaxForce 0) but push with 15 N each:
    the check must see that squeeze, as the trial does."""
    from graspkit.sim.gripper import JAW_FORCE_N

    block = dict(a_cm=6.0, b_cm=4.0, c_cm=3.0, mass_g=80.0, shape="prism", material="wood", texture="medium")
    check = check_grasp(block, "rp.b", hand="parallel")
    assert check.grip_n == pytest.approx(JAW_FORCE_N) and "grip_too_weak" not in check.failed


def test_a_closure_that_would_sweep_into_the_table_is_rejected():
    # a screwdriver-sized handle lying on the table: the wrap's fingers would pass under it, so the
    # plan raises the hand off the grasp it was planned for; the check says so instead
    handle = dict(a_cm=20.0, b_cm=3.5, c_cm=3.5, mass_g=100.0, shape="long", material="plastic", texture="medium")
    check = check_grasp(handle, "wh.bc")
    assert not check.feasible and "clears the table only with the hand raised" in check.reason
    assert check.planned and "; ".join(check.failures) == check.reason  # one phrase per failed criterion
    assert any("clears the table" in f for f in check.failures)
    # the same criteria by name, and by how much the hand must be raised
    assert len(check.failed) == len(check.failures) and "table_raise" in check.failed
    assert set(check.failed) <= set(CRITERIA) and check.raise_excess_cm > 0
    row = check.as_row()
    assert row["fails_table_raise"] and row["failed_criteria"] == len(check.failed) and row["carry_ratio"] is None


def test_a_pinch_reports_what_its_squeeze_carries():
    light, heavy = check_grasp(CALCULATOR, "rp.b"), check_grasp({**CALCULATOR, "mass_g": 5000.0}, "rp.b")
    assert light.carry_ratio > 1.0 and light.raise_excess_cm == 0.0 and light.failed == ()
    assert heavy.carry_ratio == pytest.approx(light.carry_ratio * 116.0 / 5000.0)
    assert not heavy.feasible and heavy.failed == ("grip_too_weak",)


def test_a_wrap_whose_open_fingers_straddle_the_object_on_the_way_in_is_rejected():
    # a deodorant stick standing up: the open wrap's curved thumb and little finger meet it before
    # the hand gets to its grasp pose (in the trial the wrist stalls 2 cm short: a timeout)
    stick = dict(a_cm=14.4, b_cm=6.9, c_cm=6.1, mass_g=276.0, shape="prism", material="plastic", texture="medium")
    check = check_grasp(stick, "wh.bc")
    assert not check.feasible and "on its way in" in check.reason


def test_first_feasible_skips_classes_the_planner_rejects():
    chosen, checks = first_feasible(["wh.bc", "rp.b", "rc.bc"], {**CALCULATOR, "b_cm": 9.5})
    assert [c.grasp_class for c in checks][-1] == chosen
    assert all(not c.feasible for c in checks[:-1]) and checks[-1].feasible
    none, tried = first_feasible(["xx.y"], CALCULATOR)
    assert none is None and len(tried) == 1


def test_an_unexpected_error_is_a_verdict_not_a_crash(monkeypatch):
    from graspkit.sim import feasibility

    def broken(*args, **kwargs):
        raise RuntimeError("a bug in the planner")

    monkeypatch.setattr(feasibility, "plan_approach", broken)
    check = check_grasp(CALCULATOR, "rp.c")
    assert not check.feasible and not check.planned
    assert "internal error: RuntimeError: a bug in the planner" in check.reason


def test_the_check_says_when_a_pinch_lets_the_wrist_follow_the_table():
    cassette = dict(a_cm=8.5, b_cm=5.0, c_cm=1.0, mass_g=55.0, shape="flat", material="plastic", texture="smooth")
    thin, block = check_grasp(cassette, "rp.b"), check_grasp(CALCULATOR, "rp.b")
    assert thin.follows_table and thin.as_row()["follows_table"] and thin.failed == ()
    assert not block.follows_table and not block.as_row()["follows_table"]
