"""Will a grasp class hold this object? The trial planner's kinematic check, without physics.

Before a trial runs, `graspkit.sim.planning.plan_approach` replays the planned closure against
the object as the robot believes it (its planning dimensions, resting at its nominal place) and
scores every presentation: the pre-shaped hand clears the object, the object rests stably, and
the thumb and an opposing finger meet it with their pads inside the friction cone. A robot can
run the same check before it commits to a class; `first_feasible` does, in the order of the
predicted probabilities, which is the rule ``graspkit plan`` and notebook 07 use ("the most
probable class the planner predicts to hold").

Pinches (the precision types and the lateral pinch wt, which hold the object between two
virtual fingers only) must also be strong enough: the largest squeeze the actuators can apply
along the closure axis, from each fingertip's Jacobian and the joints' force limits
(f <= tau_max_j / |J_j . n| for every joint j), gives a friction capacity 2 mu F (F: the weaker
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

from ..taxonomy import split
from .approach import AXES, PRESENTATION
from .hands import PlanningError, get_hand
from .objects import InvalidObjectError, make_object
from .planning import PlanFailure, plan_approach, plan_dims
from .records import TrialSpec

#: A pinch's friction capacity must carry this multiple of the object's weight (lift
#: acceleration, an off-centre grip's torque and uneven finger forces eat into the margin).
WEIGHT_SAFETY_FACTOR = 1.5
GRAVITY_M_S2 = 9.81
#: Grasp types that hold the object between two virtual fingers only.
PINCH_TYPES = ("rp", "rc", "wt")

_CHECKS = ("the pre-shaped hand touches the object", "the object cannot rest stably in that presentation",
           "the fingertips are not predicted to hold it")


@dataclass(frozen=True)
class GraspCheck:
    """The planner's verdict on one class: ``feasible``, else ``reason`` says why not.
    ``grip_n``: a pinch's largest squeeze force [N] along the closure axis (None for wraps and
    for classes that could not be planned)."""

    grasp_class: str
    feasible: bool
    reason: str = ""
    grip_n: float | None = None


def squeeze_capacity_n(cid: int, loaded, hand, grasp_class: str, closure, width_m: float) -> float:
    """The largest force [N] the thumb can press against the opposing fingers (or they against
    it, whichever is weaker) along the closure axis, at the completion where the virtual
    fingers are ``width_m`` apart (module docstring)."""
    from .planning import virtual_fingers

    gc = split(grasp_class)
    alpha = 1.0
    for a in np.linspace(0.0, 1.0, 41):
        vf1, vf2 = virtual_fingers(cid, loaded, hand, gc, closure, float(a))
        if np.linalg.norm(vf2 - vf1) <= width_m:
            alpha = float(a)
            break
    vf1, vf2 = virtual_fingers(cid, loaded, hand, gc, closure, alpha)  # also poses the hand at alpha
    u = (vf2 - vf1) / max(np.linalg.norm(vf2 - vf1), 1e-9)
    _, orn = p.getBasePositionAndOrientation(loaded.body_id, physicsClientId=cid)
    u_world = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3) @ u
    body = loaded.body_id
    movable = [j for j in range(p.getNumJoints(body, physicsClientId=cid))
               if p.getJointInfo(body, j, physicsClientId=cid)[2] != p.JOINT_FIXED]
    q = [p.getJointState(body, j, physicsClientId=cid)[0] for j in movable]
    tau_max = np.array([p.getJointInfo(body, j, physicsClientId=cid)[10] for j in movable])
    zeros = [0.0] * len(movable)

    def tip_force(finger: str, direction: np.ndarray) -> float:
        link = loaded.tip_links[finger]
        tip = [0.0, 0.0, float(p.getJointInfo(body, link + 1, physicsClientId=cid)[14][2])] \
            if link + 1 < p.getNumJoints(body, physicsClientId=cid) else [0.0, 0.0, 0.0]
        jac = np.array(p.calculateJacobian(body, link, tip, q, zeros, zeros, physicsClientId=cid)[0])[:, -len(movable):]
        lever = np.abs(jac.T @ direction)
        used = lever > 1e-6
        return float(np.min(tau_max[used] / lever[used])) if used.any() else 0.0

    thumb = tip_force("thumb", u_world)
    opposing = sum(tip_force(f, -u_world) for f in closure.active_fingers if f != "thumb")
    return min(thumb, opposing)


def check_grasp(features: Mapping[str, Any], grasp_class: str, *,
                plan_dims_cm: tuple[float, float, float] | None = None, hand: str = "ar10") -> GraspCheck:
    """Plan ``grasp_class`` on an object (a_cm, b_cm, c_cm, mass_g, shape, material, texture)
    and report whether the planner predicts the grasp to hold (module docstring)."""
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
        failed = [why for ok, why in zip(grasp.score[:3], _CHECKS) if not ok]
        grip = None
        if gc.type in PINCH_TYPES:
            believed = make_object({**spec.features(), **dict(zip(("a_cm", "b_cm", "c_cm"), plan_dims(spec)))})
            width = 2 * believed.half_extents_m[AXES.index(PRESENTATION[grasp_class].closes)]
            width += 2 * float(getattr(sim_hand, "tip_radius_m", 0.0))
            grip = squeeze_capacity_n(cid, loaded, sim_hand, grasp_class, closure, width)
            carried_g = 2 * believed.lateral_friction * grip / GRAVITY_M_S2 * 1000 / WEIGHT_SAFETY_FACTOR
            if carried_g < believed.mass_g:
                failed.append(f"a {grip:.1f} N squeeze (mu {believed.lateral_friction:.2f}) carries "
                              f"{carried_g:.0f} g with a {WEIGHT_SAFETY_FACTOR:g}x margin, not {believed.mass_g:g} g")
    finally:
        p.disconnect(physicsClientId=cid)
    return GraspCheck(grasp_class, not failed, "; ".join(failed), grip)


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
