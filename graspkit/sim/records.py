"""Values of a simulated trial: what to run (`TrialSpec`), how (`TrialParams`), what happened
(`TrialOutcome` with its `Trace`). All frozen; traces are numpy arrays compared with
`Trace.equals` (array equality, used by the determinism tests)."""

from __future__ import annotations

import numbers
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

#: Outcomes: success, or one failure reason.
FAILURE_REASONS: tuple[str, ...] = (
    "no_contact", "slip", "drop", "physics_instability", "timeout", "ik_failed", "invalid_object", "internal_error",
)
OUTCOMES: tuple[str, ...] = ("success", *FAILURE_REASONS)
#: Phases of a trial, in order; `Trace.phase` holds their indices.
PHASES: tuple[str, ...] = ("settle", "approach", "close", "squeeze", "lift", "hold", "place", "release")


@dataclass(frozen=True)
class TrialParams:
    """Timings [s], distances [m], forces [N] of one trial (the state machine of `trial.py`).

    fsr_threshold_n: a fingertip's FSR "feels contact" at this normal force (the lab's 1 N).
    close_duration_s: alpha goes 0 -> 1 in this time (the AR10's 100:1 actuators take about
    2-3 s for a full 20 mm stroke; a grasp uses part of it). squeeze_alpha: once a finger has
    felt contact its target moves this fraction of its closing stroke further, so the stalled
    actuator presses with its force limit (the real servos are position-controlled and not
    back-drivable). lift_m / lift_duration_s: wrist lift. hold_s: the hold checked after it.
    min_lift_m: the object must rise at least this much. slip_limit_m: relative motion of the
    object in the hand above this is a slip (the lab used 4 cm sideways; we count 3 cm in any
    direction, the stricter test). position_noise_m / yaw_noise_rad: standard deviations of the
    object's placement error (the camera's localization), drawn from the trial seed and the
    object's id (`TrialSpec.placement_error`). wrist_max_force_n: force (and torque, N m) cap of
    the wrist constraint, above the Sawyer's 4 kg payload.

    back_drivable: True (default) gives plain pybullet position motors, which yield at their force
    limit. False models the AR10's leadscrew actuators, which a load cannot push back: from the
    squeeze on, a joint moves freely in the direction its actuator drives
    it (at most at its stall force), while a joint pushed back by more than
    `ratchet_tolerance_rad` from the furthest it got is driven back there with
    `holding_force_scale` x its force limit (the leadscrew's static friction, not the motor,
    holds it). It held less often than the plain motors in our sweeps, so it is not the default.
    (Locking the fingers rigidly at their measured angles instead would release the squeeze,
    since rigid contacts keep no preload: the ratchet keeps the stall force pressing.)
    """

    fsr_threshold_n: float = 1.0
    settle_min_s: float = 0.2
    settle_max_s: float = 1.0
    settle_poll_s: float = 0.05  # how often a settling object is checked for rest
    rest_speed_m_s: float = 0.005  # the object is at rest below this speed and spin
    rest_spin_rad_s: float = 0.05
    approach_duration_s: float = 0.5
    approach_dwell_s: float = 0.1  # the wrist settles at the grasp pose before the closure
    close_duration_s: float = 1.5
    squeeze_alpha: float = 0.15
    squeeze_s: float = 0.3
    lift_m: float = 0.12
    lift_duration_s: float = 1.2
    hold_s: float = 2.0
    place_duration_s: float = 1.0
    release_s: float = 0.5
    min_lift_m: float = 0.10
    slip_limit_m: float = 0.03
    position_noise_m: float = 0.003
    yaw_noise_rad: float = 0.05
    wrist_max_force_n: float = 100.0
    wrist_tolerance_m: float = 0.01
    sensor_period_steps: int = 4  # FSRs and the closing targets update at 60 Hz
    trace_period_steps: int = 8  # trace rows at 30 Hz
    max_speed_m_s: float = 5.0  # faster than this is a physics blow-up
    max_spin_rad_s: float = 200.0  # so is spinning faster than this (fixed: it no longer follows max_speed_m_s)
    drop_after_s: float = 0.2  # no hand contact this long during lift or hold is a drop
    place_height_m: float = 0.003  # the object is set down this far above where it was grasped
    place: bool = True
    back_drivable: bool = True
    holding_force_scale: float = 5.0
    ratchet_tolerance_rad: float = 0.005

    def __post_init__(self) -> None:
        for name in ("sensor_period_steps", "trace_period_steps"):
            value = getattr(self, name)
            if not isinstance(value, numbers.Integral) or isinstance(value, bool) or value < 1:
                raise ValueError(f"TrialParams.{name} must be a whole number of steps >= 1, got {value!r}")


@dataclass(frozen=True)
class TrialSpec:
    """One trial: an object (its true physical features), the grasp class, the dimensions the
    planner believes (default: the true ones) and the seed of the placement noise, which is
    drawn per (seed, object id): the objects of a sweep get independent errors.

    dims_cm need not be sorted or valid: an impossible object is a recorded failure.
    """

    object_id: str
    dims_cm: tuple[float, float, float]
    mass_g: float
    grasp_class: str
    seed: int = 0
    shape: str | None = None
    material: str | None = None
    texture: str | None = None
    name: str = ""
    plan_dims_cm: tuple[float, float, float] | None = None
    hand: str = "ar10"
    params: TrialParams = field(default_factory=TrialParams)
    keep_trace: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.seed, numbers.Integral) or isinstance(self.seed, bool) or self.seed < 0:
            raise ValueError(f"TrialSpec.seed must be a whole number >= 0, got {self.seed!r}")
        # an array or list of dimensions is kept as a tuple, so that specs compare and hash
        for name in ("dims_cm", "plan_dims_cm"):
            value = getattr(self, name)
            if isinstance(value, (list, np.ndarray)):
                object.__setattr__(self, name, tuple(_number(v) for v in value))

    @classmethod
    def from_features(cls, object_id: str, features: Mapping[str, Any], grasp_class: str, **kw: Any) -> TrialSpec:
        """From a KB row (or any mapping with a_cm, b_cm, c_cm, mass_g, shape, material,
        texture, name). A value that is no number is kept as given, so that the trial records
        it as an ``invalid_object`` naming it."""
        dims = tuple(_number(features.get(k, np.nan)) for k in ("a_cm", "b_cm", "c_cm"))
        return cls(object_id=object_id, dims_cm=dims, mass_g=_number(features.get("mass_g", np.nan)),  # type: ignore[arg-type]
                   grasp_class=grasp_class, shape=features.get("shape"), material=features.get("material"),
                   texture=features.get("texture"), name=str(features.get("name") or object_id), **kw)

    def placement_error(self) -> tuple[float, float, float]:
        """The object's localization error (dx [m], dy [m], yaw [rad]), each normal with the
        `TrialParams` deviation and clipped at two deviations. Its stream is keyed by the seed
        and the object's id (CRC-32), so the same seed gives every object its own draw, the same
        for every class tried on it."""
        prm = self.params
        rng = np.random.default_rng([self.seed, zlib.crc32(str(self.object_id).encode())])
        dxy = np.clip(rng.normal(0.0, prm.position_noise_m, 2), -2 * prm.position_noise_m, 2 * prm.position_noise_m)
        yaw = np.clip(rng.normal(0.0, prm.yaw_noise_rad), -2 * prm.yaw_noise_rad, 2 * prm.yaw_noise_rad)
        return float(dxy[0]), float(dxy[1]), float(yaw)

    def features(self) -> dict[str, Any]:
        dims = tuple(self.dims_cm) if isinstance(self.dims_cm, (tuple, list, np.ndarray)) else ()
        if len(dims) != 3:
            from .objects import InvalidObjectError

            raise InvalidObjectError(f"dims_cm must be 3 numbers (a, b, c), got {self.dims_cm!r}")
        a, b, c = dims
        return {"a_cm": a, "b_cm": b, "c_cm": c, "mass_g": self.mass_g, "shape": self.shape,
                "material": self.material, "texture": self.texture, "name": self.name}


def _number(value: Any) -> Any:
    try:
        return float(value)
    except (TypeError, ValueError):
        return value


def _same_value(a: Any, b: Any) -> bool:
    """Equality with NaN equal to NaN, also inside tuples and dataclasses (a spec with a missing
    texture or size holds NaN, and its copy from a worker process holds another NaN object)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (np.isnan(a) and np.isnan(b))
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same_value(x, y) for x, y in zip(a, b))
    if hasattr(a, "__dataclass_fields__") and type(a) is type(b):
        return all(_same_value(getattr(a, f.name), getattr(b, f.name)) for f in fields(a))
    return bool(a == b)


@dataclass(frozen=True, eq=False)
class Trace:
    """Sampled at `TrialParams.trace_period_steps`. fsr_n: fingertip normal force per finger
    (columns in `fingers` order) from contacts with anything; contact_n: total normal force
    between the hand and the object; alpha: each finger's commanded closure completion (columns
    in `fingers` order)."""

    fingers: tuple[str, ...]
    t_s: np.ndarray
    phase: np.ndarray
    object_pos_m: np.ndarray
    object_quat_xyzw: np.ndarray
    wrist_pos_m: np.ndarray
    fsr_n: np.ndarray
    contact_n: np.ndarray
    alpha: np.ndarray

    def equals(self, other: Trace) -> bool:
        """Exact equality of every field (bit-identical arrays)."""
        return all(np.array_equal(getattr(self, f.name), getattr(other, f.name)) for f in fields(self))


@dataclass(frozen=True)
class TrialOutcome:
    """What happened. outcome: "success" or a failure reason; detail says why.

    lift_cm: the object's rise at the end of the hold; slip_cm: its largest motion relative to
    the wrist during lift and hold; alpha_stop: closure completion when the closure stopped;
    stopped_by_fsr: the thumb's FSR stopped its closure (it feels any contact, the table's too)
    and an opposing finger's stopped it or one of its links presses on the object at the
    threshold; held_by: hand
    links touching the object at the end of the hold; approach: how the object was presented
    and approached; grasp_angles_rad: the hand's actuated joint angles once the closure has
    squeezed (the executed grasp, e.g. for a preview) and object_in_hand the object's pose then
    (x, y, z [m], quaternion xyzw) in the hand's URDF base frame. wall_time_s is not part of
    equality.
    """

    spec: TrialSpec
    outcome: str
    detail: str = ""
    lift_cm: float = 0.0
    slip_cm: float = 0.0
    alpha_stop: float = float("nan")
    stopped_by_fsr: bool = False
    held_by: tuple[str, ...] = ()
    approach: str = ""
    grasp_angles_rad: tuple[float, ...] = ()
    object_in_hand: tuple[float, ...] = ()
    sim_time_s: float = 0.0
    wall_time_s: float = field(default=0.0, compare=False)
    trace: Trace | None = field(default=None, compare=False)

    @property
    def success(self) -> bool:
        return self.outcome == "success"

    def same_as(self, other: TrialOutcome) -> bool:
        """Equal fields (NaN equal to NaN) and bit-identical trace: the determinism check."""
        for f in fields(self):
            if f.name in ("wall_time_s", "trace"):
                continue
            if not _same_value(getattr(self, f.name), getattr(other, f.name)):
                return False
        if (self.trace is None) != (other.trace is None):
            return False
        return self.trace is None or self.trace.equals(other.trace)  # type: ignore[arg-type]

    def summary(self) -> dict[str, Any]:
        """A flat dict for a results table (no trace)."""
        return {"object_id": self.spec.object_id, "grasp_class": self.spec.grasp_class, "seed": self.spec.seed,
                "hand": self.spec.hand, "outcome": self.outcome, "success": self.success, "detail": self.detail,
                "lift_cm": self.lift_cm, "slip_cm": self.slip_cm, "alpha_stop": self.alpha_stop,
                "stopped_by_fsr": self.stopped_by_fsr, "held_by": ";".join(self.held_by), "approach": self.approach,
                "sim_time_s": self.sim_time_s, "wall_time_s": self.wall_time_s}
