"""The object knowledge base (``data/objects.csv``): loading and validation.

One row per object: ``id`` (unique slug), ``name``, ``aliases`` (``;``-separated), the nine
features of `graspkit.features` (all filled), ``source`` and ``source_ref`` (where the facts
come from, and the object's name there), and ``annotated``: the ``;``-separated feature names
whose value we estimated rather than read from the source.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from .exceptions import DataValidationError, FeatureError
from .features import CATEGORICAL, DIMENSIONS, FEATURES, NUMERIC, check_category
from .paths import data_file

KB_COLUMNS: tuple[str, ...] = (
    "id", "name", "aliases", "a_cm", "b_cm", "c_cm", "mass_g", "shape", "material", "texture",
    "rigidity", "fragility", "source", "source_ref", "annotated",
)
assert set(FEATURES) <= set(KB_COLUMNS)
_TEXT_COLUMNS = ("id", "name", "aliases", "source", "source_ref", "annotated")


def slugify(text: str) -> str:
    """``"YCB 006 French's Mustard bottle"`` -> ``"ycb-006-french-s-mustard-bottle"``."""
    slug = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    if not slug:
        raise FeatureError(f"cannot make an id from {text!r}")
    return slug


def split_list(cell: object) -> tuple[str, ...]:
    """A ``;``-separated cell as a tuple of stripped, non-empty strings."""
    if cell is None or (isinstance(cell, float) and np.isnan(cell)):
        return ()
    return tuple(part.strip() for part in str(cell).split(";") if part.strip())


def read_csv_text(path: Path) -> pd.DataFrame:
    """Read a CSV keeping every cell as text, so validation sees what the file says."""
    try:
        return pd.read_csv(path, dtype=str, keep_default_na=False)
    except FileNotFoundError:
        raise DataValidationError(path, None, None, "file not found") from None
    except IsADirectoryError:
        raise DataValidationError(path, None, None, "is a directory, not a CSV file") from None
    except OSError as exc:
        raise DataValidationError(path, None, None, f"cannot be read ({exc.strerror or exc})") from None
    except pd.errors.EmptyDataError:  # also a file of blank lines: pandas skips them
        raise DataValidationError(path, None, None, "empty file (no header)") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise DataValidationError(path, None, None, f"not a readable CSV: {exc}") from None


def require_columns(frame: pd.DataFrame, columns: tuple[str, ...], path: Path | str) -> None:
    for col in columns:
        if col not in frame.columns:
            raise DataValidationError(path, None, col, "missing column")


def parse_positive(frame: pd.DataFrame, column: str, path: Path | str, *, allow_zero: bool = False,
                   allow_empty: bool = False) -> np.ndarray:
    """Column as floats; an empty, non-numeric, NaN, infinite or negative cell is an error
    that names the row (1-based data row) and column."""
    values = np.empty(len(frame))
    for i, cell in enumerate(frame[column].tolist()):
        text = str(cell).strip()
        if text == "" and allow_empty:
            values[i] = np.nan
            continue
        try:
            x = float(text)
        except ValueError:
            raise DataValidationError(path, i + 1, column, f"not a number: {cell!r}") from None
        if not np.isfinite(x):
            raise DataValidationError(path, i + 1, column, f"not a finite number: {cell!r}")
        if x < 0 or (x == 0 and not allow_zero):
            raise DataValidationError(path, i + 1, column, f"must be positive, got {cell!r}")
        values[i] = x
    return values


def validate_kb(frame: pd.DataFrame, path: Path | str = "<knowledge base>") -> pd.DataFrame:
    """Check a knowledge base read as text; return it typed (floats for numeric features).

    Raises DataValidationError naming the file, row and column of the first problem.
    """
    require_columns(frame, KB_COLUMNS, path)
    out = frame.copy()
    for col in NUMERIC:
        out[col] = parse_positive(frame, col, path)
    for i, row in enumerate(out.itertuples(index=False), start=1):
        dims = [getattr(row, d) for d in DIMENSIONS]
        for (n1, v1), (n2, v2) in zip(zip(DIMENSIONS, dims), zip(DIMENSIONS[1:], dims[1:])):
            if v1 < v2:
                raise DataValidationError(path, i, n2, f"dimensions must satisfy a >= b >= c: {n1}={v1} < {n2}={v2}")
        for col in CATEGORICAL:
            value = getattr(row, col)
            try:
                if check_category(col, value) is None:
                    raise FeatureError(f"{col} is empty")
            except FeatureError as exc:
                raise DataValidationError(path, i, col, str(exc)) from None
        for col in ("id", "name", "source", "source_ref"):
            if not str(getattr(row, col)).strip():
                raise DataValidationError(path, i, col, "empty")
        for feat in split_list(row.annotated):
            if feat not in FEATURES:
                raise DataValidationError(path, i, "annotated", f"{feat!r} is not a feature name")
    for col in CATEGORICAL:
        out[col] = out[col].str.strip().str.lower()
    duplicated = out["id"].duplicated()
    if duplicated.any():
        i = int(np.argmax(duplicated.to_numpy()))
        raise DataValidationError(path, i + 1, "id", f"duplicate id {out['id'].iloc[i]!r}")
    return out.reset_index(drop=True)


def load_kb(path: Path | str | None = None) -> pd.DataFrame:
    """Load and validate a knowledge-base CSV (default ``data/objects.csv``).

    The default file is cached; a fresh copy is returned each time, so callers may modify it.
    """
    if path is None:
        return _load_default().copy()
    path = Path(path)
    return validate_kb(read_csv_text(path), path)


@lru_cache(maxsize=1)
def _load_default() -> pd.DataFrame:
    path = data_file("objects.csv")
    return validate_kb(read_csv_text(path), path)


def annotated_share(kb: pd.DataFrame) -> pd.Series:
    """Fraction of rows in which each feature was annotated (estimated by us)."""
    sets = kb["annotated"].map(split_list)
    return pd.Series({f: float(np.mean([f in s for s in sets])) for f in FEATURES})
