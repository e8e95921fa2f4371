"""Grasp topologies h for the six Cutkosky types and the nine extended classes, and where each
class holds its object in the hand.

A topology is a start pose and a closing pose (10 angles each, servo order); a grasp is
G = alpha . h: joint j at completion alpha_f of its finger is
``start_j + alpha_f (close_j - start_j)`` (per-finger alpha in [0, 1], ``pose``). The closing
pose deliberately overshoots the object (fingers meet or curl fully): the closure stops at
contact. Values are design choices that mimic the human grasp of each type, started from the
AR10 ROS presets (servo 0 = 6400 there, thumb rotation 1.44 rad, thumb facing the fingers).

Each class also says which fingers form the opposing virtual finger (VF2; the thumb is VF1),
its canonical object (a primitive sized for the class), and the object's place and axes in
the wrist frame: ``palm`` objects rest against the palm (power grasps), ``pinch`` objects sit
where the closing pose brings thumb and VF2 together (precision grasps), ``lateral`` objects
sit against the radial side of the index finger (lateral pinch).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..taxonomy import CLASSES, TYPES, split
from .contact import object_clearance
from .kinematics import fk
from .model import FINGER_CHANNELS, FINGERS, N_JOINTS, HandError, check_angles
from .shapes import Primitive

PALM_FRONT_MM = 9.75  # the palm's surface on the flexion side (y)
HAND_AXES = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def _q(thumb_rot, thumb_flex, little, ring, middle, index) -> tuple[float, ...]:
    """A pose from (MCP, PIP) pairs per finger, in servo order."""
    return (thumb_rot, thumb_flex, *little, *ring, *middle, *index)


@dataclass(frozen=True)
class Topology:
    """A grasp topology h: start and closing poses [rad], servo order."""

    name: str
    start_rad: tuple[float, ...]
    close_rad: tuple[float, ...]

    def __post_init__(self) -> None:
        check_angles(self.start_rad)
        check_angles(self.close_rad)


OPEN = (0.17, 0.52)  # an extended finger
CURLED = (1.57, 1.74)  # a fully flexed finger

#: The six types' topologies (TYPES order). Fingers a type does not use stay extended.
TYPE_TOPOLOGIES: dict[str, Topology] = {
    # lateral pinch: fingers curled, the thumb's pad flexes onto the index's radial side
    "wt": Topology("wt", _q(0.85, 0.34, (1.2, 1.4), (1.2, 1.4), (1.2, 1.4), (0.8, 1.0)),
                   _q(0.85, 1.50, (1.2, 1.4), (1.2, 1.4), (1.2, 1.4), (0.8, 1.0))),
    # light tool: a wrap whose index curls less, along the handle
    "wp": Topology("wp", _q(2.15, 0.34, OPEN, OPEN, OPEN, OPEN), _q(2.15, 1.50, CURLED, CURLED, CURLED, (1.2, 1.3))),
    # heavy wrap: the thumb crosses the palm and closes over the object from below
    "wh": Topology("wh", _q(2.15, 0.34, OPEN, OPEN, OPEN, OPEN), _q(2.15, 1.50, CURLED, CURLED, CURLED, CURLED)),
    "wc": Topology("wc", _q(1.90, 0.34, OPEN, OPEN, OPEN, OPEN), _q(1.90, 1.50, CURLED, CURLED, CURLED, CURLED)),
    # precision: thumb opposite index and middle (rp) or index, middle and ring (rc) pads
    "rp": Topology("rp", _q(1.30, 0.34, OPEN, OPEN, (0.17, 0.60), (0.17, 0.60)),
                   _q(1.30, 1.05, OPEN, OPEN, (0.80, 1.40), (0.75, 1.40))),
    "rc": Topology("rc", _q(1.40, 0.34, OPEN, (0.17, 0.60), (0.17, 0.60), (0.17, 0.60)),
                   _q(1.40, 1.15, OPEN, (0.70, 1.50), (0.70, 1.50), (0.65, 1.50))),
}


@dataclass(frozen=True)
class ClassPreset:
    """One extended class deployed on the AR10.

    ``frame``: hand directions of the primitive's local x and y (z = x cross y); ``x``, ``y``,
    ``z`` are the wrist axes, ``u`` the closing direction (thumb tip toward VF2 at the start
    pose), ``w`` = u cross x. ``local_dims``: which object dimension (a, b, c) lies along the
    primitive's local x, y, z (a cylinder's axis is its local z). ``size_range_mm``: the
    grasp-dimension sizes d_o the class is swept over. ``canonical_cm``: (a, b, c) of its
    canonical object.
    """

    grasp_class: str
    topology: Topology
    opposing: tuple[str, ...]
    vf2_point: str  # "tip" (fingertip centres) or "middle" (centre of the middle phalanx)
    shape: str
    frame: tuple[str, str]
    local_dims: tuple[str, str, str]
    site: str
    site_mm: tuple[float, float, float]  # palm: (x, top z, gap); pinch/lateral: offset from the site point
    size_range_mm: tuple[float, float]
    canonical_cm: tuple[float, float, float]

    @property
    def dimension(self) -> str:
        return split(self.grasp_class).dimension

    @property
    def moving_fingers(self) -> tuple[str, ...]:
        s, c = np.asarray(self.topology.start_rad), np.asarray(self.topology.close_rad)
        return tuple(f for f in FINGERS if np.any(s[list(FINGER_CHANNELS[f])] != c[list(FINGER_CHANNELS[f])]))

    def pose(self, alpha) -> np.ndarray:
        """Joint angles [rad] at completion ``alpha``: a scalar, or one value per finger (5,)."""
        return pose(self.topology, alpha)

    def grasp_size_mm(self, dims_cm) -> float:
        """d_o [mm]: the mean of the object dimensions the class closes across (equal for the
        canonical objects: a cylinder's b = c, a sphere's a = b = c)."""
        a = dict(zip("abc", object_dims_cm(dims_cm, allow_missing=True)))
        vals = [a[d] for d in self.dimension]
        if any(v is None or np.isnan(v) for v in vals):  # object_dims_cm refused any other bad value
            raise HandError(f"class {self.grasp_class} closes across {self.dimension}: need positive "
                            f"{', '.join(self.dimension)} dimensions, got a, b, c = {tuple(dims_cm)} cm")
        return 10.0 * float(np.mean(vals))

    def canonical_dims_cm(self, d_o_mm: float | None = None) -> tuple[float, float, float]:
        """The canonical object's (a, b, c) [cm], with the grasped dimensions set to d_o."""
        dims = dict(zip("abc", self.canonical_cm))
        if d_o_mm is not None:
            for d in self.dimension:
                dims[d] = d_o_mm / 10.0
        return dims["a"], dims["b"], dims["c"]

    def place(self, dims_cm) -> Primitive:
        """The class's primitive for an object of (a, b, c) [cm], placed in the wrist frame."""
        return place_object(self, dims_cm)

    def canonical_object(self, d_o_mm: float | None = None) -> Primitive:
        return self.place(self.canonical_dims_cm(d_o_mm))


def pose(topology: Topology, alpha) -> np.ndarray:
    """G = alpha . h: ``start + alpha_f (close - start)`` with alpha scalar or per finger (5,)."""
    a = np.asarray(alpha, dtype=float)
    if a.shape not in ((), (len(FINGERS),)) or not np.all(np.isfinite(a)):
        raise HandError(f"alpha must be a number or {len(FINGERS)} numbers (one per finger), got {alpha!r}")
    if np.any((a < 0) | (a > 1)):
        raise HandError(f"alpha must lie in [0, 1], got {a.tolist()}")
    per_joint = np.empty(N_JOINTS)
    for k, f in enumerate(FINGERS):
        per_joint[list(FINGER_CHANNELS[f])] = a if a.ndim == 0 else a[k]
    s, c = np.asarray(topology.start_rad), np.asarray(topology.close_rad)
    return s + per_joint * (c - s)


def vf_points_mm(preset: ClassPreset, q) -> tuple[np.ndarray, np.ndarray]:
    """Virtual-finger points (VF1 = thumb tip, VF2 = centroid of the opposing points) [mm] for
    joint angles ``q`` (..., 10)."""
    pose_ = fk(np.asarray(q, dtype=float))
    chains = [FINGERS.index(f) for f in preset.opposing]
    if preset.vf2_point == "tip":
        vf2 = pose_.points_mm[..., chains, 3, :].mean(axis=-2)
    else:  # middle phalanx centre
        vf2 = 0.5 * (pose_.points_mm[..., chains, 1, :] + pose_.points_mm[..., chains, 2, :]).mean(axis=-2)
    return pose_.tips_mm[..., 0, :], vf2


def _direction(name: str, u: np.ndarray) -> np.ndarray:
    if name in HAND_AXES:
        return HAND_AXES[name]
    x = HAND_AXES["x"] - u * float(u @ HAND_AXES["x"])
    x /= np.linalg.norm(x)
    return {"u": u, "w": np.cross(u, x)}[name]


def closing_axis(preset: ClassPreset) -> tuple[np.ndarray, np.ndarray]:
    """(site point [mm], closing direction u): the site is where thumb and VF2 meet at the
    closing pose, u points from the thumb tip to VF2 at the start pose."""
    t, f = vf_points_mm(preset, preset.pose(1.0))
    t0, f0 = vf_points_mm(preset, preset.pose(0.0))
    u = (f0 - t0) / np.linalg.norm(f0 - t0)
    return 0.5 * (t + f), u


def object_dims_cm(dims_cm, *, allow_missing: bool = False) -> tuple:
    """(a, b, c) [cm] as three floats; HandError naming the input unless they are three finite
    positive numbers (``allow_missing``: None or NaN may stand for a dimension not known)."""
    try:
        dims = tuple(None if v is None else float(v) for v in dims_cm)
    except (TypeError, ValueError):
        raise HandError(f"object dimensions must be three numbers (a, b, c) in cm, got {dims_cm!r}") from None
    known = [v for v in dims if v is not None and not (allow_missing and np.isnan(v))]
    if len(dims) != 3 or (not allow_missing and len(known) != 3) or not all(np.isfinite(known)) \
            or any(v <= 0 for v in known):
        raise HandError(f"object dimensions must be three positive numbers (a, b, c) in cm, got {dims_cm!r}")
    return dims


def place_object(preset: ClassPreset, dims_cm) -> Primitive:
    dims = dict(zip("abc", (10.0 * v for v in object_dims_cm(dims_cm))))
    local = np.array([dims[d] for d in preset.local_dims])  # extents along local x, y, z [mm]
    extent = local.copy()
    if preset.shape == "cylinder":
        extent[:2] = local[:2].mean()
    elif preset.shape == "sphere":
        extent[:] = local.mean()
    site, u = closing_axis(preset)
    ex, ey = _direction(preset.frame[0], u), _direction(preset.frame[1], u)
    ey = ey - ex * float(ex @ ey)
    ey /= np.linalg.norm(ey)
    rot = np.column_stack([ex, ey, np.cross(ex, ey)])
    if preset.site == "palm":
        x_c, top_z, gap = preset.site_mm
        _, depth, height = np.abs(rot) @ extent  # its box extents along the palm normal and z
        centre = np.array([x_c, PALM_FRONT_MM + gap + depth / 2, top_z - height / 2])
        # against the palm, or against the (slightly flexed) fingers of the start pose if they
        # stand further out: shift out along the palm normal until the start pose is clear
        start = fk(np.asarray(preset.topology.start_rad))
        for _ in range(3):
            obj = Primitive(preset.shape, tuple(extent), tuple(centre), tuple(map(tuple, rot)))
            short = gap - float(object_clearance(start, obj).min())
            if short <= 0.05:
                break
            centre[1] += short
    elif preset.site == "lateral":
        # the object's face rests on the radial (-x) side of the index's middle phalanx
        _, side = vf_points_mm(preset, preset.pose(0.0))
        width = float((np.abs(rot) @ extent)[0])
        radius = fk(np.asarray(preset.topology.start_rad)).hand.capsule_radius_mm[FINGERS.index("index"), 1]
        centre = side - HAND_AXES["x"] * (radius + 0.2 + width / 2) + np.asarray(preset.site_mm)
    else:
        centre = site + np.asarray(preset.site_mm)
    return Primitive(preset.shape, tuple(float(v) for v in extent), tuple(float(v) for v in centre),
                     tuple(tuple(float(v) for v in row) for row in rot))


ALL4 = ("index", "middle", "ring", "little")

# Size ranges: the object sizes d_o [mm] the class's virtual-finger sweep covers (``vf.fit``).
# rp.c shares the rp topology with rp.b and reaches the same 70 mm (a 5 cm box pinched on its
# two large faces), the lateral pinch wt.c 30 mm: widened to where their sweeps stay usable with
# a linear fit R^2 >= 0.99 (notebook 06: rp.c 0.997, wt.c 0.994), from 30 and 16 mm.

CLASS_PRESETS: dict[str, ClassPreset] = {
    "rc.ab": ClassPreset("rc.ab", TYPE_TOPOLOGIES["rc"], ("index", "middle", "ring"), "tip", "cylinder",
                         ("u", "x"), ("a", "b", "c"), "pinch", (0.0, 0.0, 0.0), (30.0, 80.0), (6.0, 6.0, 1.5)),
    "rc.bc": ClassPreset("rc.bc", TYPE_TOPOLOGIES["rc"], ("index", "middle", "ring"), "tip", "sphere",
                         ("u", "x"), ("a", "b", "c"), "pinch", (0.0, 0.0, 0.0), (25.0, 70.0), (5.0, 5.0, 5.0)),
    "rp.b": ClassPreset("rp.b", TYPE_TOPOLOGIES["rp"], ("index", "middle"), "tip", "box",
                        ("x", "u"), ("a", "b", "c"), "pinch", (0.0, 0.0, 0.0), (20.0, 70.0), (8.0, 4.0, 1.5)),
    "rp.c": ClassPreset("rp.c", TYPE_TOPOLOGIES["rp"], ("index", "middle"), "tip", "box",
                        ("x", "w"), ("a", "b", "c"), "pinch", (0.0, 0.0, 0.0), (3.0, 70.0), (5.0, 3.0, 1.0)),
    "wc.abc": ClassPreset("wc.abc", TYPE_TOPOLOGIES["wc"], ALL4, "tip", "sphere",
                          ("x", "y"), ("a", "b", "c"), "palm", (-15.0, 170.0, 1.0), (64.0, 88.0), (7.5, 7.5, 7.5)),
    "wh.bc": ClassPreset("wh.bc", TYPE_TOPOLOGIES["wh"], ALL4, "tip", "cylinder",
                         ("z", "y"), ("b", "c", "a"), "palm", (-15.0, 160.0, 1.0), (35.0, 75.0), (15.0, 5.5, 5.5)),
    "wh.c": ClassPreset("wh.c", TYPE_TOPOLOGIES["wh"], ALL4, "tip", "box",
                        ("x", "z"), ("a", "b", "c"), "palm", (-15.0, 170.0, 1.0), (10.0, 40.0), (15.0, 4.5, 2.5)),
    "wp.bc": ClassPreset("wp.bc", TYPE_TOPOLOGIES["wp"], ALL4, "middle", "cylinder",
                         ("z", "y"), ("b", "c", "a"), "palm", (-15.0, 170.0, 1.0), (16.0, 44.0), (15.0, 3.0, 3.0)),
    "wt.c": ClassPreset("wt.c", TYPE_TOPOLOGIES["wt"], ("index",), "middle", "box",
                        ("x", "y"), ("c", "a", "b"), "lateral", (0.0, 20.0, 0.0), (1.0, 30.0), (6.0, 4.0, 0.6)),
}


def class_preset(grasp_class: str) -> ClassPreset:
    """The AR10 preset of an extended class (``rc.ab`` ... ``wt.c``)."""
    if grasp_class not in CLASS_PRESETS:
        try:
            split(grasp_class)
        except ValueError as exc:  # the taxonomy's message lists the classes; callers catch HandError
            raise HandError(str(exc)) from None
        raise HandError(f"no hand preset for {grasp_class!r}")
    return CLASS_PRESETS[grasp_class]


assert tuple(CLASS_PRESETS) == CLASSES and tuple(TYPE_TOPOLOGIES) == TYPES
