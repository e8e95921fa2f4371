"""What a trial needs from a hand, and the registry of hands by name.

A trial is hand-agnostic: it drives any `SimHand` (our AR10 model through `graspkit.sim.ar10`,
or the two-jaw `graspkit.sim.gripper.ParallelGripper` used by the tests). Trial specs name the
hand by a string so that they pickle cheaply to joblib workers, which resolve it with
`get_hand`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..exceptions import GraspkitError


class PlanningError(GraspkitError, ValueError):
    """The hand cannot plan the requested closure (object out of reach, unknown class...).

    A trial records it as the failure ``ik_failed``.
    """


#: Completion beyond alpha = 1 over which a closure moves on from its planned end to its
#: press pose (when the fingertips have not felt the object yet).
OVERSHOOT_ALPHA = 0.3


@dataclass(frozen=True, eq=False)
class Closure:
    """A planned closure: actuated joint targets from the start pose (alpha = 0) to the planned
    closing pose (alpha = 1), then on to ``press_rad`` for alpha in (1, 1 + OVERSHOOT_ALPHA].

    angles_rad: (steps, n_joints). active_fingers: the thumb and the opposing virtual finger.
    moving_fingers: the fingers whose joints move along the path (the others hold a preshape).
    d_vf_mm: the planned virtual-finger distance, when the hand knows it.
    """

    angles_rad: np.ndarray
    active_fingers: tuple[str, ...]
    d_vf_mm: float = float("nan")
    press_rad: np.ndarray | None = None
    moving_fingers: tuple[str, ...] | None = None

    @property
    def max_alpha(self) -> float:
        return 1.0 + OVERSHOOT_ALPHA if self.press_rad is not None else 1.0

    def at(self, alpha: float) -> np.ndarray:
        """Joint targets at completion ``alpha`` in [0, max_alpha], linear between samples."""
        if alpha > 1.0 and self.press_rad is not None:
            w = min((alpha - 1.0) / OVERSHOOT_ALPHA, 1.0)
            return (1 - w) * self.angles_rad[-1] + w * np.asarray(self.press_rad)
        n = len(self.angles_rad) - 1
        if n == 0:
            return self.angles_rad[0].copy()
        x = min(max(alpha, 0.0), 1.0) * n
        i = min(int(x), n - 1)
        w = x - i
        return (1 - w) * self.angles_rad[i] + w * self.angles_rad[i + 1]


class LoadedHand(Protocol):
    """A hand instantiated in one pybullet client."""

    body_id: int
    #: FSR links: finger name -> pybullet link index whose contact force stands in for the FSR
    tip_links: dict[str, int]

    def set_targets(self, angles_rad: np.ndarray, force_scale: float | np.ndarray = 1.0) -> None:
        """Command the actuated joints (position control, force-limited), couplings included;
        ``force_scale`` scales the joints' force limits (one number, or one per joint)."""

    def reset(self, angles_rad: np.ndarray) -> None:
        """Teleport the joints to a pose (before a trial only)."""

    def angles(self) -> np.ndarray:
        """Measured actuated joint angles [rad]."""

    def force_limits(self) -> dict[int, float]:
        """The force [N] or torque [N m] limit of each driven joint at ``force_scale`` 1, by
        pybullet joint index (a joint not listed is not driven)."""

    def fingertip_positions(self) -> dict[str, np.ndarray]:
        """World positions [m] of the fingertip pad centres, by finger."""


class SimHand(Protocol):
    """A hand model that can be loaded into a client and plan a closure for a grasp class."""

    name: str
    #: finger names, the opposing "thumb" first
    fingers: tuple[str, ...]
    #: finger name -> indices of its actuated joints in the joint vector
    finger_joints: dict[str, tuple[int, ...]]
    #: the palm's centre in the hand base frame [m] (where the approach direction starts)
    palm_point_m: tuple[float, float, float]
    #: unit normal of the palm surface in the hand base frame (the power grasps' approach axis)
    palm_normal: tuple[float, float, float]
    #: a lower and upper joint limit per actuated joint [rad; a prismatic joint's in m, as in
    #: pybullet, so the parallel gripper's ``*_rad`` values are travels in metres]
    lower_rad: np.ndarray
    upper_rad: np.ndarray

    def load(self, client: int, position_m: np.ndarray, orientation_xyzw: np.ndarray) -> LoadedHand:
        """Load a floating (not fixed-base) instance at a base pose."""

    def plan(self, grasp_class: str, dims_cm: tuple[float, float, float]) -> Closure:
        """Plan the closure of ``grasp_class`` for an object of sorted dimensions (a, b, c);
        raise PlanningError when it cannot."""

    # Optional, used when present: ``tip_radius_m`` (the fingertip pads' radius, for where the
    # pads meet the object) and ``virtual_fingers(grasp_class, angles_rad) -> (vf1_m, vf2_m)``
    # (the class's two virtual fingers in the URDF base frame; default: the thumb tip and the
    # centroid of the active fingertips).


_REGISTRY: dict[str, Callable[[], SimHand]] = {}
_CACHE: dict[str, SimHand] = {}


def register_hand(name: str, factory: Callable[[], SimHand]) -> None:
    """Make a hand available to trial specs under ``name``."""
    _REGISTRY[name] = factory
    _CACHE.pop(name, None)


def get_hand(name: str) -> SimHand:
    """The hand registered under ``name`` (built once per process)."""
    if name not in _CACHE:
        if name not in _REGISTRY:
            _register_builtin()
        if name not in _REGISTRY:
            raise PlanningError(f"unknown hand {name!r}; known: {', '.join(sorted(_REGISTRY))}")
        _CACHE[name] = _REGISTRY[name]()
    return _CACHE[name]


def _register_builtin() -> None:
    from .gripper import ParallelGripper

    _REGISTRY.setdefault("parallel", ParallelGripper)
    try:
        from .ar10 import AR10Hand
    except ImportError:  # the hand model is not available (yet)
        return
    _REGISTRY.setdefault("ar10", AR10Hand)
