"""Many trials at once, in parallel over cores with joblib, and sweeps over the knowledge base.

``backend`` is handed to `joblib.Parallel` unchanged, so the same call runs on a Dask or Ray
cluster (``backend="dask"`` after creating a ``dask.distributed.Client``; ``backend="ray"``
after ``ray.util.joblib.register_ray()``). Every trial builds its own pybullet client, so
workers share nothing; the outcomes come back in the order of the specs and, trials being
deterministic, equal a serial run's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import pandas as pd

from .records import TrialOutcome, TrialParams, TrialSpec
from .scene import PhysicsParams
from .trial import run_trial

#: Objects the hand can be asked to hold (this project's choice, see `eligibility`).
MAX_WIDTH_CM = 9.0  # b: the widest closure among the AR10 presets' size ranges (wc.abc, to 88 mm), rounded up
MIN_THICKNESS_CM = 0.2  # c: thinner than this lies flat on the table, out of the fingers' reach
MAX_LENGTH_CM = 40.0  # a: longer objects do not fit between the hand and the table
MAX_MASS_G = 1000.0  # the Yale records cap masses here; the AR10 has no published payload


def run_trials(specs: Iterable[TrialSpec], *, n_jobs: int = 1, backend: Any = None, physics: PhysicsParams | None = None,
               batch_size: int | str = "auto", verbose: int = 0) -> list[TrialOutcome]:
    """Run trials, serially (``n_jobs=1`` and no backend) or with joblib; outcomes in spec order.

    A failing trial is a recorded outcome, never an exception (see `run_trial`).
    """
    specs = list(specs)
    if n_jobs == 1 and backend is None:
        return [run_trial(s, physics) for s in specs]
    from joblib import Parallel, delayed

    jobs = Parallel(n_jobs=n_jobs, backend=backend, batch_size=batch_size, verbose=verbose)
    return list(jobs(delayed(run_trial)(s, physics) for s in specs))


def outcomes_frame(outcomes: Sequence[TrialOutcome]) -> pd.DataFrame:
    """One row per trial (`TrialOutcome.summary`)."""
    return pd.DataFrame([o.summary() for o in outcomes])


def eligibility(row: Mapping[str, Any]) -> str:
    """Why an object cannot be a trial of the KB sweep, or "" when it can: it must be rigid (the
    simulation has no soft bodies), at most `MAX_WIDTH_CM` wide (b), at least
    `MIN_THICKNESS_CM` thick (c), at most `MAX_LENGTH_CM` long (a) and `MAX_MASS_G` heavy.
    The first reason of `ineligibility_reasons`."""
    reasons = ineligibility_reasons(row)
    return reasons[0] if reasons else ""


def ineligibility_reasons(row: Mapping[str, Any]) -> list[str]:
    """Every reason `eligibility` could give, in its order (empty: the object is eligible)."""
    reasons = [] if row.get("rigidity") == "rigid" else [f"not rigid ({row.get('rigidity')})"]
    missing = [k for k in ("a_cm", "b_cm", "c_cm", "mass_g") if not _is_number(row.get(k))]
    if missing:  # every comparison below is False for NaN, which would pass the row
        return [*reasons, f"{', '.join(missing)} not known"]
    if float(row["b_cm"]) > MAX_WIDTH_CM:
        reasons.append(f"b = {float(row['b_cm']):g} cm is wider than {MAX_WIDTH_CM:g} cm")
    if float(row["c_cm"]) < MIN_THICKNESS_CM:
        reasons.append(f"c = {float(row['c_cm']):g} cm is thinner than {MIN_THICKNESS_CM:g} cm")
    if float(row["a_cm"]) > MAX_LENGTH_CM:
        reasons.append(f"a = {float(row['a_cm']):g} cm is longer than {MAX_LENGTH_CM:g} cm")
    if float(row["mass_g"]) > MAX_MASS_G:
        reasons.append(f"{float(row['mass_g']):g} g is heavier than {MAX_MASS_G:g} g")
    return reasons


def _is_number(value: Any) -> bool:
    try:
        return not isinstance(value, bool) and math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def eligible_objects(kb: pd.DataFrame) -> pd.DataFrame:
    """The KB rows that fit the hand (`eligibility`)."""
    keep = [eligibility(row) == "" for row in kb.to_dict(orient="records")]
    return kb[keep].reset_index(drop=True)


@dataclass(frozen=True)
class Sweep:
    """Outcomes of a sweep and their table (one row per trial, with the object's features)."""

    outcomes: tuple[TrialOutcome, ...]
    table: pd.DataFrame

    def success_rate(self, by: str | None = None) -> float | pd.Series:
        """Share of successful trials, overall or grouped by a column (e.g. ``grasp_class``)."""
        if by is None:
            return float(self.table["success"].mean()) if len(self.table) else float("nan")
        return self.table.groupby(by)["success"].mean()


def sweep_specs(kb: pd.DataFrame, choose: Callable[[Mapping[str, Any]], str | None] | Mapping[str, str], *,
                seeds: Sequence[int] = (0,), hand: str = "ar10", params: TrialParams | None = None,
                plan_dims: Mapping[str, tuple[float, float, float]] | None = None,
                keep_trace: bool = False) -> list[TrialSpec]:
    """Trial specs for every KB row and seed: ``choose`` gives the row's grasp class (a function
    of the row, or a mapping id -> class; None or absent skips the row); ``plan_dims`` optionally
    gives, per id, the dimensions the planner believes."""
    specs = []
    for row in kb.to_dict(orient="records"):
        grasp = choose.get(row["id"]) if isinstance(choose, Mapping) else choose(row)
        if grasp is None:
            continue
        extra: dict[str, Any] = {"hand": hand, "keep_trace": keep_trace}
        if params is not None:
            extra["params"] = params
        if plan_dims is not None and row["id"] in plan_dims:
            extra["plan_dims_cm"] = tuple(float(v) for v in plan_dims[row["id"]])
        specs += [TrialSpec.from_features(row["id"], row, grasp, seed=int(seed), **extra) for seed in seeds]
    return specs


def sweep_kb(kb: pd.DataFrame, choose: Callable[[Mapping[str, Any]], str | None] | Mapping[str, str], *,
             seeds: Sequence[int] = (0,), n_jobs: int = 1, backend: Any = None, eligible_only: bool = True,
             physics: PhysicsParams | None = None, **spec_options: Any) -> Sweep:
    """Run one trial per (object, seed) over a knowledge base (by default only the rows that fit
    the hand), the grasp class of each object given by ``choose``."""
    rows = eligible_objects(kb) if eligible_only else kb.reset_index(drop=True)
    specs = sweep_specs(rows, choose, seeds=seeds, **spec_options)
    outcomes = run_trials(specs, n_jobs=n_jobs, backend=backend, physics=physics)
    table = outcomes_frame(outcomes)
    if len(table):
        feats = rows.set_index("id")[["name", "a_cm", "b_cm", "c_cm", "mass_g", "shape", "material", "texture"]]
        table = table.join(feats, on="object_id")
    return Sweep(tuple(outcomes), table)
