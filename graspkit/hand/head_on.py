"""The head-on finish of a precision-prismatic closure on an object narrower than the pads.

The paper's closure (`graspkit.hand.closure`) shrinks the virtual-finger distance along a
straight line, d(alpha) = d_start + alpha (d_vf - d_start), and keeps the middle and proximal
phalanges in the shape the class takes on its objects (low priority). The fingertips then
sweep along their curl arcs: on a 12.5 mm rod the index tip of rp.b travels some 55 mm across
the closing axis while d shrinks. On a face wider than the pads that only slides the pad along
the face. On an object narrower than a pad (15 mm: a pen, a knife, a key lying on its edge)
the pad lands on its edge or top and the contact normal leaves the friction cone.

So for rp classes on objects with d_o below `HEAD_ON_BELOW_MM`, the end of the closure is
replanned (`head_on_path`). The distance task keeps its priority. The low-priority tasks pull
the fingertips onto the closing axis u of the paper's contact pose instead, over a blend, while
d shrinks to `TRAVEL_MM` per side short of contact. The pads then close along the axis, to the
contact of a pad face-on with the object (d = d_o + both pads' radii) and `squeeze_mm` past it.
Only classes whose virtual fingers are fingertips (rp) can finish so.

The thumb's two joints cannot move its tip along an arbitrary line: the pads come within a few
millimetres of the axis, not exactly on it, and on a rod the thumb barely moves in the last
stretch while the fingers close onto it. In a development run (the 73 eligible objects thinner
than 1.5 cm, seed 0) this lifted rp.c from 2.7 % to 23 % of trials held, rp.b from 1.4 % to
2.7 % (a blend of 2 samples in 12 instead of 4 held 26 % with rp.c, but moved a fingertip 58 mm
between two samples); wider objects never take this path. The same finish on rc classes held
nothing more (1.4 % of rc.ab and rc.bc trials either way), so they keep the paper's path.
"""

from __future__ import annotations

import numpy as np

from .ik import DistanceTask, PointTask, solve
from .kinematics import fk
from .model import FINGERS, N_JOINTS
from .presets import ClassPreset
from .urdf import FINGER_RADIUS_MM, THUMB_RADIUS_MM

#: Objects narrower than a fingertip pad's diameter [mm] get the head-on finish.
HEAD_ON_BELOW_MM = 2 * FINGER_RADIUS_MM
#: Each pad travels this far [mm] along the closing axis before it meets the object.
TRAVEL_MM = 15.0
#: The pose the actuators press toward after the plan: the pads this far [mm] past contact.
PRESS_MM = 8.0
#: Shares of the samples: the paper's closure up to the head-on start, the blend onto the axis.
PREFIX_SHARE, BLEND_SHARE = 0.3, 0.3  # a tip moves at most ~34 mm between two of 12 samples
MIN_HEAD_ON_STEPS = 6


def wants_head_on(preset: ClassPreset, d_o_mm: float) -> bool:
    """Whether the class's closure on a grasp size d_o [mm] finishes head-on."""
    return preset.grasp_class.startswith("rp.") and d_o_mm < HEAD_ON_BELOW_MM


def contact_distance_mm(d_o_mm: float) -> float:
    """Thumb-tip to opposing-tip-centroid distance [mm] when the pads touch the object face-on."""
    return d_o_mm + THUMB_RADIUS_MM + FINGER_RADIUS_MM


def head_on_path(preset: ClassPreset, paper_path: np.ndarray, paper_d_mm: np.ndarray, paper_planned_mm: np.ndarray,
                 contact_pose: np.ndarray, d_o_mm: float, steps: int,
                 squeeze_mm: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Replan the end of a closure to finish head-on.

    paper_path (n, 10), paper_d_mm (n,), paper_planned_mm (n,): the paper's closure, the
    virtual-finger distance it reaches and the one it plans; contact_pose (10,): where it
    touches an object of d_o (the closing axis is taken there). Returns (angles (steps, 10),
    planned d (steps,), press pose (10,), the worst distance-task residual [mm]).
    """
    if preset.vf2_point != "tip":
        raise ValueError(f"class {preset.grasp_class} measures d_vf on the middle phalanges: no head-on finish")
    if not preset.grasp_class.startswith("rp."):
        # the pads' face-on contact distance (contact_distance_mm) is a two-pad pinch's
        raise ValueError(f"class {preset.grasp_class} is no precision-prismatic (rp) pinch: no head-on finish")
    start, close = np.asarray(preset.topology.start_rad), np.asarray(preset.topology.close_rad)
    active = [j for j in range(N_JOINTS) if start[j] != close[j]]
    opposing = [FINGERS.index(f) for f in preset.opposing]
    chains = [0, *opposing]
    tips = fk(contact_pose).points_mm[:, 3]
    centroid = tips[opposing].mean(axis=0)
    u = (centroid - tips[0]) / np.linalg.norm(centroid - tips[0])
    middle = (centroid + tips[0]) / 2
    d_touch = contact_distance_mm(d_o_mm)
    vf_task = (((0, 3, 1.0),), tuple((c, 3, 1.0 / len(opposing)) for c in opposing))

    def on_axis(s: float) -> list[np.ndarray]:
        """Tip targets with each pad s [mm] short of face-on contact (the opposing fingers keep
        their spacing across the axis)."""
        thumb = middle - u * (d_o_mm / 2 + THUMB_RADIUS_MM + s)
        return [thumb] + [tips[c] - centroid + middle + u * (d_o_mm / 2 + FINGER_RADIUS_MM + s) for c in opposing]

    n_prefix = max(2, int(round(PREFIX_SHARE * steps)))
    n_blend = max(1, int(round(BLEND_SHARE * steps)))
    n_line = steps - n_prefix - n_blend
    if steps < MIN_HEAD_ON_STEPS or n_line < 2:
        raise ValueError(f"a head-on closure needs at least {MIN_HEAD_ON_STEPS} steps, got {steps}")
    # the paper's closure up to where the pads are TRAVEL_MM (and the blend) from the object;
    # all of it if it never gets that close, only its start pose if it starts closer
    near = np.flatnonzero(paper_d_mm <= d_touch + 2 * TRAVEL_MM)
    k = max(int(near[0]), 1) if near.size else len(paper_d_mm)
    x = np.linspace(0.0, k - 1, n_prefix)
    lo = np.floor(x).astype(int)
    hi = np.minimum(lo + 1, k - 1)
    prefix = paper_path[lo] + (x - lo)[:, None] * (paper_path[hi] - paper_path[lo])
    q = paper_path[k - 1].copy()
    s_first = (float(paper_d_mm[k - 1]) - d_touch) / 2
    s_axis = min(TRAVEL_MM, s_first)  # where the pads are on the axis; d never grows
    blend_from = [fk(q).points_mm[c, 3] for c in chains]
    worst = 0.0

    def step(q0: np.ndarray, s: float, beta: float) -> np.ndarray:
        nonlocal worst
        targets = [(1 - beta) * a + beta * b for a, b in zip(blend_from, on_axis(s))]
        res = solve(q0, [DistanceTask(*vf_task, d_touch + 2 * s)],
                    [PointTask(c, 3, tuple(t)) for c, t in zip(chains, targets)], active=active)
        worst = max(worst, res.high_residual_mm)
        return res.angles_rad

    rows, planned = [], []
    for j, s in enumerate(np.linspace(s_first, s_axis, n_blend + 1)[1:]):
        q = step(q, float(s), (j + 1) / n_blend)
        rows.append(q)
        planned.append(d_touch + 2 * s)
    for s in np.linspace(s_axis, -squeeze_mm / 2, n_line + 1)[1:]:
        q = step(q, float(s), 1.0)
        rows.append(q)
        planned.append(d_touch + 2 * s)
    press = step(q, -PRESS_MM, 1.0)
    prefix_d = np.interp(x, np.arange(len(paper_planned_mm)), paper_planned_mm)
    return np.vstack([prefix, rows]), np.concatenate([prefix_d, planned]), press, worst
