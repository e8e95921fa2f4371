"""Grasp taxonomy: the paper's six Cutkosky types, its nine extended classes, and the mapping
from the Yale records' Feix grasp names onto them.

How we read the paper's letters (it gives only ``w`` = power, ``r`` = precision and the second
letters, "after Cutkosky's branches" of his 1989 grasp tree):

=====  ===========================  =========================================================
type   Cutkosky branch              Cutkosky grasps (his numbers)
=====  ===========================  =========================================================
wh     power, prismatic heavy wrap  large diameter 1, small diameter 2, medium wrap 3,
                                    adducted thumb 4; also the hook (15), a wrap with no thumb
wp     power, prismatic, light      light tool 5 (and Feix's other palm grasps of long tools:
                                    index finger extension, stick, palmar)
wt     power, thin (lateral pinch)  lateral pinch 16: the thumb clamps a thin object sideways
wc     power, circular              power disk 10, power sphere 11
rp     precision, prismatic         thumb-4/3/2 finger 6-8, thumb-index finger 9
rc     precision, circular          precision disk 12, precision sphere 13, tripod 14
=====  ===========================  =========================================================

Reading ``h`` as *heavy wrap* (not *hook*) is what the paper's own Table III supports: the
metal water bottle's most frequent class is ``wh.bc``, and humans hold a 660 g bottle in a
medium wrap or large-diameter grasp, not a hook.

The grasp dimension ``d`` says which object dimensions the closure spans (paper Fig. 5). Only
nine (type, dimension) pairs occur in the paper's extended taxonomy, eq. (grasp-topology).
"""

from __future__ import annotations

from dataclasses import dataclass

#: The paper's extended classes H, in its order (Table III columns).
CLASSES: tuple[str, ...] = ("rc.ab", "rc.bc", "rp.b", "rp.c", "wc.abc", "wh.bc", "wh.c", "wp.bc", "wt.c")
#: The six Cutkosky grasp types h.
TYPES: tuple[str, ...] = ("wt", "wp", "wh", "wc", "rp", "rc")
#: Grasp dimensions d (paper eq. 7); only some occur in CLASSES.
DIMENSIONS: tuple[str, ...] = ("a", "b", "c", "ab", "bc", "ac", "abc")

TYPE_NAMES: dict[str, str] = {
    "wt": "power thin (lateral pinch)",
    "wp": "power prismatic, light tool",
    "wh": "power prismatic, heavy wrap",
    "wc": "power circular (sphere / disk)",
    "rp": "precision prismatic (thumb against fingers)",
    "rc": "precision circular (disk, sphere, tripod)",
}


@dataclass(frozen=True)
class GraspClass:
    """One extended class H = h.d, e.g. ``rp.b``: precision prismatic closing across b."""

    name: str
    type: str
    dimension: str

    @property
    def is_power(self) -> bool:
        return self.type.startswith("w")

    @property
    def closes_around(self) -> tuple[str, ...]:
        """Feature names of the object dimensions the closure spans, e.g. ('b_cm', 'c_cm')."""
        return tuple(f"{axis}_cm" for axis in self.dimension)


def by_probability(probabilities) -> list[str]:
    """The nine classes, most probable first (ties keep `CLASSES` order), for probabilities
    (9,) in `CLASSES` order."""
    order = sorted(range(len(CLASSES)), key=lambda i: -float(probabilities[i]))
    return [CLASSES[i] for i in order]


def split(name: str) -> GraspClass:
    """Decompose an extended class name into its grasp type h and grasp dimension d."""
    if name not in CLASSES:
        raise ValueError(f"unknown grasp class {name!r}; expected one of {', '.join(CLASSES)}")
    h, d = name.split(".")
    return GraspClass(name, h, d)


GRASP_CLASSES: dict[str, GraspClass] = {c: split(c) for c in CLASSES}

#: The 32 Feix grasp names of the Yale records -> Cutkosky type. ``None`` = not a prehensile
#: closure the hand can deploy (platform: the object rests on the open palm, so there is no
#: virtual-finger distance to size); those records are left out of the labels.
FEIX_TO_TYPE: dict[str, str | None] = {
    # power, palm opposition, fingers wrap a prism: heavy wrap (Cutkosky 1-4) and hook (15)
    "large diameter": "wh",
    "small diameter": "wh",
    "medium wrap": "wh",
    "adducted thumb": "wh",
    "fixed hook": "wh",
    "ring": "wh",  # thumb and index wrap a cylinder's cross-section (Feix 31, power)
    # power, light prismatic grasps of tools and handles (Cutkosky 5)
    "light tool": "wp",
    "index finger extension": "wp",
    "stick": "wp",
    "palmar": "wp",
    # power circular (Cutkosky 10, 11)
    "power sphere": "wc",
    "power disk": "wc",
    # thin objects clamped sideways or flat between thumb and fingers (Cutkosky 16)
    "lateral pinch": "wt",
    "lateral tripod": "wt",
    "extension type": "wt",
    "ventral": "wt",
    # precision prismatic: thumb opposes one or more finger pads (Cutkosky 6-9)
    "thumb-4 finger": "rp",
    "thumb-3 finger": "rp",
    "thumb-2 finger": "rp",
    "thumb-index finger": "rp",
    "tip pinch": "rp",
    "inferior pincer": "rp",
    "parallel extension": "rp",
    "writing tripod": "rp",
    "adduction": "rp",
    # precision circular (Cutkosky 12-14)
    "precision disk": "rc",
    "precision sphere": "rc",
    "tripod": "rc",
    "quadpod": "rc",
    "sphere-3 finger": "rc",
    "sphere-4 finger": "rc",
    # non-prehensile
    "platform": None,
}

#: Yale ``GraspedDimension`` values.
YALE_DIMENSIONS: tuple[str, ...] = ("a/b", "a/b/c", "b", "b/c", "c", "floppy")


def class_dimension(grasp_type: str, grasped: str) -> str:
    """The extended-class dimension for a Cutkosky type and a Yale ``GraspedDimension``.

    Each type admits only the dimensions of the paper's nine classes; the recorded dimension
    picks among them:

    - wc: always ``abc`` (the hand surrounds the object);
    - wp, wt: always ``bc`` / ``c`` (their only classes);
    - wh: ``c`` when only c was grasped (a flat handle), otherwise ``bc``;
    - rp: ``c`` when only c was grasped (pinching the thickness) or the object is floppy (a
      pinch of cloth), otherwise ``b``;
    - rc: ``ab`` when the grasp spans a (a lid or a disk held at its rim), otherwise ``bc``.
      A circular grasp surrounds two dimensions; a "circular" record whose grasped dimension
      is a single one (``b`` or ``c``) is an opposition across that one dimension, i.e. the
      precision prismatic class ``rp.b`` / ``rp.c`` (see `extended_class`).

    The rule reads only the record (grasp name and grasped dimension), never the object's
    measured features, so labels stay independent of the features they are predicted from.
    """
    if grasped not in YALE_DIMENSIONS:
        raise ValueError(f"unknown GraspedDimension {grasped!r}")
    if grasp_type == "wc":
        return "abc"
    if grasp_type == "wp":
        return "bc"
    if grasp_type == "wt":
        return "c"
    if grasp_type == "wh":
        return "c" if grasped == "c" else "bc"
    if grasp_type == "rp":
        return "c" if grasped in ("c", "floppy") else "b"
    if grasp_type == "rc":
        return "ab" if grasped in ("a/b", "a/b/c") else "bc"
    raise ValueError(f"unknown grasp type {grasp_type!r}")


def extended_class(feix_grasp: str, grasped_dimension: str) -> str | None:
    """Map one Yale record (Feix grasp name, GraspedDimension) to an extended class, or None
    for a non-prehensile grasp that the labels leave out."""
    key = feix_grasp.strip().lower()
    if key not in FEIX_TO_TYPE:
        raise ValueError(f"unknown Feix grasp name {feix_grasp!r}")
    grasp_type = FEIX_TO_TYPE[key]
    if grasp_type is None:
        return None
    grasped = grasped_dimension.strip()
    if grasp_type == "rc" and grasped in ("b", "c"):
        grasp_type = "rp"  # one grasped dimension: two virtual fingers oppose across it
    name = f"{grasp_type}.{class_dimension(grasp_type, grasped)}"
    assert name in CLASSES, name
    return name


#: Which Yale records serve the paper's task, "securely holding and supporting an object in
#: midair": those whose ``Force`` is ``weight`` (the hand carries the object's weight), not
#: ``interaction`` (the hand pushes the object against the world: wiping, turning, writing).
YALE_HOLDING_FORCE = "weight"
