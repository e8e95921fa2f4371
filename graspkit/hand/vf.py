"""Virtual-finger distance d_vf and the paper's linear model d_vf = w1 d_o + w0 per class.

d_vf is the distance between the two virtual fingers of a class: VF1 = the thumb tip, VF2 =
the centroid of the opposing fingers' points (fingertip centres, or middle-phalanx centres for
the light-tool and lateral grasps, where the thumb presses the object against those). The
paper fits the linear model on a sweep of the real hand; we sweep in simulation: the class's
canonical object is grown over the class's size range, the hand closes on each size until
contact (``contact.close_on``), and d_vf is measured where it stopped. Sizes where the hand
cannot hold the object (the thumb or the whole VF2 misses it, or it does not fit the start
pose) are outside the class's usable range and are kept out of the fit (and reported).
Lengths in mm.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .contact import close_on
from .model import FINGER_CHANNELS, FINGERS, HandError
from .presets import ClassPreset, class_preset, vf_points_mm

DEFAULT_SIZES = 10
DEFAULT_STEPS = 40


def d_vf_mm(grasp_class: str | ClassPreset, q) -> np.ndarray:
    """d_vf [mm] of a class for joint angles ``q`` (..., 10)."""
    preset = class_preset(grasp_class) if isinstance(grasp_class, str) else grasp_class
    t, f = vf_points_mm(preset, q)
    return np.linalg.norm(t - f, axis=-1)


@dataclass(frozen=True)
class SweepPoint:
    """One closure of the sweep: object size d_o, d_vf where the hand stopped, and why."""

    d_o_mm: float
    d_vf_mm: float
    angles_rad: tuple[float, ...]
    touching: tuple[bool, ...]
    self_blocked: tuple[str, ...]
    start_blocked: bool
    usable: bool


def sweep(grasp_class: str, sizes: int = DEFAULT_SIZES, steps: int = DEFAULT_STEPS) -> tuple[SweepPoint, ...]:
    """Close the class on its canonical object at ``sizes`` sizes over its size range."""
    preset = class_preset(grasp_class)
    lo, hi = preset.size_range_mm
    out = []
    for d_o in np.linspace(lo, hi, sizes):
        res = close_on(preset.canonical_object(float(d_o)), preset.topology.start_rad, preset.topology.close_rad,
                       steps=steps)
        usable = (not res.start_blocked and res.touches("thumb")
                  and any(res.touches(f) for f in preset.opposing))
        out.append(SweepPoint(float(d_o), float(d_vf_mm(preset, res.angles_rad)),
                              tuple(float(v) for v in res.angles_rad), res.touching, res.self_blocked,
                              res.start_blocked, bool(usable)))
    return tuple(out)


@dataclass(frozen=True)
class VFModel:
    """d_vf = w1 d_o + w0 for one class, fitted by least squares on the usable sweep points."""

    grasp_class: str
    w1: float
    w0_mm: float
    r2: float
    rmse_mm: float
    d_o_range_mm: tuple[float, float]  # the usable sizes the fit saw
    n_fit: int
    n_swept: int
    points: tuple[SweepPoint, ...]

    def d_vf_mm(self, d_o_mm):
        return self.w1 * np.asarray(d_o_mm, dtype=float) + self.w0_mm

    def d_o_mm(self, d_vf_mm):
        """The inverse: the object size a virtual-finger distance grasps."""
        return (np.asarray(d_vf_mm, dtype=float) - self.w0_mm) / self.w1

    def contact_pose(self, d_o_mm: float) -> np.ndarray:
        """Joint angles [rad] where the closure stops on an object of size d_o, interpolated
        between the usable sweep points (clamped at the ends of the usable range)."""
        pts = [p for p in self.points if p.usable]
        xs = np.array([p.d_o_mm for p in pts])
        qs = np.array([p.angles_rad for p in pts])
        return np.array([np.interp(d_o_mm, xs, qs[:, j]) for j in range(qs.shape[1])])


def fit(grasp_class: str, sizes: int = DEFAULT_SIZES, steps: int = DEFAULT_STEPS) -> VFModel:
    """Sweep the class and fit d_vf = w1 d_o + w0 on its usable points."""
    pts = sweep(grasp_class, sizes, steps)
    use = [p for p in pts if p.usable]
    if len(use) < 3:
        raise HandError(f"class {grasp_class}: only {len(use)} of {len(pts)} sweep sizes give a grasp; "
                        "cannot fit the virtual-finger model")
    x = np.array([p.d_o_mm for p in use])
    y = np.array([p.d_vf_mm for p in use])
    a = np.column_stack([x, np.ones_like(x)])
    (w1, w0), *_ = np.linalg.lstsq(a, y, rcond=None)
    resid = y - (w1 * x + w0)
    ss_tot = float(((y - y.mean()) ** 2).sum())
    r2 = 1.0 - float((resid ** 2).sum()) / ss_tot if ss_tot > 0 else float("nan")
    return VFModel(grasp_class, float(w1), float(w0), r2, float(np.sqrt((resid ** 2).mean())),
                   (float(x.min()), float(x.max())), len(use), len(pts), pts)


@functools.cache
def vf_model(grasp_class: str) -> VFModel:
    """The default-resolution model of a class, computed once per process (about 0.3 s)."""
    return fit(grasp_class)


def finger_alpha(preset: ClassPreset, q) -> np.ndarray:
    """Per-finger completion alpha (..., 5) in [0, 1] of joint angles ``q`` (..., 10): the mean
    over a finger's moving joints of how far each went from start to close (0 for a finger the
    topology does not move)."""
    q = np.asarray(q, dtype=float)
    s, c = np.asarray(preset.topology.start_rad), np.asarray(preset.topology.close_rad)
    span = c - s
    frac = np.divide(q - s, span, out=np.zeros_like(q), where=span != 0)
    out = []
    for f in FINGERS:
        ch = [j for j in FINGER_CHANNELS[f] if span[j] != 0]
        out.append(frac[..., ch].mean(axis=-1) if ch else np.zeros(q.shape[:-1]))
    return np.clip(np.stack(out, axis=-1), 0.0, 1.0)


def alpha_for_object(grasp_class: str, dims_cm) -> tuple[np.ndarray, float]:
    """The inverse from an object to the grasp: per-finger alpha (5,) of the pose the class's
    closure stops at on an object of (a, b, c) [cm], and the model's target d_vf [mm]. Only
    inside the class's usable size range, where the pose and the target agree (outside it the
    pose is the range end's and the target extrapolated): HandError otherwise, naming it."""
    preset = class_preset(grasp_class)
    model = vf_model(grasp_class)
    d_o = preset.grasp_size_mm(dims_cm)
    lo, hi = model.d_o_range_mm
    if not lo <= d_o <= hi:
        raise HandError(f"class {grasp_class} closes on {preset.dimension} sizes {lo:.0f}-{hi:.0f} mm; "
                        f"this object's is {d_o:.0f} mm (a, b, c = {tuple(dims_cm)} cm)")
    return finger_alpha(preset, model.contact_pose(d_o)), float(model.d_vf_mm(d_o))
