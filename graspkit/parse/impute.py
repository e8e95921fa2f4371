"""DataImputation (Algorithm 1): fill what a description leaves out from knowledge-base priors.

"The rule itself was derived from the priors in the data." The priors are medians computed
from `data/objects.csv` by `priors_from_kb` (cached), never typed in:

- dimensions: per-shape median ratios b/a and c/b of the objects whose size was measured; when
  the mass is stated, the missing dimensions are then scaled together so that the object's
  effective density m / (a b c) is the mass prior's median (below), as when only a mass is
  stated (our extension: the paper derives missing dimensions from the stated ones only);
- mass: per-material (else per-shape, else overall) quartiles of the effective density
  m / (a b c) of measured objects; "light" takes the lower quartile, "heavy" the upper;
- shape, when all three dimensions are stated: the shape whose median (log b/a, log c/b) is
  nearest;
- rigidity, texture, fragility: the material's most common value when it covers >= 60 % of
  that material's objects ("plastic objects are rigid", as the paper's subjects assumed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import lru_cache
from operator import attrgetter
from typing import Any

import numpy as np

from ..features import FEATURES, ObjectFeatures

#: a group (one material, one shape) needs this many objects to give its own prior
MIN_GROUP = 5
#: a material's most common rigidity/texture/fragility is imputed only above this share
MODE_SHARE = 0.6
_QUALITIES = ("rigidity", "texture", "fragility")
_all_features = attrgetter(*FEATURES)
#: ObjectFeatures' fields are FEATURES, in order: positional construction
_POSITION = {name: k for k, name in enumerate(FEATURES)}
assert tuple(f.name for f in fields(ObjectFeatures)) == FEATURES


@dataclass(frozen=True)
class Priors:
    """Knowledge-base priors; keys "*" hold the overall value."""

    ratio_ba: dict[str, float]  # shape -> median b/a
    ratio_cb: dict[str, float]  # shape -> median c/b
    density: dict[str, tuple[float, float, float]]  # "material:x" / "shape:x" / "*" -> q25, q50, q75 (g/cm³)
    shape_centroids: dict[str, tuple[float, float]]  # shape -> median (log b/a, log c/b)
    modes: dict[tuple[str, str], str]  # (feature, material) -> value
    n_objects: int


def _measured(kb: Any, names: tuple[str, ...]) -> np.ndarray:
    from ..kb import split_list  # pandas is imported only when priors are computed

    annotated = kb["annotated"].map(split_list)
    return np.array([not (set(names) & set(a)) for a in annotated], dtype=bool)


def priors_from_kb(kb: Any) -> Priors:
    """Compute the priors from a knowledge-base DataFrame (columns of `graspkit.kb.KB_COLUMNS`)."""
    dims_ok = _measured(kb, ("a_cm", "b_cm", "c_cm"))
    mass_ok = dims_ok & _measured(kb, ("mass_g",))
    a, b, c = (kb[k].to_numpy(dtype=float) for k in ("a_cm", "b_cm", "c_cm"))
    mass = kb["mass_g"].to_numpy(dtype=float)
    shape = kb["shape"].to_numpy(dtype=object)
    material = kb["material"].to_numpy(dtype=object)
    ba, cb = b / a, c / b
    if dims_ok.sum() == 0:
        raise ValueError("the knowledge base has no object with measured dimensions")

    ratio_ba = {"*": float(np.median(ba[dims_ok]))}
    ratio_cb = {"*": float(np.median(cb[dims_ok]))}
    centroids: dict[str, tuple[float, float]] = {}
    for s in sorted(set(shape)):
        sel = dims_ok & (shape == s)
        if sel.sum() >= MIN_GROUP:
            ratio_ba[s] = float(np.median(ba[sel]))
            ratio_cb[s] = float(np.median(cb[sel]))
            centroids[s] = (float(np.median(np.log(ba[sel]))), float(np.median(np.log(cb[sel]))))

    rho = mass / (a * b * c)
    density: dict[str, tuple[float, float, float]] = {}

    def quartiles(sel: np.ndarray) -> tuple[float, float, float]:
        q = np.quantile(rho[sel], [0.25, 0.5, 0.75])
        return float(q[0]), float(q[1]), float(q[2])

    density["*"] = quartiles(mass_ok)
    for key, column in (("material", material), ("shape", shape)):
        for value in sorted(set(column)):
            sel = mass_ok & (column == value)
            if sel.sum() >= MIN_GROUP:
                density[f"{key}:{value}"] = quartiles(sel)

    modes: dict[tuple[str, str], str] = {}
    for m in sorted(set(material)):
        sel = material == m
        if sel.sum() < MIN_GROUP:
            continue
        for feat in _QUALITIES:
            values, counts = np.unique(kb[feat].to_numpy(dtype=object)[sel].astype(str), return_counts=True)
            k = int(np.argmax(counts))
            if counts[k] / sel.sum() >= MODE_SHARE:
                modes[(feat, m)] = str(values[k])
    return Priors(ratio_ba, ratio_cb, density, centroids, modes, int(len(kb)))


@lru_cache(maxsize=1)
def default_priors() -> Priors:
    """Priors of the shipped knowledge base (computed once per process)."""
    from ..kb import load_kb

    return priors_from_kb(load_kb())


def _round(x: float) -> float:
    return float(f"{x:.3g}")


def infer_shape(a: float, b: float, c: float, priors: Priors) -> str | None:
    """Shape whose median proportions (log b/a, log c/b) are nearest to the object's."""
    if not priors.shape_centroids:
        return None
    x, y = math.log(b / a), math.log(c / b)
    best, best_d = None, math.inf
    for shape, (cx, cy) in priors.shape_centroids.items():  # the first of equally near ones, as min()
        d = (x - cx) ** 2 + (y - cy) ** 2
        if d < best_d or best is None:
            best, best_d = shape, d
    return best


def _density(priors: Priors, material: str | None, shape: str | None, hint: str | None) -> float:
    for key in (f"material:{material}", f"shape:{shape}", "*"):
        if key in priors.density:
            q25, q50, q75 = priors.density[key]
            return q25 if hint == "light" else q75 if hint == "heavy" else q50
    raise KeyError("no density prior")  # "*" is always present


def _fill_dims(a: float | None, b: float | None, c: float | None, r_ba: float, r_cb: float):
    if a is not None and b is None and c is not None:
        b = min(a, max(c, a * r_ba))
    if b is None and a is not None:
        b = a * r_ba
    if b is None and c is not None:
        b = c / r_cb
    if a is None and b is not None:
        a = b / r_ba
    if c is None and b is not None:
        c = b * r_cb
    return a, b, c


def impute(stated: ObjectFeatures, priors: Priors, mass_hint: str | None = None
           ) -> tuple[ObjectFeatures, tuple[str, ...]]:
    """Fill the missing features of `stated`; return the result and the names filled."""
    a, b, c, m = stated.a_cm, stated.b_cm, stated.c_cm, stated.mass_g
    shape = stated.shape
    if shape is None and None not in (a, b, c):
        shape = infer_shape(a, b, c, priors)
    r_ba = priors.ratio_ba.get(shape or "*", priors.ratio_ba["*"])
    r_cb = priors.ratio_cb.get(shape or "*", priors.ratio_cb["*"])
    if (a, b, c) == (None, None, None) and m is not None:
        # size from mass: a b c = m / rho and b = a r_ba, c = b r_cb
        volume = m / _density(priors, stated.material, shape, None)
        a = (volume / (r_ba * r_ba * r_cb)) ** (1 / 3)
    a, b, c = _fill_dims(a, b, c, r_ba, r_cb)
    missing = [k for k, v in enumerate((stated.a_cm, stated.b_cm, stated.c_cm)) if v is None]
    if m is not None and 0 < len(missing) < 3 and None not in (a, b, c):
        # a stated mass sizes the missing dimensions too: scaled together (keeping the prior
        # proportions between them) until a b c = m / rho, as the size-from-mass rule above;
        # the ratios alone would make "a 6 inch steel ruler weighing 1 oz" 8.5 x 6.4 cm across
        dims = [a, b, c]
        scale = (m / _density(priors, stated.material, shape, None) / (a * b * c)) ** (1 / len(missing))
        for k in missing:
            dims[k] *= scale
        a, b, c = dims  # the order a >= b >= c is restored below, against the stated ones
    if m is None and None not in (a, b, c):
        m = _density(priors, stated.material, shape, mass_hint) * a * b * c
    filled: dict[str, Any] = {}
    for name, value in (("a_cm", a), ("b_cm", b), ("c_cm", c), ("mass_g", m), ("shape", shape)):
        if getattr(stated, name) is None and value is not None:
            filled[name] = _round(value) if isinstance(value, float) else value
    if stated.material is not None:
        for feat in _QUALITIES:
            value = priors.modes.get((feat, stated.material))
            if getattr(stated, feat) is None and value is not None:
                filled[feat] = value
    # rounding an imputed value may break a >= b >= c by a hair: clamp it to its stated neighbour
    # (the stated dimensions alone are in order: ObjectFeatures checks it)
    keys = ("a_cm", "b_cm", "c_cm")
    if "a_cm" in filled or "b_cm" in filled or "c_cm" in filled:
        vals = [filled.get(k, getattr(stated, k)) for k in keys]
        for i in range(3):
            for j in range(i + 1, 3):
                if vals[i] is not None and vals[j] is not None and vals[i] < vals[j]:
                    if keys[j] in filled:
                        vals[j] = filled[keys[j]] = vals[i]
                    else:
                        vals[i] = filled[keys[i]] = vals[j]
    if not filled:
        return stated, ()
    values = list(_all_features(stated))
    for name, value in filled.items():
        values[_POSITION[name]] = value
    features = ObjectFeatures(*values)
    return features, tuple([f for f in FEATURES if f in filled])
