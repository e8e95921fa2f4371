"""graspkit.parse.quantities: number phrases, units, ranges and dimension words as tags."""

import pytest

from graspkit.parse.quantities import annotate
from graspkit.parse.tagging import tag_sentence, tokenize


def tagged(text):
    sent = tokenize(text)[0]
    tag_sentence(sent)
    return [(t.text, t.tag, t.value) for t in annotate(sent) if t.tag != "DROP"]


def test_paper_example_numbers_and_units():
    out = tagged("about fifteen and half centimeters long")
    assert ("fifteen and half", "CD", 15.5) in out
    assert [tag for _, tag, _ in out][-2:] == ["NNU", "JJD"]


@pytest.mark.parametrize("text, value", [
    ("an inch and a half", 1.5), ("a pound and a quarter", 1.25), ("an inch and three quarters", 1.75),
    ("half a kilo", 0.5), ("a foot", 1.0),
])
def test_articles_and_fraction_tails(text, value):
    out = tagged(text)
    assert out[0][1] == "CD" and out[0][2] == pytest.approx(value)
    assert out[1][1] in ("NNU", "NNM")


@pytest.mark.parametrize("text, value", [
    ("10-12 cm", 11.0), ("10 to 12 cm", 11.0), ("between 10 and 12 cm", 11.0), ("15 cm to 20 cm", 17.5),
    ("1-1/2 in", 1.5), ("23 or 24 cm", 23.5),
])
def test_ranges(text, value):
    cds = [v for _, tag, v in tagged(text) if tag == "CD"]
    assert cds == [pytest.approx(value)]


def test_conversion_with_or_keeps_the_first_value():
    cds = [v for _, tag, v in tagged("15 cm or 6 inches") if tag == "CD"]
    assert cds == [15.0]


@pytest.mark.parametrize("text, tag", [
    ("500 ml", "NNV"), ("16 fl oz", "NNV"), ("100 square cm", "NNV"), ("2 kg", "NNM"), ("6 in", "NNU"),
    ("400 G", "NNM"),
])
def test_unit_tags(text, tag):
    assert tagged(text)[1][1] == tag or tagged(text)[2][1] == tag


@pytest.mark.parametrize("text", ["made in China", "2 in the box", "7 in diameter", "3M tape", "5G phone"])
def test_words_that_are_not_units(text):
    assert not any(tag in ("NNU", "NNM") for _, tag, _ in tagged(text))


def test_separators_and_dimension_words():
    out = tagged("15 x 8 by 2 cm, diameter 7 cm, 3 cm long")
    tags = [tag for _, tag, _ in out]
    assert tags.count("XBY") == 2 and "NND" in tags and "JJD" in tags
    # "long" that follows no measure is an ordinary adjective
    assert ("long", "JJ", None) in tagged("a long handle") or ("long", "RB", None) in tagged("a long handle")


# -- review fixes, second round --------------------------------------------------------------

def test_a_folded_fraction_tail_keeps_the_dimension_word():
    out = [(tag, v) for _, tag, v in tagged("an inch and a half thick")]
    assert out == [("CD", 1.5), ("NNU", None), ("JJD", None)]


@pytest.mark.parametrize("text, value", [("12-10 cm", 11.0), ("12 to 10 cm", 11.0), ("between 12 and 10 cm", 11.0)])
def test_descending_ranges(text, value):
    cds = [v for _, tag, v in tagged(text) if tag == "CD"]
    assert cds == [pytest.approx(value)]


@pytest.mark.parametrize("text, cds", [("300 - 25 cm", [300.0, 25.0]), ("10 or 8 cm", [10.0, 8.0]),
                                       ("2 250 g", [2.0, 250.0]), ("2 x 100 g", [2.0, 100.0])])
def test_numbers_far_apart_or_alternatives_stay_two(text, cds):
    assert [v for _, tag, v in tagged(text) if tag == "CD"] == cds


@pytest.mark.parametrize("text", ["a foot pump", "a gram scale", "a pound cake", "foot pumps"])
def test_a_unit_word_before_its_noun_is_no_unit(text):
    assert [tag for _, tag, _ in tagged(text) if tag in ("CD", "NNU", "NNM")] == []


@pytest.mark.parametrize("text", ["a foot long", "a pound of flour", "an inch diameter", "a foot x 6 inches",
                                  "a kilo", "100 square cm box", "15 cm box", "a kilo bag", "a meter stick"])
def test_a_unit_word_before_a_measure_word_stays_a_unit(text):
    assert any(tag in ("NNU", "NNM", "NNV") for _, tag, _ in tagged(text))


@pytest.mark.parametrize("text, value", [
    ("a quarter-inch", 0.25), ("a third-metre", 1 / 3), ("about a quarter-inch", 0.25),
    ("and a quarter-inch", 0.25), ("one and a quarter-inch", 1.25),
])
def test_words_before_a_hyphenated_fraction_unit_that_count_nothing_are_the_number(text, value):
    """Only a count right before "quarter-inch" counts things ("three quarter-inch bolts")."""
    assert [v for _, tag, v in tagged(text) if tag == "CD"] == [pytest.approx(value)]


@pytest.mark.parametrize("text, value", [
    ("5 ft 3 in", 5.25), ("5 feet and 3 inches", 5.25), ("1 lb, 4 oz", 1.25), ("1 lb and 4 oz", 1.25),
    ("2lbs3oz", 2.1875), ("5'2\"", 5 + 2 / 12), ("5′3″", 5.25), ("5’3”", 5.25), ("5ft3in", 5.25),
    ("1 m 20 cm", 1.2), ("5'2", 5 + 2 / 12), ("5'11", 5 + 11 / 12),  # the inch mark left out
])
def test_a_compound_measure_is_one_number_in_its_first_unit(text, value):
    out = tagged(text)
    assert len(out) == 2 and out[0][1] == "CD" and out[0][2] == pytest.approx(value)
    assert out[1][1] in ("NNU", "NNM")


@pytest.mark.parametrize("text, cds", [
    ("10 cm and 5 cm", 2), ("15 cm 6 in", 2), ("5 ft 3 cm", 2), ("2 lb 40 oz", 2),
    ("20 cm, 10 cm and 5 mm", 3), ("1 m and 20 cm", 2),  # a metric pair with "and" is a list
])
def test_measures_that_are_no_compound_stay_apart(text, cds):
    assert [tag for _, tag, _ in tagged(text)].count("CD") == cds


@pytest.mark.parametrize("text", ["12 cm2", "5 m³", "3 cm3"])
def test_a_digit_glued_after_a_length_unit_is_its_power(text):
    assert [tag for _, tag, _ in tagged(text)] == ["CD", "NNV", "SYM"]


@pytest.mark.parametrize("text", ["5 cm and", "1 lb,", "5 ft and", "5'", "5 ft 3"])
def test_a_measure_at_the_end_before_a_separator_is_read_alone(text):
    out = tagged(text)
    assert out[0][1] == "CD" and out[1][1] in ("NNU", "NNM")


@pytest.mark.parametrize("text, value", [("1m20", 1.2), ("1m05", 1.05), ("2m50 pole", 2.5)])
def test_centimetres_written_after_the_metre_symbol_are_part_of_it(text, value):
    """The European "1m20" (1.20 m): the "cm" of "1 m 20 cm" left out, as the inch mark of "5'2"."""
    out = tagged(text)
    assert out[0][1] == "CD" and out[0][2] == pytest.approx(value) and out[1][1] == "NNU"
    assert [tag for _, tag, _ in out].count("CD") == 1


@pytest.mark.parametrize("text, cds", [
    ("1 m 20", 2),  # spaced from its number, the metre is no "1m20"
    ("1m5", 2), ("1m 150", 2),  # the centimetres are two digits
    ("1m20 g", 2), ("1m 20 kg", 2),  # 20 has a unit of its own
    ("1m 20", 2), ("5m 60 LEDs", 2),  # spaced, the number may count something
    ("1.5m20", 2),
])
def test_a_number_after_a_metre_that_is_no_centimetres_stays_apart(text, cds):
    assert [tag for _, tag, _ in tagged(text)].count("CD") == cds


def annotated(text, all_caps=None):
    sent = tokenize(text)[0]
    tag_sentence(sent)
    return [(t.text, t.tag) for t in annotate(sent, all_caps)]


@pytest.mark.parametrize("text, all_caps, tag", [
    ("A 64 G memory card", None, "NNV"),  # mixed case: "G" is no gram (the symbol is g)
    ("COFFEE BEANS 500G", None, "NNM"), ("COFFEE BEANS 500 G", None, "NNM"),  # all caps: it is
    ("WEIGHT 400 G", False, "NNV"),  # the text decides when it is given (an all-caps header in mixed text)
    ("a 2 M cable", None, "NNV"), ("A 1.5 M CABLE", None, "NNU"),  # "M" likewise
])
def test_an_upper_case_g_or_m_is_a_unit_only_in_an_all_caps_text(text, all_caps, tag):
    assert [t for w, t in annotated(text, all_caps) if w in ("G", "M")] == [tag]


# -- tonnes, stone, negative numbers -----------------------------------------------------------

@pytest.mark.parametrize("text, unit", [
    ("a 3 tonne block", "tonne"), ("weighs 90000 tonnes", "tonnes"), ("a 1 metric ton crate", "metric ton"),
    ("3 long tons", "long tons"), ("a 2 ton jack", "ton"), ("a 2-ton jack", "ton"), ("2 stone", "stone"),
    ("weighs 12 stone 7 lb", "stone"), ("weighs 3 stones", "stones"), ("a 10 st sack", "st"), ("11st", "st"),
    ("A 10 ST SACK", "ST"),
])
def test_tonnes_tons_and_stone_after_a_number_are_mass_units(text, unit):
    assert [w for w, tag, _ in tagged(text) if tag == "NNM"] == [unit]


@pytest.mark.parametrize("text", [
    "it weighs a ton", "a stone bowl", "tons of pockets", "a 3 stone ring",  # three stones
    "a ring with 3 stones", "Safety 1st plugs", "SAFETY 1ST PLUGS", "the 21st century", "10 St Mary Street",
])
def test_tons_and_stones_that_are_no_measure(text):
    assert not any(tag == "NNM" for _, tag, _ in tagged(text))


@pytest.mark.parametrize("text, value", [
    ("minus 5 cm", -5.0), ("negative 2.5 kg", -2.5), ("minus five and a half inches", -5.5), ("-5 cm", -5.0),
    ("−5 cm", -5.0),
])
def test_a_sign_word_makes_its_number_negative(text, value):
    out = tagged(text)
    assert out[0][1] == "CD" and out[0][2] == pytest.approx(value) and out[1][1] in ("NNU", "NNM")


def test_minus_after_plus_is_a_tolerance_as_before():
    assert [v for _, tag, v in tagged("10 cm plus or minus 2 mm") if tag == "CD"] == [10.0, 2.0]
