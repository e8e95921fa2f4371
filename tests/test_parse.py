"""graspkit.parse.parse end to end, and the fuzz test: any text gives a valid result."""

import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from graspkit.exceptions import ParseError
from graspkit.features import VOCABULARY
from graspkit.parse import JSON_KEYS, parse

PAPER = ("A scientific calculator with plastic body. It is about fifteen and half centimeters long, 8 "
         "centimeters wide and appears to be more than one and half centimeters thick.")


def test_paper_example():
    r = parse(PAPER)
    assert r.label == "scientific calculator"
    assert (r.stated.a_cm, r.stated.b_cm, r.stated.c_cm) == (15.5, 8.0, 1.5)
    assert r.stated.material == "plastic" and r.stated.mass_g is None
    assert "mass_g" in r.imputed and r.features.mass_g > 0  # imputed from the knowledge base
    assert r.features.a_cm == 15.5  # stated values are never changed by imputation


@pytest.mark.parametrize("text, a, b, c, mass", [
    ("A wooden box, 20 x 10 x 5 cm, 400 g", 20, 10, 5, 400),
    ("Metal flask about eight and a half inches high and just under 3 inches across; weighs roughly a "
     "pound and a half.", 21.59, 7.62, 7.62, 680.389),
    ("a tennis ball 6.4 cm in diameter, 56 g", 6.4, 6.4, 6.4, 56),
    ("Rubik's cube, 5.7 cm on each side", 5.7, 5.7, 5.7, None),
    ("kitchen scale, 20 cm square and 1.8 cm thick, 830 g, capacity up to 5 kg", 20, 20, 1.8, 830),
    ("a 2-in-1 screwdriver, 8 inches long, half a pound", 20.32, None, None, 226.796),
])
def test_stated_values(text, a, b, c, mass):
    s = parse(text).stated
    for got, want in ((s.a_cm, a), (s.b_cm, b), (s.c_cm, c), (s.mass_g, mass)):
        assert got == (None if want is None else pytest.approx(want, rel=1e-4))


def test_counts_volumes_and_model_numbers_are_not_sizes():
    s = parse("A pack of 12 AA batteries, model 3000, 500 ml, a 3-hole punch, 16 fl oz").stated
    assert (s.a_cm, s.b_cm, s.c_cm, s.mass_g) == (None, None, None, None)


def test_implausible_values_are_dropped_with_a_warning():
    r = parse("a 10 km pencil weighing -5 g")
    assert r.stated.a_cm is None and r.stated.mass_g is None
    assert sum("implausible" in w for w in r.warnings) == 2


def test_no_imputation_on_request_and_with_nothing_to_go_on():
    r = parse(PAPER, impute_missing=False)
    assert r.imputed == () and r.features == r.stated
    r = parse("a nice thing")
    assert r.imputed == () and r.to_json()["a_cm"] is None


def test_non_text_is_a_parse_error():
    with pytest.raises(ParseError, match="must be text"):
        parse(b"15 cm")  # type: ignore[arg-type]


def check_valid(text):
    r = parse(text)
    j = r.to_json()
    assert tuple(j) == JSON_KEYS
    json.dumps(j, allow_nan=False)
    dims = [j["a_cm"], j["b_cm"], j["c_cm"]]
    for v in dims + [j["mass_g"]]:
        assert v is None or (isinstance(v, float) and math.isfinite(v) and v > 0), j
    known = [d for d in dims if d is not None]
    assert known == sorted(known, reverse=True), j
    for name, vocabulary in VOCABULARY.items():
        assert j[name] is None or j[name] in vocabulary, j
    assert set(j["imputed"]) <= set(JSON_KEYS)
    assert all(isinstance(w, str) for w in r.warnings)


_WORDS = ["cm", "mm", "in", "inch", "ft", "'", '"', "x", "by", "kg", "g", "lb", "oz", "long", "wide", "thick",
          "tall", "diameter", "radius", "across", "square", "on", "each", "side", "a", "an", "half", "quarter",
          "and", "one", "fifteen", "twenty-five", "-", "to", "between", "(", ")", "/", "or", ".", ",", "ml",
          "fl", "plastic", "wooden", "not", "fragile", "ball", "cube", "made", "of", "weighs", "up", "capacity",
          "1/2", "½", "1,200", "15,5", "-3", "0", "1e9", "12-pack", "3-hole", "6-inch", "#", "3M", "G", "km",
          "light", "point", "hundred", "ø", "×", "\n", "quarter-inch", "''", "⁄", "2⁄3", "nought", "cm-12cm",
          "ft3in", "5'2\"", "key", "cup", "bottle", "thickness", "1m20", "1m", "m", "M", "2x4", "500G", "COFFEE",
          "remote", "black"]
_TEXTS = st.one_of(
    st.text(),
    st.lists(st.one_of(st.sampled_from(_WORDS), st.integers(-10**6, 10**12).map(str),
                       st.floats(allow_nan=True, allow_infinity=True).map(str)), max_size=40).map(" ".join),
    st.lists(st.sampled_from(_WORDS), max_size=40).map("".join),
)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_TEXTS)
def test_fuzz_any_text_gives_a_valid_result(text):
    check_valid(text)


@pytest.mark.parametrize("text", [
    "", " ", "\t\n  \n", "12 34 5.6 -7 1/2 ½ 1,000,000", "😀🎉🥄 " * 20, "直径6厘米的球，重58克",
    "Мяч диаметром 6 см, весит 58 г", "كرة قطرها 6 سم", "\x00\x01\ud800 15 cm",
])
def test_odd_inputs_give_valid_results(text):
    check_valid(text)


def test_one_megabyte_input():
    text = ("A 15 cm long plastic box weighing 2 kg, 😀 " * 30000)[:1_000_000]
    check_valid(text)
    assert any("only the first" in w for w in parse(text).warnings)


def test_warnings_are_capped():
    r = parse("a 10 km rod, " * 500)
    assert len(r.warnings) == 21 and r.warnings[-1].startswith("... and")


@pytest.mark.parametrize("text, a, mass", [
    ("a baseball, nine inches around, five ounces", 9 * 2.54 / math.pi, 141.7476),
    ("a racquetball, 2.25 in diameter, 1.4 oz", 5.715, 39.6893),
    ("a guitar pick, about an inch long, under a tenth of an ounce", 2.54, 2.83495),
    ("a doorknob, diameter roughly 6 cm, 130 g", 6.0, 130.0),
])
def test_phrasings_from_the_second_held_out_batch(text, a, mass):
    s = parse(text).stated
    assert s.a_cm == pytest.approx(a, rel=1e-4) and s.mass_g == pytest.approx(mass, rel=1e-4)


# -- review fixes (B1-B3, B7) ------------------------------------------------------------------

@pytest.mark.parametrize("text, a, mass", [
    ("a box 2.5e1 cm long", 25.0, None),
    ("a cup 1e3 g", None, 1000.0),
    ("a 1.5E-1 m long rod", 15.0, None),
])
def test_scientific_notation_is_one_number(text, a, mass):
    r = parse(text, impute_missing=False)
    assert (r.stated.a_cm, r.stated.mass_g) == (a, mass)


@pytest.mark.parametrize("text", ["a box 1e400 cm long", "a cup 1e400 g", "a box 1e-400 cm long"])
def test_non_finite_and_implausible_scientific_values_are_dropped(text):
    r = parse(text)
    assert r.stated.a_cm is None and r.stated.mass_g is None
    assert any("finite" in w or "implausible" in w for w in r.warnings)
    assert all(v is None or math.isfinite(v) for v in json.loads(json.dumps(r.to_json())).values()
               if isinstance(v, float))


def test_zero_denominator_is_warned_not_silently_lost():
    r = parse("a pin 3/4 in long, 1/0 in wide", impute_missing=False)
    assert r.stated.a_cm == pytest.approx(1.905) and r.stated.b_cm is None
    assert any("zero denominator" in w and "1/0" in w for w in r.warnings)


def test_unread_number_and_unit_is_warned_and_unit_kept_out_of_label():
    r = parse("a box 1.000,5 g")
    assert r.label == "box" and r.stated.mass_g is None
    assert any("1.000,5 g" in w for w in r.warnings)


def test_readable_measures_give_no_unread_warning():
    r = parse("A wooden box, 20 x 10 x 5 cm, 300 g, 6 in (15 cm) tall")
    assert not any("fits no size" in w for w in r.warnings), r.warnings


@pytest.mark.parametrize("text, warning", [
    ("", "no text"), ("   \t\n", "no text"), ("😀🎉🥄", "no object or feature"),
])
def test_nothing_to_parse_is_warned(text, warning):
    r = parse(text)
    assert r.to_json() == {k: ([] if k == "imputed" else None) for k in JSON_KEYS}
    assert any(warning in w for w in r.warnings)


@pytest.mark.parametrize("text, a, b, c", [
    ("a box 10 cm long, 3 feet wide", 91.44, 10.0, None),  # words out of order: larger is a
    ("a box 30 cm wide and 20 cm long", 30.0, 20.0, None),
    ("a tray 8 cm wide and 2 cm thick", None, 8.0, 2.0),  # words in order: they decide
    ("a board 40 cm long and 2 cm thick", 40.0, None, 2.0),
])
def test_two_dimensions_slot_rule(text, a, b, c):
    r = parse(text, impute_missing=False)
    assert (r.stated.a_cm, r.stated.b_cm, r.stated.c_cm) == (a, b, c)
    full = parse(text).features
    assert full.a_cm >= max(v for v in (a, b, c) if v is not None)  # never a stated size above a


def test_json_keeps_small_values_positive():
    from graspkit.features import ObjectFeatures
    from graspkit.parse import ParseResult

    f = ObjectFeatures(a_cm=0.0123456789, b_cm=0.01, c_cm=0.01, mass_g=0.0000412345)
    j = ParseResult("grain", f, f).to_json()
    assert j["mass_g"] == pytest.approx(0.0000412345) and j["mass_g"] > 0 and j["a_cm"] == 0.0123457


@pytest.mark.parametrize("text", ["1e400 1/2 cm", "1e400 and a half cm", "1e400 point five cm", "a 1e400 inch and a half box"])
def test_an_infinite_number_with_a_fraction_tail_does_not_crash(text):
    check_valid(text)  # int(inf) raised OverflowError


@pytest.mark.parametrize("text", ["HUNDRED M", "hundred m", "thousand g long", "a million cm"])
def test_number_words_without_a_value_do_not_crash(text):
    check_valid(text)  # found by the fuzz test: the tagger's CD with no readable value reached a chunk


def test_an_implausible_guess_is_warned_about():
    result = parse("a 4 m by 3 m pole")
    assert "mass_g" in result.imputed and result.features.mass_g > 200_000
    assert any(w.startswith("imputed mass_g") and "outside the plausible" in w for w in result.warnings)
    assert not any(w.startswith("imputed") for w in parse("a 15 cm plastic ruler").warnings)



# -- review fixes, second round --------------------------------------------------------------

def stated(text):
    r = parse(text, impute_missing=False)
    return r, (r.stated.a_cm, r.stated.b_cm, r.stated.c_cm, r.stated.mass_g)


@pytest.mark.parametrize("text, a", [
    ("a 1/2-inch dowel", 1.27), ("a 1½-inch dowel", 3.81), ("a ½-inch dowel", 1.27),
    ("a 1-1/2-inch dowel", 3.81), ("a 3/4-in. dowel", 1.905), ("a 2.5-inch dowel", 6.35),
    ("a 10-3/4-inch dowel", 27.305),
])
def test_a_fraction_glued_to_its_unit_is_read(text, a):
    r, (got_a, b, c, mass) = stated(text)
    assert r.label == "dowel" and got_a == pytest.approx(a) and (b, c, mass) == (None, None, None)


@pytest.mark.parametrize("text, dims", [
    ("it weighs half of a kilo", (None, None, None, 500.0)),
    ("half of an inch thick", (None, None, 1.27, None)),
    ("three-quarters of an inch thick", (None, None, 1.905, None)),
    ("one-half inch thick", (None, None, 1.27, None)),
    ("a three-quarter inch dowel", (1.905, None, None, None)),
    ("two and three-quarters inches long", (6.985, None, None, None)),
    ("an inch and a half thick", (None, None, 3.81, None)),  # the folded tail keeps "thick"
    ("three quarter inch wide", (None, 1.905, None, None)),  # spaced, singular: not a quarter inch
    ("two and three quarter inches long", (6.985, None, None, None)),
    ("a foot and a half long, an inch and a half wide", (45.72, 3.81, None, None)),
])
def test_fraction_phrases(text, dims):
    r, got = stated(text)
    assert got == tuple(None if v is None else pytest.approx(v) for v in dims)
    assert r.label in (None, "dowel")  # no fraction word is left over as a label ("three-quarters")


@pytest.mark.parametrize("text, dims", [
    ("three quarter-inch bolts, 5 cm long", (5.0, 0.635, None, None)),  # the hyphen binds quarter to inch
    ("2 quarter-inch plates, 10 cm wide", (None, 10.0, 0.635, None)),
])
def test_a_count_before_a_hyphenated_fraction_unit_counts_things(text, dims):
    _, got = stated(text)
    assert got == tuple(None if v is None else pytest.approx(v) for v in dims)


@pytest.mark.parametrize("text", [
    "a 5 kg capacity scale weighing 1 kg", "a scale with 5 kg capacity, weighs 1 kg",
    "a scale weighing 1 kg, with a maximum load of 5 kg",
])
def test_the_capacity_is_the_mass_next_to_the_capacity_word(text):
    r, (*_, mass) = stated(text)
    assert mass == 1000.0
    assert any("'5 kg'" in w and "capacity" in w for w in r.warnings), r.warnings


@pytest.mark.parametrize("text, dims, label", [
    ("a foot pump, 30 cm long", (30.0, None, None, None), "foot pump"),
    ("a gram scale 15 cm wide", (None, 15.0, None, None), "gram scale"),
    ("a pound cake", (None, None, None, None), "pound cake"),
    ("a foot pump, 30 long", (None, None, None, None), "foot pump"),  # "foot" lends no unit either
    # a unit before a dimension word, a preposition or a separator is still a measure
    ("a ruler, a foot long", (30.48, None, None, None), "ruler"),
    # and so before a noun outside the compounds that name a thing (lexicon.UNIT_COMPOUNDS)
    ("a meter stick", (100.0, None, None, None), "stick"),
    ("a kilo bag of rice", (None, None, None, 1000.0), "bag of rice"),
    ("an inch cube", (2.54, 2.54, 2.54, None), "cube"),
    ("a bag of flour, a pound", (None, None, None, 453.59237), "bag of flour"),
    ("a plate a foot across", (30.48, 30.48, None, None), "plate"),
    ("a tile, a foot square", (30.48, 30.48, None, None), "tile"),
    ("a board a foot x 6 inches", (30.48, 15.24, None, None), "board"),
])
def test_a_unit_word_that_modifies_a_noun_is_no_measure(text, dims, label):
    r, got = stated(text)
    assert got == tuple(None if v is None else pytest.approx(v) for v in dims) and r.label == label


@pytest.mark.parametrize("filler", [150, 197, 198, 199, 200, 201, 399, 400])
def test_a_measure_on_a_chunking_window_boundary_is_read(filler):
    r, (a, *_) = stated("word " * filler + "15 cm long box")
    assert a == 15.0 and r.warnings == ()


def test_a_window_of_measure_words_grows_rather_than_split_a_measure():
    # 197 adjectives leave no cut before the triple in the window: it ends after it instead
    r, dims = stated("a mug " + "nice " * 197 + "15 x 8 x 2 cm")
    assert dims[:3] == (15.0, 8.0, 2.0)


@pytest.mark.parametrize("text, dims", [
    ("12-10 cm long", (11.0, None, None, None)),  # a range written high to low is still a range
    ("between 12 and 10 cm long", (11.0, None, None, None)),
    ("15 cm - 10 cm", (15.0, 10.0, None, None)),  # two measures, each with its unit, stay two
    # but not between numbers far apart, or offered as alternatives
    ("Model 300 - 25 cm tall", (25.0, None, None, None)),
    ("size 10 or 8 cm", (8.0, None, None, None)),
    ("a 24 or 12 inch ruler", (30.48, None, None, None)),
])
def test_descending_ranges(text, dims):
    r, got = stated(text)
    assert got == tuple(None if v is None else pytest.approx(v) for v in dims)
    assert not any("implausible" in w for w in r.warnings)


def test_a_count_before_a_number_is_not_a_digit_group():
    # "1 000 g" cannot be told from "2 250 g" (two bars of 250 g) without context: not merged
    assert stated("a pack of 2 250 g bars")[1][3] == 250.0
    assert stated("3 125 mm")[1][0] == 12.5


def test_a_size_without_a_unit_is_warned_once_with_the_whole_triple():
    r, _ = stated("a box 12 x 5 x 3")
    assert [w for w in r.warnings if "without a unit" in w] == ["ignored '12 x 5 x 3': a size without a unit"]


@pytest.mark.parametrize("text, label", [
    ("Dimensions (L x W x H): 12 x 5 x 3 cm", None),
    ("H 10cm W 5cm D 3cm", None),
    ("a 12 cm² tile", "tile"),
    ("a 3M tape roll", "3m tape roll"),
    ("a 5G phone", "5g phone"),
])
def test_labels_without_dimension_letters_or_split_units(text, label):
    assert parse(text, impute_missing=False).label == label


@pytest.mark.parametrize("text, warning", [
    ("a box -1e400 cm", "not a finite number"),  # raised OverflowError: read as a number word
    ("a box -1/2 cm", "= -0.5 cm"),  # was read as the integer part of -0.5: "= 0 cm"
])
def test_signed_numbers_are_not_number_words(text, warning):
    r = parse(text, impute_missing=False)
    assert r.stated.a_cm is None and any(warning in w for w in r.warnings), r.warnings


# -- review fixes, eleventh round ------------------------------------------------------------

@pytest.mark.parametrize("text, dims", [
    ("a quarter-inch bolt", (0.635, None, None, None)),
    ("a third-metre stick", (100 / 3, None, None, None)),
    ("about a quarter-inch", (0.635, None, None, None)),
    ("and a quarter-inch", (0.635, None, None, None)),
    ("one and a quarter-inch", (3.175, None, None, None)),
    ("a man 5'2\" tall", (157.48, None, None, None)), ("a man 6'2\" tall", (187.96, None, None, None)),
    ("a man 5′3″ tall", (160.02, None, None, None)), ("a man 5’3” tall", (160.02, None, None, None)),
    ("a 5ft3in pole", (160.02, None, None, None)),
    ("a 7'' plate", (17.78, None, None, None)), ("a 3'' x 5'' card", (12.7, 7.62, None, None)),
    ("a 12'' ruler", (30.48, None, None, None)),
    ("a bolt 2⁄3 inch long", (2 / 3 * 2.54, None, None, None)),
    ("nought point five kg", (None, None, None, 500.0)), ("point five cm", (0.5, None, None, None)),
])
def test_phrasings_of_the_eleventh_review(text, dims):
    check_valid(text)
    r, got = stated(text)
    assert got == tuple(None if v is None else pytest.approx(v) for v in dims)
    assert r.label not in ("point", "nought point")


_BALL_DIAMETER = {"radius": 6.0, "circumference": 70 / math.pi}


@pytest.mark.parametrize("text", [
    "a ball with a 3 cm radius", "a ball with a radius of 3 cm",
    "a ball with a 70 cm circumference", "a ball with a circumference of 70 cm",
])
def test_a_dimension_noun_before_or_after_its_measure(text):
    d = _BALL_DIAMETER["radius" if "radius" in text else "circumference"]
    assert stated(text)[1] == (pytest.approx(d), pytest.approx(d), pytest.approx(d), None)


@pytest.mark.parametrize("text, dims", [
    ("a tube 20 cm long with a 2 cm radius", (20.0, 4.0, 4.0, None)),
    ("a plank with a 2 cm thickness, 1 m long", (100.0, None, 2.0, None)),
])
def test_a_measure_before_a_dimension_noun_names_that_dimension(text, dims):
    assert stated(text)[1] == dims


@pytest.mark.parametrize("text, label, dims, warnings", [
    # the unitless "2x4" borrows no feet from "8 ft"
    ("a 2x4 board 8 ft long", "board", (pytest.approx(243.84), None, None, None),
     ("ignored '2x4': a size without a unit",)),
    # "G" in mixed case is no gram; in an all-caps text it is
    ("A 64 G memory card", "memory card", (None, None, None, None), ()),
    ("COFFEE BEANS 500G", "coffee beans", (None, None, None, 500.0), ()),
    ("A remote, black plastic", "remote", (None, None, None, None), ()),
    ("a 1m20 pole", "pole", (pytest.approx(120.0), None, None, None), ()),
])
def test_fixed_misreadings(text, label, dims, warnings):
    r, got = stated(text)
    assert (r.label, got, r.warnings) == (label, dims, warnings)
    if "remote" in text:
        assert r.stated.material == "plastic"


@pytest.mark.parametrize("text, label, mass, warning", [
    ("a steel bar weighing 3 tons", "steel bar", None, "dropped implausible mass '3 tons'"),
    ("90000 tonnes", None, None, "dropped implausible mass '90000 tonnes'"),
    ("a 3 tonne block", "block", None, "dropped implausible mass '3 tonne'"),
    ("a 10 st sack", "sack", 63_502.9318, None),
    ("a rock weighing 2 stone", "rock", 12_700.58636, None),
    ("minus 5 cm", None, None, "dropped implausible length 'minus 5 cm' = -5 cm: a size cannot be negative"),
    ("a rod 3 zorks long", "rod", None, "ignored '3 zorks long': 'zorks' is no unit of length the parser knows"),
])
def test_masses_in_tons_and_stone_negative_and_unknown_units_are_read_or_reported(text, label, mass, warning):
    """Nothing is lost silently: a mass in tons is read and dropped as implausible, stone kept,
    a negative or unreadable measure named in a warning; unit words are no part of the label."""
    r = parse(text, impute_missing=False)
    assert r.label == label and r.stated.mass_g == (None if mass is None else pytest.approx(mass))
    assert r.stated.a_cm is None and r.stated.material == ("metal" if "steel" in text else None)  # no stone
    assert (warning is None and r.warnings == ()) or any(w.startswith(warning) for w in r.warnings), r.warnings
