import math

import numpy as np
import pandas as pd
import pytest

from graspkit.exceptions import FeatureError
from graspkit.features import (
    CATEGORICAL,
    ENCODED_COLUMNS,
    FEATURE_SLICES,
    FEATURES,
    N_ENCODED,
    VOCABULARY,
    ObjectFeatures,
    encode,
    encode_frame,
    encode_many,
    sort_dimensions,
    twin_groups,
)


def test_paper_order_and_vocabularies():
    assert FEATURES == ("a_cm", "b_cm", "c_cm", "mass_g", "shape", "material", "rigidity", "texture", "fragility")
    assert VOCABULARY["shape"] == ("thin", "compact", "prism", "long", "radial")
    assert len(VOCABULARY["material"]) == 8 and VOCABULARY["material"][-1] == "other"
    assert N_ENCODED == 4 + 5 + 8 + 3 + 3 + 3 == len(ENCODED_COLUMNS)


def test_dimension_order_enforced():
    with pytest.raises(FeatureError, match="a >= b >= c"):
        ObjectFeatures(a_cm=2, b_cm=3)
    ObjectFeatures(a_cm=3, c_cm=1)  # a gap is fine
    with pytest.raises(FeatureError, match="a >= b >= c"):
        ObjectFeatures(a_cm=5, c_cm=7)  # ... but not an out-of-order pair across it


@pytest.mark.parametrize("bad", [-1, 0, math.inf, "abc"])
def test_bad_numbers_rejected(bad):
    with pytest.raises(FeatureError):
        ObjectFeatures(mass_g=bad)


def test_unknown_category_rejected_and_case_folded():
    with pytest.raises(FeatureError, match="material"):
        ObjectFeatures(material="ceramic")
    assert ObjectFeatures(material=" Metal ").material == "metal"


def test_missing_is_none_and_nan_is_missing():
    f = ObjectFeatures(a_cm=float("nan"), material="")
    assert f.a_cm is None and f.material is None
    assert f.missing() == FEATURES and not f.is_complete()


def test_sort_dimensions():
    assert sort_dimensions([1, 5, 3]) == (5, 3, 1)
    assert sort_dimensions([2, None]) == (2, None, None)
    f = ObjectFeatures.from_unsorted([1.5, 15.4, 7.9], material="plastic")
    assert (f.a_cm, f.b_cm, f.c_cm) == (15.4, 7.9, 1.5)


def test_encode_one_hot_and_missing_nan():
    v = encode(ObjectFeatures(a_cm=10, b_cm=5, shape="long"))
    assert v[FEATURE_SLICES["a_cm"]][0] == 10 and np.isnan(v[FEATURE_SLICES["c_cm"]]).all()
    assert v[FEATURE_SLICES["shape"]].tolist() == [0, 0, 0, 1, 0]
    assert np.isnan(v[FEATURE_SLICES["material"]]).all()


def test_encode_frame_matches_encode():
    rows = [dict(a_cm=3, b_cm=2, c_cm=1, mass_g=5, shape="thin", material="wood", rigidity="rigid",
                 texture="rough", fragility="sturdy"),
            dict(a_cm=4, b_cm=None, c_cm=None, mass_g=None, shape=None, material="glass", rigidity=None,
                 texture=None, fragility="fragile")]
    frame = pd.DataFrame(rows)
    np.testing.assert_array_equal(encode_frame(frame), encode_many(rows))
    for feat in CATEGORICAL:
        block = encode_frame(frame.iloc[:1])[0, FEATURE_SLICES[feat]]
        assert block.sum() == 1


def test_twin_groups_join_identical_features_only():
    rows = [ObjectFeatures(10, 5, 2, 50, "prism", "wood"), ObjectFeatures(10, 5, 2, 50, "prism", "wood"),
            ObjectFeatures(10, 5, 2, 51, "prism", "wood"), ObjectFeatures(10, 5, 2, 50, "prism"),
            ObjectFeatures(10, 5, 2, 50, "prism")]
    groups = twin_groups(["a", "b", "c", "d", "e"], encode_many(rows))
    assert list(groups) == ["a", "a", "c", "d", "d"]  # missing material equals missing, not wood
    with pytest.raises(FeatureError, match="2 ids for 5"):
        twin_groups(["a", "b"], encode_many(rows))
