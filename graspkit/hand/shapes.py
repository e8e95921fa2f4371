"""Object primitives (box, cylinder, sphere) in the hand's wrist frame, and the distances the
closure needs: signed distance of points to a primitive, of the hand's capsules to it, and
between the hand's own capsules (self-collision). Lengths in mm, vectorized over points.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .model import HandError

SHAPES: tuple[str, ...] = ("box", "cylinder", "sphere")


@dataclass(frozen=True)
class Primitive:
    """A solid primitive: ``extent_mm`` = full sizes along its local x, y, z (a cylinder's axis
    is its local z and its diameter is extent x = y; a sphere has x = y = z = diameter).
    ``position_mm`` and ``rotation`` (local-to-wrist 3x3) place it in the wrist frame."""

    shape: str
    extent_mm: tuple[float, float, float]
    position_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation: tuple[tuple[float, ...], ...] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    _r: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise HandError(f"unknown primitive {self.shape!r}; expected one of {', '.join(SHAPES)}")
        ext = np.asarray(self.extent_mm, dtype=float)
        if ext.shape != (3,) or not np.all(np.isfinite(ext)) or np.any(ext <= 0):
            raise HandError(f"primitive extents must be 3 positive sizes in mm, got {self.extent_mm}")
        if self.shape == "cylinder" and not np.isclose(ext[0], ext[1]):
            raise HandError(f"a cylinder's x and y extents (its diameter) must match, got {self.extent_mm}")
        if self.shape == "sphere" and not np.allclose(ext, ext[0]):
            raise HandError(f"a sphere's extents must all equal its diameter, got {self.extent_mm}")
        rot = np.asarray(self.rotation, dtype=float)
        if rot.shape != (3, 3) or not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6) or np.linalg.det(rot) < 0:
            raise HandError("primitive rotation must be a 3x3 rotation matrix (orthogonal, not a mirror)")
        object.__setattr__(self, "_r", rot)

    @property
    def rotation_matrix(self) -> np.ndarray:
        return self._r.copy()

    def moved(self, position_mm, rotation=None) -> Primitive:
        rot = self._r if rotation is None else np.asarray(rotation, dtype=float)
        return Primitive(self.shape, self.extent_mm, tuple(float(v) for v in position_mm),
                         tuple(tuple(float(v) for v in row) for row in rot))

    def sdf(self, points_mm: np.ndarray) -> np.ndarray:
        """Signed distance [mm] of points (..., 3): negative inside."""
        local = (np.asarray(points_mm, dtype=float) - np.asarray(self.position_mm)) @ self._r
        half = np.asarray(self.extent_mm) / 2.0
        if self.shape == "sphere":
            return np.linalg.norm(local, axis=-1) - half[0]
        if self.shape == "cylinder":
            d = np.stack([np.linalg.norm(local[..., :2], axis=-1) - half[0], np.abs(local[..., 2]) - half[2]], -1)
        else:
            d = np.abs(local) - half
        outside = np.linalg.norm(np.maximum(d, 0.0), axis=-1)
        return outside + np.minimum(d.max(axis=-1), 0.0)


def sample_segments(segments_mm: np.ndarray, spacing_mm: float = 4.0, max_length_mm: float = 60.0) -> np.ndarray:
    """Points along capsule axes: (..., 2, 3) segments -> (..., n, 3) with n fixed by the
    longest segment a hand link can have, so shapes stay static for vectorization."""
    n = int(np.ceil(max_length_mm / spacing_mm)) + 1
    t = np.linspace(0.0, 1.0, n)[:, None]
    a, b = segments_mm[..., :1, :], segments_mm[..., 1:, :]
    return a + t * (b - a)


def capsule_distance(segments_mm: np.ndarray, radii_mm: np.ndarray, obj: Primitive) -> np.ndarray:
    """Signed distance [mm] of each capsule (..., 2, 3) with radius (...) to the primitive.

    Sampled along the axis (4 mm spacing: the error is below 0.3 mm for 7.5 mm radii)."""
    pts = sample_segments(segments_mm)
    return obj.sdf(pts).min(axis=-1) - radii_mm


def segment_distance(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Closest distance between segments a0-a1 and b0-b1 (..., 3) [mm]; vectorized."""
    u, v, w = a1 - a0, b1 - b0, a0 - b0
    a, b, c = (u * u).sum(-1), (u * v).sum(-1), (v * v).sum(-1)
    d, e = (u * w).sum(-1), (v * w).sum(-1)
    den = a * c - b * b
    s = np.where(den > 1e-12, np.clip((b * e - c * d) / np.maximum(den, 1e-12), 0.0, 1.0), 0.0)
    t = np.clip((b * s + e) / np.maximum(c, 1e-12), 0.0, 1.0)
    s = np.clip((b * t - d) / np.maximum(a, 1e-12), 0.0, 1.0)
    diff = w + s[..., None] * u - t[..., None] * v
    return np.linalg.norm(diff, axis=-1)
