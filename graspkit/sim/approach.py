"""Geometry of the approach: which object axis each class closes across, the hand's grasp
geometry from its own kinematics, and distances between hand, object and table.

Per class, the axis the closure spans and (power grasps) the axis that faces the palm:

=======  ======  ==========  ===================================================
class    closes  faces palm  e.g.
=======  ======  ==========  ===================================================
rp.b     b       -           a block pinched across its width
rp.c     c       -           a flat object pinched on its two faces
rc.ab    b       -           a lid or disk held at its rim
rc.bc    b       -           a cube or a short rod held at one end
wc.abc   b       c           a ball against the palm, fingers around it
wh.bc    b       c           a bottle in a full wrap, its axis a along the fingers' hinge axes
wh.c     c       b           a flat handle wrapped across c
wp.bc    b       c           a tool handle
wt.c     c       -           a card clamped between the thumb and the index's side
=======  ======  ==========  ===================================================

The hand's grasp geometry (`planning.contact_geometry`) is read off its own kinematics where
the closure should meet the object: the grasp centre g midway between its two virtual fingers
and the closure axis u from the thumb to the opposing one. A hand is described to the planner
only through these, its collision shapes (`hand_points`) and its palm.

Also here: the 24 axis-aligned `ORIENTATIONS` an object may rest in, and the wrist's way in to
a planned grasp (`way_in`), which `placement.plan_grasp` uses.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as p

from ..taxonomy import GraspClass
from .objects import SimObject

if TYPE_CHECKING:  # contacts and placement import this module
    from .contacts import ClosureSamples
    from .placement import HandGeometry

AXES = "abc"
#: Precision grasps hold a deep object this far [m] in from the face the fingers reach over.
PINCH_DEPTH_M = 0.02
#: Power grasps put the palm this far [m] from the object before closing.
PALM_GAP_M = 0.004
#: The hand starts this far [m] back along its approach.
PREGRASP_M = 0.06
#: The pre-shaped hand keeps this much [m] from the object on its way in.
APPROACH_GAP_M = 0.003
#: Every hand pose of the closure must stay this far [m] above the table: the table's height
#: is known and the arm repeats to 0.1 mm; every millimetre lets a round pad reach lower on a thin
#: object lying there (1 mm held 1.9 points more of the eligible KB objects than 3 mm in a
#: development sweep, before objects rested only in stable presentations).
TABLE_CLEARANCE_M = 0.001


@dataclass(frozen=True)
class Presentation:
    closes: str  # object axis the closure spans
    palm: str = ""  # object axis along the palm normal (power grasps)


PRESENTATION: dict[str, Presentation] = {
    "rp.b": Presentation("b"),
    "rp.c": Presentation("c"),
    "rc.ab": Presentation("b"),
    "rc.bc": Presentation("b"),
    "wc.abc": Presentation("b", "c"),
    "wh.bc": Presentation("b", "c"),
    "wh.c": Presentation("c", "b"),
    "wp.bc": Presentation("b", "c"),
    "wt.c": Presentation("c"),
}


@dataclass(frozen=True, eq=False)
class WristPlan:
    """Wrist poses (world frame, metres, xyzw quaternions) for one trial."""

    grasp_position_m: np.ndarray
    pregrasp_position_m: np.ndarray
    orientation_xyzw: np.ndarray
    approach_dir: np.ndarray  # unit vector of the approach in the world
    #: the pre-shaped hand keeps `APPROACH_GAP_M` from the (believed) object at 4 points
    #: of the last `PREGRASP_M` of its way in (the table is not checked; set before any raise)
    clear_path: bool = True


def closure_width_cm(gc: GraspClass, dims_cm: tuple[float, float, float]) -> float:
    """The object extent the fingers close across for a class (sorted dims a >= b >= c)."""
    return float(dims_cm[AXES.index(PRESENTATION[gc.name].closes)])


def raised(plan: WristPlan, dz_m: float) -> WristPlan:
    """The same plan with both wrist positions raised by ``dz_m``."""
    up = np.array([0.0, 0.0, dz_m])
    return WristPlan(plan.grasp_position_m + up, plan.pregrasp_position_m + up, plan.orientation_xyzw,
                     plan.approach_dir, plan.clear_path)


def quat_from_matrix(m: np.ndarray) -> np.ndarray:
    """xyzw quaternion of a rotation matrix (the hand package's Shepperd's-method conversion)."""
    from ..hand.bullet import _quat_from_matrix

    q = np.asarray(_quat_from_matrix(np.asarray(m, dtype=float)))
    return q / np.linalg.norm(q)


def matrix(quat_xyzw) -> np.ndarray:
    return np.array(p.getMatrixFromQuaternion(list(quat_xyzw))).reshape(3, 3)


def extent_along(obj: SimObject, rot_obj: np.ndarray, direction: np.ndarray) -> float:
    """Support distance [m] of the primitive from its centre along a direction, the object
    turned by ``rot_obj`` (object frame -> that direction's frame)."""
    d = rot_obj.T @ (np.asarray(direction, float) / np.linalg.norm(direction))  # in the object frame
    h = np.array(obj.half_extents_m)
    if obj.kind == "sphere":
        return float(h[0])
    if obj.kind == "box":
        return float(np.abs(d) @ h)
    axis_i = 2 if obj.axis == "c" else 0
    radius = h[1] if axis_i == 0 else h[0]
    cos_axis = abs(d[axis_i])
    return float(h[axis_i] * cos_axis + radius * np.sqrt(max(0.0, 1 - cos_axis**2)))


def object_sdf(obj: SimObject, pts_m: np.ndarray) -> np.ndarray:
    """Signed distance [m] of points (N, 3) in the object frame (x, y, z = a, b, c) to the
    primitive; negative inside."""
    h = np.array(obj.half_extents_m)
    if obj.kind == "sphere":
        return np.linalg.norm(pts_m, axis=1) - h[0]
    if obj.kind == "cylinder":
        axis = 2 if obj.axis == "c" else 0
        radial = np.linalg.norm(np.delete(pts_m, axis, axis=1), axis=1) - (h[0] if axis == 2 else h[1])
        d = np.stack([radial, np.abs(pts_m[:, axis]) - h[axis]], axis=1)
    else:
        d = np.abs(pts_m) - h
    return np.linalg.norm(np.maximum(d, 0.0), axis=1) + np.minimum(d.max(axis=1), 0.0)


def hand_points(client: int, body: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points (N, 3) [m] in the body's base (inertial) frame, radii (N,) [m] and link indices
    (N,) of spheres covering the hand's collision shapes as posed now: capsule axes sampled at
    least every 1 cm, box surfaces (`BOX_SAMPLE_M`, the palm's `PALM_SAMPLE_M`), sphere centres,
    cylinder rims."""
    base_pos, base_orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
    inv_pos, inv_orn = p.invertTransform(base_pos, base_orn)
    pts, radii, links = [], [], []
    for link in range(-1, p.getNumJoints(body, physicsClientId=client)):
        if link == -1:
            lpos, lorn = base_pos, base_orn
        else:
            lpos, lorn = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=client)[:2]
        for shape in p.getCollisionShapeData(body, link, physicsClientId=client):
            kind, dims = shape[2], shape[3]
            if kind == p.GEOM_CAPSULE:
                n = max(2, int(np.ceil(dims[0] / 0.01)) + 1)
                local, r = [(0, 0, z) for z in np.linspace(-dims[0] / 2, dims[0] / 2, n)], dims[1]
            elif kind == p.GEOM_BOX:  # its surface, sampled at least every BOX_SAMPLE_M
                spacing = PALM_SAMPLE_M if link == -1 else BOX_SAMPLE_M
                local, r = _box_surface(np.asarray(dims[:3], float) / 2, spacing), 0.0
            elif kind == p.GEOM_SPHERE:
                local, r = [(0, 0, 0)], dims[0]
            elif kind == p.GEOM_CYLINDER:
                h, rad = dims[0] / 2, dims[1]
                local = [(rad * np.cos(t), rad * np.sin(t), z) for t in np.linspace(0, 2 * np.pi, 8, endpoint=False)
                         for z in (-h, h)]
                r = 0.0
            else:  # meshes are not used by our hands
                continue
            spos, sorn = p.multiplyTransforms(lpos, lorn, shape[5], shape[6])
            spos, sorn = p.multiplyTransforms(inv_pos, inv_orn, spos, sorn)
            local = np.asarray(local, dtype=float).reshape(-1, 3)
            pts.append(np.asarray(spos) + local @ matrix(sorn).T)
            radii.append(np.full(len(local), r))
            links.append(np.full(len(local), link))
    return np.concatenate(pts), np.concatenate(radii), np.concatenate(links)


#: Sample spacing [m] of box surfaces in `hand_points`: fingertip pads (15 mm wide) and the palm.
BOX_SAMPLE_M = 0.005
PALM_SAMPLE_M = 0.02


def _box_surface(half_m: np.ndarray, spacing_m: float) -> np.ndarray:
    """Points on a box's surface (its centre at the origin), at most ``spacing_m`` apart."""
    return _box_surface_cached(tuple(float(h) for h in half_m), float(spacing_m))


@functools.lru_cache(maxsize=64)
def _box_surface_cached(half_m: tuple[float, float, float], spacing_m: float) -> np.ndarray:
    half = np.array(half_m)
    axes = [np.linspace(-h, h, max(2, int(np.ceil(2 * h / spacing_m)) + 1)) for h in half]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    out = grid[np.any(np.isclose(np.abs(grid), half), axis=1)]
    out.flags.writeable = False  # shared between calls
    return out


def orthonormal_to(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing u to a right-handed orthonormal basis (u, e1, e2)."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(u, helper)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(u, e1)


def _rotations() -> tuple[np.ndarray, ...]:
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            m = np.zeros((3, 3))
            for col, (row, s) in enumerate(zip(perm, signs)):
                m[row, col] = s
            if np.linalg.det(m) > 0:
                out.append(m)
    return tuple(out)


ORIENTATIONS: tuple[np.ndarray, ...] = _rotations()


def min_gap(obj: SimObject, samples: ClosureSamples, centre: np.ndarray, rot_oh: np.ndarray, a: int) -> float:
    """Smallest gap [m] between the hand at closure sample ``a`` and the object placed in the hand."""
    local = (samples.points[a] - centre) @ rot_oh
    return float(np.min(object_sdf(obj, local) - samples.radii))


def way_in(obj: SimObject, samples: ClosureSamples, x: np.ndarray, rot_hand: np.ndarray, centre: np.ndarray,
           rot_oh: np.ndarray, geo: HandGeometry, a_pre: int) -> WristPlan:
    """The wrist's way in to grasp pose ``x``: straight down, else along the palm line, whichever
    keeps `APPROACH_GAP_M` (``clear_path`` False when neither does)."""
    palm_line = rot_hand @ (centre - geo.palm_point)
    palm_line /= max(np.linalg.norm(palm_line), 1e-9)
    if palm_line[2] > 0:  # never come up from below
        palm_line = palm_line * np.array([1.0, 1.0, -1.0])
    approach, clear = palm_line, False
    for cand in (np.array([0.0, 0.0, -1.0]), palm_line):
        gaps = [min_gap(obj, samples, centre + rot_hand.T @ (cand * s * PREGRASP_M), rot_oh, a_pre)
                for s in (1.0, 0.75, 0.5, 0.25)]
        if min(gaps) >= APPROACH_GAP_M:
            approach, clear = cand, True
            break
    return WristPlan(grasp_position_m=x, pregrasp_position_m=x - approach * PREGRASP_M,
                     orientation_xyzw=quat_from_matrix(rot_hand), approach_dir=approach, clear_path=clear)
