"""The paper's object feature vector f = [a, b, c, m, s, mt, r, t, fr] (its Table I).

Units are part of the names: dimensions in centimetres (`a_cm >= b_cm >= c_cm`), mass in grams.
A feature may be missing (None); missing is different from zero. The one-hot encoding used by
every later stage (distance metrics, grasp learning) is defined once here, in `encode`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np

from .exceptions import FeatureError

NUMERIC: tuple[str, ...] = ("a_cm", "b_cm", "c_cm", "mass_g")
DIMENSIONS: tuple[str, ...] = ("a_cm", "b_cm", "c_cm")

#: Categorical vocabularies, in the paper's order (Table I).
VOCABULARY: dict[str, tuple[str, ...]] = {
    "shape": ("thin", "compact", "prism", "long", "radial"),
    "material": ("fabric", "glass", "metal", "paper", "plastic", "rubber", "wood", "other"),
    "rigidity": ("rigid", "squeezable", "floppy"),
    "texture": ("smooth", "medium", "rough"),
    "fragility": ("sturdy", "medium", "fragile"),
}
CATEGORICAL: tuple[str, ...] = tuple(VOCABULARY)

#: All nine features in the paper's order f = [a, b, c, m, s, mt, r, t, fr].
FEATURES: tuple[str, ...] = NUMERIC + CATEGORICAL

#: Column names of the encoded vector: 4 numeric, then one column per category value.
ENCODED_COLUMNS: tuple[str, ...] = NUMERIC + tuple(
    f"{feat}={value}" for feat in CATEGORICAL for value in VOCABULARY[feat]
)


def _slices() -> dict[str, slice]:
    out, start = {}, 0
    for feat in FEATURES:
        width = len(VOCABULARY[feat]) if feat in VOCABULARY else 1
        out[feat] = slice(start, start + width)
        start += width
    return out


#: Which encoded columns belong to each feature.
FEATURE_SLICES: dict[str, slice] = _slices()
N_ENCODED: int = len(ENCODED_COLUMNS)


def _check_number(name: str, value: Any) -> float | None:
    if value is None:
        return None
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise FeatureError(f"{name} must be a number, got {value!r}") from None
    if math.isnan(x):
        return None
    if not math.isfinite(x) or x <= 0:
        raise FeatureError(f"{name} must be a positive finite number, got {value!r}")
    return x


def check_category(name: str, value: Any) -> str | None:
    """Return a valid category value (lower-cased) or None; raise FeatureError otherwise."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    v = str(value).strip().lower()
    if v == "":
        return None
    if v not in VOCABULARY[name]:
        raise FeatureError(f"{name} must be one of {', '.join(VOCABULARY[name])}; got {value!r}")
    return v


def sort_dimensions(values: Iterable[float | None]) -> tuple[float | None, float | None, float | None]:
    """Sort known dimensions descending into (a, b, c); unknown ones fill the tail as None.

    The paper: "the largest value is assigned to feature a, the smallest to feature c".
    """
    known = sorted((float(v) for v in values if v is not None), reverse=True)[:3]
    known += [None] * (3 - len(known))
    return known[0], known[1], known[2]


@dataclass(frozen=True)
class ObjectFeatures:
    """One object's feature vector; any feature may be None (unknown).

    a_cm, b_cm, c_cm: dimensions in cm along orthogonal axes, a_cm >= b_cm >= c_cm.
    mass_g: mass in grams. shape, material, rigidity, texture, fragility: see VOCABULARY.
    """

    a_cm: float | None = None
    b_cm: float | None = None
    c_cm: float | None = None
    mass_g: float | None = None
    shape: str | None = None
    material: str | None = None
    rigidity: str | None = None
    texture: str | None = None
    fragility: str | None = None

    def __post_init__(self) -> None:
        for name in NUMERIC:
            object.__setattr__(self, name, _check_number(name, getattr(self, name)))
        for name in CATEGORICAL:
            object.__setattr__(self, name, check_category(name, getattr(self, name)))
        # every known pair, not only neighbours: (a=5, b=None, c=7) is out of order too
        known = [(d, getattr(self, d)) for d in DIMENSIONS if getattr(self, d) is not None]
        for (n1, v1), (n2, v2) in zip(known, known[1:]):
            if v1 < v2:
                raise FeatureError(f"dimensions must satisfy a >= b >= c; got {n1}={v1} < {n2}={v2}")

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any]) -> ObjectFeatures:
        """Build from any mapping (a dict, a pandas row); unknown keys are ignored."""
        return cls(**{f.name: data.get(f.name) for f in fields(cls)})

    @classmethod
    def from_unsorted(cls, dims: Iterable[float | None], **others: Any) -> ObjectFeatures:
        a, b, c = sort_dimensions(dims)
        return cls(a_cm=a, b_cm=b, c_cm=c, **others)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def present(self) -> tuple[str, ...]:
        """Names of the features that are known."""
        return tuple(f for f in FEATURES if getattr(self, f) is not None)

    def missing(self) -> tuple[str, ...]:
        return tuple(f for f in FEATURES if getattr(self, f) is None)

    def is_complete(self) -> bool:
        return not self.missing()


def encode(features: ObjectFeatures | Mapping[str, Any]) -> np.ndarray:
    """One-hot encode one object into a float vector of length N_ENCODED.

    Numeric features are kept in their units (cm, g): the paper's Joint Probability Distance
    uses no normalization. A missing feature is NaN in every column of its slice, so that
    metrics can skip it.
    """
    if not isinstance(features, ObjectFeatures):
        features = ObjectFeatures.from_mapping(features)
    out = np.full(N_ENCODED, np.nan)
    for name in NUMERIC:
        v = getattr(features, name)
        if v is not None:
            out[FEATURE_SLICES[name]] = v
    for name in CATEGORICAL:
        v = getattr(features, name)
        if v is not None:
            block = np.zeros(len(VOCABULARY[name]))
            block[VOCABULARY[name].index(v)] = 1.0
            out[FEATURE_SLICES[name]] = block
    return out


def encode_many(rows: Iterable[ObjectFeatures | Mapping[str, Any]]) -> np.ndarray:
    """Encode many objects into an (n, N_ENCODED) array."""
    encoded = [encode(r) for r in rows]
    return np.vstack(encoded) if encoded else np.empty((0, N_ENCODED))


def encode_frame(frame: Any) -> np.ndarray:
    """Vectorized `encode` for a pandas DataFrame with the feature columns (the KB)."""
    n = len(frame)
    out = np.full((n, N_ENCODED), np.nan)
    for name in NUMERIC:
        out[:, FEATURE_SLICES[name]] = frame[name].to_numpy(dtype=float)[:, None]
    for name in CATEGORICAL:
        col = frame[name].to_numpy(dtype=object)
        known = np.array([v in VOCABULARY[name] for v in col])
        block = np.zeros((n, len(VOCABULARY[name])))
        for j, value in enumerate(VOCABULARY[name]):
            block[:, j] = col == value
        block[~known] = np.nan
        out[:, FEATURE_SLICES[name]] = block
    return out


def twin_groups(ids: Iterable[str], encoded: np.ndarray) -> np.ndarray:
    """A group label per object for held-out splits: the first id (in row order) whose encoded
    features equal this one's (missing equal to missing). Objects with identical features (the
    Yale glass container and glass jar) are one object to every model here, so a split that
    put one in training and its twin in the test fold would test on a training input."""
    ids = list(ids)
    enc = np.asarray(encoded, dtype=float)
    if enc.shape[0] != len(ids):
        raise FeatureError(f"{len(ids)} ids for {enc.shape[0]} encoded rows")
    missing = np.isnan(enc)
    keys = np.hstack([np.where(missing, -1.0, enc.round(9)), missing])
    first: dict[bytes, str] = {}
    return np.array([first.setdefault(key.tobytes(), oid) for key, oid in zip(keys, ids)], dtype=object)
