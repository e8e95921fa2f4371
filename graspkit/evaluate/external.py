"""External test: train without the paper's Table III objects, then predict them.

The Table III labels come from lab trials (9 per object, subjects asked to try alternative
grasps); the Yale labels from everyday tasks. `similar_to` finds training objects of the same
kind (by head noun) for a stricter variant that also leaves those out.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..scores import per_object
from ..strategy.dataset import TrainingSet
from .cv import Factory, Grid, as_grid, fit_predict, select

_WORD = re.compile(r"[a-z]+")
#: Head nouns that name no kind of object ("wood piece" is not the same kind as "piece of tape").
GENERIC_NOUNS = frozenset({"piece", "part", "thing", "object", "item", "set", "top", "end"})


def head_nouns(phrase: str) -> set[str]:
    """Crude head noun of a name: the last word, or the word before "of" ("block of wood");
    generic nouns (`GENERIC_NOUNS`) give none."""
    words = _WORD.findall(phrase.lower())
    if "of" in words[1:]:
        words = words[:words.index("of", 1)]
    return {words[-1]} - GENERIC_NOUNS if words else set()


def similar_to(data: TrainingSet, targets: np.ndarray) -> np.ndarray:
    """Mask of non-target objects of the same kind as a target object: a head noun of their
    name (or source name) is a head noun of a target's name or aliases (a Yale "ball" for the
    paper's "tennis ball", "bottle cap" for "plastic cap", every bottle for the water bottle)."""
    feats = data.features

    def phrases(i: int, columns: tuple[str, ...]) -> list[str]:
        out = []
        for col in columns:
            if col in feats:
                out += [p for p in str(feats[col].iloc[i]).split(";") if p.strip()]
        return out

    nouns: set[str] = set()
    for i in np.flatnonzero(targets):
        for p in phrases(i, ("name", "aliases")):
            nouns |= head_nouns(p)
    out = np.zeros(len(data), dtype=bool)
    for i in np.flatnonzero(~targets):
        out[i] = any(head_nouns(p) & nouns for p in phrases(i, ("name", "source_ref")))
    return out


@dataclass(frozen=True, eq=False)
class External:
    """Predictions for held-out target objects after training on the others."""

    names: tuple[str, ...]
    truth: np.ndarray
    proba: np.ndarray
    values: dict[str, np.ndarray]
    excluded: tuple[str, ...]
    chosen: str

    def summary(self) -> dict[str, float]:
        return {m: float(v.mean()) for m, v in self.values.items()}


def external_table3(model: Factory | Grid, data: TrainingSet, *, exclude_similar: bool = False,
                    seed: int = 0, k_inner: int = 4, criterion: str = "f_l+f_m") -> External:
    """Train on every labelled object except the paper's Table III ones, the objects with a
    target's very features (its twin group) and, with ``exclude_similar``, objects of the same
    kind; then predict the Table III objects. `External.excluded` lists the left-out non-targets."""
    targets = data.table3
    if not targets.any():
        raise ValueError("the training set has no paper Table III objects")
    drop = similar_to(data, targets) if exclude_similar else np.zeros(len(data), dtype=bool)
    # an object with a target's very features (its twin group, as the CV keeps together) is
    # the target again to the model: it leaves the training set too
    groups = data.groups
    drop |= np.isin(groups, groups[targets]) & ~targets
    train, test = data.subset(~targets & ~drop), data.subset(targets)
    grid = as_grid(model, "model")
    best = next(iter(grid)) if len(grid) == 1 else select(grid, train, k=k_inner, seed=seed, criterion=criterion).best
    proba = fit_predict(grid[best], train, test)
    return External(test.names, test.counts, proba, per_object(test.counts, proba),
                    tuple(data.ids[i] for i in np.flatnonzero(drop)), best)
