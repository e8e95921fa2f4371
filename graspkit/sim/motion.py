"""The mutable state of one running trial: stepping, the wrist and finger commands, the
simulated FSRs, the physics-instability checks and the trace (used by `graspkit.sim.trial`)."""

from __future__ import annotations

import numpy as np
import pybullet as p

from .hands import Closure, LoadedHand, SimHand
from .planning import base_frame
from .records import PHASES, Trace, TrialSpec
from .scene import TABLE_HALF_EXTENTS_M, Scene


class TrialFailure(Exception):
    """A trial ends early with a recorded failure reason."""

    def __init__(self, reason: str, detail: str):
        super().__init__(detail)
        self.reason, self.detail = reason, detail


#: An object further than this from the table's centre along x or y (or below -0.5 m, above 2 m) has left the scene.
SCENE_HALF_WIDTH_M = 1.0


class ObserverError(Exception):
    """An exception raised by the caller's observer (``run_trial`` lets its cause through)."""


def min_jerk(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)


class TrialRun:
    """The mutable state of one trial while it runs (never leaves `run_trial`)."""

    def __init__(self, scene: Scene, spec: TrialSpec, hand: SimHand, loaded: LoadedHand, closure: Closure,
                 wrist_cid: int, orientation: np.ndarray, observer=None):
        self.scene, self.spec, self.prm = scene, spec, spec.params
        self.hand, self.loaded, self.closure = hand, loaded, closure
        self.cid, self.wrist_cid, self.orientation = scene.client, wrist_cid, orientation
        self.fingers = tuple(hand.fingers)
        self.alpha = {f: 0.0 for f in self.fingers}
        self.stopped = {f: False for f in self.fingers}
        self.wrist = np.zeros(3)
        self.steps = 0
        self._phase = 0
        self.observer = observer
        self.fsr = np.zeros(len(self.fingers))
        self.obj_contact: dict[int, float] = {}
        # until the first sensor period: trace rows may come first when the periods differ
        pos, orn = p.getBasePositionAndOrientation(scene.object_id, physicsClientId=self.cid)
        self.obj_pos, self.obj_orn = np.array(pos), np.array(orn)
        self.rows: list[tuple] = []
        self._squeezing = False
        self.n_joints = closure.angles_rad.shape[1]
        # the non-back-drivable actuators' ratchet (TrialParams.back_drivable), set by hold_fingers
        self.held: np.ndarray | None = None
        self.drive_dir = np.sign(np.round(closure.at(closure.max_alpha) - closure.at(0.0), 6))

    @property
    def phase(self) -> int:
        return self._phase

    @phase.setter
    def phase(self, value: int) -> None:
        self._phase = value
        self.notify(PHASES[value])

    def notify(self, event: str) -> None:
        if self.observer is not None:
            try:
                self.observer(event, self.cid, self.loaded.body_id, self.scene.object_id)
            except Exception as exc:  # the caller's bug, not the trial's: run_trial re-raises it
                raise ObserverError(exc) from exc

    # -- actuation ----------------------------------------------------------------------------
    def move_wrist(self, position: np.ndarray) -> None:
        self.wrist = np.asarray(position, float)
        p.changeConstraint(self.wrist_cid, jointChildPivot=list(self.wrist), jointChildFrameOrientation=list(
            self.orientation), maxForce=self.prm.wrist_max_force_n, physicsClientId=self.cid)

    def command_fingers(self, squeeze: bool = False) -> None:
        q = self.closure.at(0.0).astype(float)  # joints no finger owns keep their open pose
        for f in self.fingers:
            idx = list(self.hand.finger_joints[f])
            alpha = self.alpha[f] + (self.prm.squeeze_alpha if squeeze and self.stopped[f] else 0.0)
            q[idx] = self.closure.at(alpha)[idx]
        q = np.clip(q, self.hand.lower_rad, self.hand.upper_rad)
        self._squeezing = squeeze
        if self.held is None:
            self.loaded.set_targets(q)
            return
        # leadscrew ratchet: a joint follows its actuator's drive direction at the stall force;
        # pushed back past the furthest it got, it is driven back there, stiffly
        measured = self.loaded.angles()
        d = self.drive_dir
        self.held = np.where(d > 0, np.maximum(self.held, measured), np.where(d < 0, np.minimum(self.held, measured),
                                                                              self.held))
        pushed_back = np.where(d != 0, d * (self.held - measured), np.abs(self.held - measured))
        pushed_back = pushed_back > self.prm.ratchet_tolerance_rad
        self.loaded.set_targets(np.where(pushed_back, self.held, q),
                                force_scale=np.where(pushed_back, self.prm.holding_force_scale, 1.0))

    def hold_fingers(self, on: bool) -> None:
        """Engage (from the squeeze on) or release the leadscrew ratchet; no-op for back-drivable
        actuators (`TrialParams.back_drivable`)."""
        if on and not self.prm.back_drivable:
            self.held = self.loaded.angles()
        else:
            self.held = None

    # -- sensing ------------------------------------------------------------------------------
    def sense(self) -> None:
        body, obj = self.loaded.body_id, self.scene.object_id
        per_link: dict[int, float] = {}
        self.obj_contact = {}
        for c in p.getContactPoints(bodyA=body, physicsClientId=self.cid):
            if c[2] == body:
                continue
            per_link[c[3]] = per_link.get(c[3], 0.0) + c[9]
            if c[2] == obj:
                self.obj_contact[c[3]] = self.obj_contact.get(c[3], 0.0) + c[9]
        self.fsr = np.array([per_link.get(self.loaded.tip_links[f], 0.0) for f in self.fingers])
        pos, orn = p.getBasePositionAndOrientation(obj, physicsClientId=self.cid)
        lin, ang = p.getBaseVelocity(obj, physicsClientId=self.cid)
        hlin, _ = p.getBaseVelocity(body, physicsClientId=self.cid)
        vals = np.concatenate([pos, orn, lin, ang, hlin, self.fsr])
        if not np.all(np.isfinite(vals)):
            raise TrialFailure("physics_instability", f"non-finite state in phase {PHASES[self.phase]}")
        v_max = self.prm.max_speed_m_s
        if np.linalg.norm(lin) > v_max or np.linalg.norm(hlin) > v_max or np.linalg.norm(ang) > self.prm.max_spin_rad_s:
            raise TrialFailure("physics_instability", f"velocity blow-up in phase {PHASES[self.phase]} "
                           f"(object {np.linalg.norm(lin):.1f} m/s, hand {np.linalg.norm(hlin):.1f} m/s)")
        if abs(pos[0]) > SCENE_HALF_WIDTH_M or abs(pos[1]) > SCENE_HALF_WIDTH_M or not -0.5 < pos[2] < 2.0:
            hx, hy, _ = TABLE_HALF_EXTENTS_M
            if pos[2] < 0 and abs(pos[0]) < hx and abs(pos[1]) < hy:  # below the top, inside its edges
                raise TrialFailure("physics_instability", f"the object passed through the table in phase "
                                   f"{PHASES[self.phase]}")
            # at a plausible speed (checked above) it was pushed or rolled off the table, or fell
            raise TrialFailure("drop", f"the object fell off the table in phase {PHASES[self.phase]}")
        self.obj_pos, self.obj_orn = np.array(pos), np.array(orn)

    def step(self, n: int, on_sense=None) -> None:
        for _ in range(n):
            p.stepSimulation(physicsClientId=self.cid)
            self.steps += 1
            # from the step count, as a finished trial reports it (a running sum drifts in the last bits)
            self.scene.sim_time_s = self.steps * self.scene.physics.time_step_s
            if self.steps % self.prm.sensor_period_steps == 0:
                self.sense()
                if self.held is not None:
                    self.command_fingers(self._squeezing)
                if on_sense is not None:
                    on_sense()
            if self.spec.keep_trace and self.steps % self.prm.trace_period_steps == 0:
                self.rows.append((self.steps * self.scene.physics.time_step_s, self.phase, *self.obj_pos,
                                  *self.obj_orn, *self.wrist, *self.fsr, sum(self.obj_contact.values()),
                                  *(self.alpha[f] for f in self.fingers)))

    def n_steps(self, seconds: float) -> int:
        return max(1, int(round(seconds / self.scene.physics.time_step_s)))

    def move_wrist_over(self, start: np.ndarray, end: np.ndarray, seconds: float, on_sense=None) -> None:
        n = self.n_steps(seconds)
        for i in range(1, n + 1):
            self.move_wrist(start + (end - start) * min_jerk(i / n))
            self.step(1, on_sense)

    def wrist_error(self) -> float:
        pos, _ = base_frame(self.cid, self.loaded.body_id)
        return float(np.linalg.norm(pos - self.wrist))

    def trace(self) -> Trace | None:
        if not self.spec.keep_trace:
            return None
        k = len(self.fingers)
        a = np.array(self.rows, dtype=float).reshape(-1, 13 + 2 * k)
        return Trace(fingers=self.fingers, t_s=a[:, 0], phase=a[:, 1].astype(int), object_pos_m=a[:, 2:5],
                     object_quat_xyzw=a[:, 5:9], wrist_pos_m=a[:, 9:12], fsr_n=a[:, 12:12 + k],
                     contact_n=a[:, 12 + k], alpha=a[:, 13 + k:])
