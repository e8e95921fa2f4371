"""The labelled training set: knowledge-base features joined with human grasp counts.

Labels join the knowledge base by ``object_id == id``. The features are the knowledge base's
(what acquisition returns for a recognised object); the labels are counts of human records.
`data_hash` identifies a training set by its encoded features and counts, so a
saved model can tell whether it was trained on the data now in the repository.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..features import N_ENCODED, VOCABULARY, encode_frame, twin_groups
from ..kb import load_kb
from ..labels import counts as label_counts
from ..labels import load_labels
from ..taxonomy import CLASSES

TABLE3_SOURCE = "paper Table III"
#: The paper's protocol: 9 human trials per object.
PRIMARY_MIN_RECORDS = 9


def data_hash(encoded: np.ndarray, targets: np.ndarray) -> str:
    """SHA-256 (hex) of a training set: its encoded features and its targets (counts or
    distributions), in row order. A model records the hash of what it was fitted on."""
    h = hashlib.sha256()
    enc = np.ascontiguousarray(np.asarray(encoded, dtype=np.float64))
    tgt = np.ascontiguousarray(np.asarray(targets, dtype=np.float64))
    h.update(f"{enc.shape};{tgt.shape};".encode())
    h.update(np.nan_to_num(enc, nan=-1.0).round(9).tobytes())
    h.update(np.isnan(enc).tobytes())
    h.update(tgt.round(12).tobytes())
    return h.hexdigest()


@dataclass(frozen=True, eq=False)
class TrainingSet:
    """Objects with human labels. ``encoded``: (n, N_ENCODED) shared encoding of the KB
    features; ``counts``: (n, 9) integer record counts in CLASSES order."""

    ids: tuple[str, ...]
    names: tuple[str, ...]
    sources: tuple[str, ...]
    encoded: np.ndarray
    counts: np.ndarray
    features: pd.DataFrame

    def __post_init__(self) -> None:
        n = len(self.ids)
        if self.encoded.shape != (n, N_ENCODED) or self.counts.shape != (n, len(CLASSES)):
            raise ValueError(f"inconsistent training set: {n} ids, encoded {self.encoded.shape}, "
                             f"counts {self.counts.shape}")

    def __len__(self) -> int:
        return len(self.ids)

    @property
    def n_records(self) -> np.ndarray:
        return self.counts.sum(axis=1)

    @property
    def distributions(self) -> np.ndarray:
        return self.counts / self.n_records[:, None]

    @property
    def primary(self) -> np.ndarray:
        """Mask of the paper's protocol: objects with at least 9 human records."""
        return self.n_records >= PRIMARY_MIN_RECORDS

    @property
    def table3(self) -> np.ndarray:
        """Mask of the paper's Table III objects (lab trials, 9 per object)."""
        return np.array([s == TABLE3_SOURCE for s in self.sources], dtype=bool)

    @property
    def groups(self) -> np.ndarray:
        """The unit of every held-out split (`graspkit.features.twin_groups`): the object, with
        objects of identical features counted as one."""
        return twin_groups(self.ids, self.encoded)

    @property
    def hash(self) -> str:
        return data_hash(self.encoded, self.counts)

    def subset(self, mask_or_index: np.ndarray) -> TrainingSet:
        idx = np.arange(len(self))[np.asarray(mask_or_index)]
        return TrainingSet(
            tuple(self.ids[i] for i in idx), tuple(self.names[i] for i in idx),
            tuple(self.sources[i] for i in idx), self.encoded[idx], self.counts[idx],
            self.features.iloc[idx].reset_index(drop=True),
        )


def training_set(kb: pd.DataFrame | None = None, labels: pd.DataFrame | None = None) -> TrainingSet:
    """Join labels to the knowledge base (default: the repository's data files), in label order."""
    kb = load_kb() if kb is None else kb
    labels = load_labels() if labels is None else labels
    rows = kb.set_index("id")
    unknown = sorted(set(labels["object_id"]) - set(rows.index))
    if unknown:
        raise ValueError(f"labels name object ids not in the knowledge base: {unknown[:5]}")
    feats = rows.loc[labels["object_id"]].reset_index()
    return TrainingSet(
        ids=tuple(labels["object_id"]), names=tuple(feats["name"]), sources=tuple(labels["source"]),
        encoded=encode_frame(feats), counts=label_counts(labels), features=feats,
    )


def synthetic_set(n_objects: int = 60, seed: int = 0, records: tuple[int, int] = (1, 20)) -> TrainingSet:
    """A small labelled set whose grasp choice depends on size and shape (for tests and demos).

    Humans in this toy world pinch small things (rp.c), wrap long heavy things (wh.bc), hold
    thin things sideways (wt.c) and cup round ones (wc.abc), each with some random noise.
    """
    rng = np.random.default_rng(seed)
    dims = np.sort(rng.lognormal(np.log(6), 0.8, size=(n_objects, 3)), axis=1)[:, ::-1]
    mass = np.exp(rng.normal(np.log(0.4), 0.5, n_objects)) * dims.prod(axis=1)
    shape = rng.choice(VOCABULARY["shape"], n_objects)
    frame = pd.DataFrame({
        "id": [f"syn-{i}" for i in range(n_objects)], "name": [f"synthetic object {i}" for i in range(n_objects)],
        "a_cm": dims[:, 0], "b_cm": dims[:, 1], "c_cm": dims[:, 2], "mass_g": mass, "shape": shape,
        "material": rng.choice(VOCABULARY["material"], n_objects), "rigidity": rng.choice(VOCABULARY["rigidity"], n_objects),
        "texture": rng.choice(VOCABULARY["texture"], n_objects), "fragility": rng.choice(VOCABULARY["fragility"], n_objects),
    })
    logits = np.zeros((n_objects, len(CLASSES)))
    col = {c: i for i, c in enumerate(CLASSES)}
    logits[:, col["rp.c"]] = 2.0 * (dims[:, 0] < 5)
    logits[:, col["wh.bc"]] = 2.0 * ((dims[:, 0] > 10) & (mass > 100))
    logits[:, col["wt.c"]] = 2.5 * (shape == "thin")
    logits[:, col["wc.abc"]] = 2.5 * (shape == "radial")
    logits[:, col["rp.b"]] = 1.0
    p = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
    n = rng.integers(records[0], records[1] + 1, n_objects)
    c = np.array([rng.multinomial(k, pi) for k, pi in zip(n, p)])
    return TrainingSet(tuple(frame["id"]), tuple(frame["name"]), tuple(["synthetic"] * n_objects),
                       encode_frame(frame), c, frame)
