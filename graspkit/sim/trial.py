"""One simulated grasp trial: approach, close along alpha(t) until the fingertip "FSRs" feel the
object, lift, hold, place.

Why the Sawyer arm is not simulated: the paper's outcome (does the object stay in the hand
through lift, hold and place) is decided by the hand-object contacts; the arm only carries the
wrist along a slow path, which a position-controlled Sawyer (repeatability about 0.1 mm,
payload 4 kg) tracks closely at 10 cm/s. Simulating it would need the arm's model (not part of
this project), its IK and 7 more links per step, for no effect on the grasp. So the hand base
floats and a 6-DoF fixed constraint drags it along the commanded wrist path, with a force cap
(`TrialParams.wrist_max_force_n`) so that a jammed hand cannot push with unbounded force. No
constraint ever acts on the object: it is held by contact forces alone.

Before the trial, `planning.plan_approach` decides from what the robot believes (the planning
dimensions, the object at its nominal place) how the object rests on the table, where the
wrist goes and the hand's pre-shape; the true object is then placed with the localization
error of the seed and the object (`TrialSpec.placement_error`; `TrialParams.position_noise_m`,
`yaw_noise_rad`), which the plan ignores.

State machine (sim time; the world is reset per trial, so a spec, its seed and object, gives
bit-identical results on one machine; across machines the last bits of floating-point results
(numpy's and the engine's vectorised kernels depend on the CPU) can differ and a trial on the
edge can flip: re-running notebook 07's census of 1658 trials on a second machine of the same
kind changed 3 outcomes):

1. settle: the object rests on the table (failure ``timeout`` if it never comes to rest);
2. approach: the pre-shaped hand moves from the pre-grasp pose to the grasp pose (``timeout``
   if the wrist cannot get there);
3. close: every moving finger follows alpha(t) (the planned path, then on toward the class's
   closing pose) and stops once its own fingertip (FSR) normal force reaches the threshold;
   FSRs feel any contact, the table's too;
4. squeeze: stopped fingers press on (`TrialParams.squeeze_alpha`), their actuators stalling at
   their force limit; ``no_contact`` if the hand does not touch the object at all;
5. lift >= 10 cm and 6. hold 2 s: ``drop`` if the object leaves the hand, ``slip`` if it stays
   but moves more than `slip_limit_m` in the hand or rises less than `min_lift_m`; an object
   pushed or rolled off the table in any phase is a ``drop`` too;
7. place and 8. release: the object is set down and the fingers open.

A planning error is ``ik_failed``, an unsimulable object ``invalid_object``, non-finite or
absurd velocities or an object that passes through the table ``physics_instability``: recorded
outcomes, not exceptions.
"""

from __future__ import annotations

import time

import numpy as np
import pybullet as p

from ..taxonomy import split
from . import approach as ap
from .hands import Closure, PlanningError, SimHand, get_hand
from .motion import ObserverError, TrialFailure, TrialRun
from .objects import InvalidObjectError, make_object
from .placement import GraspPlan
from .planning import PlanFailure, base_frame, describe, plan_approach, plan_dims, yaw_quat
from .records import PHASES, TrialOutcome, TrialSpec
from .scene import PhysicsParams, Scene


def _link_names(client: int, body: int) -> dict[int, str]:
    out = {-1: "palm"}
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        out[j] = p.getJointInfo(body, j, physicsClientId=client)[12].decode()
    return out


def _object_in_wrist_frame(client: int, hand: int, obj: int) -> tuple[float, ...]:
    """The object's pose (x, y, z [m], qx, qy, qz, qw) in the hand's URDF base (wrist) frame."""
    base_pos, base_orn = p.getBasePositionAndOrientation(hand, physicsClientId=client)
    local_pos, local_orn = p.getDynamicsInfo(hand, -1, physicsClientId=client)[3:5]
    wrist = p.multiplyTransforms(base_pos, base_orn, *p.invertTransform(local_pos, local_orn))
    inv = p.invertTransform(*wrist)
    pos, orn = p.multiplyTransforms(*inv, *p.getBasePositionAndOrientation(obj, physicsClientId=client))
    return tuple(float(v) for v in (*pos, *orn))


def _execute(scene: Scene, spec: TrialSpec, hand: SimHand, closure: Closure, info: dict,
             observer=None) -> TrialOutcome:
    """The phases in order; each raises `TrialFailure` to end the trial. ``info`` collects what
    a failed trial still reports (`run_trial`'s ``fail``)."""
    run, grasp = _set_up(scene, spec, hand, closure, info, observer)
    plan = grasp.wrist
    _settle(run, plan.pregrasp_position_m)
    _approach(run, plan.pregrasp_position_m, plan.grasp_position_m)
    _close(run, info, grasp)
    _squeeze(run, info)
    # the grasp pose, or where a table-following closure ended
    closed_at = plan.grasp_position_m if grasp.wrist_z_m is None else run.wrist.copy()
    result = _lift_and_hold(run, closed_at, info)
    if spec.params.place and result["outcome"] == "success":
        _place_and_release(run, closed_at + np.array([0.0, 0.0, spec.params.lift_m]), closed_at)
    return TrialOutcome(spec=spec, sim_time_s=run.steps * scene.physics.time_step_s, trace=run.trace(),
                        approach=info["approach"], grasp_angles_rad=info["grasp_angles_rad"],
                        object_in_hand=info["object_in_hand"], **result)


def _set_up(scene: Scene, spec: TrialSpec, hand: SimHand, closure: Closure, info: dict, observer):
    """Plan from what the robot believes, place the true object with its localization error
    (the plan does not know it), park the pre-shaped hand above."""
    cid = scene.client
    park = np.array([0.0, 0.0, 1.0])
    loaded = hand.load(cid, park, np.array([0.0, 0.0, 0.0, 1.0]))
    try:
        grasp = plan_approach(cid, spec, split(spec.grasp_class), hand, loaded, closure)
    except PlanFailure as exc:
        raise TrialFailure("ik_failed", str(exc)) from None
    info["approach"] = describe(grasp, max(0.0, ap.TABLE_CLEARANCE_M - grasp.lowest_m))
    dx, dy, yaw = spec.placement_error()
    scene.add_object(make_object(spec.features()), (dx, dy), yaw_quat(yaw, grasp.object_orientation_xyzw))
    orientation = grasp.wrist.orientation_xyzw
    loaded.reset(closure.at(grasp.pre_alpha))
    p.resetBasePositionAndOrientation(loaded.body_id, list(park), list(orientation), physicsClientId=cid)
    wrist_cid = p.createConstraint(loaded.body_id, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], list(park),
                                   physicsClientId=cid)
    run = TrialRun(scene, spec, hand, loaded, closure, wrist_cid, orientation, observer)
    run.alpha = {f: grasp.pre_alpha for f in run.fingers}
    info["run"] = run
    run.move_wrist(park)
    run.command_fingers()
    return run, grasp


def _settle(run: TrialRun, pregrasp: np.ndarray) -> None:
    """1. The object comes to rest on the table while the hand waits above; then the hand is
    put at the pre-grasp pose."""
    prm, scene = run.prm, run.scene
    run.phase = 0
    run.step(run.n_steps(prm.settle_min_s))
    lin, ang = scene.object_velocity()
    while np.linalg.norm(lin) > prm.rest_speed_m_s or np.linalg.norm(ang) > prm.rest_spin_rad_s:
        if run.steps * scene.physics.time_step_s > prm.settle_max_s:
            raise TrialFailure("timeout", "the object did not come to rest on the table")
        run.step(run.n_steps(prm.settle_poll_s))
        lin, ang = scene.object_velocity()
    body = run.loaded.body_id
    p.resetBasePositionAndOrientation(body, list(pregrasp), list(run.orientation), physicsClientId=run.cid)
    p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=run.cid)
    run.move_wrist(pregrasp)


def _approach(run: TrialRun, pregrasp: np.ndarray, grasp: np.ndarray) -> None:
    """2. The pre-shaped hand moves in to the grasp pose."""
    prm = run.prm
    run.phase = 1
    run.move_wrist_over(pregrasp, grasp, prm.approach_duration_s)
    run.step(run.n_steps(prm.approach_dwell_s))
    if run.wrist_error() > prm.wrist_tolerance_m:
        raise TrialFailure("timeout", f"the wrist could not reach the grasp pose ({run.wrist_error() * 100:.1f} cm off)")


def _close(run: TrialRun, info: dict, grasp: GraspPlan) -> None:
    """3. Each moving finger follows alpha(t) until its fingertip FSR reads the threshold (then
    it presses on by squeeze_alpha), or to the end of its path. A table-following plan moves the
    wrist to its planned height for the furthest finger's completion (`GraspPlan.wrist_z_at`)."""
    prm, closure, cid = run.prm, run.closure, run.cid
    run.phase = 2
    moving = [f for f in run.hand.fingers if f in (closure.moving_fingers or closure.active_fingers)]
    d_alpha = prm.sensor_period_steps * run.scene.physics.time_step_s / prm.close_duration_s
    thr, end_alpha = prm.fsr_threshold_n, closure.max_alpha
    while not all(run.stopped[f] or run.alpha[f] >= end_alpha for f in moving):
        run.step(prm.sensor_period_steps)
        for i, f in enumerate(run.fingers):
            if f in moving and not run.stopped[f]:
                if run.fsr[i] >= thr:
                    run.stopped[f] = True
                else:
                    run.alpha[f] = min(end_alpha, run.alpha[f] + d_alpha)
        run.command_fingers(squeeze=True)
        if grasp.wrist_z_m is not None:
            lead = max(run.alpha[f] for f in moving)
            run.move_wrist(np.array([*run.wrist[:2], grasp.wrist_z_at(lead)]))
    alpha_stop = float(np.mean([run.alpha[f] for f in moving])) if moving else 0.0
    opposing = [f for f in closure.active_fingers if f != "thumb"]
    names = _link_names(cid, run.loaded.body_id)
    pressing = {names[k].split("_")[0] for k, force in run.obj_contact.items() if force >= thr}
    by_fsr = run.stopped.get("thumb", False) and any(run.stopped.get(f, False) or f in pressing for f in opposing)
    info.update(alpha_stop=alpha_stop, stopped_by_fsr=by_fsr)


def _squeeze(run: TrialRun, info: dict) -> None:
    """4. The stopped fingers' actuators stall against the object at their force limit."""
    run.phase = 3
    run.hold_fingers(True)
    run.step(run.n_steps(run.prm.squeeze_s))
    info.update(grasp_angles_rad=tuple(float(v) for v in run.loaded.angles()),
                object_in_hand=_object_in_wrist_frame(run.cid, run.loaded.body_id, run.scene.object_id))
    if not run.obj_contact:
        raise TrialFailure("no_contact", f"closure ended at alpha={info['alpha_stop']:.2f} without touching the object")


class _HoldWatch:
    """Watches the object in the wrist frame during lift and hold (called every sensor period)."""

    def __init__(self, run: TrialRun, info: dict):
        self.run, self.info = run, info
        self.z0 = float(run.obj_pos[2])
        self.rel0 = self.rel_pos()
        self.slip_m, self.lost_periods = 0.0, 0

    def rel_pos(self) -> np.ndarray:
        pos, rot = base_frame(self.run.cid, self.run.loaded.body_id)
        return rot.T @ (self.run.obj_pos - pos)

    def __call__(self) -> None:
        run, prm = self.run, self.run.prm
        self.slip_m = max(self.slip_m, float(np.linalg.norm(self.rel_pos() - self.rel0)))
        self.info["slip_cm"] = self.slip_m * 100
        self.info["lift_cm"] = (float(run.obj_pos[2]) - self.z0) * 100
        self.lost_periods = 0 if run.obj_contact else self.lost_periods + 1
        if self.lost_periods * prm.sensor_period_steps * run.scene.physics.time_step_s >= prm.drop_after_s:
            raise TrialFailure("drop", f"the object left the hand during {PHASES[run.phase]} (slid "
                                       f"{self.slip_m * 100:.1f} cm first)")


def _lift_and_hold(run: TrialRun, grasp: np.ndarray, info: dict) -> dict:
    """5. Lift and 6. hold, then the verdict: the outcome, its detail and the measurements."""
    prm, cid = run.prm, run.cid
    watch = _HoldWatch(run, info)
    run.phase = 4
    top = grasp + np.array([0.0, 0.0, prm.lift_m])
    run.move_wrist_over(grasp, top, prm.lift_duration_s, watch)
    run.phase = 5
    run.step(run.n_steps(prm.hold_s), watch)
    lift = float(run.obj_pos[2]) - watch.z0
    run.notify("hold_end")
    names = _link_names(cid, run.loaded.body_id)
    held_by = tuple(sorted({names.get(k, str(k)) for k in run.obj_contact}))
    touches_table = bool(p.getContactPoints(bodyA=run.scene.object_id, bodyB=run.scene.table_id, physicsClientId=cid))
    if touches_table:
        outcome, detail = "drop", "the object is back on the table at the end of the hold"
    elif not run.obj_contact:
        outcome, detail = "drop", "the hand no longer touches the object at the end of the hold"
    elif lift < prm.min_lift_m:
        outcome, detail = "slip", f"the object rose only {lift * 100:.1f} cm"
    elif watch.slip_m > prm.slip_limit_m:
        outcome, detail = "slip", f"the object moved {watch.slip_m * 100:.1f} cm in the hand"
    else:
        outcome, detail = "success", f"held by {', '.join(held_by)}"
    return dict(outcome=outcome, detail=detail, lift_cm=lift * 100, slip_cm=watch.slip_m * 100,
                alpha_stop=info["alpha_stop"], stopped_by_fsr=info["stopped_by_fsr"], held_by=held_by)


def _place_and_release(run: TrialRun, top: np.ndarray, grasp: np.ndarray) -> None:
    """7. Place and 8. release. The hold's verdict stands unless the object is knocked off the
    table or the physics blows up while it is set down (`TrialRun.sense`): then the trial is
    the ``drop`` or ``physics_instability`` it raises, as in any other phase."""
    prm = run.prm
    run.phase = 6
    run.move_wrist_over(top, grasp + np.array([0.0, 0.0, prm.place_height_m]), prm.place_duration_s)
    run.phase = 7
    run.hold_fingers(False)
    n = run.n_steps(prm.release_s)
    start = dict(run.alpha)
    for i in range(1, n + 1):
        for f in run.fingers:
            run.alpha[f] = start[f] * (1 - i / n)
            run.stopped[f] = False
        if i % prm.sensor_period_steps == 0 or i == n:
            run.command_fingers()
        run.step(1)


def run_trial(spec: TrialSpec, physics: PhysicsParams | None = None, observer=None) -> TrialOutcome:
    """Run one trial in a fresh DIRECT client; every failure is a recorded outcome.

    ``observer(event, client, hand_body, object_body)``, if given, is called at the start of
    every phase (event = its name) and at the end of the hold (``"hold_end"``), e.g. to render
    the scene; it must not change the world.
    """
    t0 = time.perf_counter()

    def fail(reason: str, detail: str, info: dict | None = None, sim_time_s: float = 0.0) -> TrialOutcome:
        info = dict(info or {})
        run = info.pop("run", None)
        return TrialOutcome(spec=spec, outcome=reason, detail=detail, sim_time_s=sim_time_s,
                            wall_time_s=time.perf_counter() - t0, trace=run.trace() if run is not None else None,
                            **info)

    info: dict = {}
    try:
        return _attempt(spec, physics, observer, info, fail, t0)
    except ObserverError as exc:
        raise exc.__cause__ from None
    except Exception as exc:  # a bug must not end a sweep: recorded with its type, never a success
        info.pop("run", None)  # its trace may be what failed
        return fail("internal_error", f"{type(exc).__name__}: {exc}", info)


def _attempt(spec: TrialSpec, physics: PhysicsParams | None, observer, info: dict, fail, t0: float) -> TrialOutcome:
    try:
        make_object(spec.features())
    except InvalidObjectError as exc:
        return fail("invalid_object", str(exc))
    try:
        split(spec.grasp_class)
        hand = get_hand(spec.hand)
        closure = hand.plan(spec.grasp_class, plan_dims(spec))
    except (PlanningError, ValueError) as exc:  # HandError is a ValueError too
        return fail("ik_failed", str(exc))
    with Scene(physics or PhysicsParams()) as scene:
        try:
            out = _execute(scene, spec, hand, closure, info, observer)
        except TrialFailure as exc:
            return fail(exc.reason, exc.detail, info, scene.sim_time_s)
        # a pybullet API error (p.error) is a bug of ours, not the physics': run_trial records it
        # as an internal_error
    return TrialOutcome(**{**out.__dict__, "wall_time_s": time.perf_counter() - t0})
