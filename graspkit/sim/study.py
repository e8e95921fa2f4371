"""The robot-trial experiments of notebook 07: which grasp each arm of the study deploys.

- the paper's 10 test objects (its Table III), with the human-labelled class H (most frequent)
  and the learned class H^;
- the learned grasp over every KB object that fits the hand, against two baselines: one fixed
  power grasp for everything (`FIXED_GRASP`) and a random human-feasible grasp (a class the
  humans used for that object, uniformly, seeded);
- the whole pipeline from a description (parse -> acquire -> learned class, planned with the
  parsed dimensions) against the same objects planned from their true KB features.

The learned class is always held out: a labelled object is predicted by the fold model of a
grouped K-fold over labelled objects that did not see it. Each fold model's configuration is
chosen by 4-fold CV on that fold's training objects alone (`graspkit.evaluate.select` over
`graspkit.strategy.CANDIDATES`, the procedure that chose the shipped model on all labels and
that notebook 05 evaluates by nested CV), so neither the weights of the model that predicts an
object nor its choice among the candidates saw its labels (the candidate grid itself came from
exploratory CV on the same labels, see `graspkit.strategy.default`). An unlabelled object,
which has no labels to leak, gets the shipped model. `HeldOutStrategy.source` says so.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ..features import FEATURES
from ..taxonomy import CLASSES, by_probability
from .records import TrialOutcome, TrialSpec

#: The paper's success on the real robot over its 10 test objects.
PAPER_SUCCESS = 0.89
#: The fixed-grasp baseline: a heavy wrap across b and c, the most common power grasp.
FIXED_GRASP = "wh.bc"
TABLE3_SOURCE = "paper Table III"


def label_counts(labels: pd.DataFrame) -> pd.DataFrame:
    return labels.set_index("object_id")[list(CLASSES)]


def human_top(labels: pd.DataFrame) -> dict[str, str]:
    """Each labelled object's most frequent human class (ties: the first in CLASSES order)."""
    counts = label_counts(labels)
    return {oid: CLASSES[int(np.argmax(row))] for oid, row in zip(counts.index, counts.to_numpy())}


def random_feasible(labels: pd.DataFrame, seed: int = 0) -> dict[str, str]:
    """A class the humans used at least once for each object, drawn uniformly with ``seed``."""
    rng = np.random.default_rng(seed)
    counts = label_counts(labels)
    return {oid: CLASSES[int(rng.choice(np.flatnonzero(row > 0)))] for oid, row in zip(counts.index, counts.to_numpy())}


def paper10_ids(labels: pd.DataFrame) -> list[str]:
    """The paper's Table III objects, in its order."""
    return list(labels.loc[labels["source"] == TABLE3_SOURCE, "object_id"])


class HeldOutStrategy:
    """Held-out learned grasp classes (module docstring). ``k`` folds, grouped by object.

    ``candidates``: the configurations each fold selects from (default
    `graspkit.strategy.network_grid()`, the shipped model's grid); ``chosen`` holds each fold's
    pick and ``train_ids`` the objects its model was fitted on. A missing or stale shipped model
    raises `ModelError` (run ``python -m graspkit.strategy train``).
    """

    def __init__(self, kb: pd.DataFrame, labels: pd.DataFrame, *, k: int = 4, seed: int = 0,
                 candidates: Mapping[str, Any] | None = None):
        from ..evaluate import select
        from ..strategy import default_model, network_grid
        from ..strategy.dataset import training_set

        self.kb = kb.set_index("id")
        self.all_model = default_model()  # first: a stale model stops here, before any fitting
        grid = network_grid(seed=0) if candidates is None else dict(candidates)
        data = training_set(kb, labels)
        groups = data.groups  # an object and its identical-feature twin share a fold
        unique = list(dict.fromkeys(groups))
        order = np.random.default_rng(seed).permutation(len(unique))
        fold_of_group = {unique[i]: f for f, part in enumerate(np.array_split(order, k)) for i in part}
        self.fold_of = {oid: fold_of_group[g] for oid, g in zip(data.ids, groups)}
        folds = [np.flatnonzero([fold_of_group[g] == f for g in groups]) for f in range(k)]
        self.models, self.chosen, self.train_ids = [], [], []
        for idx in folds:
            train = data.subset(np.setdiff1d(np.arange(len(data.ids)), idx))
            best = next(iter(grid)) if len(grid) == 1 else select(grid, train, k=4, seed=seed + 1).best
            self.chosen.append(best)
            self.train_ids.append(frozenset(train.ids))
            self.models.append(grid[best]().fit(train.encoded, train.counts))
        self.source = (f"graspkit.strategy network, {k}-fold out-of-fold for labelled objects, each fold's "
                       f"configuration chosen by CV on its training objects ({', '.join(self.chosen)}); "
                       f"the shipped model for the others")

    def _model_for(self, object_id: str):
        if object_id in self.fold_of:
            return self.models[self.fold_of[object_id]]
        return self.all_model

    def proba(self, object_id: str, features: Mapping[str, Any] | None = None) -> np.ndarray:
        """P^(H | f) for an object's features (default: its KB row) from the model that did not
        see ``object_id``."""
        feats = dict(self.kb.loc[object_id]) if features is None else dict(features)
        row = {f: feats.get(f) for f in FEATURES}
        return self._model_for(object_id).predict_proba([row])[0]

    def predict(self, object_id: str, features: Mapping[str, Any] | None = None) -> str:
        """The paper's rule: the most probable class."""
        return CLASSES[int(np.argmax(self.proba(object_id, features)))]

    def predict_deployable(self, object_id: str, features: Mapping[str, Any] | None = None) -> str:
        """What ``graspkit plan`` executes: the most probable class whose closure the hand can
        size to the object (`graspkit.hand.first_deployable`), else the argmax."""
        from ..hand import first_deployable

        feats = dict(self.kb.loc[object_id]) if features is None else dict(features)
        order = by_probability(self.proba(object_id, features))
        chosen, _, _ = first_deployable(order, tuple(float(feats[d]) for d in ("a_cm", "b_cm", "c_cm")))
        return chosen or order[0]

    def predict_planned(self, object_id: str, features: Mapping[str, Any] | None = None) -> str:
        """What ``graspkit plan --simulate`` executes: the most probable class the trial planner
        predicts to hold (`graspkit.sim.feasibility.first_feasible`), else `predict_deployable`."""
        from .feasibility import first_feasible

        feats = dict(self.kb.loc[object_id]) if features is None else dict(features)
        chosen, _ = first_feasible(by_probability(self.proba(object_id, features)), feats)
        return chosen or self.predict_deployable(object_id, features)


def planned_classes(strategy: HeldOutStrategy, object_ids: Sequence[str], *, n_jobs: int = 1) -> dict[str, str]:
    """`HeldOutStrategy.predict_planned` for many objects, the planner checks run with joblib."""
    from joblib import Parallel, delayed

    from .feasibility import first_feasible

    jobs = [(oid, by_probability(strategy.proba(oid))) for oid in object_ids]
    found = Parallel(n_jobs=n_jobs)(delayed(first_feasible)(order, dict(strategy.kb.loc[oid])) for oid, order in jobs)
    return {oid: chosen or strategy.predict_deployable(oid) for (oid, _), (chosen, _) in zip(jobs, found)}


def description_plans(descriptions: pd.DataFrame, kb: pd.DataFrame, strategy: HeldOutStrategy,
                      object_ids: Sequence[str]) -> pd.DataFrame:
    """`graspkit plan`'s parse, recall and sizing for each description of the given objects:
    parse, acquire the most similar KB object from the features the description states (the
    hybrid matcher of `graspkit match`, label and features), predict the class from the
    acquired object's features (the paper's argmax, with the fold model that did not see the
    described object; not `plan`'s deployable or checked rule), and size the hand on the stated
    dimensions, the acquired object's for the rest (`graspkit.plan.hand_dimensions`).

    Columns: object_id, text, matched_id (None: nothing to match), grasp_class, plan_a_cm,
    plan_b_cm, plan_c_cm.
    """
    from ..acquire_command import MatchService
    from ..exceptions import GraspkitError
    from ..features import ObjectFeatures
    from ..plan import hand_dimensions

    keep = descriptions[descriptions["object_id"].isin(set(object_ids))]
    service = MatchService("hybrid", 1, kb=kb)
    rows_by_id = kb.set_index("id")
    rows = []
    for oid, text in zip(keep["object_id"], keep["text"]):
        try:
            found = service.match(text)
        except GraspkitError:  # nothing to match on: the robot has no plan
            rows.append({"object_id": oid, "text": text, "matched_id": None, "grasp_class": None,
                         "plan_a_cm": np.nan, "plan_b_cm": np.nan, "plan_c_cm": np.nan})
            continue
        match = found["matches"][0]["id"]
        feats = dict(rows_by_id.loc[match])
        dims, _ = hand_dimensions(found["_parsed"].stated, ObjectFeatures.from_mapping(feats))
        rows.append({"object_id": oid, "text": text, "matched_id": match,
                     "grasp_class": strategy.predict(oid, feats), "plan_a_cm": dims[0], "plan_b_cm": dims[1],
                     "plan_c_cm": dims[2]})
    return pd.DataFrame(rows)


def description_specs(plans: pd.DataFrame, kb: pd.DataFrame, *, seed: int = 0, **kw: Any) -> list[TrialSpec]:
    """Trials of the described objects as the description pipeline planned them (the true
    object is simulated; the planner believes the parsed sizes)."""
    rows = kb.set_index("id")
    out = []
    for i, r in enumerate(plans.itertuples()):
        if pd.isna(r.grasp_class):  # nothing to match on: no plan
            continue
        out.append(TrialSpec.from_features(r.object_id, rows.loc[r.object_id], r.grasp_class,
                                           seed=seed + i, plan_dims_cm=(r.plan_a_cm, r.plan_b_cm, r.plan_c_cm), **kw))
    return out


def truth_specs(plans: pd.DataFrame, kb: pd.DataFrame, strategy: HeldOutStrategy, *, seed: int = 0,
                **kw: Any) -> list[TrialSpec]:
    """The same objects and seeds as `description_specs`, planned from the true KB features."""
    rows = kb.set_index("id")
    out = []
    for i, r in enumerate(plans.itertuples()):
        if pd.isna(r.grasp_class):  # nothing to match on: no plan
            continue
        out.append(TrialSpec.from_features(r.object_id, rows.loc[r.object_id], strategy.predict(r.object_id),
                                           seed=seed + i, **kw))
    return out


def success_table(outcomes: Sequence[TrialOutcome]) -> pd.DataFrame:
    """Per object: trials, successes, success rate, and the failure reasons seen."""
    frame = pd.DataFrame([o.summary() for o in outcomes])
    g = frame.groupby("object_id", sort=False)
    return pd.DataFrame({
        "grasp_class": g["grasp_class"].first(), "trials": g.size(), "successes": g["success"].sum(),
        "success": g["success"].mean(),
        "failures": g["outcome"].agg(lambda s: ", ".join(f"{k} x{v}" for k, v in s[s != "success"].value_counts().items())),
    })


def _census_rows(object_id: str, features: Mapping[str, Any], classes: Sequence[str], seed: int) -> list[dict]:
    from .feasibility import check_grasp
    from .trial import run_trial

    out = []
    for grasp_class in classes:
        check = check_grasp(features, grasp_class)
        trial = run_trial(TrialSpec.from_features(object_id, features, grasp_class, seed=seed, keep_trace=False))
        out.append({"object_id": object_id, "grasp_class": grasp_class, **check.as_row(), "outcome": trial.outcome,
                    "success": trial.success})
    return out


def class_census(kb_rows: pd.DataFrame, object_ids: Sequence[str], *, classes: Sequence[str] = CLASSES,
                 seed: int = 0, n_jobs: int = 1) -> pd.DataFrame:
    """Every class on every object: the planner's check (`feasibility.check_grasp`) and one
    trial with the seed. One row per (object, class): ``feasible``, ``planned`` (False: the hand
    cannot size the class or no approach exists), ``failed_criteria`` (how many of the check's
    criteria the plan fails; <NA> when not planned), one ``fails_<criterion>`` flag per
    `feasibility.CRITERIA`, ``carry_ratio``, ``raise_excess_cm``, ``follows_table`` (`GraspCheck`), ``reason``,
    ``outcome``, ``success``.

    What class choice alone can reach: an object some class holds in the trial bounds any rule
    that picks one class per object (an oracle that has seen the outcomes), and the success by
    number of failed criteria calibrates the check. ``kb_rows`` is the KB indexed by id."""
    from joblib import Parallel, delayed

    jobs = Parallel(n_jobs=n_jobs)(delayed(_census_rows)(oid, dict(kb_rows.loc[oid]), tuple(classes), seed)
                                   for oid in object_ids)
    frame = pd.DataFrame([row for rows in jobs for row in rows])
    frame["failed_criteria"] = frame["failed_criteria"].astype("Int64")  # <NA>: not planned
    return frame
