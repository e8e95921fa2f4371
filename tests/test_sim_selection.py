"""The learned success model: its inputs, held-out folds, and that it learns what the trials show."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from graspkit.exceptions import DataValidationError
from graspkit.kb import load_kb
from graspkit.sim import selection
from graspkit.sim.feasibility import CRITERIA, GraspCheck, check_grasp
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
    planned = GraspCheck("rp.b", False, "why", 3.0, ("why",), ("tips_miss",), 0.8, 1.5, True).as_row()
    row = selection.design_row(feats, "rp.b", planned, 0.4)
    assert set(row) == set(selection.FEATURE_COLUMNS)
    assert row["is_rp.b"] == 1.0 and sum(row[f"is_{c}"] for c in CLASSES) == 1.0
    assert row["prior"] == 0.4 and row["planned"] == 1.0 and row["failed_criteria"] == 1.0
    assert row["fails_tips_miss"] == 1.0 and sum(row[f"fails_{c}"] for c in CRITERIA) == 1.0
    assert row["log_carry_ratio"] == pytest.approx(np.log(0.8)) and row["raise_excess_cm"] == 1.5
    assert row["follows_table"] == 1.0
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
    # a twin goes with the object it maps to; without twins the split is as before
    twinned = selection.object_folds(ids, 4, seed=3, twin_of={"o5": "o2"})
    assert twinned["o5"] == twinned["o2"] and set(twinned) == set(ids)
    assert selection.object_folds(ids, 4, seed=3, twin_of={}) == folds


def test_design_twins_are_objects_the_model_cannot_tell_apart():
    census = pd.DataFrame({"object_id": ["x", "x", "y", "y", "z", "z"], "grasp_class": ["rp.b", "rp.c"] * 3})
    design = pd.DataFrame({"a_cm": [5.0, 5.0, 5.0, 5.0, 5.0, 5.0], "prior": [0.2, 0.8, 0.2, 0.8, 0.3, 0.7]})
    assert selection.design_twins(census, design) == {"y": "x"}
    # an object with fewer census rows is nobody's twin, even where its rows match
    assert selection.design_twins(census.iloc[:5], design.iloc[:5]) == {"y": "x"}
    assert selection.design_twins(census.iloc[[0, 2, 3]], design.iloc[[0, 2, 3]]) == {}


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
    with pytest.raises(ValueError, match="census's index"):
        selection.held_out_choices(census, design.iloc[::-1], n_folds=4)


def test_held_out_choices_pick_only_classes_the_hand_can_plan(kb_rows):
    census = fake_census(kb_rows, holds="wh.bc")
    # the class that holds elsewhere cannot be planned on the first object: never chosen there
    first = census["object_id"] == kb_rows.index[0]
    census.loc[first & (census["grasp_class"] == "wh.bc"), "planned"] = False
    census.loc[first & (census["grasp_class"] == "wh.bc"), "failed_criteria"] = None
    census.loc[first & (census["grasp_class"] == "wh.bc"), "fails_tips_miss"] = False
    design = selection.design_matrix(census, kb_rows, uniform_prior)
    best, _ = selection.held_out_choices(census, design, n_folds=4, seed=0)
    assert best.loc[kb_rows.index[0], "grasp_class"] != "wh.bc"
    assert (best["grasp_class"].drop(kb_rows.index[0]) == "wh.bc").all()
    # an object on which no class can be planned still gets one (its trial records the failure)
    census.loc[first, "planned"] = False
    best, _ = selection.held_out_choices(census, selection.design_matrix(census, kb_rows, uniform_prior), n_folds=4)
    assert kb_rows.index[0] in best.index


def test_the_prior_breaks_ties():
    class Flat(selection.SuccessModel):
        def predict_proba(self, X):
            return np.tile([0.5, 0.5], (len(X), 1))

    prior = np.linspace(0.0, 1.0, len(CLASSES))[::-1] / 4.5  # the first class most probable
    cube = dict(a_cm=4.0, b_cm=4.0, c_cm=4.0, mass_g=60.0, shape="compact", material="wood", texture="smooth")
    plannable = [c for c in CLASSES if check_grasp(cube, c).planned]
    picks = []
    for pr in (prior, prior[::-1]):
        chosen, p, can_plan = selection.choose(Flat(), cube, pr)
        assert can_plan and (p == 0.5).all() and chosen == max(plannable, key=lambda c: pr[CLASSES.index(c)])
        picks.append(chosen)
    assert picks[0] != picks[1]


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
    for value, words in (("long", "'long' is not a finite number"), (None, "an empty cell is not a finite number"),
                         ("inf", "inf is not a finite number")):
        bad = design.assign(success=census["success"]).astype(object)
        bad.loc[bad.index[2], "a_cm"] = value
        bad.to_csv(tmp_path / "bad.csv", index=False)
        with pytest.raises(DataValidationError, match=rf"row 3, column 'a_cm': {words}"):
            selection.load_training(str(tmp_path / "bad.csv"))
    design.assign(success=True).to_csv(tmp_path / "one.csv", index=False)
    with pytest.raises(DataValidationError, match="column 'success': a success model needs successes and failures"):
        selection.load_training(str(tmp_path / "one.csv"))
    with pytest.raises(DataValidationError, match="cannot be read"):
        selection.load_training(str(tmp_path))  # a directory


def test_the_committed_census_is_this_models_training_data():
    # notebook 07 writes it; a change to FEATURE_COLUMNS without re-running the notebook fails here
    root = Path(__file__).resolve().parents[1] / "figures"
    header = pd.read_csv(root / "07_robot_trials_census.csv", nrows=0).columns
    assert list(header) == [*selection.FEATURE_COLUMNS, "object_id", "grasp_class", "success"]
    X, y = selection.load_training(str(root / "07_robot_trials_census.csv"))
    summary = json.loads((root / "07_robot_trials.json").read_text())
    assert len(X) == len(CLASSES) * summary["kb_eligible"] and not summary["quick"]
    held = pd.read_csv(root / "07_robot_trials_census.csv").groupby("object_id")["success"].any()
    assert held.mean() == pytest.approx(summary["kb_oracle_class_success"])


def test_choose_ranks_every_class_when_the_hand_can_plan_none(monkeypatch):
    from graspkit.sim import feasibility

    monkeypatch.setattr(feasibility, "check_grasp", lambda features, c: GraspCheck(c, False, "cannot size it"))

    class Favour(selection.SuccessModel):  # predicts success only for wt.c
        def predict_proba(self, X):
            p = (X["is_wt.c"].to_numpy() == 1).astype(float)
            return np.stack([1 - p, p], axis=1)

    cube = dict(a_cm=4.0, b_cm=4.0, c_cm=4.0, mass_g=60.0, shape="compact", material="wood", texture="smooth")
    chosen, p, can_plan = selection.choose(Favour(), cube, [1 / 9] * 9)
    assert not can_plan and chosen == "wt.c" and p[CLASSES.index("wt.c")] == 1.0  # as held_out_choices ranks such objects
