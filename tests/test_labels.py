
import numpy as np
import pandas as pd
import pytest

from graspkit.exceptions import DataValidationError
from graspkit.kb import load_kb
from graspkit.labels import LABEL_COLUMNS, counts, distributions, load_labels
from graspkit.taxonomy import CLASSES


def write(tmp_path, rows):
    path = tmp_path / "labels.csv"
    pd.DataFrame(rows, columns=list(LABEL_COLUMNS)).to_csv(path, index=False)
    return path


def row(oid="paper-calculator", c=(0, 0, 5, 2, 0, 0, 0, 0, 2), n=9):
    return [oid, *c, n, "test"]


@pytest.fixture(scope="module")
def kb():
    return load_kb()


def test_good_labels(tmp_path, kb):
    labels = load_labels(write(tmp_path, [row()]), kb)
    assert counts(labels).tolist() == [[0, 0, 5, 2, 0, 0, 0, 0, 2]]
    np.testing.assert_allclose(distributions(labels).sum(axis=1), 1)


@pytest.mark.parametrize("rows,r,column,message", [
    ([row(oid="no-such-object")], 1, "object_id", "unknown object id"),
    ([row(n=8)], 1, "n", "sum to 9"),
    ([row(c=(0, 0, -5, 2, 0, 0, 0, 0, 2))], 1, "rp.b", "positive"),
    ([row(c=(0, 0, 4.5, 2, 0, 0, 0, 0, 2.5))], 1, "rp.b", "whole number"),
    ([row(), row()], 2, "object_id", "duplicate"),
])
def test_label_validation(tmp_path, kb, rows, r, column, message):
    with pytest.raises(DataValidationError, match=message) as info:
        load_labels(write(tmp_path, rows), kb)
    assert (info.value.row, info.value.column) == (r, column)


def test_missing_label_column(tmp_path, kb):
    path = tmp_path / "l.csv"
    pd.DataFrame([row()], columns=list(LABEL_COLUMNS)).drop(columns=["wt.c"]).to_csv(path, index=False)
    with pytest.raises(DataValidationError, match="missing column") as info:
        load_labels(path, kb)
    assert info.value.column == "wt.c"


def test_huge_counts_are_refused_not_overflowed(tmp_path, kb):
    huge = row(oid="paper-water-bottle", c=("1e20", 0, 5, 2, 0, 0, 0, 0, 2), n=str(10**20 + 9))
    path = write(tmp_path, [row(), huge])
    with pytest.raises(DataValidationError, match="'1e20' is too large") as info:
        load_labels(path, kb)
    assert (info.value.row, info.value.column) == (2, "rc.ab")


@pytest.mark.parametrize("content", ["", "\n\n", None])
def test_empty_labels_file_or_directory_is_a_clear_error(tmp_path, kb, content):
    path = tmp_path / "labels.csv"
    if content is None:
        path.mkdir()
    else:
        path.write_text(content)
    with pytest.raises(DataValidationError, match="empty file|is a directory"):
        load_labels(path, kb)


def test_real_labels():
    labels = load_labels()
    assert len(labels) >= 250
    yale = labels[labels["source"].str.startswith("Yale")]
    assert (yale[list(CLASSES)].sum(axis=1) == yale["n"]).all()
    table3 = labels[labels["source"] == "paper Table III"].set_index("object_id")
    assert len(table3) == 10 and (table3["n"] == 9).all()
    assert table3.loc["paper-water-bottle", list(CLASSES)].idxmax() == "wh.bc"
