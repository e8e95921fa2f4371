"""graspkit.parse.evaluation and data/descriptions.csv."""

import numpy as np
import pandas as pd
import pytest

from graspkit.exceptions import DataValidationError
from graspkit.kb import load_kb
from graspkit.parse.evaluation import (
    DESCRIPTION_COLUMNS,
    HELD_OUT_SPLIT,
    load_descriptions,
    material_confusion,
    ols_fit,
    parse_descriptions,
    quantulum_features,
)

PAPER_TABLE_II = ("paper-calculator", "paper-water-bottle", "paper-salt-shaker", "paper-computer-mouse",
                  "paper-mini-rubix-cube", "paper-wood-wedge", "paper-wood-disk", "paper-tennis-ball",
                  "paper-stapler", "paper-kitchen-scale")


@pytest.fixture(scope="module")
def descriptions():
    return load_descriptions(kb_ids=set(load_kb()["id"]))


def test_descriptions_file(descriptions):
    assert len(descriptions) >= 200
    assert descriptions["object_id"].nunique() >= 150
    assert set(PAPER_TABLE_II) <= set(descriptions["object_id"])
    assert descriptions["text"].is_unique
    sources = set(load_kb().set_index("id").loc[descriptions["object_id"], "source"])
    assert len(sources) == 7  # every source of the knowledge base is described
    styles = {s for cell in descriptions["style"] for s in cell.split(";")}
    assert {"metric", "imperial", "number-words", "partial", "approximate", "noisy", "named", "unnamed",
            "distractor"} <= styles
    assert (descriptions["split"] == "test").sum() >= 40


def test_bad_descriptions_name_the_cell(tmp_path):
    path = tmp_path / "d.csv"
    row = dict.fromkeys(DESCRIPTION_COLUMNS, "")
    row.update(object_id="paper-calculator", text="a calculator", stated_a_cm="-3", split="dev", style="metric")
    pd.DataFrame([row]).to_csv(path, index=False)
    with pytest.raises(DataValidationError, match=r"row 1, column 'stated_a_cm'"):
        load_descriptions(path)
    row.update(stated_a_cm="3", object_id="no-such-object")
    pd.DataFrame([row]).to_csv(path, index=False)
    with pytest.raises(DataValidationError, match="not a knowledge-base id"):
        load_descriptions(path, kb_ids={"paper-calculator"})


def test_parse_descriptions_columns(descriptions):
    out = parse_descriptions(descriptions.head(5))
    assert {"parsed_a_cm", "features_a_cm", "parsed_material", "label"} <= set(out.columns)
    assert out["features_a_cm"].notna().sum() >= out["parsed_a_cm"].notna().sum()


def test_ols_fit():
    x = np.array([1.0, 2.0, 3.0, np.nan, 5.0])
    y = np.array([2.0, 4.0, 6.0, 8.0, np.nan])
    fit = ols_fit(x, y)
    assert fit.n == 3 and fit.missing == 1 and fit.spurious == 1
    assert fit.slope == pytest.approx(2.0) and fit.r2_ols == pytest.approx(1.0) and fit.r2_identity < 1


def test_material_confusion():
    t = material_confusion(pd.Series(["wood", "", "metal"]), pd.Series(["wood", "metal", None]))
    assert t.loc["wood", "wood"] == 1 and t.loc["none", "metal"] == 1 and t.loc["metal", "none"] == 1
    assert t.to_numpy().sum() == 3


def test_quantulum_baseline():
    got = quantulum_features("A box 20 cm long and 10 cm wide, 2 kg")
    assert got["a_cm"] == pytest.approx(20) and got["b_cm"] == pytest.approx(10) and got["mass_g"] == pytest.approx(2000)


@pytest.mark.parametrize("split", ["holdout1", "holdout2", HELD_OUT_SPLIT])
def test_holdout_splits_are_grouped_by_object(descriptions, split):
    # each held-out batch describes objects that no other description mentions
    holdout = descriptions[descriptions["split"] == split]
    assert len(holdout) >= 40 and holdout["object_id"].is_unique
    assert not set(holdout["object_id"]) & set(descriptions.loc[descriptions["split"] != split, "object_id"])


def test_unknown_split_names_the_cell(tmp_path):
    path = tmp_path / "d.csv"
    row = dict.fromkeys(DESCRIPTION_COLUMNS, "")
    row.update(object_id="paper-calculator", text="a calculator", split="train", style="metric")
    pd.DataFrame([row]).to_csv(path, index=False)
    with pytest.raises(DataValidationError, match=r"column 'split'.*dev, test, holdout1, holdout2, holdout3"):
        load_descriptions(path)


@pytest.mark.parametrize("a, b, c, column", [
    ("10", "2", "5", "stated_c_cm"), ("2", "10", "", "stated_b_cm"), ("3", "", "5", "stated_c_cm"),
    ("", "2", "5", "stated_c_cm"),
])
def test_dimensions_out_of_order_name_the_smaller_first_column_that_breaks_it(tmp_path, a, b, c, column):
    # as graspkit.kb.validate_kb: the column whose value is larger than the one before it
    path = tmp_path / "d.csv"
    row = dict.fromkeys(DESCRIPTION_COLUMNS, "")
    row.update(object_id="paper-calculator", text="a calculator", split="dev", style="metric",
               stated_a_cm=a, stated_b_cm=b, stated_c_cm=c)
    pd.DataFrame([row]).to_csv(path, index=False)
    with pytest.raises(DataValidationError, match=rf"row 1, column '{column}'.*a >= b >= c"):
        load_descriptions(path)
