import pytest

from graspkit.taxonomy import (
    CLASSES,
    FEIX_TO_TYPE,
    GRASP_CLASSES,
    TYPES,
    YALE_DIMENSIONS,
    by_probability,
    extended_class,
    split,
)


def test_nine_classes_split():
    assert len(CLASSES) == 9
    assert split("rp.b").type == "rp" and split("wc.abc").closes_around == ("a_cm", "b_cm", "c_cm")
    assert {g.type for g in GRASP_CLASSES.values()} == set(TYPES)
    with pytest.raises(ValueError):
        split("rp.a")


def test_all_32_feix_names_map_and_land_in_the_nine_classes():
    assert len(FEIX_TO_TYPE) == 32
    for name in FEIX_TO_TYPE:
        for dim in YALE_DIMENSIONS:
            h = extended_class(name, dim)
            assert h is None or h in CLASSES
    assert extended_class("platform", "c") is None


@pytest.mark.parametrize("grasp,dim,expected", [
    ("medium wrap", "b/c", "wh.bc"), ("large diameter", "b/c", "wh.bc"), ("power sphere", "b/c", "wc.abc"),
    ("precision disk", "a/b", "rc.ab"), ("precision disk", "b", "rp.b"), ("thumb-2 finger", "c", "rp.c"),
    ("lateral pinch", "b/c", "wt.c"), ("light tool", "b", "wp.bc"), ("tripod", "b/c", "rc.bc"),
])
def test_reading_of_cutkosky_letters(grasp, dim, expected):
    assert extended_class(grasp, dim) == expected


def test_unknown_names_are_errors():
    with pytest.raises(ValueError, match="Feix"):
        extended_class("spider grip", "b")
    with pytest.raises(ValueError, match="GraspedDimension"):
        extended_class("tripod", "x")


def test_classes_by_probability_most_probable_first_ties_in_class_order():
    p = [0.0, 0.1, 0.5, 0.1, 0.0, 0.3, 0.0, 0.0, 0.0]
    assert by_probability(p)[:4] == ["rp.b", "wh.bc", "rc.bc", "rp.c"]
    assert sorted(by_probability(p)) == sorted(CLASSES)
