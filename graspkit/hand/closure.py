"""From a grasp class and an object's dimensions to a joint-angle trajectory for the AR10.

``plan_closure`` follows the paper's deployment: the class gives the topology h; the object's
grasp dimension d_o gives the target closure d_vf = w1 d_o + w0 (``vf``); the fingertips then
follow the straight line d(alpha) = d_start + alpha (d_vf - d_start) while the middle and
proximal phalanges keep the shape the topology takes on such an object (the pose where the
simulated closure stopped on it): a two-level IK (``ik``) at every step. ``squeeze_mm`` closes
that much beyond the expected contact so that position-controlled servos press on the object.
Precision-prismatic closures on objects narrower than a fingertip pad finish head-on
(`graspkit.hand.head_on`): the pads' curl arcs would land them on such an object's edge.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .head_on import MIN_HEAD_ON_STEPS, contact_distance_mm, head_on_path, wants_head_on
from .ik import DistanceTask, PointTask, solve
from .kinematics import fk
from .model import FINGERS, JOINT_NAMES, LOWER_RAD, N_JOINTS, UPPER_RAD, HandError, angles_to_servo
from .presets import class_preset
from .presets import object_dims_cm as checked_dims_cm
from .vf import d_vf_mm, finger_alpha, vf_model

DEFAULT_STEPS = 20
DEFAULT_SQUEEZE_MM = 4.0
MIN_OVERSHOOT = 0.02  # the squeezed shape goes at least 2 % of the closing motion past contact
#: An object this much larger than the largest usable size is out of reach of the class.
RANGE_SLACK = 1.15


@dataclass(frozen=True)
class Trajectory:
    """A planned closure, ``steps`` samples from the start pose (alpha = 0) to the grasp.

    angles_rad (steps, 10) servo order; servo_targets (steps, 10) Maestro units [0.25 us];
    alpha (steps,) the completion scale; finger_alpha (steps, 5) per finger (FINGERS order);
    d_vf_mm (steps,) the straight-line closure d(alpha); d_vf_achieved_mm (steps,) what the
    IK reached; d_vf_target_mm the final closure; d_vf_contact_mm where the object should be
    touched (the fitted model, before the squeeze; face-on pads for a head-on finish); clamped:
    d_o was outside the class's usable range (above it: the model is extrapolated, up to 15 %;
    below it: the paper's path closes fully, a head-on finish stops squeeze_mm past the pads'
    face-on contact). approach: ``"shape"`` (the paper's closure throughout) or
    ``"head-on"`` (`graspkit.hand.head_on`); press_rad: the pose the actuators should press
    toward past the plan (None: the class's closing pose).
    """

    grasp_class: str
    object_dims_cm: tuple[float, float, float]
    d_o_mm: float
    angles_rad: np.ndarray
    servo_targets: np.ndarray
    alpha: np.ndarray
    finger_alpha: np.ndarray
    d_vf_mm: np.ndarray
    d_vf_achieved_mm: np.ndarray
    d_vf_target_mm: float
    d_vf_contact_mm: float
    ik_residual_mm: float
    clamped: bool
    fingers: tuple[str, ...] = field(default=FINGERS)
    approach: str = "shape"
    press_rad: np.ndarray | None = None

    @property
    def steps(self) -> int:
        return int(self.alpha.shape[0])

    @property
    def final_angles_rad(self) -> np.ndarray:
        return self.angles_rad[-1]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready values (lists, rounded)."""
        return {
            "grasp_class": self.grasp_class,
            "object_dims_cm": list(self.object_dims_cm),
            "d_o_mm": round(self.d_o_mm, 2),
            "d_vf_target_mm": round(self.d_vf_target_mm, 2),
            "d_vf_contact_mm": round(self.d_vf_contact_mm, 2),
            "ik_residual_mm": round(self.ik_residual_mm, 4),
            "clamped": self.clamped,
            "approach": self.approach,
            "fingers": list(self.fingers),
            "joints": list(JOINT_NAMES),  # the order of angles_rad and servo_targets (servo channels)
            "alpha": np.round(self.alpha, 4).tolist(),
            "finger_alpha": np.round(self.finger_alpha, 4).tolist(),
            "d_vf_mm": np.round(self.d_vf_mm, 2).tolist(),
            "angles_rad": np.round(self.angles_rad, 5).tolist(),
            "servo_targets": self.servo_targets.tolist(),
        }


def _past_contact(preset, start: np.ndarray, contact: np.ndarray, d_target: float, squeeze_mm: float) -> np.ndarray:
    """The contact shape continued along start -> contact until d_vf reaches ``d_target``
    (at least a little, so that every moving joint presses; at most 30 % further)."""
    if squeeze_mm <= 0:
        return contact
    grid = np.linspace(0.0, 0.3, 61)
    qs = np.clip(start + (1.0 + grid[:, None]) * (contact - start), LOWER_RAD, UPPER_RAD)
    d = d_vf_mm(preset, qs)
    hit = np.flatnonzero(d <= d_target)
    over = grid[hit[0]] if hit.size else grid[-1]
    return qs[max(int(np.searchsorted(grid, over)), int(np.searchsorted(grid, MIN_OVERSHOOT)))]


def plan_closure(grasp_class: str, object_dims_cm, steps: int = DEFAULT_STEPS, *,
                 squeeze_mm: float = DEFAULT_SQUEEZE_MM, head_on: bool | None = None) -> Trajectory:
    """Plan the AR10 closure of ``grasp_class`` on an object of (a, b, c) [cm].

    ``head_on``: finish the closure head-on (`graspkit.hand.head_on`, at least 6 steps); None
    (default) does so for precision-prismatic classes on objects narrower than a fingertip pad
    when steps allow, False never (the paper's closure throughout).

    Deterministic and side-effect free (the class's virtual-finger model is computed once per
    process). Raises HandError for an unknown class, bad dimensions, an object too large for
    the class's closure, or a head-on finish the class cannot take.
    """
    preset = class_preset(grasp_class)
    dims = checked_dims_cm(object_dims_cm)
    if not isinstance(steps, (int, np.integer, float)) or isinstance(steps, bool) or not np.isfinite(steps) \
            or int(steps) != steps or steps < 2:
        raise HandError(f"steps must be an integer >= 2, got {steps!r}")
    if not isinstance(squeeze_mm, (int, float, np.number)) or not np.isfinite(squeeze_mm) or squeeze_mm < 0:
        raise HandError(f"squeeze_mm must be a finite distance >= 0 [mm], got {squeeze_mm!r}")
    model = vf_model(grasp_class)
    d_o = preset.grasp_size_mm(dims)
    lo, hi = model.d_o_range_mm
    if d_o > hi * RANGE_SLACK:
        raise HandError(f"class {grasp_class} closes on {preset.dimension} sizes up to {hi:.0f} mm; "
                        f"this object's is {d_o:.0f} mm (a, b, c = {dims} cm)")
    clamped = not lo <= d_o <= hi
    start = np.asarray(preset.topology.start_rad)
    close = np.asarray(preset.topology.close_rad)
    d_start = float(d_vf_mm(preset, start))
    if d_o < lo:
        # smaller than anything the class was swept on: close all the way (the closure stops
        # on the object, if it is there, when executed)
        d_contact = d_target = float(d_vf_mm(preset, close))
        shape_end = close
    else:
        d_contact = float(model.d_vf_mm(d_o))  # extrapolated a little above the range
        d_target = d_contact - squeeze_mm
        if d_target <= 0:
            raise HandError(f"a {squeeze_mm:g} mm squeeze closes past the virtual fingers' contact distance "
                            f"({d_contact:.1f} mm for this object)")
        # the squeeze continues the closure past contact by the same fraction in d_vf and in
        # the phalanges' shape, so that every finger (the thumb too) presses on the object
        shape_end = _past_contact(preset, start, model.contact_pose(min(d_o, hi)), d_target, squeeze_mm)
    moving = [FINGERS.index(f) for f in preset.moving_fingers]
    active = [j for j in range(N_JOINTS) if start[j] != close[j]]
    chains_vf2 = [FINGERS.index(f) for f in preset.opposing]
    if preset.vf2_point == "tip":
        vf2 = tuple((c, 3, 1.0 / len(chains_vf2)) for c in chains_vf2)
    else:  # the middle phalanges' centres
        vf2 = tuple((c, k, 0.5 / len(chains_vf2)) for c in chains_vf2 for k in (1, 2))

    alphas = np.linspace(0.0, 1.0, int(steps))
    q = start.copy()
    angles, achieved, planned = [], [], []
    worst = 0.0
    for a in alphas:
        d = d_start + a * (d_target - d_start)
        shape = fk(start + a * (shape_end - start))  # low priority: the phalanges' shape
        low = [PointTask(c, k, tuple(shape.points_mm[c, k])) for c in moving for k in (1, 2)]
        res = solve(q, [DistanceTask(((0, 3, 1.0),), vf2, d)], low, active=active)
        q = res.angles_rad
        worst = max(worst, res.high_residual_mm)
        angles.append(q)
        achieved.append(float(d_vf_mm(preset, q)))
        planned.append(d)
    angles, achieved, planned = np.array(angles), np.array(achieved), np.array(planned)
    press = None
    if head_on is None:  # auto; a head-on finish needs MIN_HEAD_ON_STEPS samples
        head_on = wants_head_on(preset, d_o) and steps >= MIN_HEAD_ON_STEPS
    if head_on:
        hit = np.flatnonzero(achieved <= d_contact)  # the closing axis is taken where the paper's closure touches
        contact_pose = angles[int(hit[0]) if hit.size else -1]
        try:
            angles, planned, press, residual = head_on_path(preset, angles, achieved, planned, contact_pose, d_o,
                                                            int(steps), squeeze_mm)
        except ValueError as exc:
            raise HandError(str(exc)) from None
        worst = max(worst, residual)
        achieved = d_vf_mm(preset, angles)
        d_contact = contact_distance_mm(d_o)
        d_target = d_contact - squeeze_mm
    return Trajectory(grasp_class, dims, d_o, angles, angles_to_servo(angles), np.linspace(0.0, 1.0, len(angles)),
                      finger_alpha(preset, angles), planned, achieved, float(d_target), d_contact, worst, clamped,
                      approach="shape" if press is None else "head-on", press_rad=press)


def first_deployable(classes_in_order, object_dims_cm, **kwargs: Any) -> tuple[str | None, Trajectory | None, tuple[str, ...]]:
    """The first class, in the given order (e.g. by predicted probability), whose closure can
    be planned on an object of (a, b, c) [cm]: ``(class, trajectory, reasons the earlier
    classes were skipped)``; ``(None, None, reasons)`` if none can. This is how ``graspkit
    plan`` falls back from an argmax class the hand cannot size to the object."""
    reasons = []
    for grasp_class in classes_in_order:
        try:
            return grasp_class, plan_closure(grasp_class, object_dims_cm, **kwargs), tuple(reasons)
        except HandError as exc:
            reasons.append(f"{grasp_class}: {exc}")
    return None, None, tuple(reasons)
