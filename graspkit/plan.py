"""The whole pipeline for one object description, behind ``graspkit plan`` (the command and
its flags: `graspkit.plan_command`):

    from graspkit.plan import Planner, checked, readable, simulate
    result = checked(Planner().plan("a tennis ball"))  # the class the planner predicts to hold
    print(readable(result), simulate(result)["outcome"])

Stages (paper Fig. 1): parse the description (`graspkit.parse`); recall the most similar
knowledge-base object (`graspkit.acquire`, the Joint Probability Distance plus the noun phrase
against KB names, so a bare label works too); predict the human grasp distribution from the
*acquired* features f* (`graspkit.strategy`, paper eq. 11) and take its argmax H* = h*.d*;
plan the AR10 closure for it (`graspkit.hand.plan_closure`); optionally execute it in
pybullet (`--simulate`) and export a meshcat preview (`--preview`).

Choices where the paper is silent:
- the hand is sized on the dimensions the description states, and on the acquired object's
  for the ones it does not (`hand_dimensions`): the robot grasps the object in front of it,
  the knowledge base only fills gaps;
- if the argmax class cannot close on an object of that size (its d_vf range, from the
  virtual-finger model), the next most probable class that can is used, and the output says
  so (``chosen_by``);
- before executing (``--simulate``), the robot checks the plan: the most probable class that
  the trial planner predicts to hold on the believed object is executed (`checked`); with
  ``--census FILE.csv``, the class a success model learned from simulated trials predicts most
  likely to hold (`selected`, notebook 07 measures both rules).
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .features import DIMENSIONS, FEATURES, ObjectFeatures, sort_dimensions
from .taxonomy import CLASSES, by_probability, split


@dataclass(frozen=True)
class PlanResult:
    """Everything one plan produced; ``to_json()`` is the ``--json`` output."""

    query: str
    parsed: dict[str, Any]
    match: dict[str, Any]
    label_only: bool
    acquired: ObjectFeatures
    probabilities: np.ndarray
    grasp_class: str
    chosen_by: str
    hand_dims_cm: tuple[float, float, float]
    trajectory: Any = None
    trajectory_error: str | None = None
    simulation: dict[str, Any] | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)

    def to_json(self) -> dict[str, Any]:
        g = split(self.grasp_class)
        return {
            "query": self.query, "parsed": self.parsed, "matched": self.match, "label_only": self.label_only,
            "acquired": self.acquired.to_dict(),
            "probabilities": {c: round(float(p), 6) for c, p in zip(CLASSES, self.probabilities)},
            "grasp_class": self.grasp_class, "grasp_type": g.type, "grasp_dimension": g.dimension,
            "chosen_by": self.chosen_by, "hand_dims_cm": list(self.hand_dims_cm),
            "trajectory": None if self.trajectory is None else self.trajectory.to_dict(),
            "trajectory_error": self.trajectory_error, "simulation": self.simulation, "notes": list(self.notes),
        }


class Planner:
    """Loads the knowledge base, the matcher and the grasp model once (reused for --jsonl)."""

    def __init__(self, kb: Any = None, model: Any = None, k: int = 5) -> None:
        from .acquire_command import MatchService
        from .strategy import default_model

        self.matcher = MatchService("hybrid", k, kb=kb)
        self.kb = self.matcher.kb.set_index("id", drop=False)
        self.model = default_model() if model is None else model

    def plan(self, text: str, *, trajectory: bool = True) -> PlanResult:
        found = self.matcher.match(text)
        parsed = found["_parsed"]
        best = found["matches"][0]
        acquired = ObjectFeatures.from_mapping(self.kb.loc[best["id"]])
        probabilities = self.model.predict_proba([acquired])[0]
        dims, notes = hand_dimensions(parsed.stated, acquired)
        notes = (tuple(f"parser: {w}" for w in parsed.warnings)  # e.g. an implausible size it dropped
                 + notes + stated_mismatch(parsed.stated, acquired))
        order = by_probability(probabilities)
        chosen, chosen_by, traj, error = order[0], "argmax", None, None
        if trajectory:
            chosen, chosen_by, traj, error = self._deployable(order, dims)
        return PlanResult(text, parsed.features_json, _public_match(best), bool(found["label_only"]), acquired,
                          probabilities, chosen, chosen_by, dims, traj, error, None, notes)

    @staticmethod
    def _deployable(order: list[str], dims: tuple[float, ...]):
        from .hand import first_deployable

        chosen, traj, reasons = first_deployable(order, dims)
        if chosen is None:
            return order[0], "argmax", None, "no class can close on this object: " + "; ".join(reasons)
        how = "argmax" if not reasons else f"rank {len(reasons) + 1}: " + "; ".join(reasons)
        return chosen, how, traj, None


def hand_dimensions(stated: ObjectFeatures, acquired: ObjectFeatures) -> tuple[tuple[float, ...], tuple[str, ...]]:
    """(a, b, c) [cm] to size the closure on: the dimensions the description states, the
    acquired object's for the rest (the robot grasps the described object; the knowledge base
    fills gaps), re-sorted so a >= b >= c."""
    said = [getattr(stated, d) for d in DIMENSIONS]
    if all(v is None for v in said):
        return tuple(getattr(acquired, d) for d in DIMENSIONS), ("hand sized on the acquired object",)
    stated_values = [v for v in said if v is not None]
    # the stated values keep their size order; each missing slot takes the acquired object's value
    filled = stated_values + [getattr(acquired, d) for d, v in zip(DIMENSIONS, said) if v is None]
    a, b, c = sort_dimensions(filled)
    size = f"hand sized on {a:g} x {b:g} x {c:g} cm"
    if len(stated_values) == 3:
        return (a, b, c), (f"{size}, as stated",)
    # the values, not the slots: a stated 0.1 cm may end up the thinnest side among acquired ones
    told = " and ".join(f"{v:g}" for v in stated_values)
    return (a, b, c), (f"{size}: {told} cm as stated, the rest from the acquired object",)


#: a stated size or mass this many times the recalled object's (or less by as much) is flagged
MISMATCH_FACTOR = 2.0


def stated_mismatch(stated: ObjectFeatures, acquired: ObjectFeatures) -> tuple[str, ...]:
    """Notes on the stated sizes and mass that the recalled object contradicts (a factor of
    `MISMATCH_FACTOR` or more): the recall may then be another object, whose features the plan
    uses for everything the description leaves out. A stated size is compared with the
    recalled object's nearest dimension, since a description's "long" or "wide" need not be
    the knowledge base's a or b."""
    recalled = [getattr(acquired, d) for d in DIMENSIONS]
    out = []
    for d in DIMENSIONS:
        value = getattr(stated, d)
        known = [r for r in recalled if r]
        if value is None or value <= 0 or not known:
            continue
        nearest = min(known, key=lambda r: abs(np.log(value / r)))
        if max(value / nearest, nearest / value) >= MISMATCH_FACTOR:
            out.append(f"the stated {value:g} cm is {value / nearest:.2g} times the recalled object's nearest "
                       f"dimension ({nearest:g} cm): the recall may be another object")
    if stated.mass_g and acquired.mass_g and max(stated.mass_g / acquired.mass_g,
                                                  acquired.mass_g / stated.mass_g) >= MISMATCH_FACTOR:
        out.append(f"the stated {stated.mass_g:g} g is {stated.mass_g / acquired.mass_g:.2g} times the recalled "
                   f"object's {acquired.mass_g:g} g: the recall may be another object")
    return tuple(out)


def _public_match(record: dict[str, Any]) -> dict[str, Any]:
    return {k: (round(v, 6) if isinstance(v, float) else v) for k, v in record.items()}


def readable(result: PlanResult) -> str:
    j = result.to_json()
    feats = ", ".join(f"{f}={j['acquired'][f]}" for f in FEATURES)
    top = sorted(j["probabilities"].items(), key=lambda kv: -kv[1])[:3]
    lines = [f"query: {result.query}",
             f"matched: {j['matched']['name']} ({j['matched']['id']}, p={j['matched']['probability']:.3f})"
             + ("  [label-only match]" if result.label_only else ""),
             f"acquired features: {feats}",
             "grasp distribution: " + ", ".join(f"{c} {p:.2f}" for c, p in top),
             f"grasp: {result.grasp_class} ({j['grasp_type']} closing on {j['grasp_dimension']}; {result.chosen_by})"]
    if result.trajectory is not None:
        t = result.trajectory
        head_on = t.approach == "head-on"
        below = "the closure stops at the pads' face-on contact" if head_on else "the hand closes fully"
        lines.append(f"closure: d_vf {t.d_vf_mm[0]:.1f} -> {t.d_vf_target_mm:.1f} mm in {len(t.alpha)} steps; "
                     f"final servo targets {' '.join(str(int(s)) for s in t.servo_targets[-1])}"
                     + ("; head-on finish (the object is narrower than a pad)" if head_on else "")
                     + (f"; d_o {t.d_o_mm:.0f} mm is outside the class's usable range (above it the closure "
                        f"is extrapolated, below it {below})" if t.clamped else ""))
    elif result.trajectory_error:
        lines.append(f"closure: {closure_summary(result.trajectory_error, result.hand_dims_cm)}")
    if result.simulation is not None:
        sim = result.simulation
        lines.append(f"simulation: {sim['outcome']} (lift {sim['lift_cm']:.1f} cm, slip {sim['slip_cm']:.1f} cm"
                     + (f"; {sim['detail']}" if sim["detail"] else "") + ")")
        if sim.get("outside_evaluated_range") and not sim.get("paper_object"):
            lines.append(f"warning: the object is outside what notebook 07 evaluates ({sim['outside_evaluated_range']}); "
                         "its success rates do not cover it")
    lines.extend(f"note: {n}" for n in result.notes)
    return "\n".join(lines)


_SIZE_REASON = re.compile(r"class (?P<cls>[\w.]+) closes on (?P<dim>\w+) sizes up to (?P<hi>\d+) mm; "
                          r"this object's is (?P<size>\d+) mm")
_NO_CLASS = "no class can close on this object: "


def closure_summary(error: str, dims_cm: tuple[float, ...]) -> str:
    """A short readable form of a plan's trajectory_error (``--json`` keeps the full text):
    when no class can close on the object, the object's size and the largest size each grasp
    type closes on, rather than nine reasons that repeat the dimensions."""
    if not error.startswith(_NO_CLASS):
        return error if len(error) <= 300 else error[:299] + "…"
    classes = "|".join(re.escape(c) for c in CLASSES)
    reasons = re.split(rf"; (?=(?:{classes}): )", error[len(_NO_CLASS):])
    largest: dict[str, int] = {}  # grasp type -> the largest size one of its classes closes on [mm]
    sizes, other = [], []
    for reason in reasons:
        m = _SIZE_REASON.search(reason)
        if m is None:
            other.append(reason)
            continue
        kind = split(m["cls"]).type if m["cls"] in CLASSES else m["cls"]
        largest[kind] = max(largest.get(kind, 0), int(m["hi"]))
        sizes.append(int(m["size"]))
    obj = " x ".join(f"{d:g}" for d in dims_cm) + " cm"
    span = "" if not sizes else f"{min(sizes)} mm" if min(sizes) == max(sizes) else f"{min(sizes)}-{max(sizes)} mm"
    parts = [f"no class can close on this object ({obj}" + (f"; {span} across the classes' grasp dimensions" if span
                                                             else "") + ")"]
    if largest:
        ranked = sorted(largest.items(), key=lambda kv: -kv[1])
        parts.append("the largest sizes the grasp types close on: "
                     + ", ".join(f"{kind} {hi}" for kind, hi in ranked) + " mm")
    if other:
        shown = "; ".join(r if len(r) <= 120 else r[:119] + "…" for r in other[:2])
        parts.append(shown + (f"; and {len(other) - 2} more" if len(other) > 2 else ""))
    return "; ".join(parts) + " (every class's reason: --json, trajectory_error)"


def _believed_object(result: PlanResult) -> dict[str, Any]:
    """The object the plan believes in: the hand-sizing dimensions, the stated mass if any
    (else the acquired object's), the acquired shape, material and texture."""
    features = {**result.acquired.to_dict(), "name": result.match.get("name")}
    features.update(zip(("a_cm", "b_cm", "c_cm"), result.hand_dims_cm))
    if result.parsed.get("mass_g") and "mass_g" not in result.parsed.get("imputed", []):
        features["mass_g"] = result.parsed["mass_g"]
    return features


def checked(result: PlanResult) -> PlanResult:
    """The plan the robot executes: the most probable class that the trial planner predicts to
    hold on the believed object (`graspkit.sim.feasibility.first_feasible`, whose module lists
    the criteria), with its closure; unchanged when that is already the planned class, and
    unchanged with a note saying why the planned class fails the check when no class passes."""
    from dataclasses import replace

    from .hand import plan_closure
    from .sim.feasibility import first_feasible

    order = by_probability(result.probabilities)
    chosen, checks = first_feasible(order, _believed_object(result))
    if chosen is None:
        why = next((c.reason for c in checks if c.grasp_class == result.grasp_class), "")
        return replace(result, notes=(*result.notes, "the planner predicts no class to hold; executing "
                                      f"{result.grasp_class} anyway" + (f" ({why})" if why else "")))
    if chosen == result.grasp_class:
        return result
    skipped = "; ".join(f"{c.grasp_class}: {c.reason}" for c in checks[:-1])
    return replace(result, grasp_class=chosen, chosen_by=f"rank {len(checks)} (planner check): {skipped}",
                   trajectory=plan_closure(chosen, result.hand_dims_cm), trajectory_error=None)


@functools.lru_cache(maxsize=4)
def _success_model(census_csv: str):
    from .sim import selection

    return selection.SuccessModel().fit(*selection.load_training(census_csv))  # once per file (--jsonl)


def selected(result: PlanResult, census_csv: str) -> PlanResult:
    """The plan the robot executes with a learned success model (`graspkit.sim.selection`):
    every class is checked on the believed object, the model fitted on all of the census's
    trials (``census_csv``, written by notebook 07) scores each with its check and the plan's
    prior, and the plannable class most likely to hold is executed, with its closure (the class
    most likely to hold when the hand can plan none; its trial then records why). Notebook 07
    measures this rule held out by object; for an object of the census itself the model here
    has seen its trials."""
    from dataclasses import replace

    from .hand import plan_closure
    from .sim import selection

    chosen, p_success, plannable = selection.choose(_success_model(census_csv), _believed_object(result),
                                                    result.probabilities)
    unplannable = "" if plannable else "; the hand can plan no class on the believed object, so the trial records why"
    result = replace(result, chosen_by=f"success model: {p_success[CLASSES.index(chosen)]:.2f} predicted to hold "
                     f"({result.grasp_class}: {p_success[CLASSES.index(result.grasp_class)]:.2f}){unplannable}")
    if chosen == result.grasp_class:
        return result
    from .hand import HandError

    try:
        return replace(result, grasp_class=chosen, trajectory=plan_closure(chosen, result.hand_dims_cm),
                       trajectory_error=None)
    except HandError as exc:  # no class is plannable: the trial records ik_failed
        return replace(result, grasp_class=chosen, trajectory=None, trajectory_error=str(exc))


def simulate(result: PlanResult, seed: int = 0) -> dict[str, Any]:
    """Execute a plan in pybullet (`graspkit.sim.run_trial`) on the object the plan believes in
    (`_believed_object`). Deterministic for a seed (the placement error is drawn per seed and
    matched object); failures are outcomes."""
    from .labels import load_labels
    from .sim import TrialSpec, run_trial, study
    from .sim.batch import ineligibility_reasons

    believed = _believed_object(result)
    spec = TrialSpec.from_features(str(result.match.get("id")), believed, result.grasp_class,
                                   seed=seed, keep_trace=False)
    out = run_trial(spec)
    # the trial samples the same closure at its own steps and curls the fingers a precision
    # grasp does not use out of the table's way (graspkit.sim.ar10): grasp_angles_rad is what ran
    return {"outcome": out.outcome, "success": out.success, "detail": out.detail, "seed": seed,
            "lift_cm": round(out.lift_cm, 3), "slip_cm": round(out.slip_cm, 3),
            "stopped_by_fsr": out.stopped_by_fsr, "held_by": list(out.held_by),
            "sim_time_s": round(out.sim_time_s, 3), "wall_time_s": round(out.wall_time_s, 3),
            "grasp_angles_rad": [round(float(a), 5) for a in out.grasp_angles_rad],
            # notebook 07's knowledge-base rates do not cover such objects (graspkit.sim.batch.eligibility),
            # but its trials of the paper's 10 objects cover those, whatever their size or rigidity
            "outside_evaluated_range": "; ".join(ineligibility_reasons(believed)) or None,
            "paper_object": str(result.match.get("id")) in study.paper10_ids(load_labels())}
