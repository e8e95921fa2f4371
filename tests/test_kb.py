"""Knowledge-base loader: validation errors name file, row and column; the real KB meets the
foundation issue's coverage targets."""

from pathlib import Path

import pandas as pd
import pytest

from graspkit.exceptions import DataValidationError
from graspkit.features import FEATURES
from graspkit.kb import KB_COLUMNS, annotated_share, load_kb, slugify, split_list

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"

GOOD = {
    "id": ["cup", "pen"], "name": ["cup", "pen"], "aliases": ["mug", ""],
    "a_cm": ["10", "14"], "b_cm": ["8", "1"], "c_cm": ["8", "1"], "mass_g": ["300", "10"],
    "shape": ["prism", "long"], "material": ["other", "plastic"], "texture": ["smooth", "smooth"],
    "rigidity": ["rigid", "rigid"], "fragility": ["fragile", "sturdy"],
    "source": ["test", "test"], "source_ref": ["cup", "pen"], "annotated": ["material", ""],
}


def write(tmp_path, **changes):
    frame = pd.DataFrame(GOOD)
    for key, value in changes.items():
        col, row = key.rsplit("__", 1) if "__" in key else (key, None)
        if row is None:
            frame = frame.drop(columns=[col])
        else:
            frame.loc[int(row), col] = value
    path = tmp_path / "kb.csv"
    frame.to_csv(path, index=False)
    return path


def test_good_file_loads(tmp_path):
    kb = load_kb(write(tmp_path))
    assert list(kb.columns) == list(KB_COLUMNS) and kb["a_cm"].dtype == float


@pytest.mark.parametrize("change,row,column,message", [
    ({"mass_g": None}, None, "mass_g", "missing column"),
    ({"material__1": "unobtainium"}, 2, "material", "material must be one of"),
    ({"a_cm__0": "-3"}, 1, "a_cm", "positive"),
    ({"b_cm__1": "nan"}, 2, "b_cm", "finite"),
    ({"b_cm__1": "abc"}, 2, "b_cm", "not a number"),
    ({"a_cm__1": "0.5"}, 2, "b_cm", "a >= b >= c"),
    ({"id__1": "cup"}, 2, "id", "duplicate id"),
    ({"shape__0": ""}, 1, "shape", "empty"),
    ({"annotated__0": "colour"}, 1, "annotated", "not a feature"),
])
def test_validation_names_file_row_column(tmp_path, change, row, column, message):
    path = write(tmp_path, **change)
    with pytest.raises(DataValidationError, match=message) as info:
        load_kb(path)
    err = info.value
    assert (err.path, err.row, err.column) == (str(path), row, column)
    assert str(path) in str(err)


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(DataValidationError, match="file not found"):
        load_kb(tmp_path / "nope.csv")


@pytest.mark.parametrize("content, message", [("", "empty file"), ("\n\n\n", "empty file"),
                                              (None, "is a directory")])
def test_empty_file_and_directory_are_clear_errors(tmp_path, content, message):
    path = tmp_path / "kb.csv"
    if content is None:
        path.mkdir()
    else:
        path.write_text(content)
    with pytest.raises(DataValidationError, match=message) as info:
        load_kb(path)
    assert str(path) in str(info.value)


def test_helpers():
    assert slugify("YCB 006 French's Mustard bottle") == "ycb-006-french-s-mustard-bottle"
    assert split_list(" a; ;b ") == ("a", "b") and split_list(float("nan")) == ()


def test_real_kb_coverage():
    kb = load_kb()
    assert len(kb) >= 450
    assert kb[list(FEATURES)].notna().all().all()
    by_source = kb.groupby("source")["source_ref"].apply(set)
    paper = by_source["paper Table II"] | by_source["paper Table III"]
    assert {"calculator", "mini rubix cube", "wood cylinder", "cardboard box", "wood piece", "plastic cap"} <= paper
    assert len(paper) == 14
    share = annotated_share(kb)
    assert share["material"] > 0.5 and share["rigidity"] < 0.5


@pytest.mark.skipif(not REFERENCE.exists(), reason="reference folder not beside the repository")
def test_every_reference_object_is_present():
    kb = load_kb()
    yale = pd.read_csv(REFERENCE / "yale_task_object_grasps.csv")["Object"].unique()
    facts = pd.read_csv(REFERENCE / "object_facts.csv")["name"]
    refs = set(kb["source_ref"])
    assert set(yale) <= refs and set(facts) <= refs
