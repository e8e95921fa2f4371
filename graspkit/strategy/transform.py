"""From the shared one-hot encoding (`graspkit.features.encode`) to the network's inputs.

The encoding keeps dimensions in cm and mass in g, which span three orders of magnitude (a
2 g coin to a 1000 g pan), and grasp choice depends on size relative to the hand and on
proportions rather than on absolute differences. So the numeric features enter as logs:

    ln a, ln b, ln c, ln m,  ln(b/a), ln(c/b)  (proportions: thin, long, compact),
    ln(m / (a b c))                               (apparent density in g/cm^3: hollow or solid)

followed by the 22 one-hot columns unchanged. Every column is then standardized with the
training mean and standard deviation, which are fitted once and stored with the model.

A missing numeric feature (NaN in the encoding) takes the training median of its log, moved
where needed to keep a >= b >= c around the stated dimensions; a missing categorical feature
takes the training frequencies of its values, i.e. it looks like the average training object
rather than like a category of its own. Acquired features (from
the knowledge base) are complete; this only matters for partial queries.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from ..exceptions import FeatureError
from ..features import (
    CATEGORICAL,
    ENCODED_COLUMNS,
    N_ENCODED,
    NUMERIC,
    VOCABULARY,
    ObjectFeatures,
    encode,
    encode_frame,
    encode_many,
)

DERIVED: tuple[str, ...] = ("ln_a", "ln_b", "ln_c", "ln_m", "ln_b_over_a", "ln_c_over_b", "ln_density")
#: Names of the network's input columns, in order.
INPUT_COLUMNS: tuple[str, ...] = DERIVED + ENCODED_COLUMNS[len(NUMERIC):]
N_INPUTS = len(INPUT_COLUMNS)
_N_NUM = len(NUMERIC)


def as_encoded(X: Any) -> np.ndarray:
    """Coerce any accepted input to an (n, N_ENCODED) float array of the shared encoding.

    Accepts an encoded array (one row or many), a DataFrame with the feature columns (e.g. the
    knowledge base), one `ObjectFeatures` or mapping, or an iterable of those.
    """
    if isinstance(X, np.ndarray):
        arr = X.astype(float, copy=False)
        if arr.ndim == 1:
            arr = arr[None, :]
        if arr.ndim != 2 or arr.shape[1] != N_ENCODED:
            raise FeatureError(f"an encoded feature array must have {N_ENCODED} columns, got shape {X.shape}")
        _check_encoded_values(arr)
        return arr
    if isinstance(X, pd.DataFrame):
        return _encode_checked_frame(X)
    if isinstance(X, ObjectFeatures | Mapping):
        return encode(X)[None, :]
    if isinstance(X, Iterable) and not isinstance(X, str | bytes):
        return encode_many(list(X))
    raise FeatureError(f"cannot read object features from {type(X).__name__}")


def _check_encoded_values(arr: np.ndarray) -> None:
    """An encoded array goes straight to logs and one-hot means: a size or mass <= 0 or
    infinite would become NaN there and be imputed as if missing, a one-hot entry outside
    0..1 would pass as a category. NaN is allowed (a missing feature)."""
    num, cat = arr[:, :_N_NUM], arr[:, _N_NUM:]
    bad_num = ~np.isnan(num) & ~(np.isfinite(num) & (num > 0))
    bad_cat = ~np.isnan(cat) & ~((cat >= 0) & (cat <= 1))
    for bad, offset, rule in ((bad_num, 0, "a positive finite number or NaN (missing)"),
                              (bad_cat, _N_NUM, "a one-hot value in 0..1 or NaN (missing)")):
        if bad.any():
            row, col = (int(i) for i in np.argwhere(bad)[0])
            raise FeatureError(f"encoded feature array row {row}, column {ENCODED_COLUMNS[offset + col]!r}: "
                               f"{arr[row, offset + col]!r} is not {rule}")


def _encode_checked_frame(frame: pd.DataFrame) -> np.ndarray:
    missing = [f for f in (*NUMERIC, *CATEGORICAL) if f not in frame.columns]
    if missing:
        raise FeatureError(f"feature table lacks column(s) {', '.join(missing)}")
    for name in CATEGORICAL:
        col = frame[name]
        bad = col.notna() & ~col.isin(VOCABULARY[name])
        if bad.any():
            i = int(np.argmax(bad.to_numpy()))
            raise FeatureError(f"row {i}, column {name!r}: {col.iloc[i]!r} is not one of {', '.join(VOCABULARY[name])}")
    for name in NUMERIC:
        try:
            v = frame[name].to_numpy(dtype=float)
        except (TypeError, ValueError):
            raise FeatureError(f"column {name!r} is not numeric") from None
        bad = ~np.isnan(v) & ~(np.isfinite(v) & (v > 0))
        if bad.any():
            i = int(np.argmax(bad))
            raise FeatureError(f"row {i}, column {name!r}: must be a positive finite number, got {v[i]!r}")
    return encode_frame(frame)


def _derived(numeric_cm_g: np.ndarray) -> np.ndarray:
    ln = np.log(numeric_cm_g)  # columns a, b, c, m
    a, b, c, m = ln.T
    return np.column_stack([a, b, c, m, b - a, c - b, m - (a + b + c)])


def _impute_numeric(num: np.ndarray, median: np.ndarray) -> np.ndarray:
    """Missing a, b, c [cm] and m [g] take the training medians, kept in the order a >= b >= c
    around the stated dimensions: with only b = 30 cm stated, a median a of 15 cm would give
    b / a = 2, a proportion no training object has (b / a <= 1 by definition)."""
    a, b, c, m = (num[:, i].copy() for i in range(4))
    missing = np.isnan(num)
    stated_max = np.fmax(b, c)  # NaN only where neither is stated
    stated_min = np.fmin(a, b)
    a = np.where(missing[:, 0], np.fmax(median[0], stated_max), a)
    c = np.where(missing[:, 2], np.fmin(median[2], stated_min), c)
    b = np.where(missing[:, 1], np.clip(median[1], c, a), b)
    m = np.where(missing[:, 3], median[3], m)
    return np.column_stack([a, b, c, m])


@dataclass(frozen=True, eq=False)
class FeatureTransform:
    """Fitted numeric transform: log features, imputation values and standardization.

    ln_median: training medians of ln a, ln b, ln c, ln m (imputation of missing numerics).
    cat_mean: training frequencies of the 22 one-hot columns (imputation of missing categories).
    mean, std: standardization of the N_INPUTS columns.
    """

    ln_median: np.ndarray
    cat_mean: np.ndarray
    mean: np.ndarray
    std: np.ndarray

    @classmethod
    def fit(cls, encoded: np.ndarray) -> FeatureTransform:
        enc = as_encoded(encoded)
        if len(enc) == 0:
            raise FeatureError("cannot fit a feature transform on zero objects")
        num = enc[:, :_N_NUM]
        if np.isnan(num).all(axis=0).any():
            raise FeatureError("a numeric feature is missing for every training object")
        ln_median = np.nanmedian(np.log(num), axis=0)
        cat = enc[:, _N_NUM:]
        known = (~np.isnan(cat)).sum(axis=0)
        cat_mean = np.nansum(cat, axis=0) / np.maximum(known, 1)
        z = cls._raw(enc, ln_median, cat_mean)
        std = z.std(axis=0)
        return cls(ln_median, cat_mean, z.mean(axis=0), np.where(std > 1e-6, std, 1.0))

    @staticmethod
    def _raw(enc: np.ndarray, ln_median: np.ndarray, cat_mean: np.ndarray) -> np.ndarray:
        num = _impute_numeric(enc[:, :_N_NUM], np.exp(ln_median))
        cat = enc[:, _N_NUM:]
        cat = np.where(np.isnan(cat), cat_mean, cat)
        return np.hstack([_derived(num), cat])

    def transform(self, X: Any) -> np.ndarray:
        """(n, N_INPUTS) standardized network inputs."""
        enc = as_encoded(X)
        return (self._raw(enc, self.ln_median, self.cat_mean) - self.mean) / self.std

    def to_state(self) -> dict[str, list[float]]:
        return {k: getattr(self, k).tolist() for k in ("ln_median", "cat_mean", "mean", "std")}

    @classmethod
    def from_state(cls, state: Mapping[str, Any]) -> FeatureTransform:
        return cls(**{k: np.asarray(state[k], dtype=float) for k in ("ln_median", "cat_mean", "mean", "std")})

