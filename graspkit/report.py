"""The README's results table, generated from the notebooks' ``figures/<notebook>.json``.

    python -m graspkit.report            # print the table
    python -m graspkit.report --write    # replace it in README.md (between the markers)

`tests/test_report.py` fails when README.md and the committed figures disagree, so every
number in the README is one a notebook computed. A value whose JSON has a sibling
``<key>_ci95`` ([low, high]) is shown with that 95 % interval in parentheses.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .paths import FIGURES_DIR, REPO_ROOT

START, END = "<!-- results:start -->", "<!-- results:end -->"


@dataclass(frozen=True)
class Row:
    """One README line: ``key`` is a ``/``-separated path into ``figures/<notebook>.json``."""

    notebook: str
    key: str
    what: str
    paper: str = "–"
    target: str = "–"
    percent: bool = False
    decimals: int | None = None  # fixed decimals instead of `fmt`'s default (e.g. points: 1)


ROWS: tuple[Row, ...] = (
    Row("02_parse_evaluation", "r2_dims_stated", "parser: dimensions R² vs stated values (development splits)", "–", "≥ 0.99"),
    Row("02_parse_evaluation", "r2_mass_stated", "parser: mass R² vs stated values (development splits)", "–", "≥ 0.99"),
    Row("02_parse_evaluation", "material_accuracy_stated", "parser: material accuracy (development splits)", "–", "≥ 95 %", True),
    Row("02_parse_evaluation", "r2_dims_stated_holdout", "parser: dimensions R² vs stated, blind holdout split", "–", "≥ 0.99"),
    Row("02_parse_evaluation", "r2_mass_stated_holdout", "parser: mass R² vs stated, blind holdout split", "–", "≥ 0.99"),
    Row("02_parse_evaluation", "material_accuracy_stated_holdout", "parser: material accuracy, blind holdout split",
        "–", "≥ 95 %", True),
    Row("02_parse_evaluation", "r2_dims_kb", "parser: dimensions R² vs KB values", "0.98"),
    Row("02_parse_evaluation", "r2_mass_kb", "parser: mass R² vs KB values", "0.87"),
    Row("02_parse_evaluation", "quantulum3_r2_dims_stated", "quantulum3 (peer): dimensions R² vs stated"),
    Row("03_knowledge_acquisition", "recall_top1/jpd", "recall top-1, JPD, parsed descriptions", "92 %", "≥ 95 %", True),
    Row("03_knowledge_acquisition", "recall_top1_best_baseline",
        "recall top-1, best baseline (Euclidean, Minkowski, cosine, K-D tree)", "< JPD", "≤ JPD", True),
    Row("03_knowledge_acquisition", "recall_top1/gower", "recall top-1, Gower (not in the paper)", "–", "≤ JPD", True),
    Row("03_knowledge_acquisition", "robustness/noise/jpd/0.1",
        "recall top-1, JPD, KB values with 10 % relative noise on the numbers", "92 %", "–", True),
    Row("03_knowledge_acquisition", "recall_top1_hybrid", "recall top-1, JPD + noun phrase (beyond the paper)", "–", "–", True),
    Row("04_feature_ranking", "spearman_vs_paper_bootstrap_median", "RFE ranking: Spearman vs the paper's ranking"),
    Row("04_feature_ranking", "spearman_vs_paper_impurity", "the same, one fit on all objects (impurity importance)"),
    Row("04_feature_ranking", "spearman_vs_paper_permutation",
        "the same, one fit, permutation importance (less biased towards continuous features)"),
    Row("05_grasp_strategy", "cv_f_l", "grasp network F_l, held-out objects with ≥ 9 records", "100 %*", "≥ 95 %", True),
    Row("05_grasp_strategy", "cv_f_m", "grasp network F_m, same protocol", "~80 %*", "≥ 65 %", True),
    Row("05_grasp_strategy", "baselines/random forest/cv_f_m", "Random Forest F_m, same protocol", "–", "< network", True),
    Row("05_grasp_strategy", "ceiling/split_half_f_m/value", "label-noise ceiling of F_m (split-half)", "–", "–", True),
    Row("05_grasp_strategy", "paper10_f_l", "grasp network F_l, the paper's 10 objects held out", "100 %", "100 %", True),
    Row("05_grasp_strategy", "paper10_f_m", "grasp network F_m, the paper's 10 objects held out", "~80 %", "–", True),
    Row("05_grasp_strategy", "paper10_strict_f_l",
        "the same F_l, Yale objects of the same kind (all bottles, balls...) held out too", "–", "–", True),
    Row("05_grasp_strategy", "paper10_strict_f_m", "the same F_m, strict", "–", "–", True),
    Row("06_hand_kinematics", "vf_fit_r2_min", "d_vf = w1 d_o + w0: lowest R² over the nine classes", "–", "≥ 0.95"),
    Row("06_hand_kinematics", "ik_residual_reachable_mm/max",
        "IK fingertip residual on FK-generated (reachable) targets, mm: a self-consistency check", "–", "≤ 2"),
    Row("07_robot_trials", "success_paper10", "simulated grasp success, the paper's 10 objects (argmax class)", "89 % (real robot)", "≥ 90 %", True),
    Row("07_robot_trials", "by_network_split_mean/success_paper10",
        "the same, mean over three assignments of the labelled objects to the network's folds", "–", "≥ 90 %", True),
    Row("07_robot_trials", "success_paper10_deployable",
        "the same, most probable class the hand can size (`graspkit plan`'s rule, on the out-of-fold network)", "–",
        "≥ 90 %", True),
    Row("07_robot_trials", "success_paper10_planned",
        "the same, most probable class the planner predicts to hold (`graspkit plan --simulate`'s rule, same network)",
        "–", "≥ 90 %", True),
    Row("07_robot_trials", "success_paper10_selected",
        "the same, class a success model learned from simulated trials picks (held out)", "–", "≥ 90 %", True),
    Row("07_robot_trials", "success_kb", "simulated grasp success, eligible KB objects", "–", "≥ 85 %", True),
    Row("07_robot_trials", "success_kb_deployable", "the same, most probable class the hand can size", "–", "≥ 85 %", True),
    Row("07_robot_trials", "success_kb_planned", "the same, most probable class the planner predicts to hold", "–",
        "≥ 85 %", True),
    Row("07_robot_trials", "success_kb_selected",
        "the same, class the learned success model picks (held out by object)", "–", "≥ 85 %", True),
    Row("07_robot_trials", "success_kb_selected_by_seed/1",
        "the same, seed 1 only (placement-error draws no training trial used)", "–", "≥ 85 %", True),
    Row("07_robot_trials", "kb_oracle_class_success",
        "ceiling of class choice: eligible objects some class holds (all nine tried, seed 0)", "–", "–", True),
    Row("07_robot_trials", "success_from_description",
        "simulated success planned from the descriptions (parse, recall, size; argmax class)", "–", "–", True),
    Row("07_robot_trials", "success_from_true_features", "the same objects and seeds planned from their true features",
        "–", "–", True),
    Row("07_robot_trials", "description_minus_truth_points",
        "planned from the descriptions − from the true features, points, paired by description", decimals=1),
    Row("07_robot_trials", "success_fixed_grasp", "baseline: one fixed power grasp for all", "–", "≤ learned − 15 pts", True),
    Row("07_robot_trials", "learned_minus_fixed_points", "learned grasp (argmax) − fixed grasp, points, paired by object",
        "–", "≥ 15", decimals=1),
    Row("07_robot_trials", "by_network_split_mean/learned_minus_fixed_points",
        "the same, mean over three assignments of the labelled objects to the network's folds", "–", "≥ 15",
        decimals=1),
    Row("07_robot_trials", "selected_minus_planned_points",
        "learned success model − planner-checked rule, points, paired by object", decimals=1),
    Row("07_robot_trials", "success_random_feasible", "baseline: a random human-feasible grasp", "–", "–", True),
)


def _best_baseline(data: dict[str, Any]) -> str:
    """The best of the paper's four baselines in notebook 03 (Gower has its own row)."""
    scores = {k: v for k, v in data["recall_top1"].items() if k not in ("jpd", "gower")}
    return max(scores, key=scores.__getitem__)


def lookup(data: dict[str, Any], key: str) -> Any:
    if key == "vf_fit_r2_min":
        return min(data["vf_fit_r2"].values())
    if key == "recall_top1_best_baseline":
        return data["recall_top1"][_best_baseline(data)]
    value: Any = data
    for part in key.split("/"):
        value = value[part]
    return value


def interval(data: dict[str, Any], key: str) -> tuple[float, float] | None:
    """The 95 % interval stored beside ``key``, if the notebook wrote one: ``<key>_ci95`` as
    [lo, hi]; for a nested ``<group>/<name>``, ``<group>_ci95/<name>`` (notebook 03's
    ``recall_top1_ci95/jpd``); or ``<key>_ci`` as a `graspkit.scores.Interval` dict (notebook 05)."""
    if key == "recall_top1_best_baseline":
        key = f"recall_top1/{_best_baseline(data)}"
    group, _, name = key.rpartition("/")
    candidates = [f"{key}_ci95"] + ([f"{group}_ci95/{name}"] if group else [])
    for candidate in candidates:
        try:
            lo, hi = lookup(data, candidate)
            return float(lo), float(hi)
        except (KeyError, TypeError, ValueError):
            continue
    try:
        stored = lookup(data, f"{key}_ci")
        return float(stored["lo"]), float(stored["hi"])
    except (KeyError, TypeError, ValueError, IndexError):
        return None


def fmt(value: Any, percent: bool, decimals: int | None = None) -> str:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return str(value)
    if percent:
        return f"{100 * value:.{1 if decimals is None else decimals}f} %"
    if decimals is not None:
        return f"{value:.{decimals}f}"
    if value == 0 or 0.01 <= abs(value) < 100:
        return f"{value:.3f}"
    return f"{value:.3g}" if abs(value) >= 1e-3 else f"{value:.1e}"


def value_cell(data: dict[str, Any], row: Row) -> str:
    """The "ours" cell: the value, and its 95 % interval when the notebook stored one."""
    out = fmt(lookup(data, row.key), row.percent, row.decimals)
    ci = interval(data, row.key)
    if ci is not None:
        lo, hi = (fmt(v, row.percent, row.decimals) for v in ci)
        dash = " to " if min(ci) < 0 else "–"  # "-2.2–1.8" would read as a range from a range
        out += f" ({lo.removesuffix(' %')}{dash}{hi})"
    return out


def table(figures: Path = FIGURES_DIR) -> str:
    lines = ["| measure | paper | ours | target | notebook |", "|---|---|---|---|---|"]
    for row in ROWS:
        path = figures / f"{row.notebook}.json"
        data = json.loads(path.read_text()) if path.exists() else None
        if data is not None and data.get("quick"):  # the README reports full runs only
            raise ValueError(f"{path} is from a QUICK run: run `python -m graspkit.runner --full {row.notebook}`")
        broken = {arm: n for arm, counts in (data or {}).get("outcomes", {}).items()
                  if (n := counts.get("internal_error", 0))}
        if broken:  # a bug recorded as failures would lower the rates silently
            raise ValueError(f"{path}: trials ended in internal_error ({broken}); fix the bug before reporting")
        ours = value_cell(data, row) if data is not None else "not run"
        lines.append(f"| {row.what} | {row.paper} | {ours} | {row.target} | `{row.notebook}` |")
    return "\n".join(lines)


def updated_readme(readme: str, figures: Path = FIGURES_DIR) -> str:
    head, rest = readme.split(START, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{START}\n{table(figures)}\n{END}{tail}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="rewrite the table in README.md")
    args = ap.parse_args(argv)
    readme = REPO_ROOT / "README.md"
    if args.write:
        readme.write_text(updated_readme(readme.read_text()))
    else:
        print(table())
    return 0


if __name__ == "__main__":
    sys.exit(main())
