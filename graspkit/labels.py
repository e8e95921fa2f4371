"""Human grasp labels (``data/grasp_labels.csv``): per-object counts over the nine classes.

Columns: ``object_id`` (a knowledge-base id), one count column per class of
`graspkit.taxonomy.CLASSES`, ``n`` (the number of records; the counts sum to it) and
``source``. Labels are data, never computed from an object's features.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from .exceptions import DataValidationError
from .kb import load_kb, parse_positive, read_csv_text, require_columns
from .paths import data_file
from .taxonomy import CLASSES

LABEL_COLUMNS: tuple[str, ...] = ("object_id", *CLASSES, "n", "source")
#: counts above this are not exact in float64 (and overflow int64 when cast)
MAX_COUNT = 2**53


def validate_labels(frame: pd.DataFrame, path: Path | str = "<labels>",
                    known_ids: set[str] | None = None) -> pd.DataFrame:
    """Check a label table read as text; return it with integer counts."""
    require_columns(frame, LABEL_COLUMNS, path)
    out = frame.copy()
    for col in (*CLASSES, "n"):
        values = parse_positive(frame, col, path, allow_zero=True)
        too_big = values > MAX_COUNT
        if too_big.any():
            i = int(np.argmax(too_big))
            raise DataValidationError(path, i + 1, col, f"count {frame[col].iloc[i]!r} is too large")
        whole = values == np.round(values)
        if not whole.all():
            i = int(np.argmin(whole))
            raise DataValidationError(path, i + 1, col, f"a count must be a whole number, got {frame[col].iloc[i]!r}")
        out[col] = values.astype(int)
    sums = out[list(CLASSES)].sum(axis=1).to_numpy()
    for i, (total, n) in enumerate(zip(sums, out["n"]), start=1):
        if total != n:
            raise DataValidationError(path, i, "n", f"class counts sum to {total}, n says {n}")
        if n == 0:
            raise DataValidationError(path, i, "n", "an object needs at least one grasp record")
    for i, oid in enumerate(out["object_id"], start=1):
        if known_ids is not None and oid not in known_ids:
            raise DataValidationError(path, i, "object_id", f"unknown object id {oid!r}")
    dup = out["object_id"].duplicated()
    if dup.any():
        i = int(np.argmax(dup.to_numpy()))
        raise DataValidationError(path, i + 1, "object_id", f"duplicate object id {out['object_id'].iloc[i]!r}")
    return out.reset_index(drop=True)


def load_labels(path: Path | str | None = None, kb: pd.DataFrame | None = None) -> pd.DataFrame:
    """Load and validate a label CSV (default ``data/grasp_labels.csv``) against a KB."""
    if path is None and kb is None:
        return _load_default().copy()
    path = Path(path) if path is not None else data_file("grasp_labels.csv")
    kb = load_kb() if kb is None else kb
    return validate_labels(read_csv_text(path), path, set(kb["id"]))


@lru_cache(maxsize=1)
def _load_default() -> pd.DataFrame:
    path = data_file("grasp_labels.csv")
    return validate_labels(read_csv_text(path), path, set(load_kb()["id"]))


def counts(labels: pd.DataFrame) -> np.ndarray:
    """(n_objects, 9) integer counts in CLASSES order."""
    return labels[list(CLASSES)].to_numpy(dtype=int)


def distributions(labels: pd.DataFrame) -> np.ndarray:
    """(n_objects, 9) human grasp frequency distributions P(H | object)."""
    c = counts(labels).astype(float)
    return c / c.sum(axis=1, keepdims=True)
