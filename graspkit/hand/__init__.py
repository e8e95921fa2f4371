"""Our AR10 hand model and the deployment of a grasp class on it (paper Sect. III-D).

- ``model``: the 10 actuated joints (servo order), limits, DIP coupling, servo conversion.
- ``urdf`` / ``ar10.urdf``: the primitive-geometry URDF; ``kinematics``: numpy FK read from it.
- ``presets``: topologies h for the six types and the nine classes, canonical objects.
- ``contact``: closure until contact; ``vf``: d_vf and the linear model d_vf = w1 d_o + w0.
- ``ik``: two-level (Yamane & Nakamura style) IK; ``closure``: ``plan_closure``; ``head_on``:
  the head-on finish of rp closures on objects narrower than a pad.
- ``bullet``: pybullet loader and handle; ``check``: the closes-on-its-object check.

Names below are imported on first use, so ``import graspkit.hand`` stays light and does not
pull in pybullet.
"""

from __future__ import annotations

import importlib
from typing import Any

_LAZY = {
    "plan_closure": "closure", "Trajectory": "closure", "first_deployable": "closure",
    "FINGERS": "model", "JOINT_NAMES": "model", "HandError": "model", "angles_to_servo": "model",
    "servo_to_angles": "model",
    "CLASS_PRESETS": "presets", "TYPE_TOPOLOGIES": "presets", "class_preset": "presets",
}
__all__ = [*_LAZY, "load_pybullet"]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def load_pybullet(client_id: int, base_pose=None, **kwargs: Any):
    """Load our AR10 into a connected pybullet client and return its handle (a
    ``bullet.BulletHand``: ``set_joints``, ``drive`` with the DIP coupling, contact forces...).
    ``base_pose`` = (position [m], quaternion xyzw) of the wrist; see ``bullet.load_pybullet``."""
    from .bullet import IDENTITY_POSE
    from .bullet import load_pybullet as _load

    return _load(client_id, IDENTITY_POSE if base_pose is None else base_pose, **kwargs)
