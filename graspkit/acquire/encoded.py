"""The knowledge base laid out for fast single-query distances, and query validation.

Every metric works on the one-hot encoding of `graspkit.features.encode` (26 columns: a_cm,
b_cm, c_cm, mass_g in their units, then one column per category value). For speed the KB is
stored by feature rather than by row:

- ``numeric``: a (4, n) float64 array, one contiguous row per numeric feature (the JPD hot path
  subtracts in float64 and carries on in float32);
- ``code``: one uint16 per object combining its five categories (5*8*3*3*3 = 1080 values).
  Any per-column metric term summed over a categorical feature's one-hot columns depends only
  on the object's category, so a query turns the five categorical features into one lookup
  table of 1080 entries and one gather over the KB, instead of 22 column passes.

The dense (n, 26) matrix is built only when asked for (K-D tree, baselines in scikit-learn).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from math import prod
from typing import Any

import numpy as np

from ..exceptions import FeatureError, NoUsableFeatureError
from ..features import (
    CATEGORICAL,
    FEATURE_SLICES,
    FEATURES,
    N_ENCODED,
    NUMERIC,
    VOCABULARY,
    ObjectFeatures,
    encode,
    encode_frame,
)

#: Number of values of each categorical feature, in CATEGORICAL order.
CAT_SIZES: tuple[int, ...] = tuple(len(VOCABULARY[f]) for f in CATEGORICAL)
N_CODES: int = prod(CAT_SIZES)
#: Multiplier of each categorical feature's value index in the combined code (C order).
_STRIDES: tuple[int, ...] = tuple(prod(CAT_SIZES[i + 1:]) for i in range(len(CAT_SIZES)))


@dataclass(frozen=True, eq=False)
class Query:
    """A validated query: its encoded vector (NaN = missing) and the features it states."""

    vector: np.ndarray
    present: tuple[str, ...]

    @property
    def numeric_stated(self) -> tuple[tuple[int, float], ...]:
        """(row of EncodedKB.numeric, query value) of each numeric feature the query states."""
        return tuple((j, float(self.vector[FEATURE_SLICES[f].start]))
                     for j, f in enumerate(NUMERIC) if f in self.present)

    @property
    def columns(self) -> np.ndarray:
        """Encoded column indices of the stated features."""
        return np.flatnonzero(~np.isnan(self.vector))

    def cat_block(self, feature: str) -> np.ndarray | None:
        """The query's one-hot block of a categorical feature, or None when it is missing."""
        return self.vector[FEATURE_SLICES[feature]] if feature in self.present else None


def as_query(query: Query | ObjectFeatures | Mapping[str, Any] | np.ndarray) -> Query:
    """Validate a query given as ObjectFeatures, a mapping of feature values, or an encoded
    vector of length N_ENCODED with NaN for missing features.

    Raises FeatureError for a malformed vector, NoUsableFeatureError when no feature is stated.
    """
    if isinstance(query, Query):
        return query
    if isinstance(query, np.ndarray):
        vec = np.asarray(query, dtype=np.float64)
        if vec.shape != (N_ENCODED,):
            raise FeatureError(f"an encoded query must have shape ({N_ENCODED},), got {vec.shape}")
        if np.isinf(vec).any():
            raise FeatureError("an encoded query must not contain infinities")
        for f in CATEGORICAL:
            block = vec[FEATURE_SLICES[f]]
            if np.isnan(block).any() and not np.isnan(block).all():
                raise FeatureError(f"{f} is partly missing in the encoded query: {block.tolist()}")
    else:
        vec = encode(query)
    present = tuple(f for f in FEATURES if not np.isnan(vec[FEATURE_SLICES[f]]).any())
    if not present:
        raise NoUsableFeatureError(
            "the query states no feature (dimensions, mass, shape, material, rigidity, texture "
            "or fragility), so no knowledge-base object can be matched on features")
    return Query(vec, present)


def category_factors(query: Query, term) -> list[np.ndarray]:
    """Per categorical feature, the metric term of each possible KB value against the query.

    ``term(block_diff)`` maps the (V, V) matrix |one_hot(value) - query block| to V numbers;
    a missing feature gives None.
    """
    out = []
    for f, size in zip(CATEGORICAL, CAT_SIZES):
        block = query.cat_block(f)
        out.append(None if block is None else term(np.abs(np.eye(size) - block[None, :])))
    return out


def combine_sum(per_feature: Sequence[np.ndarray | None]) -> np.ndarray:
    """Outer sum of per-feature vectors into a table indexed by the combined code."""
    table = np.zeros(CAT_SIZES)
    for axis, vec in enumerate(per_feature):
        if vec is not None:
            shape = [1] * len(CAT_SIZES)
            shape[axis] = CAT_SIZES[axis]
            table = table + vec.reshape(shape)
    return table.reshape(N_CODES)


def combine_product(per_feature: Sequence[np.ndarray | None]) -> np.ndarray:
    """Outer product of per-feature vectors into a table indexed by the combined code."""
    table = np.ones(CAT_SIZES)
    for axis, vec in enumerate(per_feature):
        if vec is not None:
            shape = [1] * len(CAT_SIZES)
            shape[axis] = CAT_SIZES[axis]
            table = table * vec.reshape(shape)
    return table.reshape(N_CODES)


@dataclass(frozen=True, eq=False)
class EncodedKB:
    """A complete knowledge base in the per-feature layout (see the module docstring)."""

    numeric: np.ndarray
    code: np.ndarray
    cat: np.ndarray
    ids: tuple[str, ...] = field(repr=False)

    @property
    def n(self) -> int:
        return self.code.shape[0]

    @cached_property
    def numeric_range(self) -> np.ndarray:
        """(4, 2) min and max of each numeric feature over the KB."""
        return np.stack([self.numeric.min(axis=1), self.numeric.max(axis=1)], axis=1)

    @cached_property
    def dense(self) -> np.ndarray:
        """The (n, N_ENCODED) float64 one-hot matrix, as `encode_frame` gives it."""
        out = np.zeros((self.n, N_ENCODED))
        for i, f in enumerate(NUMERIC):
            out[:, FEATURE_SLICES[f].start] = self.numeric[i]
        for i, f in enumerate(CATEGORICAL):
            out[np.arange(self.n), FEATURE_SLICES[f].start + self.cat[i]] = 1.0
        return out

    @classmethod
    def from_frame(cls, frame: Any) -> EncodedKB:
        """From a DataFrame with the nine feature columns (e.g. `graspkit.kb.load_kb()`)."""
        missing = [f for f in FEATURES if f not in frame.columns]
        if missing:
            raise FeatureError(f"the knowledge base lacks the feature column(s) {', '.join(missing)}")
        if len(frame) == 0:  # e.g. a header-only CSV: nothing to match against
            raise FeatureError("the knowledge base has no objects")
        ids = frame["id"].astype(str).tolist() if "id" in frame.columns else None
        return cls.from_encoded(encode_frame(frame), ids)

    @classmethod
    def from_encoded(cls, X: np.ndarray, ids: Sequence[str] | None = None) -> EncodedKB:
        """From an (n, N_ENCODED) encoded matrix with every feature known (exact one-hot)."""
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != N_ENCODED or X.shape[0] == 0:
            raise FeatureError(f"an encoded knowledge base must have shape (n>0, {N_ENCODED}), got {X.shape}")
        ids = tuple(str(i) for i in (ids if ids is not None else range(X.shape[0])))
        if len(ids) != X.shape[0]:
            raise FeatureError(f"{len(ids)} ids for {X.shape[0]} knowledge-base rows")

        def fail(row: int, feature: str, problem: str) -> None:
            raise FeatureError(f"knowledge-base row {row + 1} (id {ids[row]!r}), {feature}: {problem}")

        numeric = np.ascontiguousarray(X[:, [FEATURE_SLICES[f].start for f in NUMERIC]].T)
        bad = ~np.isfinite(numeric)
        if bad.any():
            j, i = np.argwhere(bad)[0]
            fail(i, NUMERIC[j], "missing or not finite; every KB feature must be known")
        cat = np.empty((len(CATEGORICAL), X.shape[0]), dtype=np.uint8)
        for j, f in enumerate(CATEGORICAL):
            block = X[:, FEATURE_SLICES[f]]
            ok = np.isin(block, (0.0, 1.0)).all(axis=1) & (block.sum(axis=1) == 1.0)
            if not ok.all():
                i = int(np.argmin(ok))
                fail(i, f, f"not exactly one category set (missing or malformed one-hot {block[i].tolist()})")
            cat[j] = block.argmax(axis=1)
        code = np.zeros(X.shape[0], dtype=np.int64)
        for j, stride in enumerate(_STRIDES):
            code += cat[j].astype(np.int64) * stride
        return cls(numeric, code.astype(np.uint16), cat, ids)
