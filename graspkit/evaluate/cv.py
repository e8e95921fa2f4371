"""Grouped K-fold cross-validation, nested model selection and model comparison."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from ..scores import METRICS, Interval, bootstrap, paired_bootstrap, per_object
from ..strategy.dataset import TrainingSet

Factory = Callable[[], Any]
Grid = Mapping[str, Factory]
CRITERIA = ("f_l+f_m", "cross_entropy")


def grouped_folds(groups: Any, k: int = 5, seed: int = 0) -> list[tuple[np.ndarray, np.ndarray]]:
    """K (train, test) index pairs; each group (an object, `TrainingSet.groups`) falls in exactly
    one test fold."""
    groups = np.asarray(groups)
    unique = np.unique(groups)
    if not 2 <= k <= len(unique):
        raise ValueError(f"need 2 <= k <= number of groups ({len(unique)}), got k={k}")
    order = np.random.default_rng(seed).permutation(unique)
    fold_of = {g: i % k for i, g in enumerate(order)}
    fold = np.array([fold_of[g] for g in groups])
    return [(np.flatnonzero(fold != i), np.flatnonzero(fold == i)) for i in range(k)]


def fit_predict(factory: Factory, train: TrainingSet, test: TrainingSet) -> np.ndarray:
    return np.asarray(factory().fit(train.encoded, train.counts).predict_proba(test.encoded), dtype=float)


def cross_val_proba(factory: Factory, data: TrainingSet, *, k: int = 5, seed: int = 0) -> np.ndarray:
    """Out-of-fold (n, 9) probabilities of grouped K-fold CV."""
    out = np.full((len(data), 9), np.nan)
    for tr, te in grouped_folds(data.groups, k, seed):
        out[te] = fit_predict(factory, data.subset(tr), data.subset(te))
    return out


def criterion_value(truth: np.ndarray, pred: np.ndarray, criterion: str = "f_l+f_m") -> float:
    """Higher is better: F_l + F_m (ties broken by cross-entropy in `select`), or -cross-entropy."""
    v = per_object(truth, pred)
    if criterion == "f_l+f_m":
        return float(v["f_l"].mean() + v["f_m"].mean())
    if criterion == "cross_entropy":
        return -float(v["cross_entropy"].mean())
    raise ValueError(f"criterion must be one of {', '.join(CRITERIA)}, got {criterion!r}")


@dataclass(frozen=True)
class Selection:
    """The chosen candidate and the inner-CV table that chose it."""

    best: str
    table: pd.DataFrame


def select(candidates: Grid, data: TrainingSet, *, k: int = 4, seed: int = 0, criterion: str = "f_l+f_m",
           min_records: int = 9) -> Selection:
    """Pick a candidate by K-fold CV on ``data`` alone, scored on its objects with >= min_records."""
    if not candidates:
        raise ValueError("no candidates to select from")
    mask = data.n_records >= min_records
    if not mask.any():
        mask = np.ones(len(data), dtype=bool)
    rows = []
    for name, factory in candidates.items():
        oof = cross_val_proba(factory, data, k=k, seed=seed)
        v = per_object(data.counts[mask], oof[mask])
        rows.append({"candidate": name, "criterion": criterion_value(data.counts[mask], oof[mask], criterion),
                     **{m: float(v[m].mean()) for m in METRICS}})
    table = pd.DataFrame(rows).sort_values(["criterion", "cross_entropy"], ascending=[False, True], kind="stable")
    return Selection(str(table["candidate"].iloc[0]), table.reset_index(drop=True))


def nested_cross_val_proba(candidates: Grid, data: TrainingSet, *, k: int = 5, k_inner: int = 4, seed: int = 0,
                           criterion: str = "f_l+f_m") -> tuple[np.ndarray, list[str]]:
    """Out-of-fold probabilities where each outer fold's model is chosen by inner CV on its
    training objects only. Returns (probabilities, the candidate chosen in each outer fold)."""
    if len(candidates) == 1:
        (name, factory), = candidates.items()
        return cross_val_proba(factory, data, k=k, seed=seed), [name] * k
    out, chosen = np.full((len(data), 9), np.nan), []
    for tr, te in grouped_folds(data.groups, k, seed):
        train = data.subset(tr)
        best = select(candidates, train, k=k_inner, seed=seed + 1, criterion=criterion).best
        chosen.append(best)
        out[te] = fit_predict(candidates[best], train, data.subset(te))
    return out, chosen


def as_grid(model: Factory | Grid, name: str) -> Grid:
    return dict(model) if isinstance(model, Mapping) else {name: model}


@dataclass(frozen=True, eq=False)
class Comparison:
    """Repeated grouped-CV results of several predictors on one training set.

    proba[name]: (repeats, n, 9) out-of-fold probabilities; values[name][metric]: per-object
    scores averaged over the repeats (so F_l of an object may be 2/3 after 3 repeats)."""

    data: TrainingSet
    proba: dict[str, np.ndarray]
    values: dict[str, dict[str, np.ndarray]]
    chosen: dict[str, list[str]] = field(default_factory=dict)

    def mask(self, population: str) -> np.ndarray:
        if population == "primary":
            return self.data.primary
        if population == "all":
            return np.ones(len(self.data), dtype=bool)
        raise ValueError(f"population must be 'primary' or 'all', got {population!r}")

    def intervals(self, name: str, population: str = "primary", *, n_boot: int = 2000,
                  seed: int = 0) -> dict[str, Interval]:
        m = self.mask(population)
        return bootstrap({k: v[m] for k, v in self.values[name].items()}, n_boot=n_boot, seed=seed)

    def table(self, population: str = "primary", *, n_boot: int = 2000, seed: int = 0) -> pd.DataFrame:
        rows = []
        for name in self.values:
            iv = self.intervals(name, population, n_boot=n_boot, seed=seed)
            row: dict[str, Any] = {"model": name, "n": int(self.mask(population).sum())}
            for metric in METRICS:
                row.update({metric: iv[metric].value, f"{metric}_lo": iv[metric].lo, f"{metric}_hi": iv[metric].hi})
            rows.append(row)
        return pd.DataFrame(rows).set_index("model")

    def difference(self, a: str, b: str, metric: str, population: str = "primary", *, n_boot: int = 2000,
                   seed: int = 0) -> Interval:
        """Paired bootstrap interval of score(a) - score(b) on the same objects."""
        m = self.mask(population)
        return paired_bootstrap(self.values[a][metric][m], self.values[b][metric][m], n_boot=n_boot, seed=seed)


def compare(models: Mapping[str, Factory | Grid], data: TrainingSet, *, k: int = 5, seeds: tuple[int, ...] = (0,),
            k_inner: int = 4, criterion: str = "f_l+f_m",
            progress: Callable[[str], None] | None = None) -> Comparison:
    """Grouped K-fold CV (repeated over ``seeds``) of each model; a model given as a grid of
    candidates is selected by nested CV in every outer fold."""
    proba, values, chosen = {}, {}, {}
    for name, model in models.items():
        grid = as_grid(model, name)
        runs, picks = [], []
        for s in seeds:
            p, c = nested_cross_val_proba(grid, data, k=k, k_inner=k_inner, seed=s, criterion=criterion)
            runs.append(p)
            picks += c
            if progress:
                progress(f"{name} seed {s}: chose {sorted(set(c))}")
        proba[name] = np.stack(runs)
        per = [per_object(data.counts, p) for p in runs]
        values[name] = {m: np.mean([v[m] for v in per], axis=0) for m in METRICS}
        chosen[name] = picks
    return Comparison(data, proba, values, chosen)


def learning_curve(factory: Factory, data: TrainingSet, fractions: tuple[float, ...] = (0.25, 0.5, 0.75, 1.0), *,
                   k: int = 5, seeds: tuple[int, ...] = (0,), n_boot: int = 1000) -> pd.DataFrame:
    """Held-out scores on the primary objects when each training fold keeps only a random
    fraction of its objects: does more data of this kind help?"""
    rows = []
    for frac in fractions:
        if not 0 < frac <= 1:
            raise ValueError(f"fractions must be in (0, 1], got {frac}")
        runs, sizes = [], []
        for s in seeds:
            rng = np.random.default_rng(1000 + s)
            out = np.full((len(data), 9), np.nan)
            for tr, te in grouped_folds(data.groups, k, s):
                keep = rng.permutation(tr)[:max(2, round(frac * len(tr)))]
                sizes.append(len(keep))
                out[te] = fit_predict(factory, data.subset(np.sort(keep)), data.subset(te))
            runs.append(per_object(data.counts[data.primary], out[data.primary]))
        iv = bootstrap({m: np.mean([r[m] for r in runs], axis=0) for m in METRICS}, n_boot=n_boot)
        rows.append({"fraction": frac, "n_train": float(np.mean(sizes)),
                     **{f"{m}{suffix}": getattr(iv[m], attr) for m in ("f_l", "f_m")
                        for suffix, attr in (("", "value"), ("_lo", "lo"), ("_hi", "hi"))}})
    return pd.DataFrame(rows)
