"""Numbers as people write them: digits, decimals, fractions, number words and ranges.

    number_value("15,5") -> 15.5        number_value("1½") -> 1.5
    read_number(["fifteen", "and", "half"], 0) -> (15.5, 3)
    read_number(["an", "inch", ...]) is handled by the caller (it needs to know units)

Everything here is pure and allocation-light: the parser calls it once per token.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

_ONES = {
    "zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
    "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14,
    "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18, "nineteen": 19,
    "nought": 0, "naught": 0,  # British zero: "nought point five kg"
}
_TENS = {
    "twenty": 20, "thirty": 30, "forty": 40, "fourty": 40, "fifty": 50, "sixty": 60, "seventy": 70,
    "eighty": 80, "ninety": 90,
}
_SCALES = {"hundred": 100, "thousand": 1000}
#: fraction words -> value of one part ("three quarters" = 3 * 0.25)
FRACTION_WORDS = {
    "half": 0.5, "halves": 0.5, "quarter": 0.25, "quarters": 0.25, "third": 1 / 3, "thirds": 1 / 3,
    "fourth": 0.25, "fourths": 0.25, "fifth": 0.2, "fifths": 0.2, "eighth": 0.125, "eighths": 0.125,
    "tenth": 0.1, "tenths": 0.1,
}
#: fraction words that follow "a"/"one" ("a tenth of an ounce")
_ONE_PART = frozenset("half quarter third fourth fifth eighth tenth".split())
_PARTS = frozenset("quarters thirds halves eighths fourths fifths tenths".split())
#: singular part words a count may take, as in "three quarter inch" ("half" never: "two half")
COUNTED_PART = frozenset("quarter third fourth fifth eighth tenth".split())
_UNICODE_FRACTIONS = {
    "½": 0.5, "¼": 0.25, "¾": 0.75, "⅓": 1 / 3, "⅔": 2 / 3, "⅛": 0.125, "⅜": 0.375, "⅝": 0.625,
    "⅞": 0.875, "⅕": 0.2,
}
#: words read_number may start at besides numbers ("a half", "half a kilo", "one and a half")
NUMBER_STARTERS = frozenset("a an half quarter one point".split())
#: words after a number that may continue it: "point", "and a half", "a half", "three quarters"
_TAIL_STARTERS = frozenset(("point", "and", "a", "an", "one")) | _PARTS | COUNTED_PART
#: words that are a number on their own ("a couple of inches")
_VAGUE = {"couple": 2.0, "pair": 2.0, "dozen": 12.0}

NUMBER_WORDS = frozenset(_ONES) | frozenset(_TENS) | frozenset(_SCALES)

_DIGITS = re.compile(r"[-\u2212]?(?:\d+(?:\.\d*)?|\.\d+)")
_THOUSANDS = re.compile(r"[-\u2212]?\d{1,3}(?:,\d{3})+(?:\.\d+)?")
_DECIMAL_COMMA = re.compile(r"[-\u2212]?\d+,\d{1,2}")
#: "/" or U+2044 FRACTION SLASH ("2⁄3"); words.FACTS reads the latter as "/" in a token's lower form
_FRACTION = re.compile(r"([-\u2212]?\d+)[/\u2044](\d+)")
_SCIENTIFIC = re.compile(r"[-\u2212]?\d+(?:\.\d+)?[eE][-+]?\d+")


@lru_cache(maxsize=4096)
def number_value(word: str) -> float | None:
    """Value of one token that is a number by itself, or None.

    Digits ("15", "15.5", ".5", "1,200", European "15,5"), fractions ("1/2"), unicode fractions
    ("½", "1½"), number words ("fifteen", "twenty-five") and fraction words ("half").
    """
    w = word.strip().lower()
    if not w:
        return None
    if w[-1] in _UNICODE_FRACTIONS:
        head = w[:-1]
        if not head:
            return _UNICODE_FRACTIONS[w]
        whole = number_value(head) if head.replace(".", "").isdigit() else None
        return None if whole is None else whole + _UNICODE_FRACTIONS[w[-1]]
    if w[0].isdigit() or w[0] in "-\u2212.":
        return _digits_value(w)
    if w in _ONES:
        return float(_ONES[w])
    if w in _TENS:
        return float(_TENS[w])
    if "-" in w:  # twenty-five, three-quarters
        tens, _, ones = w.partition("-")
        if tens in _TENS and ones in _ONES and 0 < _ONES[ones] < 10:
            return float(_TENS[tens] + _ONES[ones])
        return hyphen_fraction(w)
    if w in FRACTION_WORDS and w in ("half", "quarter", "third"):
        return FRACTION_WORDS[w]
    return None


def _digits_value(w: str) -> float | None:
    sign = -1.0 if w[0] in "-\u2212" else 1.0
    if _FRACTION.fullmatch(w):
        num, den = _FRACTION.fullmatch(w).groups()
        den_f = float(den)
        return None if den_f == 0 else float(num.replace("\u2212", "-")) / den_f
    if _SCIENTIFIC.fullmatch(w):
        # may be inf ("1e400"): the plausibility check of measures.py drops it with a warning
        return sign * float(w.lstrip("-\u2212"))
    if _THOUSANDS.fullmatch(w):
        return sign * float(w.lstrip("-\u2212").replace(",", ""))
    if _DECIMAL_COMMA.fullmatch(w):
        return sign * float(w.lstrip("-\u2212").replace(",", "."))
    if _DIGITS.fullmatch(w):
        body = w.lstrip("-\u2212")
        if body in (".", ""):
            return None
        return sign * float(body)
    return None


def hyphen_fraction(w: str) -> float | None:
    """'three-quarters' -> 0.75, 'one-half' -> 0.5, 'three-quarter' -> 0.75 (a lower-cased word)."""
    count, _, part = w.partition("-")
    if part in FRACTION_WORDS and count in _ONES and _ONES[count] > 0:
        return _ONES[count] * FRACTION_WORDS[part]
    return None


def is_fraction_token(word: str) -> bool:
    """True for tokens that denote a proper fraction: '1/2', '½', 'half', 'quarter'."""
    w = word.lower()
    return bool(_FRACTION.fullmatch(w)) or w in _UNICODE_FRACTIONS or w in FRACTION_WORDS


def _is_word_number(w: str) -> bool:
    """An integer in words: "fifteen", "twenty-five" (not "three-quarters")."""
    return w in _ONES or w in _TENS or (  # w[0]: "-5", "-1e400" are signed digits, no words
        "-" in w and w[0].isalpha() and number_value(w) is not None and hyphen_fraction(w) is None)


def read_number(words: list[str], i: int) -> tuple[float, int] | None:
    """Read the longest number phrase starting at words[i] (lower-cased words).

    Returns (value, j) with words[i:j] consumed, or None when words[i] starts no number.
    Handles "one hundred and twenty", "two point five", "fifteen and half", "one and a half",
    "1 1/2", "1 and 1/2", "three quarters (of an)", "a half", "half a", "a couple of".
    "a"/"an" followed by a unit is left to the caller.
    """
    n = len(words)
    w = words[i]
    if w[:1].isdigit():  # "15", "1,200", "2.5e1": none of the word forms below starts with a digit
        base = number_value(w)
        if base is None:
            return None
        return _read_tail(words, base, i + 1)
    # "a half", "a quarter", "a couple of", "a dozen"
    if w in ("a", "an", "one") and i + 1 < n and words[i + 1] in _ONE_PART:
        value, j = FRACTION_WORDS[words[i + 1]], i + 2
        return value, _skip_of_an(words, j)
    if w in ("a", "an") and i + 1 < n and words[i + 1] in _VAGUE:
        j = i + 2
        if j < n and words[j] == "of":
            j += 1
        return _VAGUE[words[i + 1]], j
    if w in ("a", "an") and i + 1 < n and words[i + 1] in _SCALES:  # "a hundred grams"
        return _read_word_integer(words, i + 1)
    if w in ("half", "quarter"):  # "half a kilo", "half of a kilo", "quarter inch"
        j = i + 1
        if j < n and words[j] in ("a", "an"):
            return FRACTION_WORDS[w], j + 1
        return FRACTION_WORDS[w], _skip_of_an(words, j)
    if w == "point" and i + 1 < n and _ONES.get(words[i + 1], 10) < 10:  # "point five cm": a decimal
        return _read_tail(words, 0.0, i)  # said aloud; not "point 5" ("a point 2 cm from the end")
    base = number_value(w)
    if base is None or w in FRACTION_WORDS:
        return None
    if "-" in w and hyphen_fraction(w) is not None:  # "three-quarters (of an)", as "three quarters"
        return base, _skip_of_an(words, i + 1)
    j = i + 1
    if _is_word_number(w):
        base, j = _read_word_integer(words, i)
    return _read_tail(words, base, j)


def _read_tail(words: list[str], base: float, j: int) -> tuple[float, int]:
    """The number `base` read up to words[j], with what follows it: a decimal ("two point five"),
    a fraction ("1 1/2", "fifteen and half") or parts ("three quarters")."""
    n = len(words)
    # fast path: only these next words start a decimal, fraction or parts tail (see below)
    if j >= n or (words[j] not in _TAIL_STARTERS and "/" not in words[j] and words[j] not in _UNICODE_FRACTIONS):
        return base, j
    if not math.isfinite(base):  # "1e400 1/2": no tail (int() below would raise); dropped later
        return base, j
    # decimals said aloud: "two point five"
    if j + 1 < n and words[j] == "point" and words[j + 1].isdigit():
        base, j = float(f"{int(base)}.{words[j + 1]}"), j + 2
    elif j + 1 < n and words[j] == "point" and words[j + 1] in _ONES:
        digits = ""
        k = j + 1
        while k < n and words[k] in _ONES and _ONES[words[k]] < 10:
            digits += str(_ONES[words[k]])
            k += 1
        if digits:
            base, j = float(f"{int(base)}.{digits}"), k
    # fractional tail: "1 1/2", "fifteen and half", "one and a half", "two and three quarters"
    frac, k = _read_fraction_tail(words, j)
    if frac is not None and base == int(base):
        return base + frac, k
    # "three quarters (of an)" where base counts parts; "three quarter inch" (the spaced
    # "three-quarter") too: a count of two or more parts
    if j < n and (words[j] in _PARTS or (words[j] in COUNTED_PART and _is_part_count(base))):
        return base * FRACTION_WORDS[words[j]], _skip_of_an(words, j + 1)
    return base, j


def _is_part_count(value: float) -> bool:
    """2 to 9: the counts that make "quarter" or "third" a count of parts ("three quarter inch")."""
    return value == int(value) and 2 <= value <= 9


def _skip_of_an(words: list[str], j: int) -> int:
    # "three quarters of an inch", "half of a kilo"
    if j + 1 < len(words) and words[j] == "of" and words[j + 1] in ("a", "an"):
        return j + 2
    return j


def _read_fraction_tail(words: list[str], j: int) -> tuple[float | None, int]:
    n = len(words)
    k = j
    if k < n and words[k] == "and":
        k += 1
    if k < n and words[k] in ("a", "an", "one") and k + 1 < n and words[k + 1] in _ONE_PART:
        return FRACTION_WORDS[words[k + 1]], _skip_of_an(words, k + 2)
    if k < n and words[k] in ("half", "quarter", "third") and k > j:  # needs the "and"
        return FRACTION_WORDS[words[k]], _skip_of_an(words, k + 1)
    if k < n and (_FRACTION.fullmatch(words[k]) or words[k] in _UNICODE_FRACTIONS):
        v = number_value(words[k])
        if v is not None and 0 < v < 1:
            return v, k + 1
    if k < n and k > j and words[k] in _ONES and k + 1 < n and (
            words[k + 1] in _PARTS or (words[k + 1] in COUNTED_PART and _is_part_count(_ONES[words[k]]))):
        return _ONES[words[k]] * FRACTION_WORDS[words[k + 1]], _skip_of_an(words, k + 2)
    if k < n and k > j and "-" in words[k]:  # "two and three-quarters"
        v = hyphen_fraction(words[k])
        if v is not None and 0 < v < 1:
            return v, _skip_of_an(words, k + 1)
    return None, j


def _read_word_integer(words: list[str], i: int) -> tuple[float, int]:
    """'one hundred and twenty five' -> 125; stops before anything that is not part of it."""
    n = len(words)
    total, current, j = 0, 0, i
    last_was_scale = False
    while j < n:
        w = words[j]
        if w in _ONES or w in _TENS or ("-" in w and _is_word_number(w)):
            v = int(number_value(w))
            # "twenty five" continues; "five twenty" does not
            if current and not (current % 100 >= 20 and current % 10 == 0 and v < 10) and not last_was_scale:
                break
            current += v
            last_was_scale = False
        elif w in _SCALES and (current or j == i):
            current = max(current, 1) * _SCALES[w]
            if w == "thousand":
                total, current = total + current, 0
            last_was_scale = True
        elif w == "and" and last_was_scale and j + 1 < n and (words[j + 1] in _ONES or words[j + 1] in _TENS):
            j += 1
            continue
        else:
            break
        j += 1
    return float(total + current), j


def midpoint(low: float, high: float) -> float:
    """The value a range ("10-12 cm", "between 10 and 12 cm") stands for."""
    return (low + high) / 2.0
