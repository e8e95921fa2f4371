"""Where the object sits in the hand, how it rests on the table, and where the wrist goes.

The hand's closing pose fixes the object in the hand up to a little freedom: the object's
closure axis (`approach.PRESENTATION`) lies along the hand's closure axis u, centred on the
grasp centre g (precision; a deep object may also sit deeper, so that the fingertips hold it
`PINCH_DEPTH_M` in from the face they reach over) or pressed against the palm (power: its palm
axis along the palm normal, `PALM_GAP_M` off the palm). Precision grasps may still roll the
object about u (`N_ROLL` angles). The object may rest on the table in any of its 24
axis-aligned orientations in which it is stable (the narrow side of the face it rests on >=
`STABLE_RATIO` x its height; a plate stood on its edge would topple on a real table, though the
simulation, exactly balanced, would keep it up); together these fix the wrist pose.

For each placement the closure is replayed kinematically against the (believed) object: every
finger moves along the planned path until one of its links touches (`contacts.replay`), which
predicts where each finger meets the object and with what contact normal. `plan_grasp` keeps
the best combination, comparing in order:

1. a pre-shaped hand (alpha > 0, see below) clears the object by `PRESHAPE_GAP_M`. The open
   hand (alpha 0) passes unchecked: a power grasp's palm sits `PALM_GAP_M` off the object by
   design, and a class's open pose may already touch the object it wraps. Requiring the open
   hand not to overlap the object would flag 507 of the 1962 plans of notebook 07's class census
   (a development run), 89 of which held, and leave the check's precision unchanged (89 % of the
   plans passing every criterion held either way), so it is not a criterion;
2. the object's closure axis is level (one virtual finger cannot be under it);
3. the grasp is predicted to hold: the thumb and an opposing finger touch the object, with
   their distal pads and contact normals within the friction cone of the closure axis, and no
   opposing finger touches it otherwise (precision), or anywhere (power); a precision grip must
   also pass the antipodal test (`contacts.antipodal`): the line from the thumb's contact to the
   opposing contacts' centroid lies inside both friction cones, else the squeeze turns the
   object out of the grip (two pads offset along a handle, the lateral pinch's usual failure);
4. the closure (each finger up to its contact) sweeps no deeper than `RAISE_TOLERANCE_M` into
   the table (else the hand is raised by what is missing, and the contacts re-predicted; a
   precision plan that still fails 1-4 may be replaced by one whose wrist follows the table
   as the fingers close, `graspkit.sim.follow`, when that one is predicted to hold);
5. a lower object centre (a larger face down), then a precision grip `LOW_GRIP` below the
   object's centre over one at its centre, then better aligned contact normals, then a higher
   wrist.

Pre-shape (the paper's d_start): the hand may start its closure from alpha > 0; the widest
start (smallest alpha of `PRESHAPE_ALPHAS`) whose best combination meets 1-4 is used. The wrist's
way in is `approach.way_in`: straight down from `approach.PREGRASP_M` above, unless that runs the
pre-shaped hand into the object, then along the line from its palm to the object; when that
line is not clear either (open fingers curving round the object they straddle), the plan says so
(`WristPlan.clear_path`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..taxonomy import GraspClass
from .approach import (
    AXES,
    ORIENTATIONS,
    PALM_GAP_M,
    PINCH_DEPTH_M,
    PRESENTATION,
    TABLE_CLEARANCE_M,
    WristPlan,
    extent_along,
    min_gap,
    orthonormal_to,
    quat_from_matrix,
    way_in,
)
from .contacts import ClosureSamples, Contacts, replay_many
from .objects import SimObject

RAISE_TOLERANCE_M = 0.005
STABLE_RATIO = 0.25
PRESHAPE_ALPHAS = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
PRESHAPE_GAP_M = 0.006
N_ROLL = 24
#: Precision grips are placed this fraction of the object's half-height below its centre when
#: the table allows (the pads then press on or below the widest section of a round object).
LOW_GRIP = 0.35


@dataclass(frozen=True, eq=False)
class HandGeometry:
    """The hand as the planner sees it, in its base frame [m]: grasp centre g and closure axis
    u where the fingertips should meet the object, the palm point and normal."""

    g: np.ndarray
    u: np.ndarray
    palm_point: np.ndarray
    palm_normal: np.ndarray


class PlanScore(NamedTuple):
    """How `plan_grasp` ranks plans, compared in field order (module docstring, 1-5)."""

    clear: bool  # the pre-shaped hand clears the object
    level: bool  # the closure axis is level
    holds: bool  # the predicted contacts hold the object
    neg_raise_excess_m: float  # minus the raise beyond `RAISE_TOLERANCE_M` the table forces
    neg_height_m: float  # minus the object's centre height (a larger face down is better)
    low_grip: bool  # a precision grip `LOW_GRIP` below the centre
    alignment: float  # the worst contact normal's |cos| to the closure axis
    wrist_z_m: float  # the wrist's height (higher is better)


@dataclass(frozen=True, eq=False)
class GraspPlan:
    """The chosen presentation: object orientation (xyzw, world), wrist plan, pre-shape alpha,
    the lowest hand point over the closure before raising [m], and the score it won with. A
    table-following plan (`graspkit.sim.follow`) also gives the wrist's world height [m] at each
    closure completion of ``alphas``; None: the wrist stays at its grasp pose while closing."""

    object_orientation_xyzw: np.ndarray
    wrist: WristPlan
    pre_alpha: float
    lowest_m: float
    score: PlanScore
    wrist_z_m: tuple[float, ...] | None = None
    alphas: tuple[float, ...] | None = None

    def wrist_z_at(self, alpha: float) -> float:
        """The wrist's height [m] at closure completion ``alpha`` (the grasp pose's if fixed)."""
        if self.wrist_z_m is None:
            return float(self.wrist.grasp_position_m[2])
        return float(np.interp(alpha, self.alphas, self.wrist_z_m))

    @property
    def raise_excess_m(self) -> float:
        """How much more than `RAISE_TOLERANCE_M` the hand must be raised off this plan for the
        closure to clear the table (0 when it need not)."""
        return -float(self.score.neg_raise_excess_m)


def in_hand_placements(gc: GraspClass, obj: SimObject, geo: HandGeometry) -> list[tuple[np.ndarray, np.ndarray]]:
    """Candidate (object centre, object->hand rotation) placements in the hand frame."""
    pres = PRESENTATION[gc.name]
    j_close = AXES.index(pres.closes)
    others = [j for j in range(3) if j != j_close]
    u = geo.u
    if pres.palm:
        n = geo.palm_normal - (geo.palm_normal @ u) * u
        dirs = [(AXES.index(pres.palm), n / np.linalg.norm(n))]
    else:
        e1, e2 = orthonormal_to(u)
        dirs = [(others[0], np.cos(t) * e1 + np.sin(t) * e2) for t in np.linspace(0, 2 * np.pi, N_ROLL, endpoint=False)]
    reach = geo.g - geo.palm_point
    reach = reach - (reach @ u) * u
    reach /= max(np.linalg.norm(reach), 1e-9)
    out = []
    for j_second, v in dirs:
        rot = np.zeros((3, 3))
        rot[:, j_close], rot[:, j_second] = u, v
        j_third = 3 - j_close - j_second
        rot[:, j_third] = np.cross(u, v)
        if np.linalg.det(rot) < 0:
            rot[:, j_third] *= -1
        if pres.palm:  # against the palm
            out.append((geo.g + v * ((geo.palm_point - geo.g) @ v + PALM_GAP_M + extent_along(obj, rot, -v)), rot))
        else:  # centred on g, or (a deep object) held near the face the fingers reach over
            depth = extent_along(obj, rot, -reach)
            out.append((geo.g, rot))
            if depth > PINCH_DEPTH_M + 0.005:
                out.append((geo.g + reach * (depth - PINCH_DEPTH_M), rot))
    return out


def _base_width(obj: SimObject, rot_obj: np.ndarray) -> float:
    ext = np.abs(rot_obj) @ (2 * np.array(obj.half_extents_m))
    return float(min(ext[0], ext[1]))


def resting_orientations(obj: SimObject) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned orientations (object -> world, (K, 3, 3)) the object keeps on a real
    table (its largest face down always is one), and its centre's height [m] in each."""
    rots = np.array(ORIENTATIONS)
    heights = np.array([extent_along(obj, r, np.array([0.0, 0.0, -1.0])) for r in rots])
    stable = np.array([_base_width(obj, r) for r in rots]) >= STABLE_RATIO * 2 * heights
    return rots[stable], heights[stable]


def plan_grasp(gc: GraspClass, obj: SimObject, geo: HandGeometry, samples: ClosureSamples) -> GraspPlan:
    """Best presentation for ``obj`` (what the robot believes) resting at the table origin."""
    j_close = AXES.index(PRESENTATION[gc.name].closes)
    rots, heights = resting_orientations(obj)
    level = np.abs(rots[:, 2, j_close]) < 0.5
    lows = np.array([0.0] if PRESENTATION[gc.name].palm else [LOW_GRIP, 0.0])
    in_hand = in_hand_placements(gc, obj, geo)
    placements = [(c, r, cont) for (c, r), cont in zip(in_hand, replay_many(gc, obj, samples, in_hand, j_close))]
    cache: dict[tuple, Contacts] = {}
    best = None
    for pre in PRESHAPE_ALPHAS:
        a_pre = int(np.searchsorted(samples.alphas, pre - 1e-9))
        scored = []  # per placement: (clear, r, l_, key_c, x_z, lowest, excess)
        todo: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}  # contacts to re-predict, in first-seen order
        for i, (centre, rot_oh, cont) in enumerate(placements):
            # the open hand (alpha 0) is not checked: see criterion 1
            clear = pre == 0.0 or (cont.first > a_pre and min_gap(obj, samples, centre, rot_oh, a_pre) >= PRESHAPE_GAP_M)
            moving = np.arange(len(samples.alphas))[:, None]
            mask = (moving >= a_pre) & (moving <= cont.stop[None, :])  # each point up to its finger's contact
            if not mask.any():  # everything touches before the pre-shape: keep the pre-shape itself
                mask[a_pre] = True
            pts, radii = samples.points[mask], np.broadcast_to(samples.radii, mask.shape)[mask]
            rz = (rots @ rot_oh.T)[:, 2, :]  # world z row of each hand rotation, (24, 3)
            x_z = heights[:, None] * (1.0 - lows) - (rz @ centre)[:, None]  # wrist height, (24, L)
            lowest = x_z + np.min(rz @ pts.T - radii, axis=1)[:, None]
            deficit = np.maximum(0.0, TABLE_CLEARANCE_M - lowest)
            excess = np.round(np.maximum(0.0, deficit - RAISE_TOLERANCE_M), 4)
            cols = (np.round(x_z, 4), np.broadcast_to(lows > 0, x_z.shape),
                    np.broadcast_to(-np.round(heights, 3)[:, None], x_z.shape), -excess,
                    np.broadcast_to(level[:, None], x_z.shape))
            r, l_ = divmod(int(np.lexsort([c.ravel() for c in cols])[-1]), len(lows))
            # the hand ends up this far above the plan: re-predict the contacts there
            shift = float(deficit[r, l_] - lows[l_] * heights[r])
            key_c = (i, r, round(shift, 4))
            if key_c not in cache and key_c not in todo:
                if abs(shift) < 5e-4:
                    cache[key_c] = cont
                else:
                    up_in_hand = rot_oh @ rots[r][2]  # world up, in the hand frame, per unit of shift
                    todo[key_c] = (centre - up_in_hand * shift, rot_oh)
            scored.append((clear, r, l_, key_c, x_z, lowest, excess))
        cache.update(zip(todo, replay_many(gc, obj, samples, list(todo.values()), j_close)))
        for (centre, rot_oh, _), (clear, r, l_, key_c, x_z, lowest, excess) in zip(placements, scored):
            c2 = cache[key_c]
            key = PlanScore(bool(clear), bool(level[r]), c2.holds, -float(excess[r, l_]), -round(float(heights[r]), 3),
                            bool(lows[l_] > 0), round(c2.alignment, 2), round(float(x_z[r, l_]), 4))
            if best is None or key > best[0]:
                rot_hand = rots[r] @ rot_oh.T
                x = np.array([0.0, 0.0, heights[r] * (1.0 - lows[l_])]) - rot_hand @ centre
                best = (key, pre, rots[r], rot_hand, x, centre, rot_oh, float(lowest[r, l_]), a_pre)
        if best[0][:4] == (True, True, True, 0.0):
            break
    assert best is not None
    key, pre, rot_obj, rot_hand, x, centre, rot_oh, lowest, a_pre = best
    return GraspPlan(quat_from_matrix(rot_obj), way_in(obj, samples, x, rot_hand, centre, rot_oh, geo, a_pre),
                     pre, lowest, key)
