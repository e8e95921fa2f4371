"""Will a grasp class hold this object? The trial planner's kinematic check, without physics.

Before a trial runs, `graspkit.sim.planning.plan_approach` replays the planned closure against
the object as the robot believes it (its planning dimensions, resting at its nominal place) and
scores every stable presentation: the pre-shaped hand clears the object, the closure axis is level, and
the thumb and an opposing finger meet it with their pads inside the friction cone (a pinch also
on a squeeze line inside both cones, the antipodal test). The check also rejects a plan whose
closure clears the table only if the hand is raised more than `placement.RAISE_TOLERANCE_M`
off the pose the grasp was planned for (a wrap's fingers passing under a handle that lies on
the table; notebook 07's class census gives success by the number of failed criteria), and a
plan whose pre-shaped hand finds
no clear way in (`approach.WristPlan.clear_path`, checked for the chosen presentation only). A
robot can run the same check before it commits to a class; `first_feasible` does, in the order
of the predicted probabilities, which is the rule ``graspkit plan`` and notebook 07 use ("the
most probable class the planner predicts to hold").

Pinches (the precision types and the lateral pinch wt, which hold the object between two
virtual fingers only) must also be strong enough: the largest squeeze the actuators can apply
along the closure axis, from each fingertip's Jacobian and the actuators' force limits
(`LoadedHand.force_limits`; f <= tau_max_j / |J_j . n| for every joint j), gives a friction capacity 2 mu F (F: the weaker
of the thumb and the opposing fingers together; mu: the object's friction coefficient, the
documented table of `graspkit.sim.objects`) that must carry `WEIGHT_SAFETY_FACTOR` x the
believed weight. Wraps hold with the palm and many contacts and are not force-checked.

The check sees only what the planner sees (no physics, no localization noise, the believed
dimensions and mass), so it can neither peek at the trial's outcome nor guarantee it: notebook
07 reports how often feasible plans succeed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pybullet as p

from ..taxonomy import GraspClass, split
from .approach import matrix
from .hands import Closure, LoadedHand, PlanningError, SimHand, get_hand
from .objects import InvalidObjectError, SimObject, make_object
from .placement import RAISE_TOLERANCE_M
from .planning import (
    PlanFailure,
    base_frame,
    believed_object,
    contact_alpha,
    plan_approach,
    plan_dims,
    virtual_fingers,
)
from .records import TrialSpec

#: A pinch's friction capacity must carry this multiple of the object's weight (lift
#: acceleration, an off-centre grip's torque and uneven finger forces eat into the margin).
WEIGHT_SAFETY_FACTOR = 1.5
GRAVITY_M_S2 = 9.81
#: Grasp types that hold the object between two virtual fingers only.
PINCH_TYPES = ("rp", "rc", "wt")

_CHECKS = ("the pre-shaped hand touches the object", "the chosen presentation does not put the closure axis level",
           "the fingertips are not predicted to hold it")
#: Short names of the check's criteria, in the order `GraspCheck.failed` lists them.
CRITERIA = ("preshape_touches", "axis_not_level", "tips_miss", "table_raise", "blocked_way_in", "grip_too_weak")


@dataclass(frozen=True)
class GraspCheck:
    """The planner's verdict on one class: ``feasible``, else ``reason`` says why not.
    ``grip_n``: a pinch's largest squeeze force [N] along the closure axis (None for wraps and
    for classes that could not be planned). ``failures``: the criteria the plan fails, one
    phrase each (``reason`` joins them); empty when the class could not be planned at all
    (``planned`` False: the hand cannot size it, or no approach exists). ``failed``: the same
    criteria by their `CRITERIA` names. ``carry_ratio``: the mass a pinch's squeeze carries with
    the safety margin over the object's mass (>= 1 passes). ``raise_excess_cm``: how much more
    than the tolerance the hand must be raised for the closure to clear the table.
    ``follows_table``: the plan lets the wrist sink as the fingers close (`graspkit.sim.follow`)."""

    grasp_class: str
    feasible: bool
    reason: str = ""
    grip_n: float | None = None
    failures: tuple[str, ...] = ()
    failed: tuple[str, ...] = ()
    carry_ratio: float | None = None
    raise_excess_cm: float = 0.0
    follows_table: bool = False

    @property
    def planned(self) -> bool:
        """Whether the class could be planned at all (a verdict from the criteria, not a sizing
        or approach failure)."""
        return self.feasible or bool(self.failures)

    def as_row(self) -> dict[str, Any]:
        """The verdict as flat columns (`study.class_census`, `graspkit.sim.selection`)."""
        return {"feasible": self.feasible, "planned": self.planned,
                "failed_criteria": len(self.failures) if self.planned else None,
                **{f"fails_{name}": name in self.failed for name in CRITERIA},
                "carry_ratio": self.carry_ratio, "raise_excess_cm": self.raise_excess_cm,
                "follows_table": self.follows_table, "reason": self.reason}


def squeeze_capacity_n(cid: int, loaded: LoadedHand, hand: SimHand, closure: Closure, gc: GraspClass,
                       believed: SimObject) -> float:
    """The largest force [N] the thumb can press against the opposing fingers (or they against
    it, whichever is weaker) along the closure axis, where the closure meets the believed
    object (`planning.contact_alpha`; module docstring)."""
    alpha = contact_alpha(cid, loaded, hand, closure, gc, believed)
    vf1, vf2 = virtual_fingers(cid, loaded, hand, gc, closure, alpha)  # also poses the hand at alpha
    body = loaded.body_id
    base_pos, base_rot = base_frame(cid, body)
    u = base_rot @ ((vf2 - vf1) / max(np.linalg.norm(vf2 - vf1), 1e-9))  # in the world
    movable = [j for j in range(p.getNumJoints(body, physicsClientId=cid))
               if p.getJointInfo(body, j, physicsClientId=cid)[2] != p.JOINT_FIXED]
    q = [p.getJointState(body, j, physicsClientId=cid)[0] for j in movable]
    limits = loaded.force_limits()  # what the actuators drive with, not the URDF's stored efforts
    tau_max = np.array([limits.get(j, 0.0) for j in movable])
    zeros = [0.0] * len(movable)
    tips = loaded.fingertip_positions()

    def tip_force(finger: str, direction: np.ndarray) -> float:
        link = loaded.tip_links[finger]
        link_pos, link_orn = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=cid)[4:6]
        pad = matrix(link_orn).T @ (tips[finger] - np.array(link_pos))  # the pad centre in the link frame
        jac = np.array(p.calculateJacobian(body, link, pad.tolist(), q, zeros, zeros, physicsClientId=cid)[0])
        lever = np.abs(jac[:, -len(movable):].T @ direction)  # the floating base's 6 columns come first
        used = lever > 1e-6
        return float(np.min(tau_max[used] / lever[used])) if used.any() else 0.0

    thumb = tip_force("thumb", u)
    opposing = sum(tip_force(f, -u) for f in closure.active_fingers if f != "thumb")
    return min(thumb, opposing)


def check_grasp(features: Mapping[str, Any], grasp_class: str, *,
                plan_dims_cm: tuple[float, float, float] | None = None, hand: str = "ar10") -> GraspCheck:
    """Plan ``grasp_class`` on an object (a_cm, b_cm, c_cm, mass_g, shape, material, texture)
    and report whether the planner predicts the grasp to hold (module docstring). Never raises
    for one class: an unexpected error is a verdict (not feasible, not planned) naming it, so a
    sweep over classes or objects goes on."""
    try:
        return _check(features, grasp_class, plan_dims_cm, hand)
    except Exception as exc:
        return GraspCheck(grasp_class, False, f"internal error: {type(exc).__name__}: {exc}")


def _check(features: Mapping[str, Any], grasp_class: str, plan_dims_cm: tuple[float, float, float] | None,
           hand: str) -> GraspCheck:
    spec = TrialSpec.from_features("check", features, grasp_class, plan_dims_cm=plan_dims_cm, hand=hand,
                                   keep_trace=False)
    try:
        make_object(spec.features())
        gc = split(grasp_class)
        sim_hand = get_hand(hand)
        closure = sim_hand.plan(grasp_class, plan_dims(spec))
    except (InvalidObjectError, PlanningError, ValueError) as exc:
        return GraspCheck(grasp_class, False, str(exc))
    cid = p.connect(p.DIRECT)
    try:
        loaded = sim_hand.load(cid, np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 0.0, 1.0]))
        try:
            grasp = plan_approach(cid, spec, gc, sim_hand, loaded, closure)
        except PlanFailure as exc:
            return GraspCheck(grasp_class, False, str(exc))
        s = grasp.score
        failed = [(name, why) for ok, name, why in zip((s.clear, s.level, s.holds), CRITERIA, _CHECKS) if not ok]
        if grasp.raise_excess_m > 0:  # the closure runs into the table unless the hand is raised off its plan
            raise_cm = (RAISE_TOLERANCE_M + grasp.raise_excess_m) * 100
            failed.append(("table_raise", f"the closure clears the table only with the hand raised {raise_cm:.1f} cm "
                                          "off its plan"))
        if not grasp.wrist.clear_path:
            failed.append(("blocked_way_in", "the pre-shaped hand runs into the object on its way in"))
        grip = carry = None
        if gc.type in PINCH_TYPES:
            believed = believed_object(spec)
            grip = squeeze_capacity_n(cid, loaded, sim_hand, closure, gc, believed)
            carried_g = 2 * believed.lateral_friction * grip / GRAVITY_M_S2 * 1000 / WEIGHT_SAFETY_FACTOR
            carry = carried_g / believed.mass_g
            if carried_g < believed.mass_g:
                failed.append(("grip_too_weak", f"a {grip:.1f} N squeeze (mu {believed.lateral_friction:.2f}) carries "
                              f"{carried_g:.0f} g with a {WEIGHT_SAFETY_FACTOR:g}x margin, not {believed.mass_g:g} g"))
    finally:
        p.disconnect(physicsClientId=cid)
    return GraspCheck(grasp_class, not failed, "; ".join(why for _, why in failed), grip,
                      tuple(why for _, why in failed), tuple(name for name, _ in failed), carry,
                      max(0.0, grasp.raise_excess_m) * 100, grasp.wrist_z_m is not None)


def first_feasible(classes_in_order: Iterable[str], features: Mapping[str, Any], *,
                   plan_dims_cm: tuple[float, float, float] | None = None,
                   hand: str = "ar10") -> tuple[str | None, tuple[GraspCheck, ...]]:
    """The first class, in the given order, that the planner predicts to hold, and the checks
    of the classes tried (the last one is the chosen class's); ``(None, checks)`` if none."""
    checks = []
    for grasp_class in classes_in_order:
        check = check_grasp(features, grasp_class, plan_dims_cm=plan_dims_cm, hand=hand)
        checks.append(check)
        if check.feasible:
            return grasp_class, tuple(checks)
    return None, tuple(checks)
