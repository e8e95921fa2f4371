"""A two-jaw parallel gripper implementing `SimHand`: the reference hand of the tests.

It is deliberately simple (a palm box and two prismatic jaws) so that the trial machinery can
be tested independently of the AR10 model. Frame as the AR10's: z along the fingers, the jaws
close along x (the "thumb" jaw at -x moves toward +x). Joint values are jaw travels in metres.
Masses: palm 300 g, jaws 50 g each; jaw force limit 15 N (a small hobby gripper).
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from ..taxonomy import split
from .hands import Closure, PlanningError

PALM_HALF_M = (0.05, 0.015, 0.02)
JAW_HALF_M = (0.006, 0.012, 0.03)
MAX_GAP_M = 0.10  # jaw inner faces at zero travel
JAW_FORCE_N = 15.0
#: Commanded overlap beyond the object's width, so that the jaws press on it [m].
SQUEEZE_M = 0.01


class _Loaded:
    def __init__(self, client: int, body: int):
        self.client, self.body_id = client, body
        self.tip_links = {"thumb": 0, "finger": 1}

    def set_targets(self, angles_rad: np.ndarray, force_scale=1.0) -> None:
        forces = JAW_FORCE_N * np.broadcast_to(np.asarray(force_scale, dtype=float), (2,))
        p.setJointMotorControlArray(self.body_id, [0, 1], p.POSITION_CONTROL, targetPositions=list(angles_rad),
                                    forces=[float(f) for f in forces], physicsClientId=self.client)

    def reset(self, angles_rad: np.ndarray) -> None:
        for j, q in enumerate(angles_rad):
            p.resetJointState(self.body_id, j, float(q), physicsClientId=self.client)

    def force_limits(self) -> dict[int, float]:
        return {0: JAW_FORCE_N, 1: JAW_FORCE_N}

    def angles(self) -> np.ndarray:
        return np.array([s[0] for s in p.getJointStates(self.body_id, [0, 1], physicsClientId=self.client)])

    def fingertip_positions(self) -> dict[str, np.ndarray]:
        states = p.getLinkStates(self.body_id, [0, 1], physicsClientId=self.client)
        inner = (JAW_HALF_M[0], -JAW_HALF_M[0])  # the jaws' inner faces
        out = {}
        for name, s, dx in zip(self.tip_links, states, inner):
            rot = np.array(p.getMatrixFromQuaternion(s[1])).reshape(3, 3)
            out[name] = np.array(s[0]) + rot @ np.array([dx, 0.0, JAW_HALF_M[2] * 0.5])
        return out


class ParallelGripper:
    """Two parallel jaws; every grasp class is a pinch across the class's closure dimension."""

    name = "parallel"
    fingers = ("thumb", "finger")
    finger_joints = {"thumb": (0,), "finger": (1,)}
    palm_point_m = (0.0, 0.0, PALM_HALF_M[2])
    palm_normal = (0.0, 0.0, 1.0)
    tip_radius_m = 0.0  # the tip points are the jaws' inner faces
    lower_rad = np.array([0.0, 0.0])
    upper_rad = np.array([MAX_GAP_M / 2, MAX_GAP_M / 2])

    def load(self, client: int, position_m: np.ndarray, orientation_xyzw: np.ndarray) -> _Loaded:
        palm = p.createCollisionShape(p.GEOM_BOX, halfExtents=PALM_HALF_M, physicsClientId=client)
        jaw = p.createCollisionShape(p.GEOM_BOX, halfExtents=JAW_HALF_M, physicsClientId=client)
        z = PALM_HALF_M[2] + JAW_HALF_M[2]
        x = MAX_GAP_M / 2 + JAW_HALF_M[0]
        body = p.createMultiBody(
            baseMass=0.3, baseCollisionShapeIndex=palm, basePosition=list(position_m),
            baseOrientation=list(orientation_xyzw),
            linkMasses=[0.05, 0.05], linkCollisionShapeIndices=[jaw, jaw], linkVisualShapeIndices=[-1, -1],
            linkPositions=[[-x, 0, z], [x, 0, z]], linkOrientations=[[0, 0, 0, 1]] * 2,
            linkInertialFramePositions=[[0, 0, 0]] * 2, linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2,
            linkParentIndices=[0, 0], linkJointTypes=[p.JOINT_PRISMATIC] * 2,
            linkJointAxis=[[1, 0, 0], [-1, 0, 0]], physicsClientId=client,
        )
        for link in (-1, 0, 1):
            p.changeDynamics(body, link, lateralFriction=1.0, physicsClientId=client)
        for j in (0, 1):
            p.changeDynamics(body, j, jointLowerLimit=0.0, jointUpperLimit=MAX_GAP_M / 2, physicsClientId=client)
        return _Loaded(client, body)

    def plan(self, grasp_class: str, dims_cm: tuple[float, float, float]) -> Closure:
        from .approach import closure_width_cm

        try:
            width_m = closure_width_cm(split(grasp_class), dims_cm) / 100.0
        except ValueError as exc:
            raise PlanningError(str(exc)) from None
        if not np.isfinite(width_m) or width_m <= 0 or width_m > MAX_GAP_M - 0.005:
            raise PlanningError(f"a {width_m * 100:.1f} cm wide grasp does not fit the {MAX_GAP_M * 100:.0f} cm jaws")
        travel = min((MAX_GAP_M - width_m + SQUEEZE_M) / 2, MAX_GAP_M / 2)
        alphas = np.linspace(0.0, 1.0, 21)[:, None]
        return Closure(angles_rad=alphas * np.array([travel, travel]), active_fingers=self.fingers,
                       d_vf_mm=width_m * 1000.0, press_rad=np.array([MAX_GAP_M / 2, MAX_GAP_M / 2]))
