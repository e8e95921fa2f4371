"""Distances between a query and every knowledge-base object, vectorized over the KB.

All metrics use the same one-hot encoding and the same missing-feature handling: only the
features the query states enter the distance (a missing feature is skipped, never imputed as
zero). With Delta_c = x_ic - q_c over the stated encoded columns c:

- ``jpd``, the paper's Joint Probability Distance: sum_c ln(1 + |Delta_c|), in raw units (cm,
  g, one-hot 0/1), no normalization. A categorical mismatch costs 2 ln 2 (two columns differ).
- ``euclidean``: sqrt(sum_c Delta_c^2).
- ``minkowski``: (sum_c |Delta_c|^p)^(1/p), p = 3 by default (p = 2 is Euclidean, p = 1 Manhattan).
- ``cosine``: 1 - q.x / (|q| |x|) over the stated columns.
- ``kdtree``: Euclidean, searched with a scikit-learn KDTree built on the stated columns (exact
  search, so it returns the Euclidean neighbours; it is listed because the paper lists it).
- ``gower``: Gower (1971) for mixed data: mean over stated *features* of |Delta| / range (range
  over the KB) for numeric ones and of 0/1 mismatch for categorical ones.

Each metric returns `Scores`: a ranking key per KB object (lower is closer; increasing in the
distance), the map from key to distance, and log sum_i exp(-d_i) over the KB (for the match
probability of `graspkit.acquire.matcher`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..features import CATEGORICAL
from .encoded import EncodedKB, Query, category_factors, combine_product, combine_sum

_FLOAT32_SAFE = 1e30  # JPD product-form key must stay far below float32's 3.4e38


@dataclass(frozen=True, eq=False)
class Scores:
    """Distances to every KB object, in a form cheap to rank.

    key: (n,) ranking key, lower is closer, strictly increasing in the distance.
    to_distance: maps key values to distances.
    log_partition: log sum_i exp(-distance_i) over the whole KB.
    rtol: relative tolerance under which two keys count as a tie.
    """

    key: np.ndarray
    to_distance: Callable[[np.ndarray], np.ndarray]
    log_partition: float
    rtol: float = 1e-9

    def distances(self) -> np.ndarray:
        return np.asarray(self.to_distance(self.key), dtype=np.float64)


def _logsumexp_neg(d: np.ndarray) -> float:
    m = float(d.min())
    return -m + float(np.log(np.sum(np.exp(-(d - m)))))


class SumMetric:
    """A metric of the form finish(sum over stated columns of term(|Delta|))."""

    name = "sum"

    def num_term(self, absdiff: np.ndarray, j: int, kb: EncodedKB) -> None:
        """Turn |Delta| of numeric feature j into its term, in place."""
        raise NotImplementedError

    def cat_term(self, absdiff: np.ndarray) -> np.ndarray:
        """(V, V) |one_hot(value) - query block| -> V terms, one per KB category value."""
        raise NotImplementedError

    def finish(self, total: np.ndarray, query: Query) -> np.ndarray:
        return total

    def fit(self, kb: EncodedKB) -> None:
        """Learn what the metric needs from the KB (only Gower needs the ranges)."""

    def total(self, kb: EncodedKB, query: Query) -> np.ndarray:
        per_feature = category_factors(query, self.cat_term)
        if any(v is not None for v in per_feature):
            acc = combine_sum(per_feature)[kb.code]
        else:
            acc = np.zeros(kb.n)
        buf = np.empty(kb.n)
        for j, q in query.numeric_stated:
            np.subtract(kb.numeric[j], q, out=buf)
            np.abs(buf, out=buf)
            self.num_term(buf, j, kb)
            acc += buf
        return acc

    def scores(self, kb: EncodedKB, query: Query) -> Scores:
        key = self.total(kb, query)
        dist = self.finish(key, query)
        return Scores(key, lambda k: self.finish(np.asarray(k, dtype=np.float64), query), _logsumexp_neg(dist))


class JPDLogSum(SumMetric):
    """The Joint Probability Distance summed as logs in float64 (exact; the reference path)."""

    name = "jpd"

    def num_term(self, absdiff, j, kb):
        np.log1p(absdiff, out=absdiff)

    def cat_term(self, absdiff):
        return np.log1p(absdiff).sum(axis=1)


class JointProbabilityDistance:
    """The paper's JPD, computed as the product prod_c (1 + |Delta_c|) = exp(JPD).

    Ranking by the product needs no logarithm over the KB: one gather for the categorical
    features (a table of products of 1 and 2 per category), then per stated numeric feature
    subtract (in float64, rounded to float32), abs, add 1, multiply, in float32 on contiguous
    columns. The logarithm is taken only when distances are asked for, and sum_i exp(-JPD_i) =
    sum_i 1/product_i. When the product could leave float32's exact range (absurdly large query
    values) the float64 log-sum path is used instead.
    """

    name = "jpd"

    def __init__(self) -> None:
        self._exact = JPDLogSum()

    def fit(self, kb: EncodedKB) -> None:
        pass

    def scores(self, kb: EncodedKB, query: Query) -> Scores:
        table = combine_product(category_factors(query, lambda d: np.prod(1.0 + d, axis=1)))
        lo, hi = kb.numeric_range[:, 0], kb.numeric_range[:, 1]
        bound = float(table.max())
        for j, q in query.numeric_stated:
            bound *= 1.0 + max(abs(hi[j] - q), abs(q - lo[j]))
        if not bound < _FLOAT32_SAFE:
            return self._exact.scores(kb, query)
        cats_stated = any(f in query.present for f in CATEGORICAL)
        acc = table.astype(np.float32)[kb.code] if cats_stated else None
        buf = np.empty(kb.n, dtype=np.float32)
        for j, q in query.numeric_stated:
            # subtracted in float64, rounded once: raw grams in float32 (1666.6 g is exact to 1e-4 g only)
            # would cancel catastrophically for near-equal values
            np.subtract(kb.numeric[j], q, out=buf, casting="same_kind")
            np.abs(buf, out=buf)
            buf += np.float32(1.0)
            if acc is None:
                acc, buf = buf, np.empty(kb.n, dtype=np.float32)
            else:
                acc *= buf
        log_z = float(np.log(np.sum(np.reciprocal(acc), dtype=np.float64)))
        return Scores(acc, lambda k: np.log(np.asarray(k, dtype=np.float64)), log_z, rtol=1e-6)


class Euclidean(SumMetric):
    name = "euclidean"

    def num_term(self, absdiff, j, kb):
        np.square(absdiff, out=absdiff)

    def cat_term(self, absdiff):
        return (absdiff**2).sum(axis=1)

    def finish(self, total, query):
        return np.sqrt(total)


class Minkowski(SumMetric):
    name = "minkowski"

    def __init__(self, p: float = 3.0) -> None:
        if not p >= 1:
            raise ValueError(f"Minkowski p must be >= 1 (a metric), got {p}")
        self.p = float(p)

    def num_term(self, absdiff, j, kb):
        np.power(absdiff, self.p, out=absdiff)

    def cat_term(self, absdiff):
        return (absdiff**self.p).sum(axis=1)

    def finish(self, total, query):
        return total ** (1.0 / self.p)


class Gower(SumMetric):
    """Gower distance; a numeric term may exceed 1 when the query lies outside the KB's range."""

    name = "gower"

    def fit(self, kb: EncodedKB) -> None:
        span = kb.numeric_range[:, 1] - kb.numeric_range[:, 0]
        self.range_ = np.where(span > 0, span, 1.0)

    def num_term(self, absdiff, j, kb):
        absdiff /= self.range_[j]

    def cat_term(self, absdiff):
        return 0.5 * absdiff.sum(axis=1)  # a one-hot mismatch differs in two columns

    def finish(self, total, query):
        return total / len(query.present)


class Cosine:
    """Cosine distance over the stated encoded columns; dot products decompose per feature."""

    name = "cosine"

    def fit(self, kb: EncodedKB) -> None:
        pass

    def scores(self, kb: EncodedKB, query: Query) -> Scores:
        stated = [f in query.present for f in CATEGORICAL]
        # x.q over a one-hot block is the query's entry at the object's category; x.x is 1
        dot_cat = [query.cat_block(f) for f in CATEGORICAL]
        norm_cat = [None if b is None else np.ones(len(b)) for b in dot_cat]
        if any(stated):
            dot = combine_sum(dot_cat)[kb.code]
            xx = combine_sum(norm_cat)[kb.code]
        else:
            dot, xx = np.zeros(kb.n), np.zeros(kb.n)
        qv = query.vector[~np.isnan(query.vector)]
        qq = float(qv @ qv)
        for j, q in query.numeric_stated:
            col = kb.numeric[j]
            dot += col * q
            xx += col * col
        with np.errstate(invalid="ignore", divide="ignore"):
            key = 1.0 - dot / np.sqrt(xx * qq)
        key[~np.isfinite(key)] = 1.0  # a zero vector is orthogonal to everything
        np.clip(key, 0.0, 2.0, out=key)
        return Scores(key, lambda k: np.asarray(k, dtype=np.float64), _logsumexp_neg(key))


#: name -> factory of the feature metrics (the K-D tree is wired in the matcher).
METRIC_FACTORIES: dict[str, Callable[..., object]] = {
    "jpd": lambda **kw: JointProbabilityDistance(),
    "euclidean": lambda **kw: Euclidean(),
    "minkowski": lambda p=3.0, **kw: Minkowski(p),
    "cosine": lambda **kw: Cosine(),
    "kdtree": lambda **kw: Euclidean(),
    "gower": lambda **kw: Gower(),
}
METRICS: tuple[str, ...] = tuple(METRIC_FACTORIES)
