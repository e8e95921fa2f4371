"""The grasp-strategy network P^(H|f): object features -> softmax over the nine classes.

A small multilayer perceptron (paper Fig. "Grasp Selection Neural Network") trained with the
paper's loss, the cross-entropy between each object's normalized human frequency
distribution and the predicted distribution, summed over objects. Beyond the paper, and all
optional (the defaults reproduce the paper's loss with an ensemble):

- ``n_members`` networks trained at once as one batched tensor program, each on a bootstrap
  resample of the objects (``bagging``); their probabilities are averaged. With ~250 objects
  a single network's argmax is unstable; the average is not.
- ``smoothing``: alpha pseudo-records of the training prior added to every object's counts,
  (C + alpha * prior) / (n + alpha): an object seen once is a noisy one-hot, not a truth.
- ``weighting``: how much each object counts in the loss: ``object`` (paper: 1 each),
  ``reliability`` (n / (n + k): objects with few records count less) or ``records`` (n).

Training is full-batch AdamW with a fixed number of epochs, in float64, on one thread with
torch's deterministic algorithms; all randomness comes from one seeded torch.Generator, so the
same seed and data give bit-identical probabilities.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch

from ..exceptions import ModelError
from ..features import ENCODED_COLUMNS
from ..taxonomy import CLASSES
from .dataset import data_hash
from .transform import N_INPUTS, FeatureTransform, as_encoded

FORMAT_VERSION = 1
WEIGHTINGS = ("object", "reliability", "records")
ACTIVATIONS = {"tanh": torch.tanh, "relu": torch.relu}


@dataclass(frozen=True)
class NetConfig:
    """Hyperparameters of `GraspStrategyNet` (see the module docstring)."""

    hidden: tuple[int, ...] = (32,)
    activation: str = "tanh"
    weight_decay: float = 0.01
    lr: float = 0.02
    epochs: int = 100
    n_members: int = 8
    bagging: bool = True
    smoothing: float = 0.0
    weighting: str = "object"
    reliability_k: float = 9.0
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))
        if self.weighting not in WEIGHTINGS:
            raise ValueError(f"weighting must be one of {', '.join(WEIGHTINGS)}, got {self.weighting!r}")
        if self.activation not in ACTIVATIONS:
            raise ValueError(f"activation must be one of {', '.join(ACTIVATIONS)}, got {self.activation!r}")
        if self.epochs < 1 or self.n_members < 1 or any(h < 1 for h in self.hidden):
            raise ValueError("epochs, n_members and hidden sizes must be positive")
        if self.smoothing < 0 or self.weight_decay < 0 or self.lr <= 0:
            raise ValueError("smoothing and weight_decay must be >= 0 and lr > 0")


@contextmanager
def deterministic_torch(threads: int = 1) -> Iterator[None]:
    """Run torch on a fixed number of threads with deterministic algorithms, then restore."""
    prev_threads, prev_det = torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()
    torch.set_num_threads(threads)
    torch.use_deterministic_algorithms(True)
    try:
        yield
    finally:
        torch.set_num_threads(prev_threads)
        torch.use_deterministic_algorithms(prev_det)


@contextmanager
def _torch_threads(threads: int) -> Iterator[None]:
    prev = torch.get_num_threads()
    if prev != threads:
        torch.set_num_threads(threads)
    try:
        yield
    finally:
        if prev != threads:
            torch.set_num_threads(prev)


def check_targets(Y: Any, n: int) -> tuple[np.ndarray, np.ndarray | None]:
    """Validate targets; return (distributions, record counts or None when Y is not counts)."""
    y = np.asarray(Y, dtype=float)
    if y.shape != (n, len(CLASSES)):
        raise ValueError(f"targets must have shape ({n}, {len(CLASSES)}), got {y.shape}")
    if not np.isfinite(y).all() or (y < 0).any():
        raise ValueError("targets must be finite and non-negative")
    total = y.sum(axis=1)
    if (total <= 0).any():
        raise ValueError(f"target row {int(np.argmin(total))} is all zero")
    is_counts = bool(np.all(y == np.round(y)))
    return y / total[:, None], (total if is_counts else None)


class GraspStrategyNet:
    """scikit-learn style estimator: ``fit(X, Y)``, ``predict_proba(X)``, ``predict(X)``.

    X: anything `graspkit.strategy.transform.as_encoded` accepts (encoded array, DataFrame
    with the feature columns, ObjectFeatures, or a list of them). Y: (n, 9) human counts or
    frequency distributions in CLASSES order (smoothing and non-``object`` weighting need
    counts). After fitting: ``classes_``, ``data_hash_`` (what it was trained on),
    ``fit_seconds_``.
    """

    classes_ = np.array(CLASSES)

    def __init__(self, **params: Any):
        self.config = NetConfig(**params)
        self._params: list[tuple[torch.Tensor, torch.Tensor]] | None = None

    # scikit-learn protocol ------------------------------------------------------------------
    def get_params(self, deep: bool = True) -> dict[str, Any]:
        return asdict(self.config)

    def set_params(self, **params: Any) -> GraspStrategyNet:
        self.config = replace(self.config, **params)
        self._params = None
        return self

    def __repr__(self) -> str:
        default = NetConfig()
        changed = {f.name: getattr(self.config, f.name) for f in fields(NetConfig)
                   if getattr(self.config, f.name) != getattr(default, f.name)}
        return f"GraspStrategyNet({', '.join(f'{k}={v!r}' for k, v in changed.items())})"

    # training -------------------------------------------------------------------------------
    def _object_weights(self, n_records: np.ndarray | None, sample_weight: Any, n: int) -> np.ndarray:
        cfg = self.config
        if cfg.weighting != "object" and n_records is None:
            raise ValueError(f"weighting={cfg.weighting!r} needs record counts as targets, not distributions")
        w = {"object": lambda: np.ones(n), "records": lambda: n_records,
             "reliability": lambda: n_records / (n_records + cfg.reliability_k)}[cfg.weighting]()
        if sample_weight is not None:
            sw = np.asarray(sample_weight, dtype=float)
            if sw.shape != (n,) or (sw < 0).any() or not np.isfinite(sw).all():
                raise ValueError(f"sample_weight must be {n} non-negative numbers")
            w = w * sw
        return w / w.mean()

    def fit(self, X: Any, Y: Any, sample_weight: Any = None) -> GraspStrategyNet:
        cfg = self.config
        enc = as_encoded(X)
        dist, n_records = check_targets(Y, len(enc))
        if cfg.smoothing > 0:
            if n_records is None:
                raise ValueError("smoothing needs record counts as targets, not distributions")
            prior = dist.mean(axis=0)
            dist = (dist * n_records[:, None] + cfg.smoothing * prior) / (n_records[:, None] + cfg.smoothing)
        weights = self._object_weights(n_records, sample_weight, len(enc))
        self.transform_ = FeatureTransform.fit(enc)
        start = time.perf_counter()
        with deterministic_torch():
            self._params = self._train(self.transform_.transform(enc), dist, weights)
        self.fit_seconds_ = time.perf_counter() - start
        self.data_hash_ = data_hash(enc, np.asarray(Y, dtype=float))
        self.n_train_ = len(enc)
        return self

    def _train(self, Z: np.ndarray, dist: np.ndarray, weights: np.ndarray) -> list[tuple[torch.Tensor, torch.Tensor]]:
        cfg, E, n = self.config, self.config.n_members, len(Z)
        g = torch.Generator().manual_seed(cfg.seed)
        sizes = (Z.shape[1], *cfg.hidden, len(CLASSES))
        params = []
        for d_in, d_out in zip(sizes[:-1], sizes[1:]):
            W = (torch.randn(E, d_in, d_out, generator=g, dtype=torch.float64) / np.sqrt(d_in)).requires_grad_()
            params.append((W, torch.zeros(E, 1, d_out, dtype=torch.float64, requires_grad=True)))
        w = torch.as_tensor(weights, dtype=torch.float64).expand(E, n).clone()
        if cfg.bagging and E > 1:
            draws = torch.randint(0, n, (E, n), generator=g)
            boot = torch.zeros(E, n, dtype=torch.float64).scatter_add_(1, draws, torch.ones(E, n, dtype=torch.float64))
            w = w * boot
        w = w / w.sum(dim=1, keepdim=True)  # each member: weighted mean loss over its objects
        x = torch.as_tensor(Z, dtype=torch.float64)
        target = torch.as_tensor(dist, dtype=torch.float64)
        opt = torch.optim.AdamW([
            {"params": [W for W, _ in params], "weight_decay": cfg.weight_decay},
            {"params": [b for _, b in params], "weight_decay": 0.0},
        ], lr=cfg.lr)
        for _ in range(cfg.epochs):
            opt.zero_grad(set_to_none=True)
            logp = torch.log_softmax(self._logits(x, params), dim=-1)  # (E, n, 9)
            loss = -((target * logp).sum(dim=-1) * w).sum()
            loss.backward()
            opt.step()
        return [(W.detach(), b.detach()) for W, b in params]

    def _logits(self, x: torch.Tensor, params: list[tuple[torch.Tensor, torch.Tensor]]) -> torch.Tensor:
        act = ACTIVATIONS[self.config.activation]
        h = x.unsqueeze(0).expand(params[0][0].shape[0], *x.shape)
        for i, (W, b) in enumerate(params):
            h = torch.baddbmm(b, h, W)
            if i < len(params) - 1:
                h = act(h)
        return h

    # inference ------------------------------------------------------------------------------
    def _check_fitted(self) -> None:
        if self._params is None:
            raise ModelError("the grasp strategy network is not fitted: call fit() or load()")

    def predict_proba(self, X: Any) -> np.ndarray:
        """(n, 9) probabilities over CLASSES: the mean of the members' softmax outputs."""
        self._check_fitted()
        z = torch.from_numpy(self.transform_.transform(X))
        # one thread: a few objects per call, and intra-op threads only contend (0.05 vs ~13 ms
        # per object measured on a loaded 2-core machine)
        with _torch_threads(1), torch.inference_mode():
            p = torch.softmax(self._logits(z, self._params), dim=-1).mean(dim=0)
        return p.numpy()

    def predict(self, X: Any) -> np.ndarray:
        """The most probable class name per object (paper: H^_max = argmax_j P^(H_j | f))."""
        return self.classes_[self.predict_proba(X).argmax(axis=1)]

    # persistence ----------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        self._check_fitted()
        return {
            "format": FORMAT_VERSION, "config": asdict(self.config), "classes": list(CLASSES),
            "encoded_columns": list(ENCODED_COLUMNS), "n_inputs": N_INPUTS,
            "transform": self.transform_.to_state(), "data_hash": self.data_hash_, "n_train": self.n_train_,
            "weights": [W for W, _ in self._params], "biases": [b for _, b in self._params],
        }

    def save(self, path: str | Path, metadata: dict[str, Any] | None = None) -> Path:
        """Write the model (``.pt``) and a readable ``.json`` beside it; return the .pt path."""
        path = Path(path)
        meta = {"model": path.name, "format": FORMAT_VERSION, "config": asdict(self.config),
                "data_hash": self.data_hash_, "n_train": self.n_train_, "classes": list(CLASSES),
                "torch": torch.__version__}
        clash = sorted(set(metadata or {}) & set(meta))
        if clash:  # the readable file must not contradict the model it describes; refused before
            # anything is written, so that a refused call leaves the old .pt and .json a pair
            raise ValueError(f"metadata may not set {', '.join(clash)}: the model's own fields")
        meta.update(metadata or {})
        path.parent.mkdir(parents=True, exist_ok=True)
        torch.save(self.state(), path)
        path.with_suffix(".json").write_text(json.dumps(meta, indent=2, default=str) + "\n")
        return path

    @classmethod
    def load(cls, path: str | Path, expected_hash: str | None = None) -> GraspStrategyNet:
        """Load a saved model; raise ModelError if it is unreadable, was written for other
        classes or features, or (given ``expected_hash``) was trained on other data."""
        path = Path(path)
        try:
            state = torch.load(path, weights_only=True)
        except FileNotFoundError:
            raise ModelError(f"{path}: no trained model there (train one: python -m graspkit.strategy train)") from None
        except Exception as exc:  # noqa: BLE001 - any unpickling failure means an unusable file
            raise ModelError(f"{path}: not a readable grasp strategy model ({exc})") from None
        if not isinstance(state, dict) or state.get("format") != FORMAT_VERSION:
            raise ModelError(f"{path}: unknown model format {state.get('format') if isinstance(state, dict) else None!r}")
        if state["classes"] != list(CLASSES) or state["encoded_columns"] != list(ENCODED_COLUMNS) \
                or state["n_inputs"] != N_INPUTS:
            raise ModelError(f"{path}: trained for other classes or features than this graspkit version")
        if expected_hash is not None and state["data_hash"] != expected_hash:
            raise ModelError(f"{path}: stale model, trained on data {state['data_hash'][:12]}..., but the "
                             f"training data now hashes to {expected_hash[:12]}...; retrain with "
                             "python -m graspkit.strategy train")
        config = dict(state["config"])
        config["hidden"] = tuple(config["hidden"])
        model = cls(**config)
        model.transform_ = FeatureTransform.from_state(state["transform"])
        model._params = list(zip(state["weights"], state["biases"]))
        model.data_hash_, model.n_train_ = state["data_hash"], state["n_train"]
        return model
