"""Our AR10 model in pybullet: loader, a handle that drives the 10 actuated joints with the DIP
coupling applied in code (pybullet ignores URDF <mimic>), object primitives, and software-
rendered PNG previews (ER_TINY_RENDERER, works in DIRECT mode).

Units: pybullet works in metres; positions given to and returned by this module are in metres
unless a name says ``_mm``. The caller owns the client (``p.connect(p.DIRECT)``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from .model import DIP_OF, FINGERS, JOINT_NAMES, check_angles, dip_angle
from .shapes import Primitive
from .urdf import EFFORT_NM, URDF_PATH

Pose = tuple[tuple[float, float, float], tuple[float, float, float, float]]
IDENTITY_POSE: Pose = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))


@dataclass(frozen=True)
class BulletHand:
    """Handle on one AR10 body in one pybullet client."""

    client_id: int
    body_id: int
    joint_index: dict[str, int]  # URDF joint name -> pybullet joint index (= child link index)
    link_index: dict[str, int]  # link name -> pybullet link index (palm = -1)

    @property
    def actuated(self) -> list[int]:
        return [self.joint_index[n] for n in JOINT_NAMES]

    def force_limits(self) -> dict[int, float]:
        """The torque limit [N m] `drive` gives each driven joint at ``force_scale`` 1, by pybullet
        joint index: the 10 actuated ones and the coupled DIPs (which take their finger's)."""
        limits = {j: EFFORT_NM["thumb" if i < 2 else "finger"] for i, j in enumerate(self.actuated)}
        limits.update({self.joint_index[dip]: EFFORT_NM["finger"] for dip in DIP_OF})
        return limits

    def _coupled(self, q: np.ndarray) -> tuple[list[int], list[float]]:
        idx, val = list(self.actuated), [float(v) for v in q]
        for dip, pip_channel in DIP_OF.items():
            idx.append(self.joint_index[dip])
            val.append(float(dip_angle(q[pip_channel])))
        return idx, val

    def set_joints(self, angles_rad) -> None:
        """Teleport the 10 actuated joints (servo order) and their coupled DIPs (no dynamics).
        Angles beyond a joint's limits are clamped to them, as the servo saturates (non-finite
        angles or a wrong shape are a HandError)."""
        q = check_angles(angles_rad, clip=True)
        for j, v in zip(*self._coupled(q)):
            p.resetJointState(self.body_id, j, v, 0.0, physicsClientId=self.client_id)

    def drive(self, angles_rad, *, force_scale=1.0, max_velocity_rad_s: float | None = None) -> None:
        """Position-control targets for the 10 actuated joints; each DIP is targeted at the
        coupling of its PIP's *current* angle, like the real linkage. Call once per control
        step (the coupling follows the PIP as it moves or stalls on contact). ``force_scale``
        scales the force limits: one number, or one per actuated channel (a DIP takes its PIP's).
        Targets beyond a joint's limits are clamped to them, as a servo saturates."""
        q = check_angles(angles_rad, clip=True)
        idx, val = list(self.actuated), [float(v) for v in q]
        current = self.joints()
        scale = np.broadcast_to(np.asarray(force_scale, dtype=float), (len(idx),))
        scales = list(scale)
        for dip, pip_channel in DIP_OF.items():
            idx.append(self.joint_index[dip])
            val.append(float(dip_angle(current[pip_channel])))
            scales.append(scale[pip_channel])
        limits = self.force_limits()
        forces = [s * limits[j] for j, s in zip(idx, scales)]
        if max_velocity_rad_s is None:
            p.setJointMotorControlArray(self.body_id, idx, p.POSITION_CONTROL, targetPositions=val, forces=forces,
                                        physicsClientId=self.client_id)
            return
        for j, v, f in zip(idx, val, forces):  # the array call takes no velocity cap
            p.setJointMotorControl2(self.body_id, j, p.POSITION_CONTROL, targetPosition=v, force=f,
                                    maxVelocity=max_velocity_rad_s, physicsClientId=self.client_id)

    def joints(self) -> np.ndarray:
        """Current actuated joint angles (10,) [rad], servo order."""
        states = p.getJointStates(self.body_id, self.actuated, physicsClientId=self.client_id)
        return np.array([s[0] for s in states])

    def link_position(self, link: str) -> np.ndarray:
        """World position [m] of a link frame (not its centre of mass)."""
        if link == "palm":
            return np.array(p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client_id)[0])
        st = p.getLinkState(self.body_id, self.link_index[link], computeForwardKinematics=True,
                            physicsClientId=self.client_id)
        return np.array(st[4])

    def fingertips(self) -> np.ndarray:
        """Fingertip centres (5, 3) [m] in world, FINGERS order."""
        return np.array([self.link_position(f"{f}_tip") for f in FINGERS])

    def finger_of_link(self, link_index: int) -> str | None:
        """Which finger a pybullet link index belongs to (None for the palm)."""
        for name, idx in self.link_index.items():
            if idx == link_index:
                return None if name == "palm" else name.split("_")[0]
        return None

    def contact_forces(self, other_body: int) -> dict[str, float]:
        """Sum of normal forces [N] each finger (and the palm) applies to ``other_body``; needs a
        ``stepSimulation`` since the last change (contact points come from the solver)."""
        out = dict.fromkeys((*FINGERS, "palm"), 0.0)
        for c in p.getContactPoints(self.body_id, other_body, physicsClientId=self.client_id):
            out[self.finger_of_link(c[3]) or "palm"] += c[9]
        return out

    def near(self, other_body: int, margin_m: float = 0.0005) -> dict[str, bool]:
        """Which fingers (and the palm) have a collision shape within ``margin_m`` of ``other_body``."""
        out = dict.fromkeys((*FINGERS, "palm"), False)
        for c in p.getClosestPoints(self.body_id, other_body, margin_m, physicsClientId=self.client_id):
            out[self.finger_of_link(c[3]) or "palm"] = True
        return out

    def self_contacts(self, margin_m: float = 0.0) -> list[tuple[str, str, float]]:
        """Pairs of non-adjacent hand links closer than ``margin_m`` (negative = penetrating),
        from the collision shapes as they are now: (link a, link b, distance [m])."""
        names = {i: n for n, i in self.link_index.items()}
        parent = {self.joint_index[j]: p.getJointInfo(self.body_id, self.joint_index[j],
                                                      physicsClientId=self.client_id)[16]
                  for j in self.joint_index}
        out = []
        for pt in p.getClosestPoints(self.body_id, self.body_id, margin_m, physicsClientId=self.client_id):
            a, b = pt[3], pt[4]
            if a >= b or parent.get(b) == a or parent.get(a) == b:
                continue
            out.append((names.get(a, "palm"), names.get(b, "palm"), pt[8]))
        return out


def load_pybullet(client_id: int, base_pose: Pose = IDENTITY_POSE, *, fixed_base: bool = True,
                  self_collision: bool = True, friction: float = 1.0) -> BulletHand:
    """Load our AR10 into a connected pybullet client; returns a handle.

    ``base_pose`` = (position [m], quaternion xyzw) of the wrist frame. ``fixed_base=False``
    gives a free body for a floating wrist driven by a constraint. Self-collision excludes
    parent-child pairs.
    """
    flags = p.URDF_USE_SELF_COLLISION | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT if self_collision else 0
    body = p.loadURDF(str(URDF_PATH), base_pose[0], base_pose[1], useFixedBase=fixed_base, flags=flags,
                      physicsClientId=client_id)
    joint_index, link_index = {}, {"palm": -1}
    for i in range(p.getNumJoints(body, physicsClientId=client_id)):
        info = p.getJointInfo(body, i, physicsClientId=client_id)
        joint_index[info[1].decode()] = i
        link_index[info[12].decode()] = i
        p.changeDynamics(body, i, lateralFriction=friction, physicsClientId=client_id)
        if info[2] == p.JOINT_REVOLUTE:  # switch off the default velocity motors
            p.setJointMotorControl2(body, i, p.VELOCITY_CONTROL, force=0.0, physicsClientId=client_id)
    p.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=client_id)
    return BulletHand(client_id, body, joint_index, link_index)


def add_primitive(client_id: int, obj: Primitive, *, mass_kg: float = 0.0, base_pose: Pose = IDENTITY_POSE,
                  rgba=(0.3, 0.6, 0.9, 1.0), friction: float = 1.0) -> int:
    """Create ``obj`` (placed in the hand's wrist frame) as a pybullet body; ``base_pose`` is the
    wrist frame's world pose. ``mass_kg = 0`` makes it static. Returns the body id."""
    ext = np.asarray(obj.extent_mm) / 1000.0
    if obj.shape == "box":
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=(ext / 2).tolist(), physicsClientId=client_id)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=(ext / 2).tolist(), rgbaColor=rgba, physicsClientId=client_id)
    elif obj.shape == "cylinder":
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=ext[0] / 2, height=ext[2], physicsClientId=client_id)
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=ext[0] / 2, length=ext[2], rgbaColor=rgba,
                                  physicsClientId=client_id)
    else:
        col = p.createCollisionShape(p.GEOM_SPHERE, radius=ext[0] / 2, physicsClientId=client_id)
        vis = p.createVisualShape(p.GEOM_SPHERE, radius=ext[0] / 2, rgbaColor=rgba, physicsClientId=client_id)
    local_q = _quat_from_matrix(obj.rotation_matrix)
    pos, orn = p.multiplyTransforms(base_pose[0], base_pose[1], (np.asarray(obj.position_mm) / 1000.0).tolist(),
                                    local_q, physicsClientId=client_id)
    body = p.createMultiBody(mass_kg, col, vis, pos, orn, physicsClientId=client_id)
    p.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=client_id)
    return body


def _quat_from_matrix(r: np.ndarray) -> list[float]:
    """xyzw quaternion of a rotation matrix (Shepperd's method)."""
    tr = np.trace(r)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
        q = [0.0, 0.0, 0.0, (r[k, j] - r[j, k]) / s]
        q[i], q[j], q[k] = 0.25 * s, (r[j, i] + r[i, j]) / s, (r[k, i] + r[i, k]) / s
    return [float(v) for v in q]


def render_rgb(client_id: int, *, target_m=(-0.015, 0.04, 0.14), distance_m: float = 0.42, yaw_deg: float = 150.0,
               pitch_deg: float = -20.0, width: int = 480, height: int = 400) -> np.ndarray:
    """An RGB image (height, width, 3) uint8 of the scene from pybullet's software renderer.

    The camera's up axis is the wrist frame's z (the fingers point up)."""
    view = p.computeViewMatrixFromYawPitchRoll(list(target_m), distance_m, yaw_deg, pitch_deg, 0.0, 2,
                                               physicsClientId=client_id)
    proj = p.computeProjectionMatrixFOV(40.0, width / height, 0.01, 2.0, physicsClientId=client_id)
    img = p.getCameraImage(width, height, view, proj, renderer=p.ER_TINY_RENDERER, physicsClientId=client_id)
    return np.asarray(img[2], dtype=np.uint8).reshape(height, width, 4)[..., :3]


def render_class(grasp_class: str, dims_cm=None, *, width: int = 480, height: int = 400,
                 yaw_deg: float = 215.0, pitch_deg: float = -25.0) -> np.ndarray:
    """A software-rendered RGB preview of a class's planned grasp on its object (canonical
    size unless ``dims_cm``), in a private DIRECT client."""
    from .closure import plan_closure
    from .presets import class_preset

    preset = class_preset(grasp_class)
    dims = preset.canonical_cm if dims_cm is None else tuple(dims_cm)
    q = plan_closure(grasp_class, dims).final_angles_rad
    cid = p.connect(p.DIRECT)
    try:
        hand = load_pybullet(cid)
        hand.set_joints(q)
        add_primitive(cid, preset.place(dims))
        return render_rgb(cid, target_m=(-0.015, 0.035, 0.14), distance_m=0.30, yaw_deg=yaw_deg,
                          pitch_deg=pitch_deg, width=width, height=height)
    finally:
        p.disconnect(cid)


def fk_error_mm(n: int = 20, seed: int = 0) -> float:
    """Largest distance [mm] between our numpy FK and pybullet's for every link frame over
    ``n`` random poses within the limits."""
    from .kinematics import hand_kinematics
    from .model import LOWER_RAD, UPPER_RAD

    hk = hand_kinematics()
    cid = p.connect(p.DIRECT)
    try:
        hand = load_pybullet(cid, self_collision=False)
        worst = 0.0
        for q in np.random.default_rng(seed).uniform(LOWER_RAD, UPPER_RAD, size=(n, len(JOINT_NAMES))):
            hand.set_joints(q)
            pose = hk.fk(q)
            for c in range(len(FINGERS)):
                for k, link in enumerate(hk.link_names[c]):
                    worst = max(worst, float(np.abs(1000.0 * hand.link_position(link) - pose.points_mm[c, k]).max()))
        return worst
    finally:
        p.disconnect(cid)
