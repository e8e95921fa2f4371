"""The robot-trial study helpers: human and random-feasible classes from the labels, held-out
learned classes, the description pipeline, trial pictures."""

import numpy as np
import pandas as pd
import pytest

from graspkit.kb import load_kb
from graspkit.labels import load_labels
from graspkit.sim import TrialSpec, run_trial, study
from graspkit.sim.feasibility import CRITERIA
from graspkit.sim.render import render_trial
from graspkit.taxonomy import CLASSES


@pytest.fixture(scope="module")
def data():
    return load_kb(), load_labels()


@pytest.fixture(scope="module")
def held_out(data):
    """A small grid keeps the per-fold selection quick; the notebook uses the shipped grid. The
    objects every configuration choice saw are recorded in ``selected_on``."""
    import graspkit.evaluate
    from graspkit.strategy import network_grid

    grid = {k: v for k, v in network_grid(seed=0, epochs=30, n_members=2).items() if k.startswith("tanh32-")}
    seen, real_select = [], graspkit.evaluate.select

    def spy(candidates, data_, **kw):
        seen.append(frozenset(data_.ids))
        return real_select(candidates, data_, **kw)

    graspkit.evaluate.select = spy
    try:
        st = study.HeldOutStrategy(*data, k=4, seed=0, candidates=grid)
    finally:
        graspkit.evaluate.select = real_select
    st.selected_on = seen
    return st


def test_human_and_random_feasible_classes(data):
    _, labels = data
    top = study.human_top(labels)
    assert top["paper-calculator"] == "rp.b" and top["paper-tennis-ball"] == "wc.abc"
    counts = study.label_counts(labels)
    r0, r0b, r1 = (study.random_feasible(labels, seed=s) for s in (0, 0, 1))
    assert r0 == r0b and r0 != r1
    assert all(counts.loc[o, c] > 0 for o, c in r0.items())
    assert study.paper10_ids(labels)[:2] == ["paper-calculator", "paper-water-bottle"]
    assert len(study.paper10_ids(labels)) == 10


def test_learned_classes_are_held_out(data, held_out):
    kb, labels = data
    st = held_out
    assert "out-of-fold" in st.source and all(c in st.source for c in st.chosen)
    o = "paper-calculator"
    p = st.proba(o)
    assert p.shape == (len(CLASSES),) and p.sum() == pytest.approx(1.0)
    # the fold model that predicts an object was fitted, and its configuration chosen, without it
    fold = st.fold_of[o]
    assert st._model_for(o) is st.models[fold] and st.predict(o) in CLASSES
    n = len(st.fold_of)
    for f, (ids, model) in enumerate(zip(st.train_ids, st.models)):
        held = {i for i, g in st.fold_of.items() if g == f}
        assert not ids & held and len(ids) + len(held) == n and model.n_train_ == len(ids)
        assert st.selected_on[f] == ids  # the configuration was chosen on the fold's training objects
    # identical-feature twins share a fold (the glass jar is the glass container to the network)
    assert st.fold_of["yale-glass-jar"] == st.fold_of["yale-glass-container"]
    assert len(st.chosen) == 4 and set(st.chosen) <= {"tanh32-object-s0", "tanh32-object-s3", "tanh32-reliability-s0",
                                                       "tanh32-reliability-s3"}
    unlabelled = next(i for i in kb["id"] if i not in st.fold_of)
    assert st._model_for(unlabelled) is st.all_model
    plans = study.description_plans(pd.read_csv("data/descriptions.csv"), kb, st, ["paper-water-bottle"])
    assert len(plans) >= 1 and set(plans["object_id"]) == {"paper-water-bottle"}
    specs = study.description_specs(plans, kb)
    assert specs[0].plan_dims_cm is not None and specs[0].dims_cm == (21.5, 7.2, 7.2)


def test_render_does_not_change_the_trial():
    spec = TrialSpec(object_id="block", dims_cm=(6.0, 4.0, 3.0), mass_g=80.0, grasp_class="rp.b", material="wood",
                     hand="parallel", seed=1)
    out, rgb = render_trial(spec, width=64, height=48)
    assert rgb.shape == (48, 64, 3) and rgb.dtype == np.uint8 and rgb.std() > 0
    assert out.same_as(run_trial(spec))


def test_success_table():
    spec = TrialSpec(object_id="x", dims_cm=(0.0, 1.0, 1.0), mass_g=1.0, grasp_class="rp.b", hand="parallel")
    tab = study.success_table([run_trial(spec)] * 2)
    assert tab.loc["x", "trials"] == 2 and tab.loc["x", "success"] == 0.0
    assert tab.loc["x", "failures"] == "invalid_object x2"


def test_class_census_checks_and_runs_every_class(data):
    kb, _ = data
    rows = kb.set_index("id")
    census = study.class_census(rows, ["paper-calculator", "ycb-023-wine-glass"], classes=("rp.b", "wh.bc"))
    assert list(census[["object_id", "grasp_class"]].itertuples(index=False, name=None)) == [
        ("paper-calculator", "rp.b"), ("paper-calculator", "wh.bc"),
        ("ycb-023-wine-glass", "rp.b"), ("ycb-023-wine-glass", "wh.bc")]
    by = census.set_index(["object_id", "grasp_class"])
    # the check's verdict and its count of failed criteria agree
    assert by.loc[("paper-calculator", "rp.b"), "feasible"] and by.loc[("paper-calculator", "rp.b"), "failed_criteria"] == 0
    assert not by.loc[("paper-calculator", "wh.bc"), "feasible"]
    assert by.loc[("paper-calculator", "wh.bc"), "failed_criteria"] == len(by.loc[("paper-calculator", "wh.bc"), "reason"].split("; "))
    # one flag per criterion, as many set as the count; a pinch's carry ratio, none for a wrap
    flags = by[[f"fails_{c}" for c in CRITERIA]]
    planned = by["planned"].to_numpy()
    assert (flags.sum(axis=1)[planned] == by["failed_criteria"][planned].astype(int)).all()
    assert by.loc[("paper-calculator", "rp.b"), "carry_ratio"] >= 1.0
    assert pd.isna(by.loc[("paper-calculator", "wh.bc"), "carry_ratio"])
    # a class the hand cannot size to the object is not planned, and its trial says so
    wide = by.loc[("ycb-023-wine-glass", "wh.bc")]
    assert not wide["planned"] and pd.isna(wide["failed_criteria"]) and wide["outcome"] == "ik_failed"
    # the trial is the ordinary one for that class and seed
    spec = TrialSpec.from_features("paper-calculator", rows.loc["paper-calculator"], "rp.b", seed=0, keep_trace=False)
    assert by.loc[("paper-calculator", "rp.b"), "outcome"] == run_trial(spec).outcome


def test_description_plans_size_the_hand_like_graspkit_plan(data, held_out):
    """Stated sizes first, the recalled object's for the rest (never the parser's guesses)."""
    kb, labels = data
    st = held_out
    texts = pd.DataFrame({"object_id": ["paper-water-bottle"] * 2,
                          "text": ["a stainless steel water bottle, 30 cm tall", "   "]})
    plans = study.description_plans(texts, kb, st, ["paper-water-bottle"])
    said, empty = plans.iloc[0], plans.iloc[1]
    recalled = kb.set_index("id").loc[said["matched_id"]]
    assert said["plan_a_cm"] == 30.0
    assert (said["plan_b_cm"], said["plan_c_cm"]) == (recalled["b_cm"], recalled["c_cm"])
    assert pd.isna(empty["matched_id"]) and pd.isna(empty["grasp_class"])  # nothing to match: no plan
    assert len(study.description_specs(plans, kb)) == 1
