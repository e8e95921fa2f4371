"""graspkit.parse.numbers: digits, decimals, fractions, number words."""

import pytest

from graspkit.parse.numbers import is_fraction_token, midpoint, number_value, read_number


@pytest.mark.parametrize("word, value", [
    ("15", 15.0), ("15.5", 15.5), (".5", 0.5), ("1,200", 1200.0), ("15,5", 15.5), ("1/2", 0.5),
    ("½", 0.5), ("1½", 1.5), ("-5", -5.0), ("fifteen", 15.0), ("twenty-five", 25.0), ("half", 0.5),
])
def test_number_value(word, value):
    assert number_value(word) == pytest.approx(value)


@pytest.mark.parametrize("word", ["", "x", "15.5.2019", "1,2,3", "cm", "1/0", "third-party"])
def test_number_value_rejects(word):
    assert number_value(word) is None


@pytest.mark.parametrize("text, value, consumed", [
    ("fifteen and half centimeters", 15.5, 3),  # the paper's example
    ("one and a half", 1.5, 4),
    ("one hundred and twenty five g", 125.0, 5),
    ("a hundred grams", 100.0, 2),
    ("two point five", 2.5, 3),
    ("three quarters of an inch", 0.75, 4),
    ("two and three quarters", 2.75, 4),
    ("1 1/2 in", 1.5, 2),
    ("1 and 1/2", 1.5, 3),
    ("twenty five", 25.0, 2),
    ("half a kilo", 0.5, 2),
    ("a quarter inch", 0.25, 2),
    ("a couple of inches", 2.0, 3),
    ("12 pencils", 12.0, 1),
])
def test_read_number(text, value, consumed):
    assert read_number(text.split(), 0) == (pytest.approx(value), consumed)


def test_read_number_stops_between_numbers():
    assert read_number("five twenty".split(), 0) == (5.0, 1)


@pytest.mark.parametrize("text", ["an inch", "the box", "third place"])
def test_read_number_none(text):
    assert read_number(text.split(), 0) is None


def test_fraction_token_and_midpoint():
    assert is_fraction_token("1/2") and is_fraction_token("½") and is_fraction_token("quarter")
    assert not is_fraction_token("2")
    assert midpoint(10, 12) == 11


def test_an_infinite_number_takes_no_tail():
    assert read_number(["1e400", "1/2", "cm"], 0) == (float("inf"), 1)


@pytest.mark.parametrize("word, value", [
    ("three-quarters", 0.75), ("one-half", 0.5), ("three-quarter", 0.75), ("two-thirds", 2 / 3),
    ("one-tenth", 0.1),
])
def test_hyphenated_fraction_words(word, value):
    assert number_value(word) == pytest.approx(value)


@pytest.mark.parametrize("text, value, consumed", [
    ("half of a kilo", 0.5, 3),  # "of a" belongs to the number, as in "three quarters of an inch"
    ("quarter of an inch", 0.25, 3),
    ("half of the box", 0.5, 1),
    ("three-quarters of an inch", 0.75, 3),
    ("one-half inch", 0.5, 1),
    ("two and three-quarters inches", 2.75, 3),
    ("one and one-half inches", 1.5, 3),
    ("twenty-five three-quarters", 25.0, 1),  # a fraction after a number needs its "and"
    ("three quarter inch", 0.75, 2),  # the spaced "three-quarter": a count of parts
    ("two and three quarter inches", 2.75, 4),
    ("five eighth of an inch", 0.625, 4),
    ("twelve quarter inch bolts", 12.0, 1),  # twelve is a count of things, not of parts
    ("two half", 2.0, 1),
])
def test_read_number_fraction_forms(text, value, consumed):
    assert read_number(text.split(), 0) == (pytest.approx(value), consumed)


def test_the_fraction_slash():
    assert number_value("2⁄3") == pytest.approx(2 / 3)


@pytest.mark.parametrize("words, result", [
    (["nought", "point", "five", "kg"], (0.5, 3)), (["point", "five", "cm"], (0.5, 2)),
    (["point", "two", "five"], (0.25, 3)), (["naught", "point", "nought", "five"], (0.05, 4)),
    (["point", "5", "cm"], None), (["point", "fifteen"], None), (["point"], None),
])
def test_decimals_said_aloud_from_nought_or_point(words, result):
    got = read_number(words, 0)
    assert got == result if result is None else got[0] == pytest.approx(result[0]) and got[1] == result[1]
