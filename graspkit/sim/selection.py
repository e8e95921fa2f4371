"""Which class will hold? A success model learned from simulated trials.

The planner's check (`graspkit.sim.feasibility`) is a hand-written verdict: pass or fail on a
list of kinematic criteria. The class census (`study.class_census`: every class on every
eligible object, its check and one trial) is also a training set for a learned verdict: the
probability that a class's trial succeeds, from the check's criteria and margins, the object's
size, mass and friction, and the learned human prior P^(class | object). The learned choice
executes, per object, the class with the highest predicted success among those the hand can
plan on it.

The model (`SuccessModel`, scikit-learn's histogram gradient boosting, fixed settings, no early
stopping, so a fit is deterministic) is always evaluated held out: `held_out_choices` splits
the objects into folds and predicts each object's classes with the model fitted on the other
folds' objects only, so no object's own trials (nor those of a twin the model cannot tell
from it) are in the data its choice was learned from.
The trials are of one seed (one draw of the localization error per object, the same for all
its classes), so the folds already keep each object's draw out of the model that chooses for
it; the notebook also re-runs the chosen classes on another seed, whose draws no training trial
used.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
import pandas as pd

from ..features import twin_groups
from ..taxonomy import CLASSES
from .feasibility import CRITERIA
from .objects import make_object
from .records import TrialSpec

KINDS = ("box", "cylinder", "sphere")
FEATURE_COLUMNS = (
    *(f"is_{c}" for c in CLASSES), "prior", "planned", "failed_criteria", *(f"fails_{c}" for c in CRITERIA),
    "log_carry_ratio", "raise_excess_cm", "follows_table", "a_cm", "b_cm", "c_cm", "log_mass_g", "friction",
    *(f"is_{k}" for k in KINDS),
)


def design_row(features: Mapping[str, Any], grasp_class: str, check: Mapping[str, Any], prior: float) -> dict[str, float]:
    """The model's inputs for one (object, class): the object's KB ``features``, the class's
    check as columns (`feasibility.GraspCheck.as_row`) and the human prior P^(class | object)."""
    obj = make_object(TrialSpec.from_features("row", features, grasp_class).features())
    planned = bool(check["planned"])
    carry = check.get("carry_ratio")
    row = {f"is_{c}": float(c == grasp_class) for c in CLASSES}
    row.update(prior=float(prior), planned=float(planned),
               failed_criteria=float(check["failed_criteria"]) if planned else -1.0,
               **{f"fails_{c}": float(bool(check[f"fails_{c}"])) for c in CRITERIA},
               # NaN: no squeeze to rate (a wrap, or not planned); a zero squeeze is log(1e-6), not NaN
               log_carry_ratio=float(np.log(max(carry, 1e-6))) if carry is not None else np.nan,
               raise_excess_cm=float(check["raise_excess_cm"]),
               follows_table=float(bool(check["follows_table"])),
               a_cm=float(obj.dims_cm[0]), b_cm=float(obj.dims_cm[1]), c_cm=float(obj.dims_cm[2]),
               log_mass_g=float(np.log(obj.mass_g)), friction=float(obj.lateral_friction),
               **{f"is_{k}": float(obj.kind == k) for k in KINDS})
    return row


def design_matrix(census: pd.DataFrame, kb_rows: pd.DataFrame, prior: Callable[[str], np.ndarray]) -> pd.DataFrame:
    """`FEATURE_COLUMNS` for every census row (same index). ``kb_rows``: the KB indexed by id;
    ``prior(object_id)``: P^(class | object) over `CLASSES` (e.g. `study.HeldOutStrategy.proba`)."""
    priors = {oid: np.asarray(prior(oid), dtype=float) for oid in census["object_id"].unique()}
    rows = [design_row(dict(kb_rows.loc[r["object_id"]]), r["grasp_class"], r,
                       priors[r["object_id"]][CLASSES.index(r["grasp_class"])])
            for r in census.to_dict(orient="records")]
    return pd.DataFrame(rows, index=census.index, columns=list(FEATURE_COLUMNS))


class SuccessModel:
    """P(trial succeeds | design row): ``fit(X, y)`` / ``predict_proba(X)`` like scikit-learn
    (columns ``[P(fail), P(success)]``), so another classifier swaps in with ``estimator=``."""

    def __init__(self, estimator: Any = None):
        if estimator is None:
            from sklearn.ensemble import HistGradientBoostingClassifier

            estimator = HistGradientBoostingClassifier(max_depth=3, learning_rate=0.05, max_iter=200,
                                                       early_stopping=False, random_state=0)
        self.estimator = estimator

    def fit(self, X: pd.DataFrame, y: Sequence[bool]) -> SuccessModel:
        y = np.asarray(y, dtype=bool)
        if len(np.unique(y)) < 2:
            raise ValueError(f"SuccessModel.fit needs both successes and failures, got {len(y)} rows of {bool(y[0])}"
                             if len(y) else "SuccessModel.fit got no rows")
        with _one_thread():
            self.estimator.fit(np.asarray(X[list(FEATURE_COLUMNS)], dtype=float), y)
        return self

    def predict_proba(self, X: pd.DataFrame) -> np.ndarray:
        with _one_thread():
            return self.estimator.predict_proba(np.asarray(X[list(FEATURE_COLUMNS)], dtype=float))


def _one_thread():
    """OpenMP threads only slow boosting on a census this small (0.8 s against 0.1 s for one fit
    on 2 cores, and far worse when another process holds a core); the result is the same."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="openmp")


def object_folds(object_ids: Sequence[str], n_folds: int, seed: int,
                 twin_of: Mapping[str, str] | None = None) -> dict[str, int]:
    """A grouped split: each object in one of ``n_folds`` folds, shuffled with ``seed``; an
    object in ``twin_of`` goes with the object it maps to (its identical twin)."""
    twin_of = twin_of or {}
    ids = sorted(set(object_ids))
    groups = sorted({twin_of.get(i, i) for i in ids})
    if not 2 <= n_folds <= len(groups):
        raise ValueError(f"need 2 <= n_folds <= {len(groups)} objects, got n_folds={n_folds}")
    order = np.random.default_rng(seed).permutation(len(groups))
    fold_of = {groups[i]: f for f, part in enumerate(np.array_split(order, n_folds)) for i in part}
    return {i: fold_of[twin_of.get(i, i)] for i in ids}


def design_twins(census: pd.DataFrame, design: pd.DataFrame) -> dict[str, str]:
    """Objects whose census rows the success model cannot tell apart (identical design rows,
    class by class), each mapped to the first of them in id order: e.g. the red and the green
    Oral-B toothbrush. `held_out_choices` keeps twins in one fold."""
    blocks = census.groupby("object_id").indices  # sorted by id; each object's rows in census order
    values = design.to_numpy(dtype=float)
    flat = [values[rows].ravel() for rows in blocks.values()]
    width = max(map(len, flat))  # objects with fewer census rows are padded, and differ in their count
    padded = np.vstack([np.concatenate([f, np.full(width - len(f), np.nan), [len(f)]]) for f in flat])
    return {oid: twin for oid, twin in zip(blocks, twin_groups(blocks, padded)) if twin != oid}


def held_out_choices(census: pd.DataFrame, design: pd.DataFrame, *, n_folds: int = 5, seed: int = 0,
                     model: Callable[[], SuccessModel] = SuccessModel) -> tuple[pd.DataFrame, pd.Series]:
    """Each object's class with the highest held-out predicted success among the classes the
    hand can plan on it (all classes when it can plan none; ties: the higher human prior).
    Returns (one row per object: ``grasp_class``, ``p_success``, ``fold``) and the out-of-fold
    P(success) of every census row. ``design`` is `design_matrix` of ``census`` (same index)."""
    if not design.index.equals(census.index):
        raise ValueError("design must have the census's index (design_matrix(census, ...))")
    fold = census["object_id"].map(object_folds(census["object_id"], n_folds, seed, design_twins(census, design)))
    p_success = pd.Series(np.nan, index=census.index, name="p_success")
    for k in range(n_folds):
        train, test = (fold != k).to_numpy(), (fold == k).to_numpy()
        fitted = model().fit(design[train], census["success"][train])
        p_success.iloc[np.flatnonzero(test)] = fitted.predict_proba(design[test])[:, 1]
    planned = census["planned"].astype(bool)
    any_planned = planned.groupby(census["object_id"]).transform("any")
    ranked = census.assign(p_success=p_success, prior=design["prior"], fold=fold, eligible=planned | ~any_planned)
    ranked = ranked[ranked["eligible"]].sort_values(["object_id", "p_success", "prior"], ascending=[True, False, False],
                                                    kind="stable")
    best = ranked.groupby("object_id", sort=False).head(1).set_index("object_id")
    return best[["grasp_class", "p_success", "fold"]], p_success


class Choice(NamedTuple):
    """`choose`'s answer: the class, the predicted success of every class (`CLASSES` order),
    and whether the hand can plan the chosen class (False: it can plan none on the object)."""

    grasp_class: str
    p_success: np.ndarray
    plannable: bool


def choose(model: SuccessModel, features: Mapping[str, Any], prior: Sequence[float]) -> Choice:
    """Check every class on one object (``features`` as the robot believes them; ``prior``:
    P^(class | object) over `CLASSES`) and return the plannable class with the highest
    predicted success (ties: the higher prior; any class when the hand can plan none), the
    predictions over `CLASSES`, and whether the chosen class is plannable (`Choice`): the rule
    `held_out_choices` measures. Raises `InvalidObjectError` (naming the value) for an object the
    simulation cannot build, such as one with no mass: there is nothing to choose for."""
    from .feasibility import check_grasp

    checks = [check_grasp(features, c) for c in CLASSES]
    design = pd.DataFrame([design_row(features, c, chk.as_row(), prior[i]) for i, (c, chk) in
                           enumerate(zip(CLASSES, checks))], columns=list(FEATURE_COLUMNS))
    p_success = model.predict_proba(design)[:, 1]
    planned = [i for i, chk in enumerate(checks) if chk.planned]
    best = max(planned or range(len(CLASSES)), key=lambda i: (p_success[i], prior[i]))
    return Choice(CLASSES[best], p_success, bool(planned))


def load_training(path: str) -> tuple[pd.DataFrame, np.ndarray]:
    """The design rows and outcomes a `SuccessModel` is fitted on, from a CSV with
    `FEATURE_COLUMNS` and ``success`` (notebook 07 writes ``figures/07_robot_trials_census.csv``).
    Bad files raise `DataValidationError` naming the row and column."""
    from ..exceptions import DataValidationError

    try:
        frame = pd.read_csv(path)
    except FileNotFoundError:
        raise DataValidationError(path, None, None, "no such file (a relative path is read from the current "
                                  "directory; the repository ships figures/07_robot_trials_census.csv, "
                                  "which notebook 07 writes)") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise DataValidationError(path, None, None, f"not a CSV file ({exc})") from None
    except OSError as exc:  # a directory, no permission
        raise DataValidationError(path, None, None, f"cannot be read ({exc.strerror or exc})") from None
    missing = [c for c in (*FEATURE_COLUMNS, "success") if c not in frame.columns]
    if missing:
        raise DataValidationError(path, None, missing[0], f"missing column(s): {', '.join(missing)}")
    for column in ("success", *FEATURE_COLUMNS):
        values = frame[column]
        if column == "success":
            bad = ~values.isin([True, False, "True", "False"])
        else:  # finite numbers; only log_carry_ratio may be empty (no squeeze to rate)
            numeric = pd.to_numeric(values, errors="coerce")
            bad = ~np.isfinite(numeric) & (values.notna() | (column != "log_carry_ratio"))
        if bad.any():
            i = int(np.flatnonzero(bad.to_numpy())[0])
            want = "True or False" if column == "success" else "a finite number"
            value = values.iloc[i]
            cell = "an empty cell" if pd.isna(value) else repr(value) if isinstance(value, str) else str(value)
            raise DataValidationError(path, i + 1, column, f"{cell} is not {want}")
    success = frame["success"].map({True: True, False: False, "True": True, "False": False}).to_numpy(dtype=bool)
    if success.all() or not success.any():
        raise DataValidationError(path, None, "success", f"a success model needs successes and failures; the "
                                  f"{len(success)} rows hold {int(success.sum())} successes")
    return frame[list(FEATURE_COLUMNS)].apply(pd.to_numeric), success
