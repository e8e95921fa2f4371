"""Kinematic replay of a closure against an object placed in the hand: where each finger meets
the object, with what contact normal, and whether those contacts can hold it.

The hand is its collision spheres along the closure (`ClosureSamples`); the object is a
primitive in its own frame (`approach.object_sdf`). Every finger moves along the planned path
until one of its spheres touches; its contact is the sphere nearest the surface at that
completion, and the object's outward normal there. `placement.plan_grasp` and
`follow.plan_following` replay many placements of one object per plan, so `replay_many` measures
all their sphere gaps at once, exactly only for the spheres inside the object's bounding box
grown by their radius. The judgement per placement is the same as `replay`'s, bit for bit, and
the same as an exact one-at-a-time replay's: `benchmarks/bench_planner.py` checks that, and
times the two.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..taxonomy import GraspClass
from .approach import PRESENTATION, object_sdf
from .objects import SimObject

#: Contact normals must lie this much inside the friction cone (atan mu) of the closure axis.
CONE_MARGIN_RAD = np.radians(3.0)
#: Sphere-object distances measured per call of the distance function in `replay_many`
#: (bounds its scratch memory to some 100 MB).
BATCH_POINTS = 1_000_000


@dataclass(frozen=True, eq=False)
class ClosureSamples:
    """The hand's collision spheres along its closure, in its base frame: ``points`` (A, N, 3)
    and ``radii`` (N,) at completions ``alphas`` (A,); ``finger`` (N,) the index of each
    point's finger in ``fingers`` (-1: palm or a finger the class does not use); ``pad`` (N,)
    whether the point is on that finger's distal (FSR) link. ``fingers[0]`` is the thumb, the
    others the opposing virtual finger."""

    alphas: np.ndarray
    points: np.ndarray
    radii: np.ndarray
    finger: np.ndarray
    pad: np.ndarray
    fingers: tuple[str, ...]


@dataclass(frozen=True)
class Contacts:
    """What a replay predicts: ``stop`` (N,) the last sample index each sphere moves through
    (its finger's contact); ``holds`` whether the contacts can hold the object; ``alignment``
    the worst |cos| of the thumb's and the best opposing finger's normal to the closure axis
    (0 when it does not hold); ``first`` the first sample at which anything touches (A if
    nothing does)."""

    stop: np.ndarray
    holds: bool
    alignment: float
    first: int


class _FingerContact(NamedTuple):
    ok: bool | None  # None: the finger never touches; False: it touches but pushes the object out
    align: float  # |cos| of its contact normal to the closure axis
    surface: np.ndarray | None  # the touched point of the object (object frame)
    normal: np.ndarray | None  # the object's outward normal there


_PROBE = np.concatenate([np.eye(3), -np.eye(3)])


def _sdf_normals(obj: SimObject, p: np.ndarray, h: float = 1e-4) -> list[np.ndarray]:
    """Outward unit normals at points ``p`` (M, 3), object frame, by central differences."""
    d = object_sdf(obj, (p[:, None, :] + h * _PROBE).reshape(-1, 3)).reshape(len(p), 6)
    return [g / max(np.linalg.norm(g), 1e-12) for g in d[:, :3] - d[:, 3:]]


def antipodal(p1: np.ndarray, n1: np.ndarray, p2: np.ndarray, n2: np.ndarray, cos_cone: float) -> bool:
    """Two-contact force closure (Nguyen's antipodal test): the line between the contacts lies
    inside the friction cone of both inward normals (-n, n outward), so the squeeze along it
    cannot turn the object out of the grip. Contact points are those of the hand's collision
    samples (`approach.hand_points`: capsule axes every 1 cm, closure steps of
    `planning.SAMPLE_STEP`), so the test is conservative for thin parallel faces, where the
    allowed offset along the face is only thickness x tan(cone). Coincident points (under 0.1 mm
    apart) are no pinch."""
    line = p2 - p1
    dist = float(np.linalg.norm(line))
    if dist < 1e-4:
        return False
    line /= dist
    n2 = n2 / max(float(np.linalg.norm(n2)), 1e-12)
    return bool(-n1 @ line >= cos_cone and n2 @ line >= cos_cone)


def replay(gc: GraspClass, obj: SimObject, samples: ClosureSamples, centre: np.ndarray, rot_oh: np.ndarray,
           j_close: int) -> Contacts:
    """Replay the closure against ``obj`` centred at ``centre`` in the hand frame ((3,), or (A, 1, 3)
    per closure sample when the wrist moves), turned by ``rot_oh`` (object -> hand)."""
    return replay_many(gc, obj, samples, [(centre, rot_oh)], j_close)[0]


def replay_many(gc: GraspClass, obj: SimObject, samples: ClosureSamples,
                placements: Sequence[tuple[np.ndarray, np.ndarray]], j_close: int) -> list[Contacts]:
    """`replay` for each (centre, rot_oh) of ``placements``, in order."""
    n_alpha, n_pts = samples.points.shape[:2]
    chunk = max(1, BATCH_POINTS // (n_alpha * n_pts))
    out = []
    for start in range(0, len(placements), chunk):
        part = placements[start:start + chunk]
        local = np.stack([(samples.points - centre) @ rot_oh for centre, rot_oh in part])  # object frames, (K, A, N, 3)
        out += _judge(gc, obj, samples, local, _gaps(obj, samples, local), j_close)
    return out


def _gaps(obj: SimObject, samples: ClosureSamples, local: np.ndarray) -> np.ndarray:
    """Each sphere's distance to the object's surface (K, A, N) [m] for spheres at ``local``
    (K, A, N, 3), object frame: exact where a sphere may touch, +inf where it is outside the
    object's bounding box grown by its radius (most of the hand, most of the time), which
    `_judge` cannot tell from any other positive gap."""
    flat = local.reshape(-1, 3)
    radii = np.broadcast_to(samples.radii, local.shape[:-1]).reshape(-1)
    half = _bounding_half_extents(obj)
    near = np.arange(len(flat))
    for axis in np.argsort(half):  # the thinnest side first: it leaves the fewest candidates
        near = near[np.abs(flat[near, axis]) <= half[axis] + radii[near] + 1e-6]
    gap = np.full(len(flat), np.inf)
    gap[near] = object_sdf(obj, flat[near]) - radii[near]
    return gap.reshape(local.shape[:-1])


def _bounding_half_extents(obj: SimObject) -> np.ndarray:
    """Half extents [m] of the box that bounds the primitive `approach.object_sdf` measures (a
    cylinder's radius is its first cross-section extent, a sphere's its first extent)."""
    h = np.asarray(obj.half_extents_m, dtype=float)
    if obj.kind == "sphere":
        return np.full(3, h[0])
    if obj.kind == "cylinder":
        return np.array([h[0], h[0], h[2]]) if obj.axis == "c" else np.array([h[0], h[1], h[1]])
    return h


def _judge(gc: GraspClass, obj: SimObject, samples: ClosureSamples, local: np.ndarray, gap: np.ndarray,
           j_close: int) -> list[Contacts]:
    """The contacts of K placements from their spheres' positions ``local`` (K, A, N, 3) in the
    object frame and their gaps to the surface (K, A, N)."""
    n_place, n_alpha, n_pts = gap.shape
    palm = bool(PRESENTATION[gc.name].palm)
    touching = gap <= 0.0
    any_touch = touching.any(axis=2)
    first = np.where(any_touch.any(axis=1), np.argmax(any_touch, axis=1), n_alpha)
    stop = np.full((n_place, n_pts), n_alpha - 1)
    cos_cone = np.cos(max(0.0, np.arctan(obj.lateral_friction) - CONE_MARGIN_RAD))
    rows = np.arange(n_place)
    hits = []  # per finger: the placements it touches, the completion and the sphere where it does
    for k in range(len(samples.fingers)):
        mine = np.flatnonzero(samples.finger == k)
        if not mine.size:  # a finger without collision spheres never touches
            hits.append((np.zeros(n_place, bool), rows, rows))
            continue
        hit = touching[:, :, mine].any(axis=2)  # (K, A)
        a = np.argmax(hit, axis=1)
        idx = mine[np.argmin(gap[rows, a][:, mine], axis=1)]  # the finger's sphere nearest the surface then
        has = hit.any(axis=1)
        stop[np.ix_(has, mine)] = a[has, None]
        hits.append((has, a, idx))
    # one call of the distance function for every touching finger's normal
    where = [(k, int(i)) for k, (has, _, _) in enumerate(hits) for i in np.flatnonzero(has)]
    points = np.array([local[i, hits[k][1][i], hits[k][2][i]] for k, i in where]).reshape(-1, 3)
    normals = dict(zip(where, _sdf_normals(obj, points)))
    idle = samples.finger < 0
    out = []
    for i in range(n_place):
        stop_i = stop[i]
        per_finger = []
        for k, (has, a_all, idx_all) in enumerate(hits):
            if not has[i]:
                per_finger.append(_FingerContact(None, 0.0, None, None))
                continue
            a, idx = int(a_all[i]), int(idx_all[i])
            normal = normals[(k, i)]  # outward, at the touching sphere
            align = abs(normal[j_close])
            if palm:  # a wrap holds wherever it touches
                ok = True
            else:  # pinches press with the pads (a lateral pinch presses on the index's side) inside the cone
                ok = bool((samples.pad[idx] or (gc.type == "wt" and k > 0)) and align >= cos_cone)
            surface = local[i, a, idx] - normal * (gap[i, a, idx] + samples.radii[idx])
            per_finger.append(_FingerContact(ok, align, surface, normal))
        stop_i[idle] = max([int(s) for s in stop_i[~idle]] or [n_alpha - 1])
        thumb = per_finger[0]
        opp = [f for f in per_finger[1:] if f.ok]
        # an opposing finger pressing outside the friction cone pushes the object out
        holds = bool(thumb.ok and opp) and all(f.ok is not False for f in per_finger[1:])
        if holds and not palm:  # against the opposing pads' centroid: stricter than the hull for uneven contacts
            holds = antipodal(thumb.surface, thumb.normal, np.mean([f.surface for f in opp], axis=0),
                              np.mean([f.normal for f in opp], axis=0), cos_cone)
        out.append(Contacts(stop_i, holds, min(thumb.align, max(f.align for f in opp)) if holds else 0.0,
                            int(first[i])))
    return out
