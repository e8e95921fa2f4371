"""graspkit.parse.measures: chunks to lengths (cm) and masses (g)."""

import pytest

from graspkit.parse import prepare
from graspkit.parse.measures import Measure, choose_mass, drop_conversions, read_measures


def measures(text):
    return read_measures(text, prepare(text))


def values(text, quantity="length"):
    return [round(m.value, 4) for m in measures(text)[0] if m.quantity == quantity]


def test_units_inherited_and_converted():
    assert values("15 long, 8 wide and 2 cm thick") == [15.0, 8.0, 2.0]
    assert values("6 x 3 x 1 inches") == [15.24, 7.62, 2.54]
    assert values("5 ft 3 in tall") == [160.02]
    assert values("weighs 1 lb 4 oz", "mass") == [pytest.approx(566.99, abs=0.01)]


def test_counts_volumes_model_numbers_are_ignored():
    text = "a pack of 12, 500 ml, a 3-hole punch, model 3000, 16 fl oz, 4 AA batteries"
    assert measures(text)[0] == []


def test_conversions_read_once():
    assert values("15 cm (6 in) long") == [15.0]
    assert values("26.9 x 10.3 x 6.1 cm (10.6 x 4.1 x 2.4 in)") == [26.9, 10.3, 6.1]
    assert values("weighs 2 lb / 0.9 kg", "mass") == [pytest.approx(907.18, abs=0.01)]


def test_capacity_is_not_the_mass():
    ms, warnings = measures("a kitchen scale of 830 g, capacity up to 5 kg")
    assert [m.value for m in ms if m.quantity == "mass"] == [830.0]
    assert any("capacity" in w for w in warnings)


def test_implausible_values_dropped_with_warning():
    ms, warnings = measures("a 10 km pencil weighing -5 g")
    assert ms == []
    assert len(warnings) == 2 and all("implausible" in w for w in warnings)


def test_size_without_unit_is_reported():
    ms, warnings = measures("it is 15 x 8 x 2")
    assert ms == [] and any("without a unit" in w for w in warnings)


def test_choose_mass_prefers_weight_words():
    text = "a 16 oz box that weighs 7 g"  # a box: not a vessel, whose ounces are its capacity
    ms = [m for m in measures(text)[0] if m.quantity == "mass"]
    warnings = []
    assert choose_mass(text, ms, warnings) == 7.0 and warnings


def test_drop_conversions_keeps_different_values():
    a = Measure("length", 15.0, None, -1, 0, 5, "15 cm")
    b = Measure("length", 8.0, None, -1, 7, 11, "8 cm")
    assert drop_conversions("15 cm (8 cm)", [a, b]) == [a, b]


@pytest.mark.parametrize("text, mass, capacity", [
    ("a 5 kg capacity scale weighing 1 kg", 1000.0, "5 kg"),
    ("a scale with 5 kg capacity, weighs 1 kg", 1000.0, "5 kg"),
    ("a scale, 1 kg, supports 5 kg", 1000.0, "5 kg"),
    ("load capacity: 5 kg, weight 2 kg", 2000.0, "5 kg"),
    ("a hook rated up to 5 kg", None, "5 kg"),
])
def test_a_capacity_word_belongs_to_the_nearest_mass(text, mass, capacity):
    ms, warnings = measures(text)
    assert [m.value for m in ms if m.quantity == "mass"] == ([] if mass is None else [mass])
    assert warnings == [f"ignored {capacity!r}: a capacity, not the object's mass"]


@pytest.mark.parametrize("text, warning", [
    ("a box 12 x 5 x 3", "ignored '12 x 5 x 3': a size without a unit"),
    ("a weight 5 x 3 kg", "ignored '5' in '5 x 3 kg': a size without a unit"),
])
def test_a_size_without_a_unit_is_one_warning(text, warning):
    assert measures(text)[1] == [warning]


@pytest.mark.parametrize("text", ["a 32 oz water bottle", "a 16 oz cup", "a Hydro Trail 32 oz wide mouth bottle",
                                  "a 12 oz travel mug with a lid"])
def test_ounces_before_a_vessel_are_a_capacity(text):
    ms, warnings = measures(text)
    assert [m for m in ms if m.quantity == "mass"] == []
    assert any("a capacity, not the object's mass" in w for w in warnings)


@pytest.mark.parametrize("text, mass", [
    ("it weighs 32 oz", 907.18), ("a 16 oz jar of honey", 453.59),  # the contents' ounces weigh
    ("a 16 oz bottle opener", 453.59), ("a 500 g cup", 500.0),
])
def test_ounces_that_are_no_vessel_capacity_are_a_mass(text, mass):
    assert values(text, "mass") == [pytest.approx(mass, abs=0.01)]


def test_compound_measures_with_and_or_a_comma():
    assert values("a pole 5 feet and 3 inches long") == [160.02]
    assert values("a man 5'2\" tall") == [157.48]
    assert values("weighs 1 lb and 4 oz", "mass") == values("1 lb, 4 oz", "mass") == [pytest.approx(566.99, abs=0.01)]
    assert values("weighs 2lbs3oz", "mass") == [pytest.approx(992.23, abs=0.01)]
    assert values("a box 10 cm and 5 cm") == [10.0, 5.0]
    m = measures("a 5 ft 3 in pole")[0][0]
    assert m.text == "5 ft 3 in"  # the measure spans both parts


@pytest.mark.parametrize("text, quantity, value", [
    ("a pen 10cm-12cm long", "length", 11.0), ("a pen 10 cm-12 cm long", "length", 11.0),
    ("a rod 10mm-12mm thick", "length", 1.1), ("it weighs 1kg-2kg", "mass", 1500.0),
])
def test_a_hyphenated_range_with_units_on_both_sides_is_its_midpoint(text, quantity, value):
    assert values(text, quantity) == [pytest.approx(value)]


def test_a_size_without_a_unit_borrows_none_from_another_measure():
    """A unit is shared within one measure ("20 x 10 x 5 cm"), not lent by another ("8 ft")."""
    ms, warnings = measures("a 2x4 board 8 ft long")
    assert [(round(m.value, 2), m.dim) for m in ms] == [(243.84, "length")]
    assert warnings == ["ignored '2x4': a size without a unit"]
    assert values("a box 12 x 5 x 3, 2 kg, with a 4 cm handle") == [4.0]
    # a unit that measures no number is a header the size may take, in its sentence or another
    assert values("Size (cm): 12 x 5 x 3") == values("12 x 5 x 3. All sizes in cm.") == [12.0, 5.0, 3.0]
    assert values("20 x 10 x 5 cm, a 2 m cord") == [20.0, 10.0, 5.0, 200.0]


@pytest.mark.parametrize("text, warning", [
    ("minus 5 cm", "dropped implausible length 'minus 5 cm' = -5 cm: a size cannot be negative"),
    ("-5 cm", "dropped implausible length '-5 cm' = -5 cm: a size cannot be negative"),
    ("weighing -3 kg", "dropped implausible mass '-3 kg' = -3000 g: a mass cannot be negative"),
])
def test_a_negative_measure_is_dropped_with_a_warning_that_says_so(text, warning):
    assert measures(text) == ([], [warning])


@pytest.mark.parametrize("text, grams", [("weighs 3 tons", 2.72155e6), ("a 3 tonne block", 3e6),
                                         ("90000 tonnes", 9e10), ("a 1 metric ton crate", 1e6)])
def test_tons_and_tonnes_are_read_and_dropped_as_implausible(text, grams):
    ms, warnings = measures(text)
    assert ms == [] and len(warnings) == 1 and "dropped implausible mass" in warnings[0]
    assert f"= {grams:g} g" in warnings[0]


def test_a_kept_mass_in_tons_is_read_as_short_tons_with_a_warning():
    assert values("weighs 0.1 ton", "mass") == [pytest.approx(90_718.474)]
    assert measures("weighs 0.1 ton")[1] == [
        "read '0.1 ton' as US short tons (907.185 kg); a ton may also be a UK long ton (1016.05 kg) or a metric "
        "tonne (1000 kg)"]
    assert measures("weighs 0.1 long tons") == (measures("weighs 0.1 long tons")[0], [])  # unambiguous


@pytest.mark.parametrize("text, grams", [("2 stone", 12_700.586), ("a 10 st sack", 63_502.932),
                                         ("weighs 12 stone 7 lb", 79_378.665)])
def test_stone_is_a_plausible_mass(text, grams):
    assert values(text, "mass") == [pytest.approx(grams, abs=0.01)]
    assert measures(text)[1] == []


@pytest.mark.parametrize("text, warning", [
    ("3 zorks long", "ignored '3 zorks long': 'zorks' is no unit of length the parser knows"),
    ("a rod three zorks in diameter", "ignored 'three zorks in diameter': 'zorks' is no unit of length the parser knows"),
    ("a box 10 cm long, 2 fingers wide", "ignored '2 fingers wide': 'fingers' is no unit of length the parser knows"),
    ("it weighs about 3 zorks", "ignored 'weighs about 3 zorks': 'zorks' is no unit of mass the parser knows"),
    ("weight: 3 zorks", "ignored 'weight: 3 zorks': 'zorks' is no unit of mass the parser knows"),
    ("it weighs about 3.", "ignored 'weighs about 3': a mass without a unit"),
])
def test_a_number_where_a_measure_belongs_with_an_unknown_unit_is_reported(text, warning):
    assert warning in measures(text)[1]


@pytest.mark.parametrize("text", [
    "a pack of 12 pencils, each 19 cm long", "4 AA batteries", "a 3 seater sofa 200 cm long", "a 12 pack",
    "a 3-hole punch", "Safety 1st plugs, 6 inches long", "a 3 stone ring", "a set of 3 knives weighing 200 g",
    "weighs 2 kg, with 3 hooks", "a 2 person tent", "it weighs a ton",
])
def test_counts_and_ordinals_are_not_reported(text):
    assert measures(text)[1] == []
