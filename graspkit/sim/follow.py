"""A table-following closure for precision grasps of objects too thin for a fixed wrist.

With the wrist fixed, the AR10's fingertips sweep through the table on their way to an object
only a centimetre thick, so `placement.plan_grasp` must raise the hand, and the pads then
close over the object instead of on its sides (the "fingertips miss" of most objects under
1.5 cm in notebook 07's census). A person pinching a pencil off a desk lets the hand sink while
the fingers curl, keeping the fingertips just over the surface. This plan does the same: the
presentation and the hand's orientation are searched as in `placement.plan_grasp` (whose
criteria and ranking it reuses), but at every completion alpha of the closure the wrist is at
the height that puts the lowest point of the hand `approach.TABLE_CLEARANCE_M` above the table
(`GraspPlan.wrist_z_m`, world z per closure sample); the trial moves the wrist along it as the
fingers close (`trial._close`). The paper's robot could do the same with its arm, which the
simulation does not model (see `graspkit.sim.trial`).

It is a fall-back: `planning.plan_approach` uses it only for precision classes whose fixed-wrist
plan fails a criterion, and only when a following plan is predicted to hold, so every plan that
passed before is unchanged.
"""

from __future__ import annotations

import numpy as np

from ..taxonomy import GraspClass
from .approach import (
    AXES,
    PRESENTATION,
    TABLE_CLEARANCE_M,
    min_gap,
    quat_from_matrix,
    way_in,
)
from .contacts import ClosureSamples, replay_many
from .objects import SimObject
from .placement import (
    PRESHAPE_ALPHAS,
    PRESHAPE_GAP_M,
    GraspPlan,
    HandGeometry,
    PlanScore,
    in_hand_placements,
    resting_orientations,
)


def following_wrist_z(samples: ClosureSamples, rot_hand: np.ndarray) -> np.ndarray:
    """World wrist height [m] per closure sample that keeps the hand's lowest collision sphere
    `TABLE_CLEARANCE_M` over the table (z = 0), for the hand turned by ``rot_hand``."""
    low = samples.points @ rot_hand[2] - samples.radii  # (A, N): each sphere's bottom below the wrist
    return TABLE_CLEARANCE_M - low.min(axis=1)


def following_placements(gc: GraspClass, obj: SimObject, geo: HandGeometry,
                         samples: ClosureSamples) -> list[tuple[np.ndarray, np.ndarray, int, np.ndarray]]:
    """Every placement a table-following plan may use, for a precision class: (the object's
    centre in the hand frame per closure sample (A, 3), object -> hand rotation, index of its
    resting orientation in `placement.resting_orientations`, wrist height per sample (A,) [m])."""
    j_close = AXES.index(PRESENTATION[gc.name].closes)
    rots, heights = resting_orientations(obj)
    keep = np.abs(rots[:, 2, j_close]) < 0.5  # level closure axis
    up = np.array([0.0, 0.0, 1.0])
    out = []
    for centre, rot_oh in in_hand_placements(gc, obj, geo):
        for r in np.flatnonzero(keep):
            rot_hand = rots[r] @ rot_oh.T
            wrist_z = following_wrist_z(samples, rot_hand)
            # the object's centre in the hand frame moves down the hand as the wrist sinks
            centres = centre[None, :] - np.outer(wrist_z - (heights[r] - rot_hand[2] @ centre), rot_hand.T @ up)
            out.append((centres, rot_oh, int(r), wrist_z))
    return out


def plan_following(gc: GraspClass, obj: SimObject, geo: HandGeometry, samples: ClosureSamples) -> GraspPlan | None:
    """The best table-following plan predicted to hold ``obj`` resting at the table origin, by
    `placement.PlanScore` (the widest pre-shape first, as `placement.plan_grasp`); None when no
    presentation holds, or for a palm (power) class, whose fingers wrap under the object."""
    pres = PRESENTATION[gc.name]
    if pres.palm:
        return None
    j_close = AXES.index(pres.closes)
    rots, heights = resting_orientations(obj)
    placed = following_placements(gc, obj, geo, samples)
    replays = replay_many(gc, obj, samples, [(centres[:, None, :], rot_oh) for centres, rot_oh, _, _ in placed], j_close)
    candidates = [(centres, rot_oh, r, wrist_z, cont)
                  for (centres, rot_oh, r, wrist_z), cont in zip(placed, replays) if cont.holds]
    best = None
    for pre in PRESHAPE_ALPHAS:
        a_pre = int(np.searchsorted(samples.alphas, pre - 1e-9))
        for centres, rot_oh, r, wrist_z, cont in candidates:
            clear = pre == 0.0 or (cont.first > a_pre and min_gap(obj, samples, centres[a_pre], rot_oh, a_pre) >= PRESHAPE_GAP_M)
            key = PlanScore(bool(clear), True, True, 0.0, -round(float(heights[r]), 3), False,
                            round(cont.alignment, 2), round(float(wrist_z[a_pre]), 4))
            if best is None or key > best[0]:
                best = (key, pre, a_pre, centres, rot_oh, r, wrist_z)
        if best is not None and best[0].clear:
            break
    if best is None:
        return None
    key, pre, a_pre, centres, rot_oh, r, wrist_z = best
    rot_hand = rots[r] @ rot_oh.T
    x = np.array([0.0, 0.0, heights[r]]) - rot_hand @ centres[a_pre]  # the wrist at the pre-shape
    return GraspPlan(quat_from_matrix(rots[r]), way_in(obj, samples, x, rot_hand, centres[a_pre], rot_oh, geo, a_pre),
                     pre, TABLE_CLEARANCE_M, key, wrist_z_m=tuple(float(z) for z in wrist_z),
                     alphas=tuple(float(a) for a in samples.alphas))
