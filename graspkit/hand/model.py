"""The AR10 joint table: the 10 actuated joints in servo-channel order, their limits, the DIP
coupling, and the conversion between joint angles and Pololu Maestro servo targets.

Facts from the AR10 ROS description (see ``ar10_facts.md`` in the shared reference): channel =
joint index; ``target = 8000 - 3500 (theta - theta_min) / span`` so that 8000 is open
(theta_min) and 4500 is closed (theta_min + span); the DIP of each finger follows its PIP as
``theta_DIP = 0.49 theta_PIP + 0.16``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..exceptions import GraspkitError


class HandError(GraspkitError, ValueError):
    """A hand request cannot be met: bad joint vector, unknown class, object out of reach..."""


#: Fingers in the order used for per-finger values (completion alpha, fingertips).
FINGERS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "little")

SERVO_OPEN = 8000.0  # target at theta_min [0.25 us]
SERVO_STROKE = 3500.0  # target change over the span [0.25 us]
#: Targets accepted for this hand [0.25 us]. The reference facts give the Maestro's usable range
#: as 4200-7950, but the lab's ROS presets send 8200 ("open", "home") on most channels, so we
#: accept up to 8200 to read those presets; anything above SERVO_OPEN lies beyond theta_min and
#: `servo_to_angles` clamps it to the limit. `angles_to_servo` never emits more than 8000.
SERVO_USABLE = (4200.0, 8200.0)

DIP_GAIN = 0.49
DIP_OFFSET_RAD = 0.16
DIP_LIMITS_RAD = (0.35, 1.39)


@dataclass(frozen=True)
class Joint:
    """One actuated joint: servo channel, URDF name, limits [rad] and servo mapping [rad]."""

    channel: int
    name: str
    finger: str
    lower_rad: float
    upper_rad: float
    servo_min_rad: float  # theta_min of the servo mapping (target 8000)
    servo_span_rad: float  # theta span over 3500 target units


def _joints() -> tuple[Joint, ...]:
    out = [
        Joint(0, "thumb_rotation", "thumb", 0.85, 2.15, 0.85, 1.30),
        Joint(1, "thumb_flexion", "thumb", 0.34, 1.50, 0.34, 1.16),
    ]
    for k, finger in enumerate(("little", "ring", "middle", "index")):
        # MCP limits are the URDF's (0.17..1.57); its servo span 1.43 reaches 1.60, so the
        # fully flexed MCP is at target 4573, not 4500.
        out.append(Joint(2 + 2 * k, f"{finger}_mcp", finger, 0.17, 1.57, 0.17, 1.43))
        out.append(Joint(3 + 2 * k, f"{finger}_pip", finger, 0.52, 1.74, 0.52, 1.22))
    return tuple(out)


JOINTS: tuple[Joint, ...] = _joints()
N_JOINTS = len(JOINTS)
JOINT_NAMES: tuple[str, ...] = tuple(j.name for j in JOINTS)
LOWER_RAD = np.array([j.lower_rad for j in JOINTS])
UPPER_RAD = np.array([j.upper_rad for j in JOINTS])
_SERVO_MIN = np.array([j.servo_min_rad for j in JOINTS])
_SERVO_SPAN = np.array([j.servo_span_rad for j in JOINTS])
#: Coupled (DIP joint name, PIP channel) pairs.
DIP_OF: dict[str, int] = {f"{f}_dip": JOINT_NAMES.index(f"{f}_pip") for f in ("little", "ring", "middle", "index")}
#: Channels of each finger's joints.
FINGER_CHANNELS: dict[str, tuple[int, ...]] = {
    f: tuple(j.channel for j in JOINTS if j.finger == f) for f in FINGERS
}


def check_angles(angles_rad: np.ndarray | list, *, clip: bool = False) -> np.ndarray:
    """Validate a joint vector (or a stack of them, shape (..., 10)) in radians.

    Outside the limits by more than 1e-6 rad is an error unless ``clip`` (then it is clamped).
    """
    q = np.asarray(angles_rad, dtype=float)
    if q.shape[-1:] != (N_JOINTS,):
        raise HandError(f"expected {N_JOINTS} joint angles (servo order), got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise HandError("joint angles must be finite numbers")
    if clip:
        return np.clip(q, LOWER_RAD, UPPER_RAD)
    flat = q.reshape(-1, N_JOINTS)
    bad = (flat < LOWER_RAD - 1e-6) | (flat > UPPER_RAD + 1e-6)
    if np.any(bad):
        row, idx = (int(v) for v in np.argwhere(bad)[0])
        raise HandError(
            f"joint {idx} ({JOINT_NAMES[idx]}) = {flat[row, idx]:.4f} rad is outside its limits "
            f"[{LOWER_RAD[idx]:.2f}, {UPPER_RAD[idx]:.2f}]"
        )
    return q


def clip_angles(angles_rad: np.ndarray) -> np.ndarray:
    return np.clip(angles_rad, LOWER_RAD, UPPER_RAD)


def dip_angle(pip_rad: np.ndarray | float) -> np.ndarray:
    """The DIP angle the AR10's linkage sets for a PIP angle [rad]."""
    return np.clip(DIP_GAIN * np.asarray(pip_rad, dtype=float) + DIP_OFFSET_RAD, *DIP_LIMITS_RAD)


def angles_to_servo(angles_rad: np.ndarray | list) -> np.ndarray:
    """Servo targets [0.25 us] for joint angles [rad], shape (..., 10); vectorized.

    target = 8000 - 3500 (theta - theta_min) / span, rounded to the Maestro's integer units.
    """
    q = check_angles(angles_rad)
    return np.rint(SERVO_OPEN - SERVO_STROKE * (q - _SERVO_MIN) / _SERVO_SPAN).astype(int)


def servo_to_angles(targets: np.ndarray | list, *, clip: bool = True) -> np.ndarray:
    """Joint angles [rad] for servo targets [0.25 us], shape (..., 10); the inverse mapping.

    Targets outside the hand's usable 4200-8200 are an error; targets inside it but beyond a
    joint's limits (8200 = "open" in the ROS presets) are clamped to the limit when ``clip``.
    """
    t = np.asarray(targets, dtype=float)
    if t.shape[-1:] != (N_JOINTS,):
        raise HandError(f"expected {N_JOINTS} servo targets, got shape {t.shape}")
    if not np.all(np.isfinite(t)) or np.any((t < SERVO_USABLE[0]) | (t > SERVO_USABLE[1])):
        raise HandError(f"servo targets must lie in {SERVO_USABLE[0]:.0f}..{SERVO_USABLE[1]:.0f}; got {t.tolist()}")
    q = _SERVO_MIN + (SERVO_OPEN - t) * _SERVO_SPAN / SERVO_STROKE
    return clip_angles(q) if clip else q
