"""Scoring the parser on `data/descriptions.csv` (used by notebooks/02_parse_evaluation.ipynb).

The paper scores parses "by the Ordinary Least Squares Regression model": R² of the OLS line
measured ~ parsed. `ols_fit` gives that R² and also the stricter identity R²
(1 - SSE/SST of parsed used as the prediction itself), which an offset or scale error lowers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..exceptions import DataValidationError
from ..features import DIMENSIONS, VOCABULARY, sort_dimensions
from ..kb import parse_positive, read_csv_text, require_columns
from ..paths import data_file
from . import ParseResult, parse

DESCRIPTION_COLUMNS: tuple[str, ...] = (
    "object_id", "text", "stated_a_cm", "stated_b_cm", "stated_c_cm", "stated_mass_g", "stated_material",
    "style", "split",
)
NUMERIC_TARGETS: tuple[str, ...] = ("a_cm", "b_cm", "c_cm", "mass_g")
#: dev: developed on; test: written later but then used to fix the parser; holdout1, holdout2:
#: each written after the parser froze (holdout2 blind: by someone who never saw the parser's
#: code or output), scored once, then used to fix materials; holdout3: written blind after the
#: last change, scored once, never tuned on
SPLITS: tuple[str, ...] = ("dev", "test", "holdout1", "holdout2", "holdout3")
#: the split whose scores are the held-out result
HELD_OUT_SPLIT = "holdout3"


def load_descriptions(path: Path | str | None = None, kb_ids: set[str] | None = None) -> pd.DataFrame:
    """Read and validate the descriptions file; stated numbers become floats (NaN = not stated).

    Raises DataValidationError naming the file, row and column of the first bad cell.
    """
    path = Path(path) if path is not None else data_file("descriptions.csv")
    frame = read_csv_text(path)
    require_columns(frame, DESCRIPTION_COLUMNS, path)
    out = frame.copy()
    for name in NUMERIC_TARGETS:
        out[f"stated_{name}"] = parse_positive(frame, f"stated_{name}", path, allow_empty=True)
    for i, row in enumerate(out.itertuples(index=False), start=1):
        if not str(row.text).strip():
            raise DataValidationError(path, i, "text", "empty description")
        if kb_ids is not None and row.object_id not in kb_ids:
            raise DataValidationError(path, i, "object_id", f"{row.object_id!r} is not a knowledge-base id")
        if row.stated_material and row.stated_material not in VOCABULARY["material"]:
            raise DataValidationError(path, i, "stated_material", f"unknown material {row.stated_material!r}")
        if row.split not in SPLITS:
            raise DataValidationError(path, i, "split", f"must be one of {', '.join(SPLITS)}, got {row.split!r}")
        _check_dimension_order(row, path, i)
    return out


def _check_dimension_order(row, path: Path, i: int) -> None:
    """As graspkit.kb.validate_kb: name the column whose value exceeds the stated one before it."""
    known = [(f"stated_{d}", getattr(row, f"stated_{d}")) for d in DIMENSIONS]
    known = [(name, v) for name, v in known if not np.isnan(v)]  # an unstated dimension is skipped
    for (n1, v1), (n2, v2) in zip(known, known[1:]):
        if v1 < v2:
            raise DataValidationError(path, i, n2,
                                      f"stated dimensions must satisfy a >= b >= c: {n1}={v1} < {n2}={v2}")


def parse_descriptions(frame: pd.DataFrame, parser: Callable[[str], ParseResult] = parse) -> pd.DataFrame:
    """One row per description: `stated_*` of the text, `parsed_*` (before imputation), `features_*`
    (after imputation), the parsed material and the label."""
    records = []
    for text in frame["text"]:
        result = parser(text)
        rec = {"label": result.label, "n_imputed": len(result.imputed), "n_warnings": len(result.warnings)}
        for name in NUMERIC_TARGETS + ("material", "shape"):
            rec[f"parsed_{name}"] = getattr(result.stated, name)
            rec[f"features_{name}"] = getattr(result.features, name)
        records.append(rec)
    parsed = pd.DataFrame.from_records(records, index=frame.index)
    for col in parsed.columns:
        if col.startswith(("parsed_", "features_")) and col.split("_", 1)[1] in NUMERIC_TARGETS:
            parsed[col] = parsed[col].astype(float)
    return pd.concat([frame, parsed], axis=1)


def quantulum_parser():
    """quantulum3's parser, without its optional unit-disambiguation classifier.

    The classifier bundled with quantulum3 0.10 (clf.joblib) was pickled with scikit-learn 1.8 and
    cannot be unpickled with the scikit-learn of this environment; quantulum3 then falls back to
    its rule-based disambiguation, as it does when installed without the [classifier] extra.
    """
    from quantulum3 import classifier, parser

    classifier.USE_CLF = False
    return parser


def quantulum_features(text: str) -> dict[str, float | None]:
    """Baseline: quantulum3's length quantities sorted into a >= b >= c (the paper's rule), its first
    mass quantity as the mass. Units converted with graspkit.units where quantulum3 names them."""
    from ..units import to_cm, to_g

    lengths, masses = [], []
    for quantity in quantulum_parser().parse(text):
        entity, unit = quantity.unit.entity.name, quantity.unit.name
        symbol = {"centimetre": "cm", "millimetre": "mm", "metre": "m", "inch": "in", "foot": "ft",
                  "gram": "g", "kilogram": "kg", "ounce": "oz", "pound-mass": "lb", "milligram": "mg"}.get(unit)
        if symbol is None or not np.isfinite(quantity.value) or quantity.value <= 0:
            continue
        if entity == "length":
            lengths.append(to_cm(quantity.value, symbol))
        elif entity == "mass":
            masses.append(to_g(quantity.value, symbol))
    a, b, c = sort_dimensions(lengths)
    return {"a_cm": a, "b_cm": b, "c_cm": c, "mass_g": masses[0] if masses else None}


def quantulum_descriptions(frame: pd.DataFrame) -> pd.DataFrame:
    """`baseline_*` columns from `quantulum_features` for each description."""
    rows = [quantulum_features(t) for t in frame["text"]]
    base = pd.DataFrame.from_records(rows, index=frame.index).astype(float).add_prefix("baseline_")
    return pd.concat([frame, base], axis=1)


@dataclass(frozen=True)
class Fit:
    """OLS fit truth ~ prediction over the pairs where both are known."""

    n: int  # pairs scored
    missing: int  # truth known, prediction missing
    spurious: int  # prediction given, truth not stated
    slope: float
    intercept: float
    r2_ols: float  # R² of the OLS line (the paper's score)
    r2_identity: float  # 1 - SSE/SST with the prediction itself
    mape: float  # median absolute percentage error


def ols_fit(pred: np.ndarray, truth: np.ndarray) -> Fit:
    pred, truth = np.asarray(pred, dtype=float), np.asarray(truth, dtype=float)
    both = ~np.isnan(pred) & ~np.isnan(truth)
    missing = int((np.isnan(pred) & ~np.isnan(truth)).sum())
    spurious = int((~np.isnan(pred) & np.isnan(truth)).sum())
    x, y = pred[both], truth[both]
    if len(x) < 3 or np.ptp(y) == 0:
        return Fit(len(x), missing, spurious, float("nan"), float("nan"), float("nan"), float("nan"), float("nan"))
    slope, intercept = np.polyfit(x, y, 1)
    sst = float(((y - y.mean()) ** 2).sum())
    r2_ols = 1.0 - float(((y - (slope * x + intercept)) ** 2).sum()) / sst
    r2_identity = 1.0 - float(((y - x) ** 2).sum()) / sst
    mape = float(np.median(np.abs(x - y) / y))
    return Fit(len(x), missing, spurious, float(slope), float(intercept), r2_ols, r2_identity, mape)


def stack(frame: pd.DataFrame, pred_prefix: str, truth_prefix: str, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Pool several features (a, b, c) into one (prediction, truth) pair of vectors."""
    pred = np.concatenate([frame[f"{pred_prefix}{n}"].to_numpy(dtype=float) for n in names])
    truth = np.concatenate([frame[f"{truth_prefix}{n}"].to_numpy(dtype=float) for n in names])
    return pred, truth


def material_confusion(truth: pd.Series, pred: pd.Series) -> pd.DataFrame:
    """Counts, rows = stated material, columns = parsed material; "none" = not stated / not found."""
    labels = list(VOCABULARY["material"]) + ["none"]
    t = truth.fillna("").replace("", "none")
    p = pred.fillna("").replace("", "none")
    table = pd.crosstab(t, p).reindex(index=labels, columns=labels, fill_value=0)
    table.index.name, table.columns.name = "stated", "parsed"
    return table


def attach_kb(frame: pd.DataFrame, kb: pd.DataFrame) -> pd.DataFrame:
    """`kb_*` columns: the knowledge base's values for each description's object, NaN where the
    KB's value was annotated (estimated) rather than measured, and `kb_material`."""
    from ..kb import split_list

    rows = kb.set_index("id").loc[frame["object_id"]]
    annotated = rows["annotated"].map(lambda cell: set(split_list(cell))).to_numpy()
    out = frame.copy()
    for name in NUMERIC_TARGETS:
        values = rows[name].to_numpy(dtype=float).copy()
        values[[name in a for a in annotated]] = np.nan
        out[f"kb_{name}"] = values
    out["kb_material"] = rows["material"].to_numpy()
    out["kb_material_annotated"] = ["material" in a for a in annotated]
    return out
