"""The shipped model ``data/models/grasp_strategy.pt``: how it is trained and loaded.

    python -m graspkit.strategy train            # select by CV on all labels, fit, save

Training picks one configuration of `CANDIDATES` by grouped 4-fold cross-validation on all
labelled objects (F_l + F_m on objects with >= 9 records, cross-entropy breaking ties) and fits
it on all of them. The evaluation notebook runs the same selection inside every outer fold
(nested CV), so the reported numbers estimate this procedure given `CANDIDATES`; the grid
itself came from exploratory CV on the same labels, which the nested CV cannot undo (notebook
05 says so).

`default_model()` loads the file once and checks that it was trained on the data now in
``data/`` (the hash of the encoded features and counts); a stale file raises ModelError.
"""

from __future__ import annotations

import time
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..exceptions import ModelError
from ..paths import data_file
from .dataset import TrainingSet, training_set
from .network import GraspStrategyNet

#: The candidate configurations, a small grid fixed before the reported evaluation (its axes
#: came from exploratory CV on the same labels, see notebooks/05): the paper's loss
#: (``weighting="object", smoothing=0``) and our two changes to it, for two network sizes.
CANDIDATES: dict[str, dict[str, Any]] = {
    f"{arch}-{w}-s{s:g}": {**spec, "weighting": w, "smoothing": s}
    for arch, spec in {"tanh32": {"hidden": (32,), "activation": "tanh", "epochs": 100},
                       "relu64": {"hidden": (64,), "activation": "relu", "epochs": 100}}.items()
    for w in ("object", "reliability") for s in (0.0, 3.0)
}
#: The paper's loss, no smoothing, every object weighted once (for comparison).
PAPER_CONFIG: dict[str, Any] = {"hidden": (32,), "activation": "tanh", "epochs": 100,
                                "weighting": "object", "smoothing": 0.0}
QUICK_CANDIDATES: dict[str, dict[str, Any]] = {
    "tanh16-reliability-s3": {"hidden": (16,), "weighting": "reliability", "smoothing": 3.0,
                              "epochs": 60, "n_members": 4},
    "tanh16-object-s0": {"hidden": (16,), "weighting": "object", "smoothing": 0.0, "epochs": 60, "n_members": 4},
}


def model_path() -> Path:
    return data_file("models") / "grasp_strategy.pt"


def network_grid(quick: bool = False, **overrides: Any) -> dict[str, Any]:
    """Candidate factories for `graspkit.evaluate.select` (``overrides`` apply to all)."""
    configs = QUICK_CANDIDATES if quick else CANDIDATES

    def factory(cfg: dict[str, Any]) -> Any:
        return lambda: GraspStrategyNet(**{**cfg, **overrides})

    return {name: factory(cfg) for name, cfg in configs.items()}


def train_default(path: str | Path | None = None, data: TrainingSet | None = None, *, quick: bool = False,
                  seed: int = 0, log: Any = print) -> GraspStrategyNet:
    """Select a configuration by CV on all labels, fit it on all labels and save it."""
    from ..evaluate import select

    path = Path(path) if path is not None else model_path()
    data = training_set() if data is None else data
    start = time.perf_counter()
    configs = QUICK_CANDIDATES if quick else CANDIDATES
    selection = select(network_grid(quick, seed=seed), data, k=4, seed=seed)
    log(selection.table.round(3).to_string(index=False))
    model = GraspStrategyNet(**{**configs[selection.best], "seed": seed}).fit(data.encoded, data.counts)
    if model.data_hash_ != data.hash:
        raise ModelError("internal error: the fitted model's data hash differs from the training set's")
    meta = {
        "trained_by": "python -m graspkit.strategy train", "selected": selection.best,
        "selection_table": selection.table.round(4).to_dict(orient="records"),
        "n_objects": len(data), "n_primary_objects": int(data.primary.sum()),
        "n_records": int(data.n_records.sum()), "fit_seconds": round(model.fit_seconds_, 3),
        "total_seconds": round(time.perf_counter() - start, 1),
    }
    model.save(path, meta)
    log(f"chose {selection.best}; fit in {model.fit_seconds_:.2f} s; saved {path}")
    return model


@lru_cache(maxsize=1)
def default_model() -> GraspStrategyNet:
    """The shipped model, loaded and checked once per process; ModelError if it is missing
    or was trained on other data than ``data/objects.csv`` + ``data/grasp_labels.csv``."""
    return GraspStrategyNet.load(model_path(), expected_hash=training_set().hash)
