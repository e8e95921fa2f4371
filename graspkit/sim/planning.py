"""Planning a trial before it runs: the hand's grasp geometry from its own kinematics, the
object's presentation and the wrist poses (`placement.plan_grasp`), from what the robot
believes about the object (the planning dimensions, the object's nominal place)."""

from __future__ import annotations

import numpy as np
import pybullet as p

from ..taxonomy import GraspClass
from . import approach as ap
from .approach import AXES
from .contacts import ClosureSamples
from .follow import plan_following
from .hands import Closure, LoadedHand, PlanningError, SimHand
from .objects import InvalidObjectError, SimObject, make_object
from .placement import GraspPlan, HandGeometry, plan_grasp
from .records import TrialSpec

#: Completion step of the kinematic replay of the closure.
SAMPLE_STEP = 0.05


class PlanFailure(Exception):
    """No approach can be planned (recorded as ``ik_failed`` by the trial)."""


def base_frame(client: int, body: int) -> tuple[np.ndarray, np.ndarray]:
    """Position and rotation matrix of a body's base (inertial) frame."""
    pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
    return np.array(pos), ap.matrix(orn)


def plan_approach(cid: int, spec: TrialSpec, gc: GraspClass, hand: SimHand, loaded: LoadedHand,
                  closure: Closure, *, follow: bool = True) -> GraspPlan:
    """The presentation, wrist plan and pre-shape from what the robot believes: the planning
    dimensions and the object's nominal place (the table origin, no yaw). ``follow``: a
    precision plan that fails a criterion with the wrist fixed may be replaced by a
    table-following one predicted to hold (`graspkit.sim.follow`)."""
    believed, geo = hand_geometry(cid, spec, gc, hand, loaded, closure)
    samples = closure_samples(cid, loaded, closure)
    plan = plan_grasp(gc, believed, geo, samples)
    if follow and plan.score[:4] != (True, True, True, 0.0):  # the fixed wrist fails a criterion
        following = plan_following(gc, believed, geo, samples)
        if following is not None and following.score > plan.score:
            return following
    if plan.lowest_m < ap.TABLE_CLEARANCE_M:  # keep every pose of the closure clear of the table
        plan = GraspPlan(plan.object_orientation_xyzw, ap.raised(plan.wrist, ap.TABLE_CLEARANCE_M - plan.lowest_m),
                         plan.pre_alpha, plan.lowest_m, plan.score)
    return plan


def hand_geometry(cid: int, spec: TrialSpec, gc: GraspClass, hand: SimHand, loaded: LoadedHand,
                  closure: Closure) -> tuple[SimObject, HandGeometry]:
    """The object as the robot believes it, and where the closure should meet it in the hand's
    base (inertial) frame; `PlanFailure` when neither can be worked out."""
    # hand geometry is given in the URDF base link frame; pybullet's base frame is the inertial one
    inertial_pos, inertial_orn = p.getDynamicsInfo(loaded.body_id, -1, physicsClientId=cid)[3:5]
    in_rot = ap.matrix(inertial_orn)
    try:
        believed = believed_object(spec)
        g, u = contact_geometry(cid, loaded, hand, closure, gc, believed)
    except (InvalidObjectError, ValueError) as exc:
        raise PlanFailure(f"cannot plan the approach: {exc}") from None
    return believed, HandGeometry(g=g, u=u, palm_point=in_rot.T @ (np.array(hand.palm_point_m) - np.array(inertial_pos)),
                                  palm_normal=in_rot.T @ np.array(hand.palm_normal))


def closure_samples(cid: int, loaded: LoadedHand, closure: Closure) -> ClosureSamples:
    """The hand's collision spheres at `SAMPLE_STEP` steps of its closure (`ClosureSamples`)."""
    body = loaded.body_id
    active = tuple(closure.active_fingers)
    owner: dict[int, int] = {}
    for k, f in enumerate(active):  # a finger's links: its distal link and every parent up to the palm
        link = loaded.tip_links[f]
        while link >= 0:
            owner[link] = k
            link = p.getJointInfo(body, link, physicsClientId=cid)[16]
    pads = {loaded.tip_links[f] for f in active}
    alphas = np.arange(0.0, closure.max_alpha + 1e-9, SAMPLE_STEP)
    pts = []
    for a in alphas:
        loaded.reset(closure.at(float(a)))
        q, radii, links = ap.hand_points(cid, body)
        pts.append(q)
    return ClosureSamples(alphas=alphas, points=np.array(pts), radii=radii,
                          finger=np.array([owner.get(int(k), -1) for k in links]),
                          pad=np.array([int(k) in pads for k in links]), fingers=active)


def virtual_fingers(cid: int, loaded: LoadedHand, hand: SimHand, gc: GraspClass, closure: Closure,
                    alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """The two virtual fingers (VF1 = thumb, VF2 = the opposing group) in the hand base frame at
    completion ``alpha``: from the hand's own definition (`SimHand.virtual_fingers`, in its
    URDF base frame) when it has one, else the thumb tip and the active fingertips' centroid."""
    q = closure.at(alpha)
    loaded.reset(q)
    base_pos, base_rot = base_frame(cid, loaded.body_id)
    own = getattr(hand, "virtual_fingers", None)
    if own is not None:
        inertial_pos, inertial_orn = p.getDynamicsInfo(loaded.body_id, -1, physicsClientId=cid)[3:5]
        in_rot = ap.matrix(inertial_orn)
        vf1, vf2 = own(gc.name, q)
        return in_rot.T @ (vf1 - np.array(inertial_pos)), in_rot.T @ (vf2 - np.array(inertial_pos))
    tips = {f: base_rot.T @ (x - base_pos) for f, x in loaded.fingertip_positions().items()}
    others = [f for f in closure.active_fingers if f != "thumb"] or [f for f in tips if f != "thumb"]
    return tips["thumb"], np.mean([tips[f] for f in others], axis=0)


def contact_geometry(cid: int, loaded: LoadedHand, hand: SimHand, closure: Closure, gc: GraspClass,
                     believed: SimObject) -> tuple[np.ndarray, np.ndarray]:
    """Grasp centre g and closure axis u (hand base frame) where the closure should meet the
    object: at the first completion whose virtual-finger distance is down to the object's width
    plus the pads (a palm grasp wraps on to its planned end, alpha = 1)."""
    alpha = 1.0 if ap.PRESENTATION[gc.name].palm else contact_alpha(cid, loaded, hand, closure, gc, believed)
    vf1, vf2 = virtual_fingers(cid, loaded, hand, gc, closure, alpha)
    u = vf2 - vf1
    if np.linalg.norm(u) < 1e-6:
        raise ValueError("the virtual fingers coincide in the closing pose")
    return (vf1 + vf2) / 2, u / np.linalg.norm(u)


def contact_alpha(cid: int, loaded: LoadedHand, hand: SimHand, closure: Closure, gc: GraspClass,
                  believed: SimObject) -> float:
    """The first completion (in steps of 1/40) whose virtual-finger distance is down to the
    object's width across the class's closing axis plus the pads; 1.0 if none is."""
    width = 2 * believed.half_extents_m[AXES.index(ap.PRESENTATION[gc.name].closes)]
    width += 2 * float(getattr(hand, "tip_radius_m", 0.0))
    for a in np.linspace(0.0, 1.0, 41):
        vf1, vf2 = virtual_fingers(cid, loaded, hand, gc, closure, float(a))
        if np.linalg.norm(vf2 - vf1) <= width:
            return float(a)
    return 1.0


def believed_object(spec: TrialSpec) -> SimObject:
    """The object as the planner believes it: the spec's features with its planning dimensions."""
    return make_object({**spec.features(), **dict(zip(("a_cm", "b_cm", "c_cm"), plan_dims(spec)))})


def plan_dims(spec: TrialSpec) -> tuple[float, float, float]:
    """The dimensions the planner believes [cm], sorted a >= b >= c. Believed dimensions that
    are no three numbers are a planning error naming them (the true ones are checked where the
    object is made)."""
    dims = spec.plan_dims_cm if spec.plan_dims_cm is not None else spec.dims_cm
    try:
        values = [float(d) for d in dims]
    except (TypeError, ValueError):
        values = []
    if len(values) != 3:
        raise PlanningError(f"plan_dims_cm must be 3 numbers (a, b, c) in cm, got {dims!r}")
    a, b, c = sorted(values, reverse=True)
    return a, b, c


def yaw_quat(yaw_rad: float, quat: np.ndarray) -> tuple[float, ...]:
    return tuple(p.multiplyTransforms([0, 0, 0], p.getQuaternionFromEuler([0, 0, yaw_rad]), [0, 0, 0], list(quat))[1])


def describe(grasp: GraspPlan, raise_m: float) -> str:
    up = ap.matrix(grasp.object_orientation_xyzw).T @ np.array([0.0, 0.0, 1.0])
    k = int(np.argmax(np.abs(up)))
    side = "top" if grasp.wrist.approach_dir[2] < -0.99 else "side"
    clear, level, reach = grasp.score.clear, grasp.score.level, grasp.score.holds
    flags = [n for n, ok in (("pre-shape touches", not clear), ("closure axis not level", not level),
                              ("fingertips miss", not reach), ("blocked way in", not grasp.wrist.clear_path)) if ok]
    how = "the wrist following the table" if grasp.wrist_z_m is not None else f"raised {raise_m * 100:.1f} cm"
    return (f"{'+-'[int(up[k] < 0)]}{AXES[k]} up, from {side}, pre-shape alpha {grasp.pre_alpha:.1f}, "
            f"{how}" + (f" ({', '.join(flags)})" if flags else ""))
