from graspkit.paths import REPO_ROOT
from graspkit.report import END, START, fmt, table, updated_readme


def test_readme_results_match_the_committed_figures():
    readme = (REPO_ROOT / "README.md").read_text()
    assert START in readme and END in readme
    assert updated_readme(readme) == readme, "run: python -m graspkit.report --write"


def test_table_has_rows_and_formats():
    assert table().count("\n") >= 10
    assert fmt(0.9303, True) == "93.0 %" and fmt(0.98765, False) == "0.988" and fmt(1.0, False) == "1.000"


def test_a_quick_run_never_reaches_the_readme(tmp_path):
    import json

    import pytest

    (tmp_path / "07_robot_trials.json").write_text(json.dumps({"quick": True, "success_paper10": 1.0}))
    with pytest.raises(ValueError, match="QUICK run"):
        table(tmp_path)


def test_internal_errors_never_reach_the_readme(tmp_path):
    import json

    import pytest

    data = {"success_paper10": 0.9, "outcomes": {"learned": {"success": 9, "internal_error": 1}}}
    (tmp_path / "07_robot_trials.json").write_text(json.dumps(data))
    with pytest.raises(ValueError, match="internal_error"):
        table(tmp_path)


def test_an_interval_beside_a_value_is_shown_with_it():
    from graspkit.report import Row, value_cell

    data = {"success_paper10": 0.9, "success_paper10_ci95": [0.78, 0.98], "nested": {"rate": 0.5}}
    assert value_cell(data, Row("07_robot_trials", "success_paper10", "", percent=True)) == "90.0 % (78.0–98.0 %)"
    assert value_cell(data, Row("07_robot_trials", "nested/rate", "", percent=True)) == "50.0 %"  # none stored
    points = {"gap": 18.1, "gap_ci95": [13.2, 23.0]}
    assert value_cell(points, Row("07_robot_trials", "gap", "")) == "18.100 (13.200–23.000)"
    assert value_cell(points, Row("07_robot_trials", "gap", "", decimals=1)) == "18.1 (13.2–23.0)"
    around_zero = {"gap": -0.3, "gap_ci95": [-2.2, 1.8]}
    assert value_cell(around_zero, Row("07_robot_trials", "gap", "", decimals=1)) == "-0.3 (-2.2 to 1.8)"
    # notebook 05 stores its intervals as scores.Interval dicts beside the value
    nb05 = {"cv_f_m": 0.52, "cv_f_m_ci": {"value": 0.52, "lo": 0.45, "hi": 0.6}}
    assert value_cell(nb05, Row("05_grasp_strategy", "cv_f_m", "", percent=True)) == "52.0 % (45.0–60.0 %)"


def test_an_interval_stored_under_the_groups_name_is_found():
    """Notebook 03 stores recall_top1/jpd's interval as recall_top1_ci95/jpd; the best baseline
    row shows the interval of the baseline it reports."""
    from graspkit.report import Row, value_cell

    nb03 = {"recall_top1": {"jpd": 0.943, "euclidean": 0.909, "cosine": 0.892, "gower": 0.95},
            "recall_top1_ci95": {"jpd": [0.926, 0.960], "euclidean": [0.886, 0.931], "cosine": [0.87, 0.91],
                                 "gower": [0.93, 0.97]}}
    assert value_cell(nb03, Row("03_knowledge_acquisition", "recall_top1/jpd", "", percent=True)) == "94.3 % (92.6–96.0 %)"
    best = Row("03_knowledge_acquisition", "recall_top1_best_baseline", "", percent=True)
    assert value_cell(nb03, best) == "90.9 % (88.6–93.1 %)"  # euclidean: Gower is not one of the paper's four
