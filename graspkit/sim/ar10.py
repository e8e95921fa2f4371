"""Adapter from our AR10 model (`graspkit.hand`) to the trial's `SimHand` protocol.

The hand package owns the model (URDF, presets, DIP coupling, IK); this adapter only loads it
as a floating body, names the FSR links (each finger's distal phalanx), and turns the hand's
planned closure into a `Closure`: the planned joint path for alpha in [0, 1] (the class's
start pose to the IK solution for the object's grasp size), followed by the class's closing
pose, which deliberately overshoots the object, as the pose the actuators press toward when
the fingertips have not yet felt the object at alpha = 1 (a head-on finish,
`graspkit.hand.head_on`, presses on along its closing axis instead).

Fingertip friction: the hand is loaded with lateral friction 1.0 on every link; Bullet
multiplies coefficients, so each object carries the pair coefficient of the documented table in
`graspkit.sim.objects`.
"""

from __future__ import annotations

import numpy as np

from ..hand import bullet
from ..hand.closure import plan_closure
from ..hand.model import (
    FINGER_CHANNELS,
    FINGERS,
    LOWER_RAD,
    UPPER_RAD,
    HandError,
)
from ..hand.presets import PALM_FRONT_MM, class_preset, vf_points_mm
from ..hand.urdf import FINGER_RADIUS_MM, PALM_BOXES_MM
from ..taxonomy import split
from .hands import Closure, PlanningError

#: Joint-path samples of the planned closure.
PLAN_STEPS = 12
#: Curl the fingers a precision class does not move (the presets leave them extended, where a
#: table-top pinch drives them into the table).
TUCK_IDLE = True
TUCKED_RAD = (1.40, 1.60)  # (MCP, PIP) of a tucked finger; the thumb is never idle
#: Let `graspkit.hand.plan_closure` finish rp closures on objects narrower than a pad head-on
#: (`graspkit.hand.head_on`); False: the paper's closure throughout.
HEAD_ON = True


class _LoadedAR10:
    def __init__(self, handle: bullet.BulletHand):
        self.handle = handle
        self.body_id = handle.body_id
        self.tip_links = {f: handle.link_index[f"{f}_distal"] for f in FINGERS}

    def set_targets(self, angles_rad: np.ndarray, force_scale=1.0) -> None:
        self.handle.drive(angles_rad, force_scale=force_scale)

    def reset(self, angles_rad: np.ndarray) -> None:
        self.handle.set_joints(angles_rad)

    def angles(self) -> np.ndarray:
        return self.handle.joints()

    def force_limits(self) -> dict[int, float]:
        return self.handle.force_limits()

    def fingertip_positions(self) -> dict[str, np.ndarray]:
        return dict(zip(FINGERS, self.handle.fingertips()))


class AR10Hand:
    """Our AR10 model as a `SimHand`."""

    name = "ar10"
    fingers = FINGERS
    finger_joints = FINGER_CHANNELS
    palm_point_m = (PALM_BOXES_MM[0][1][0] / 1000.0, PALM_FRONT_MM / 1000.0, PALM_BOXES_MM[0][1][2] / 1000.0)
    palm_normal = (0.0, 1.0, 0.0)
    tip_radius_m = FINGER_RADIUS_MM / 1000.0  # the pads' radius (the thumb's is 0.5 mm more)
    lower_rad = LOWER_RAD
    upper_rad = UPPER_RAD

    def load(self, client: int, position_m: np.ndarray, orientation_xyzw: np.ndarray) -> _LoadedAR10:
        pose = (tuple(float(v) for v in position_m), tuple(float(v) for v in orientation_xyzw))
        return _LoadedAR10(bullet.load_pybullet(client, pose, fixed_base=False, friction=1.0))

    def object_in_hand(self, grasp_class: str, dims_cm: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
        """Where the class's preset holds an object of (a, b, c) cm: its centre [m] and the
        rotation from the object frame (x, y, z = a, b, c) to the wrist (URDF base) frame."""
        try:
            preset = class_preset(grasp_class)
            prim = preset.place(dims_cm)
        except HandError as exc:
            raise PlanningError(str(exc)) from None
        rot = prim.rotation_matrix
        cols = [rot[:, preset.local_dims.index(axis)] for axis in "abc"]
        return np.asarray(prim.position_mm) / 1000.0, np.column_stack(cols)

    def virtual_fingers(self, grasp_class: str, angles_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """VF1 (thumb tip) and VF2 (the class's opposing points, `graspkit.hand.presets.vf_points_mm`)
        in the wrist (URDF base) frame [m] for a joint pose."""
        vf1, vf2 = vf_points_mm(class_preset(grasp_class), np.asarray(angles_rad, dtype=float))
        return np.asarray(vf1) / 1000.0, np.asarray(vf2) / 1000.0

    def plan(self, grasp_class: str, dims_cm: tuple[float, float, float]) -> Closure:
        try:
            preset = class_preset(grasp_class)
            traj = plan_closure(grasp_class, dims_cm, steps=PLAN_STEPS, head_on=None if HEAD_ON else False)
        except HandError as exc:
            raise PlanningError(str(exc)) from None
        path = np.asarray(traj.angles_rad, dtype=float)
        d_vf = float(traj.d_vf_target_mm)
        # a head-on finish presses on along the closing axis; otherwise toward the class's closing pose
        press = np.asarray(preset.topology.close_rad if traj.press_rad is None else traj.press_rad, dtype=float)
        if TUCK_IDLE and split(grasp_class).type in ("rp", "rc"):
            # fingers a precision grasp does not use are curled out of the way, as a human's are
            for finger in FINGERS:
                if finger not in preset.moving_fingers:
                    channels = list(FINGER_CHANNELS[finger])  # (MCP, PIP)
                    path[:, channels] = TUCKED_RAD
                    press[channels] = TUCKED_RAD
        opposing = tuple(f for f in FINGERS if f == "thumb" or f in preset.opposing)
        return Closure(angles_rad=path, active_fingers=opposing, d_vf_mm=d_vf, press_rad=press,
                       moving_fingers=preset.moving_fingers)
