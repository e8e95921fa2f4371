"""The learned success model: its inputs, held-out folds, and that it learns what the trials show."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from graspkit.exceptions import DataValidationError
from graspkit.kb import load_kb
from graspkit.sim import selection
from graspkit.sim.feasibility import CRITERIA, GraspCheck
from graspkit.taxonomy import CLASSES


@pytest.fixture(scope="module")
def kb_rows():
    kb = load_kb().set_index("id")
    return kb[kb["rigidity"] == "rigid"].head(40)  # >= 20 training successes per fold (min_samples_leaf)


def fake_census(kb_rows: pd.DataFrame, holds: str, informative_check: bool = True) -> pd.DataFrame:
    """Every class on every object; a class's trial succeeds iff it is ``holds``, and its check
    passes iff it succeeds (``informative_check``) or always (no simulation)."""
    out = []
    for oid in kb_rows.index:
        for c in CLASSES:
            ok = c == holds or not informative_check
            check = GraspCheck(c, ok, "" if ok else "x", 5.0, () if ok else ("x",), () if ok else ("tips_miss",),
                               2.0 if ok else 0.5)
            out.append({"object_id": oid, "grasp_class": c, **check.as_row(),
                        "outcome": "success" if c == holds else "drop", "success": c == holds})
    return pd.DataFrame(out)


def uniform_prior(_oid: str) -> np.ndarray:
    return np.full(len(CLASSES), 1.0 / len(CLASSES))


def test_design_row_encodes_the_check_and_the_object(kb_rows):
    feats = dict(kb_rows.iloc[0])
    planned = GraspCheck("rp.b", False, "why", 3.0, ("why",), ("tips_miss",), 0.8, 1.5).as_row()
    row = selection.design_row(feats, "rp.b", planned, 0.4)
    assert set(row) == set(selection.FEATURE_COLUMNS)
    assert row["is_rp.b"] == 1.0 and sum(row[f"is_{c}"] for c in CLASSES) == 1.0
    assert row["prior"] == 0.4 and row["planned"] == 1.0 and row["failed_criteria"] == 1.0
    assert row["fails_tips_miss"] == 1.0 and sum(row[f"fails_{c}"] for c in CRITERIA) == 1.0
    assert row["log_carry_ratio"] == pytest.approx(np.log(0.8)) and row["raise_excess_cm"] == 1.5
    assert row["c_cm"] <= row["b_cm"] <= row["a_cm"]
    unplanned = selection.design_row(feats, "wt.c", GraspCheck("wt.c", False, "too wide").as_row(), 0.1)
    assert unplanned["planned"] == 0.0 and unplanned["failed_criteria"] == -1.0 and np.isnan(unplanned["log_carry_ratio"])


def test_object_folds_are_a_deterministic_partition():
    ids = [f"o{i}" for i in range(11)]
    folds = selection.object_folds(ids + ids[:3], 4, seed=3)
    assert sorted(folds) == sorted(ids) and set(folds.values()) == {0, 1, 2, 3}
    assert folds == selection.object_folds(list(reversed(ids)), 4, seed=3)
    assert folds != selection.object_folds(ids, 4, seed=4)
    with pytest.raises(ValueError, match="n_folds"):
        selection.object_folds(ids, 12, seed=0)


def test_model_learns_which_class_holds_and_refuses_one_outcome(kb_rows):
    census = fake_census(kb_rows, holds="rc.bc")
    design = selection.design_matrix(census, kb_rows, uniform_prior)
    model = selection.SuccessModel().fit(design, census["success"])
    p = model.predict_proba(design)[:, 1]
    assert p.shape == (len(census),)
    assert p[census["success"].to_numpy()].min() > 0.9 > 0.1 > p[~census["success"].to_numpy()].max()
    with pytest.raises(ValueError, match="both successes and failures"):
        selection.SuccessModel().fit(design, np.ones(len(design), bool))


def test_held_out_choices_never_train_on_the_object_they_choose_for(kb_rows):
    census = fake_census(kb_rows, holds="wh.bc")
    design = selection.design_matrix(census, kb_rows, uniform_prior)
    seen = []

    class Spy(selection.SuccessModel):
        def fit(self, X, y):
            seen.append(set(census.loc[X.index, "object_id"]))
            return super().fit(X, y)

    best, p = selection.held_out_choices(census, design, n_folds=4, seed=0, model=Spy)
    assert len(seen) == 4 and p.notna().all()
    for k, trained_on in enumerate(seen):
        assert trained_on.isdisjoint(best.index[best["fold"] == k])
    assert (best["grasp_class"] == "wh.bc").all() and best.index.is_unique
    again, p2 = selection.held_out_choices(census, design, n_folds=4, seed=0)
    assert again.equals(best) and p2.equals(p)  # deterministic


def test_training_data_round_trips_and_bad_files_name_the_cell(kb_rows, tmp_path):
    census = fake_census(kb_rows, holds="rp.b")
    design = selection.design_matrix(census, kb_rows, uniform_prior)
    good = tmp_path / "census.csv"
    design.assign(object_id=census["object_id"], success=census["success"]).to_csv(good, index=False)
    X, y = selection.load_training(str(good))
    assert list(X.columns) == list(selection.FEATURE_COLUMNS) and (y == census["success"].to_numpy()).all()
    assert np.allclose(X.fillna(-9).to_numpy(), design.fillna(-9).to_numpy())
    with pytest.raises(DataValidationError, match="no such file"):
        selection.load_training(str(tmp_path / "absent.csv"))
    design.drop(columns=["prior"]).assign(success=True).to_csv(tmp_path / "short.csv", index=False)
    with pytest.raises(DataValidationError, match="column 'prior'"):
        selection.load_training(str(tmp_path / "short.csv"))
    bad = design.assign(success=census["success"]).astype(object)
    bad.loc[bad.index[2], "a_cm"] = "long"
    bad.to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(DataValidationError, match=r"row 3, column 'a_cm': 'long' is not a number"):
        selection.load_training(str(tmp_path / "bad.csv"))


def test_the_committed_census_is_this_models_training_data():
    # notebook 07 writes it; a change to FEATURE_COLUMNS without re-running the notebook fails here
    root = Path(__file__).resolve().parents[1] / "figures"
    X, y = selection.load_training(str(root / "07_robot_trials_census.csv"))
    summary = json.loads((root / "07_robot_trials.json").read_text())
    assert len(X) == len(CLASSES) * summary["kb_eligible"] and not summary["quick"]
    held = pd.read_csv(root / "07_robot_trials_census.csv").groupby("object_id")["success"].any()
    assert held.mean() == pytest.approx(summary["kb_oracle_class_success"])
