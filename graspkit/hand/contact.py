"""Kinematic closure until contact, in numpy: every actuated joint advances along the straight
joint-space line from a start pose to a closing pose and stops where a link it moves would
enter the object or another part of the hand (the AR10's actuators are not back-drivable, so
a stalled joint stays where it stalled while the others keep closing; the fingers conform).

This is the quick, deterministic model behind the virtual-finger sweep; tests and the hand
notebook check it against pybullet's own collision detection. Lengths in mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import N_CHAINS, HandKinematics, Pose, hand_kinematics
from .model import FINGERS, N_JOINTS, HandError, check_angles
from .shapes import Primitive, sample_segments, segment_distance

TOUCH_MM = 0.5  # a link this close to the object touches it
PENETRATION_MM = 0.3  # allowed overlap before a joint counts as blocked
_BISECTIONS = 6


def _palm_sdf(points_mm: np.ndarray, hk: HandKinematics) -> np.ndarray:
    """Signed distance [mm] of points (..., 3) to the union of the palm's boxes."""
    # the knuckle posts sit inside the proximal phalanges' capsules: the main boxes suffice
    boxes = [b for b in hk.palm_boxes if not b.name.endswith("knuckle")]
    centre = np.array([b.centre_mm for b in boxes])
    half = np.array([b.size_mm for b in boxes]) / 2.0
    d = np.abs(points_mm[..., None, :] - centre) - half  # (..., B, 3)
    box = np.linalg.norm(np.maximum(d, 0.0), axis=-1) + np.minimum(d.max(axis=-1), 0.0)
    return box.min(axis=-1)


def object_clearance(pose: Pose, obj: Primitive) -> np.ndarray:
    """Signed distance [mm] of each link capsule (..., 5, 3) to the object."""
    pts = sample_segments(pose.segments_mm())  # (..., 5, 3, n, 3)
    return obj.sdf(pts).min(axis=-1) - pose.hand.capsule_radius_mm


def self_clearance(pose: Pose) -> np.ndarray:
    """Smallest signed distance [mm] of each link capsule (..., 5, 3) to the parts of the hand it
    can hit: thumb links against finger links, and links against the palm (except the links
    hinged on the palm). Fingers flex in parallel planes 6 mm apart and never meet each other."""
    hk = pose.hand
    seg = pose.segments_mm()
    radii = hk.capsule_radius_mm
    out = np.full(seg.shape[:-2], np.inf)
    # thumb metacarpal and finger proximal phalanges are hinged on the palm: not checked
    pts = sample_segments(seg[..., 1:, :, :])
    out[..., 1:] = _palm_sdf(pts, hk).min(axis=-1) - radii[:, 1:]
    thumb = seg[..., 0, :, None, None, :, :]  # (..., 3, 1, 1, 2, 3)
    fingers = seg[..., None, 1:, :, :, :]  # (..., 1, 4, 3, 2, 3)
    d = segment_distance(thumb[..., 0, :], thumb[..., 1, :], fingers[..., 0, :], fingers[..., 1, :])
    d = d - radii[0][:, None, None] - radii[1:][None]  # (..., 3, 4, 3)
    out[..., 0, :] = np.minimum(out[..., 0, :], d.min(axis=(-2, -1)))
    out[..., 1:, :] = np.minimum(out[..., 1:, :], d.min(axis=-3))
    return out


@dataclass(frozen=True)
class ContactClosure:
    """Where a closure stopped. ``angles_rad`` (10,); per finger (FINGERS order): whether it
    touches the object and its smallest clearance [mm]; whether a joint was stopped by the hand
    itself; ``start_blocked`` if the object already overlaps the start pose."""

    angles_rad: np.ndarray
    touching: tuple[bool, ...]
    clearance_mm: tuple[float, ...]
    self_blocked: tuple[str, ...]
    start_blocked: bool

    def touches(self, finger: str) -> bool:
        return self.touching[FINGERS.index(finger)]


def _moved_links(hk: HandKinematics) -> list[tuple[int, int]]:
    """For each actuated joint: (chain, first link it moves)."""
    out = []
    for j in range(N_JOINTS):
        c, k = np.argwhere(hk.angle_map[..., j] != 0)[0]
        out.append((int(c), int(k)))
    return out


def close_on(obj: Primitive, start_rad, close_rad, *, steps: int = 60, hand: HandKinematics | None = None,
             self_collision: bool = True) -> ContactClosure:
    """Close from ``start_rad`` toward ``close_rad`` (10 angles each) until contact with ``obj``."""
    if not isinstance(steps, (int, np.integer)) or isinstance(steps, bool) or steps < 1:
        raise HandError(f"steps must be a whole number >= 1, got {steps!r}")
    hk = hand or hand_kinematics()
    q0, q1 = check_angles(start_rad), check_angles(close_rad)
    moved = _moved_links(hk)
    link_mask = np.zeros((N_JOINTS, N_CHAINS, 3), dtype=bool)
    for j, (c, k) in enumerate(moved):
        link_mask[j, c, k:] = True

    def clearance(qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        pose = hk.fk(qs)
        obj_d = object_clearance(pose, obj)
        self_d = self_clearance(pose) if self_collision else np.full_like(obj_d, np.inf)
        return obj_d, self_d

    obj_d, self_d = clearance(q0)
    start_blocked = bool(np.any(obj_d < -PENETRATION_MM))
    # links already in contact at the start (the object against the palm side of a proximal
    # phalanx, say) must not get deeper, but their present overlap is tolerated
    floor_obj = np.minimum(obj_d, 0.0) - PENETRATION_MM
    floor_self = np.minimum(self_d, 0.0) - PENETRATION_MM
    q = q0.copy()
    blocked = q0 == q1
    self_blocked: set[str] = set()
    for step in range(1, steps + 1):
        free = np.flatnonzero(~blocked)
        if free.size == 0:
            break
        target = q0 + (step / steps) * (q1 - q0)
        q_prev = q.copy()
        cand = np.tile(q, (free.size, 1))
        cand[np.arange(free.size), free] = target[free]
        od, sd = clearance(cand)
        mask = link_mask[free]
        hit_obj = np.any((od < floor_obj) & mask, axis=(-2, -1))
        hit_self = np.any((sd < floor_self) & mask, axis=(-2, -1))
        ok = ~(hit_obj | hit_self)
        q[free[ok]] = target[free[ok]]
        stop = free[~ok]
        if stop.size:
            lo, hi = q[stop].copy(), target[stop].copy()
            rows = np.arange(stop.size)
            for _ in range(_BISECTIONS):  # the last non-penetrating angle of each stopped joint
                mid = (lo + hi) / 2
                cand = np.tile(q, (stop.size, 1))
                cand[rows, stop] = mid
                od, sd = clearance(cand)
                bad = np.any(((od < floor_obj) | (sd < floor_self)) & link_mask[stop], axis=(-2, -1))
                hi = np.where(bad, mid, hi)
                lo = np.where(bad, lo, mid)
            q[stop] = lo
            blocked[stop] = True
            self_blocked.update(FINGERS[moved[j][0]] for j in stop[hit_self[~ok] & ~hit_obj[~ok]])
        # joints of one chain advanced together may overlap where each alone did not
        od, sd = clearance(q)
        for c in np.flatnonzero(np.any((od < floor_obj) | (sd < floor_self), axis=-1)):
            joints = [j for j in free[ok] if moved[j][0] == c]
            if joints:
                q[joints[-1]] = q_prev[joints[-1]]
                blocked[joints[-1]] = True
                if np.any(sd[c] < floor_self[c]):
                    self_blocked.add(FINGERS[c])
        # ... and so may joints of one chain stopped in the same step, each bisected with the
        # others at their old angles: a chain still too deep goes back to where it was
        od, sd = clearance(q)
        for c in np.flatnonzero(np.any((od < floor_obj) | (sd < floor_self), axis=-1)):
            joints = [j for j in free if moved[j][0] == c]
            q[joints] = q_prev[joints]
            blocked[joints] = True
            if np.any(sd[c] < floor_self[c]):
                self_blocked.add(FINGERS[c])
    od, _ = clearance(q)
    per_finger = od.min(axis=-1)
    return ContactClosure(q, tuple(bool(v <= TOUCH_MM) for v in per_finger),
                          tuple(float(v) for v in per_finger), tuple(sorted(self_blocked)), start_blocked)
