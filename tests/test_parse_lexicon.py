"""graspkit.parse.lexicon: units and category synonyms."""

import pytest

from graspkit.features import VOCABULARY
from graspkit.parse import lexicon


@pytest.mark.parametrize("word, quantity, factor", [
    ("cm", "length", 1.0), ("centimetres", "length", 1.0), ("millimeters", "length", 0.1),
    ("inches", "length", 2.54), ("ft", "length", 30.48), ("m", "length", 100.0), ("km", "length", 1e5),
    ("yards", "length", 91.44), ("g", "mass", 1.0), ("grammes", "mass", 1.0), ("kilos", "mass", 1000.0),
    ("oz", "mass", 28.349523125), ("lbs", "mass", 453.59237),
])
def test_unit_factor(word, quantity, factor):
    q, f = lexicon.unit_factor(word)
    assert q == quantity and f == pytest.approx(factor)


@pytest.mark.parametrize("word", ["ml", "litre", "fl", "M", "G", "mAh", "pack", "ceramic"])
def test_not_units(word):
    assert lexicon.unit_factor(word) is None


def test_categories_are_in_the_vocabulary():
    for table, feature in ((lexicon.MATERIALS, "material"), (lexicon.TEXTURE, "texture"),
                           (lexicon.RIGIDITY, "rigidity"), (lexicon.FRAGILITY, "fragility"), (lexicon.SHAPE, "shape")):
        assert set(table.values()) <= set(VOCABULARY[feature]), feature
    assert set(lexicon.MATERIAL_BIGRAMS.values()) <= set(VOCABULARY["material"])
    for feature, value in lexicon.NEGATED.values():
        assert value in VOCABULARY[feature]


@pytest.mark.parametrize("word, material", [
    ("wooden", "wood"), ("steel", "metal"), ("aluminium", "metal"), ("aluminum", "metal"),
    ("cast-iron", "metal"), ("cardboard", "paper"), ("cotton", "fabric"), ("felt", "fabric"),
    ("ceramic", "other"), ("silicone", "rubber"), ("glass", "glass"), ("polypropylene", "plastic"),
])
def test_material_synonyms(word, material):
    assert lexicon.MATERIALS[word] == material


def test_issue_synonyms():
    assert lexicon.RIGIDITY["squeezable"] == lexicon.RIGIDITY["soft"] == "squeezable"
    assert lexicon.RIGIDITY["floppy"] == "floppy"
    assert lexicon.FRAGILITY["fragile"] == lexicon.FRAGILITY["delicate"] == "fragile"


def test_dimension_words_have_slot_preferences():
    for kind in set(lexicon.DIM_AFTER.values()) | set(lexicon.DIM_NOUN.values()):
        assert kind in lexicon.SLOT_PREFERENCE


@pytest.mark.parametrize("word, factor", [
    ("tonne", 1e6), ("tonnes", 1e6), ("metric ton", 1e6), ("metric tons", 1e6), ("stone", 6350.29318),
    ("stones", 6350.29318), ("st", 6350.29318), ("long tons", 1_016_046.9088),
    ("ton", 907_184.74), ("tons", 907_184.74),  # a bare ton: the US short ton, read with a warning
])
def test_tonnes_tons_and_stone_are_masses(word, factor):
    assert lexicon.unit_factor(word) == ("mass", pytest.approx(factor))
    assert word in lexicon.AFTER_NUMBER_UNITS  # never "a ton" (a figure of speech), "a stone" (a material)


def test_st_is_the_stone_only_in_lower_case():
    assert lexicon.unit_factor("St") is None and lexicon.unit_factor("ST") is None  # St. Ives
    assert lexicon.AMBIGUOUS_UNITS == {"ton", "tons"}
