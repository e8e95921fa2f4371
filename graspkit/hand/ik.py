"""Multi-constrained inverse kinematics of the AR10 (prioritised, after Yamane & Nakamura 2003).

Two priority levels: the high-priority tasks (on the distal phalanges: fingertip positions,
or the virtual-finger distance between the thumb tip and the opposing fingertips) are met
first; the low-priority tasks (points on the middle and proximal phalanges) are met as well
as possible in the null space of the first. Each iteration takes the damped pseudo-inverse step

    dq = J1+ e1 + (J2 N1)+ (e2 - J2 J1+ e1),   N1 = I - J1+ J1,

and joint limits are respected by clamping: a joint that would leave its range is pinned at
the limit (its Jacobian column removed) and the step is recomputed. Lengths in mm, angles rad.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .kinematics import HandKinematics, Pose, hand_kinematics
from .model import LOWER_RAD, N_JOINTS, UPPER_RAD, check_angles

DAMPING_MM = 0.5  # damping of the pseudo-inverses (in task units): keeps steps bounded near singularities
MAX_STEP_RAD = 0.25
MAX_LOW_STEP_RAD = 0.05
LOW_GAIN = 0.5
POLISH_ITER = 20
STEP_TOL_RAD = 1e-3  # stop when no joint moves more than this (about 0.1 mm at a fingertip)


@dataclass(frozen=True)
class PointTask:
    """Put point ``point`` (1 = PIP / thumb flexion joint, 2 = DIP / thumb bend, 3 = tip) of
    chain ``chain`` (index in FINGERS) at ``target_mm`` (3,)."""

    chain: int
    point: int
    target_mm: tuple[float, float, float]


@dataclass(frozen=True)
class DistanceTask:
    """Make the distance between two weighted point groups (VF1, VF2) equal ``target_mm``.
    Groups are tuples of (chain, point, weight); weights of a group sum to 1."""

    vf1: tuple[tuple[int, int, float], ...]
    vf2: tuple[tuple[int, int, float], ...]
    target_mm: float


Task = PointTask | DistanceTask


def _all_jacobians(pose: Pose) -> np.ndarray:
    """d P[c, k] / d q for every chain point: (5, 4, 3, 10), in one vectorised pass."""
    pts, axes, amap = pose.points_mm, pose.axes, pose.hand.angle_map
    diff = pts[:, :, None, :] - pts[:, None, :, :]  # (c, k, s, 3): P_k - P_s
    cols = np.cross(axes[:, None, :, :], diff)  # w_s x (P_k - P_s)
    mask = np.tri(4, 4, -1)  # s < k
    return np.einsum("cksi,ks,csj->ckij", cols, mask, amap)


@dataclass(frozen=True, eq=False)
class _Level:
    """One priority level in array form (built once per solve): point tasks by index, and
    distance tasks as weight maps over the (chain, point) grid."""

    chains: np.ndarray  # (n,)
    points: np.ndarray  # (n,)
    targets_mm: np.ndarray  # (n, 3)
    w1: np.ndarray  # (m, 5, 4)
    w2: np.ndarray  # (m, 5, 4)
    d_mm: np.ndarray  # (m,)

    @classmethod
    def of(cls, tasks: Sequence[Task]) -> _Level:
        pts = [t for t in tasks if isinstance(t, PointTask)]
        dists = [t for t in tasks if isinstance(t, DistanceTask)]
        w1, w2 = np.zeros((len(dists), 5, 4)), np.zeros((len(dists), 5, 4))
        for i, t in enumerate(dists):
            for c, k, w in t.vf1:
                w1[i, c, k] += w
            for c, k, w in t.vf2:
                w2[i, c, k] += w
        return cls(np.array([t.chain for t in pts], dtype=int), np.array([t.point for t in pts], dtype=int),
                   np.array([t.target_mm for t in pts], dtype=float).reshape(-1, 3), w1, w2,
                   np.array([t.target_mm for t in dists], dtype=float))

    @property
    def size(self) -> int:
        return 3 * len(self.chains) + len(self.d_mm)

    def stack(self, pose: Pose, jac: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """(error, Jacobian, largest task error [mm])."""
        pts = pose.points_mm
        e_pt = self.targets_mm - pts[self.chains, self.points]
        j_pt = jac[self.chains, self.points].reshape(-1, N_JOINTS)
        w = self.w1 - self.w2
        v = np.einsum("mck,cki->mi", w, pts)
        dist = np.linalg.norm(v, axis=-1)
        u = v / np.maximum(dist, 1e-9)[:, None]
        j_d = np.einsum("mi,mck,ckij->mj", u, w, jac)
        e_d = self.d_mm - dist
        worst = max(float(np.linalg.norm(e_pt, axis=-1).max(initial=0.0)), float(np.abs(e_d).max(initial=0.0)))
        return np.concatenate([e_pt.ravel(), e_d]), np.vstack([j_pt, j_d]), worst


def _dpinv(a: np.ndarray, damping: float) -> np.ndarray:
    """Damped pseudo-inverse A^T (A A^T + l^2 I)^-1 (rows <= columns) or its dual."""
    m, n = a.shape
    if m == 0:
        return np.zeros((n, 0))
    if m <= n:
        return a.T @ np.linalg.solve(a @ a.T + damping ** 2 * np.eye(m), np.eye(m))
    return np.linalg.solve(a.T @ a + damping ** 2 * np.eye(n), a.T)


@dataclass(frozen=True)
class IKResult:
    angles_rad: np.ndarray
    high_residual_mm: float  # largest high-priority error (point distance, or |d - target|)
    low_residual_mm: float
    iterations: int
    converged: bool


def _iterate(hk: HandKinematics, q: np.ndarray, high: _Level, low: _Level | None,
             free: np.ndarray) -> tuple[np.ndarray, float, float]:
    """One prioritised step; returns (new q, largest joint step, high-priority error before it)."""
    pose = hk.fk(q)
    jac = _all_jacobians(pose)
    e1, j1, r1 = high.stack(pose, jac)
    e2, j2 = (low.stack(pose, jac)[:2]) if low is not None and low.size else (np.zeros(0), np.zeros((0, N_JOINTS)))
    pinned = ~free
    q = q.copy()
    for _ in range(N_JOINTS):  # pin joints at their limits until the step stays inside
        a1, a2 = j1 * ~pinned, j2 * ~pinned
        dq = _dpinv(a1, DAMPING_MM) @ e1
        dq = dq / max(1.0, float(np.abs(dq).max()) / MAX_STEP_RAD)
        if e2.size:  # the exact projector, so that the second level cannot disturb the first
            n1 = np.eye(N_JOINTS) - np.linalg.pinv(a1, rcond=1e-8) @ a1
            dq2 = LOW_GAIN * (_dpinv(a2 @ n1, DAMPING_MM) @ (e2 - a2 @ dq))
            # null-space steps keep the first level only to first order: keep them short
            dq = dq + dq2 / max(1.0, float(np.abs(dq2).max()) / MAX_LOW_STEP_RAD)
        new = q + dq
        out = (~pinned) & ((new < LOWER_RAD) | (new > UPPER_RAD))
        if not out.any():
            break
        pinned |= out
        q = np.where(out, np.clip(new, LOWER_RAD, UPPER_RAD), q)
    dq = dq * ~pinned
    return np.clip(q + dq, LOWER_RAD, UPPER_RAD), float(np.abs(dq).max()), r1


def solve(q0, high: Sequence[Task], low: Sequence[Task] = (), *, active: Sequence[int] | None = None,
          max_iter: int = 60, tol_mm: float = 0.05, hand: HandKinematics | None = None) -> IKResult:
    """Solve the two-level problem from ``q0`` (10 angles). ``active`` = the joints allowed to
    move (default all). Stops when the high-priority error is below ``tol_mm`` and the step is
    small, or after ``max_iter`` iterations. A ``q0`` beyond the joint limits is clamped to
    them first, and every iterate stays within them."""
    hk = hand or hand_kinematics()
    q = check_angles(q0, clip=True).copy()
    free = np.zeros(N_JOINTS, dtype=bool)
    free[list(range(N_JOINTS)) if active is None else list(active)] = True
    lv1, lv2 = _Level.of(high), _Level.of(low)
    it = 0
    while it < max_iter:
        q, step, r1 = _iterate(hk, q, lv1, lv2, free)
        it += 1
        if r1 < tol_mm and step < STEP_TOL_RAD:
            break
    # the low level may keep pulling along curved null-space directions: finish on the first
    # level alone so that it is met (this moves the least-norm way)
    for _ in range(POLISH_ITER):
        q, step, r1 = _iterate(hk, q, lv1, None, free)
        it += 1
        if r1 < tol_mm / 10 or step < 1e-7:
            break
    pose = hk.fk(q)
    jac = _all_jacobians(pose)
    r1 = lv1.stack(pose, jac)[2]
    r2 = lv2.stack(pose, jac)[2] if lv2.size else 0.0
    return IKResult(q, r1, r2, it, r1 <= tol_mm)


def fingertip_tasks(targets_mm: np.ndarray, chains: Sequence[int] = range(5)) -> list[PointTask]:
    """High-priority fingertip tasks for chains' tips at ``targets_mm`` (n, 3)."""
    return [PointTask(c, 3, tuple(float(v) for v in targets_mm[i])) for i, c in enumerate(chains)]


def phalanx_tasks(pose: Pose, chains: Sequence[int]) -> list[PointTask]:
    """Low-priority tasks: the ends of the proximal and middle phalanges of ``chains`` where
    they are in ``pose``."""
    return [PointTask(c, k, tuple(float(v) for v in pose.points_mm[c, k])) for c in chains for k in (1, 2)]
