"""The paper's grasp scores, vectorized over objects, with bootstrap confidence intervals.

For each object the human truth is a row of counts (or a frequency distribution) over the nine
classes `graspkit.taxonomy.CLASSES`, and the prediction a row of probabilities P^(H|f). With
H^_max = argmax_j P^(H_j|f):

- F_l, feasibility (paper eq. Fl): 1 if humans used H^_max at least once, P(H^_max) > 0.
- F_m, match (paper eq. Fm): 1 if P(H^_max) = P(H_max), i.e. H^_max is *a* most frequent
  human class; ties in the human maximum all count as a match.
- top-2: a most frequent human class is among the two most probable predicted classes.
- cross-entropy: -sum_j P(H_j) ln P^(H_j) in nats, the paper's loss (predictions are clipped
  at 1e-12 so that a zero on a used class costs a finite 27.6 nats instead of infinity).

A prediction that ties several classes for the maximum (a nearest-neighbour baseline's count
ratios do) gets the credit a uniformly random pick among them would get on average: the share
of tied classes that score for F_l and F_m, and for top-2 the chance that a random completion
of the two slots holds a human mode (only classes with a positive probability are candidates).
A fixed pick (the first class) would score a tying predictor by the classes' order.

Scores are means of per-object values (0/1 without ties); `bootstrap` resamples objects to give percentile
95 % intervals, and `paired_bootstrap` the interval of a difference between two predictors
scored on the same objects.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .taxonomy import CLASSES

N_CLASSES = len(CLASSES)
METRICS: tuple[str, ...] = ("f_l", "f_m", "top2", "cross_entropy")
_EPS = 1e-12


def _truth(truth: np.ndarray) -> np.ndarray:
    t = np.asarray(truth, dtype=float)
    if t.ndim != 2 or t.shape[1] != N_CLASSES:
        raise ValueError(f"human labels must be an (n_objects, {N_CLASSES}) array, got shape {t.shape}")
    if not np.isfinite(t).all() or (t < 0).any():
        raise ValueError("human labels must be finite and non-negative")
    if (t.sum(axis=1) <= 0).any():
        raise ValueError(f"object {int(np.argmin(t.sum(axis=1)))} has no human grasp record")
    return t


def _pred(pred: np.ndarray, n: int) -> np.ndarray:
    p = np.asarray(pred, dtype=float)
    if p.shape != (n, N_CLASSES):
        raise ValueError(f"predictions must have shape ({n}, {N_CLASSES}), got {p.shape}")
    if not np.isfinite(p).all():
        raise ValueError("predictions contain NaN or infinity")
    if (p < 0).any() or (p.sum(axis=1) <= 0).any():
        raise ValueError("predictions must be non-negative with a positive sum in every row")
    return p


def chosen(pred: np.ndarray) -> np.ndarray:
    """Index of H^_max for each row of probabilities (first index on a tie: one class to
    execute; the scores give a tie its expected credit instead, `per_object`)."""
    return np.asarray(pred).argmax(axis=1)


def _tied_top(q: np.ndarray) -> np.ndarray:
    """Boolean (n, 9): the classes tied for each row's largest probability."""
    return np.isclose(q, q.max(axis=1, keepdims=True), rtol=1e-9, atol=0.0)


def _top2_credit(q: np.ndarray, modes: np.ndarray) -> np.ndarray:
    """Per row, the chance that the two most probable classes, ties broken uniformly at
    random, include a human mode."""
    out = np.empty(len(q))
    for i, (row, mode) in enumerate(zip(q, modes)):
        values = np.unique(row[row > 0])[::-1]  # distinct probabilities, largest first; a class
        # predicted with probability 0 is no candidate (a one-hot prediction names one class)
        slots, credit = 2, 0.0
        for v in values:
            group = np.isclose(row, v, rtol=1e-9, atol=0.0)
            g, m = int(group.sum()), int((group & mode).sum())
            if g <= slots:  # the whole group is in the top two
                if m:
                    credit = 1.0
                    break
                slots -= g
            else:  # `slots` of its g classes are drawn: P(some mode drawn) = 1 - C(g-m, s) / C(g, s)
                miss = 1.0
                for k in range(slots):
                    miss *= (g - m - k) / (g - k)
                credit = 1.0 - max(miss, 0.0)
                break
            if slots == 0:
                break
        out[i] = credit
    return out


def human_modes(truth: np.ndarray) -> np.ndarray:
    """Boolean (n, 9): which classes are a most frequent human class (ties all True)."""
    t = _truth(truth)
    top = t.max(axis=1, keepdims=True)
    # relative tolerance: distributions built from counts are exact ratios, but allow float noise
    return np.isclose(t, top, rtol=1e-9, atol=0.0)


def per_object(truth: np.ndarray, pred: np.ndarray) -> dict[str, np.ndarray]:
    """Per-object values of every metric: f_l, f_m and top2 in [0, 1] (0/1 unless the
    prediction ties classes for the top: then the expected credit); nats for cross_entropy."""
    t = _truth(truth)
    p = _pred(pred, len(t))
    modes = human_modes(t)
    dist = t / t.sum(axis=1, keepdims=True)
    q = p / p.sum(axis=1, keepdims=True)
    tied = _tied_top(q)  # one True per row unless the prediction ties
    n_tied = tied.sum(axis=1)
    return {
        "f_l": (tied & (t > 0)).sum(axis=1) / n_tied,
        "f_m": (tied & modes).sum(axis=1) / n_tied,
        "top2": _top2_credit(q, modes),
        "cross_entropy": -(dist * np.log(np.clip(q, _EPS, None))).sum(axis=1),
    }


@dataclass(frozen=True)
class Scores:
    """Mean scores over n objects (f_l, f_m, top2 are fractions in [0, 1])."""

    f_l: float
    f_m: float
    top2: float
    cross_entropy: float
    n: int

    def as_dict(self) -> dict[str, float]:
        return {"f_l": self.f_l, "f_m": self.f_m, "top2": self.top2,
                "cross_entropy": self.cross_entropy, "n": self.n}


def score(truth: np.ndarray, pred: np.ndarray) -> Scores:
    """Mean F_l, F_m, top-2 and cross-entropy of predictions against human labels."""
    values = per_object(truth, pred)
    return Scores(**{m: float(values[m].mean()) for m in METRICS}, n=len(values["f_l"]))


def f_l(truth: np.ndarray, pred: np.ndarray) -> float:
    return score(truth, pred).f_l


def f_m(truth: np.ndarray, pred: np.ndarray) -> float:
    return score(truth, pred).f_m


@dataclass(frozen=True)
class Interval:
    """A point estimate with its bootstrap percentile interval."""

    value: float
    lo: float
    hi: float

    def as_dict(self) -> dict[str, float]:
        return {"value": self.value, "lo": self.lo, "hi": self.hi}


def _indices(n: int, n_boot: int, seed: int) -> np.ndarray:
    if n == 0:
        raise ValueError("cannot bootstrap zero objects")
    return np.random.default_rng(seed).integers(0, n, size=(n_boot, n))


def bootstrap(values: Mapping[str, np.ndarray] | np.ndarray, *, n_boot: int = 2000, seed: int = 0,
              level: float = 0.95) -> dict[str, Interval] | Interval:
    """Percentile bootstrap interval of the mean of per-object values (objects resampled).

    Pass one array, or the dict of `per_object`; the same resamples are used for every metric.
    """
    single = not isinstance(values, Mapping)
    table = {"x": np.asarray(values, dtype=float)} if single else {k: np.asarray(v, float) for k, v in values.items()}
    lengths = {k: len(v) for k, v in table.items()}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"every metric needs one value per object, got lengths {lengths}")
    n = len(next(iter(table.values())))
    idx = _indices(n, n_boot, seed)
    q = [(1 - level) / 2 * 100, (1 + level) / 2 * 100]
    out = {}
    for name, v in table.items():
        means = v[idx].mean(axis=1)
        lo, hi = np.percentile(means, q)
        out[name] = Interval(float(v.mean()), float(lo), float(hi))
    return out["x"] if single else out


def ratio_bootstrap(numerators: np.ndarray, denominators: np.ndarray, *, n_boot: int = 2000, seed: int = 0,
                    level: float = 0.95) -> Interval:
    """Interval of sum(numerators) / sum(denominators) with the objects resampled: a pooled rate
    over objects with unequal numbers of trials (each object's trials stay together)."""
    num, den = np.asarray(numerators, float), np.asarray(denominators, float)
    if num.shape != den.shape:
        raise ValueError(f"one numerator and one denominator per object: shapes {num.shape} and {den.shape}")
    if not (den > 0).all():  # else a resample of only such objects has no rate
        i = int(np.flatnonzero(~(den > 0))[0])
        raise ValueError(f"every object needs a denominator > 0 (at least one trial), object {i} has {den[i]}")
    idx = _indices(len(num), n_boot, seed)
    ratios = num[idx].sum(axis=1) / den[idx].sum(axis=1)
    lo, hi = np.percentile(ratios, [(1 - level) / 2 * 100, (1 + level) / 2 * 100])
    return Interval(float(num.sum() / den.sum()), float(lo), float(hi))


def paired_bootstrap(a: np.ndarray, b: np.ndarray, *, n_boot: int = 2000, seed: int = 0,
                     level: float = 0.95) -> Interval:
    """Interval of mean(a) - mean(b) for two per-object score arrays on the same objects."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        raise ValueError(f"paired scores need the same objects: shapes {a.shape} and {b.shape}")
    return bootstrap(a - b, n_boot=n_boot, seed=seed, level=level)


def score_with_intervals(truth: np.ndarray, pred: np.ndarray, *, n_boot: int = 2000, seed: int = 0,
                         level: float = 0.95) -> dict[str, Interval]:
    """Every metric of `per_object` with its bootstrap interval."""
    return bootstrap(per_object(truth, pred), n_boot=n_boot, seed=seed, level=level)

