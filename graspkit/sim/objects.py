"""Simulated objects: a knowledge-base row as a pybullet primitive with its mass and friction.

The knowledge base stores three sorted dimensions (a >= b >= c), a coarse shape class and the
object's name, but no cross-section. The primitive is chosen by `primitive_for`:

- a round body is a ``radial`` object or one whose name says it is round (bottle, can, ball,
  disk, cap, ...); for it, in this order:
  - ``sphere`` when c >= 0.8 a and it is ``radial`` or its name is a sphere word (ball,
    orange, ...);
  - a *disk* ``cylinder`` (axis along c, diameter (a+b)/2) when b >= 0.85 a;
  - a *rod* ``cylinder`` (axis along a, diameter (b+c)/2) when c >= 0.85 b;
  - else a box;
- ``box`` (a x b x c) for everything else, cubes included.

Every primitive is expressed in the object frame whose x, y, z axes are a, b, c, so the rest of
`graspkit.sim` reasons about "the a axis" regardless of the primitive.

Friction (dry contact against the AR10's fingertip pads) is a documented table, not a tuned
value: `FRICTION_BY_MATERIAL` gives a representative handbook coefficient for the pair
material vs. firm plastic/elastomer (Engineering Toolbox-style ranges: plastic-plastic 0.3-0.4,
steel-plastic 0.3-0.4, glass-plastic 0.2-0.3, wood-plastic 0.4-0.5, paper/cardboard 0.4-0.5,
cloth 0.5-0.6, rubber 0.8-1.0), scaled by `TEXTURE_FACTOR` (smooth 0.85, medium 1.0,
rough 1.15). Bullet multiplies the two bodies' lateral coefficients, so the hand and table are
given lateral friction 1.0 and the object carries the pair coefficient. Spinning and rolling
friction follow Bullet's combination rule (object coefficient x other body's lateral
friction) and model a contact patch: spinning = mu x 3 mm (torsional friction of a ~6 mm pad
patch), rolling = 0.2 mm (a rigid object rolling on a firm surface).

Known engine artifact: a rod (a cylinder lying on its side) that a finger sets rolling speeds
up instead of slowing down, sinking a few millimetres into the table as it goes (Bullet's
contact points on a rolling cylinder; it happens with zero spinning and rolling friction too,
and with a polygonal prism in place of the cylinder). In notebook 07's class census (seed 0,
in a development run) 16 of the 297 rod trials ended with the rod rolled off the table,
recorded as a ``drop``. A table rolling resistance large enough to stop most of it (2 mm,
unphysically high: 5 of 297) changed which of those trials failed but not how many held (43
either way), so the physics is left as it is.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..exceptions import GraspkitError

#: Lateral friction coefficient of the pair (object material, AR10 fingertip pad), dry.
FRICTION_BY_MATERIAL: dict[str, float] = {
    "plastic": 0.35,
    "metal": 0.35,
    "glass": 0.25,
    "wood": 0.45,
    "paper": 0.45,
    "rubber": 0.90,
    "fabric": 0.55,
    "other": 0.35,
}
#: Multiplier on the material coefficient for the surface texture.
TEXTURE_FACTOR: dict[str, float] = {"smooth": 0.85, "medium": 1.0, "rough": 1.15}
#: Contact-patch radius for torsional (spinning) friction: spinning = mu * this [m].
SPIN_PATCH_M = 0.003
#: Rolling-resistance length of a rigid object on a firm surface [m].
ROLLING_M = 0.0002

#: Dimensions outside this range cannot be simulated meaningfully (cm).
MIN_DIM_CM = 0.05
MAX_DIM_CM = 200.0
MAX_MASS_G = 50_000.0

_ROUND_WORDS = (
    "bottle", "can", "cup", "mug", "jar", "cylinder", "ball", "tube", "pipe", "dowel", "disk",
    "disc", "cap", "lid", "roll", "pen", "pencil", "marker", "candle", "glass", "tumbler",
    "battery", "shaker", "canister", "flask", "tin", "orange", "apple", "lemon", "lime", "peach",
    "plum", "pear", "egg", "sphere", "globe", "coin", "plate", "bowl", "puck", "spool", "rod",
)
_SPHERE_WORDS = ("ball", "orange", "apple", "lemon", "lime", "peach", "plum", "sphere", "globe")


class InvalidObjectError(GraspkitError, ValueError):
    """An object that cannot be simulated (zero, negative, non-finite or absurd size or mass).

    Raised only by `make_object`; `graspkit.sim.trial` turns it into the recorded failure
    ``invalid_object`` rather than letting it escape a batch.
    """


@dataclass(frozen=True)
class SimObject:
    """A rigid primitive standing in for one object.

    kind: ``box``, ``cylinder`` or ``sphere``. dims_cm: the (a, b, c) extent of the primitive
    along its object-frame x, y, z axes. axis: for a cylinder, ``"a"`` (a rod lying along x) or
    ``"c"`` (a disk with its axis along z). mass_g: the KB mass. lateral_friction etc.: the
    coefficients given to pybullet (see the module docstring).
    """

    kind: str
    dims_cm: tuple[float, float, float]
    mass_g: float
    lateral_friction: float
    spinning_friction: float
    rolling_friction: float
    axis: str = ""
    material: str = "other"
    texture: str = "medium"
    name: str = ""

    @property
    def half_extents_m(self) -> tuple[float, float, float]:
        return tuple(d / 200.0 for d in self.dims_cm)  # type: ignore[return-value]

    @property
    def mass_kg(self) -> float:
        return self.mass_g / 1000.0


def friction_for(material: str | None, texture: str | None) -> tuple[float, float, float]:
    """(lateral, spinning, rolling) coefficients for a material and texture (unknown -> other /
    medium)."""
    mu = FRICTION_BY_MATERIAL.get(material or "other", FRICTION_BY_MATERIAL["other"])
    mu *= TEXTURE_FACTOR.get(texture or "medium", 1.0)
    return mu, mu * SPIN_PATCH_M, ROLLING_M


def _name_words(name: str) -> set[str]:
    words = set(re.findall(r"[a-z]+", name.lower()))
    return words | {w[:-1] for w in words if w.endswith("s")}


def primitive_for(dims_cm: tuple[float, float, float], shape: str | None, name: str = "") -> tuple[str, str]:
    """(kind, axis) of the primitive for sorted dimensions, a KB shape class and a name."""
    a, b, c = dims_cm
    words = _name_words(name)
    round_name = any(w in words for w in _ROUND_WORDS)
    if shape == "radial" or round_name:
        if c / a >= 0.8 and (shape == "radial" or any(w in words for w in _SPHERE_WORDS)):
            return "sphere", ""
        if b / a >= 0.85:
            return "cylinder", "c"
        if c / b >= 0.85:
            return "cylinder", "a"
    return "box", ""


def _check(name: str, value: Any, low: float, high: float, unit: str) -> float:
    if isinstance(value, bool):  # float(True) is 1.0: a flag is not a size or a mass
        raise InvalidObjectError(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidObjectError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x < low or x > high:
        raise InvalidObjectError(f"{name}={value!r} {unit} is outside the simulable range [{low}, {high}] {unit}")
    return x


def make_object(features: Mapping[str, Any], *, name: str | None = None, kind: str | None = None) -> SimObject:
    """Build the simulated primitive of an object from its features (a KB row or a mapping with
    a_cm, b_cm, c_cm, mass_g, shape, material, texture and optionally name).

    Raises InvalidObjectError for a size or mass that cannot be simulated (e.g. 0 or 10 m).
    """
    dims = sorted((_check(d, features.get(d), MIN_DIM_CM, MAX_DIM_CM, "cm") for d in ("a_cm", "b_cm", "c_cm")),
                  reverse=True)
    mass = _check("mass_g", features.get("mass_g"), 0.1, MAX_MASS_G, "g")
    label = name if name is not None else str(features.get("name") or "")
    if kind is None:
        kind, axis = primitive_for((dims[0], dims[1], dims[2]), features.get("shape"), label)
    else:
        axis = {"cylinder": "a", "box": "", "sphere": ""}.get(kind)
        if axis is None:
            raise InvalidObjectError(f"unknown primitive kind {kind!r}")
    a, b, c = dims
    if kind == "sphere":
        d = (a + b + c) / 3.0
        extent = (d, d, d)
    elif kind == "cylinder" and axis == "c":
        d = (a + b) / 2.0
        extent = (d, d, c)
    elif kind == "cylinder":
        d = (b + c) / 2.0
        extent = (a, d, d)
    else:
        extent = (a, b, c)
    material = features.get("material") or "other"
    texture = features.get("texture") or "medium"
    lateral, spinning, rolling = friction_for(material, texture)
    return SimObject(kind=kind, dims_cm=extent, mass_g=mass, lateral_friction=lateral,
                     spinning_friction=spinning, rolling_friction=rolling, axis=axis,
                     material=str(material), texture=str(texture), name=label)
