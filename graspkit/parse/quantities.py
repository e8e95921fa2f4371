"""Domain tags on top of the Penn tags: numbers merged to one CD token with its value, units,
compound measures ("5 ft 3 in", "1 lb, 4 oz") folded into one number, ranges, "x"/"by"
separators and dimension words.

Tags added (Penn-compatible prefixes, so Algorithm 1's <NN.?> and <JJ.?> still match them):
NNU length unit, NNM mass unit, NNV other measure (ml, fl oz, cm², mAh), XBY the "x" of
"15 x 8 x 2 cm", JJD a dimension word after a measure ("long"), NND a dimension noun
("diameter", "side").
"""

from __future__ import annotations

import math

from .lexicon import (
    AFTER_NUMBER_UNITS,
    DIM_AFTER,
    DIM_NOUN,
    OTHER_UNITS,
    UNIT_COMPOUNDS,
    WEIGHT_WORDS,
    unit_factor,
)
from .numbers import COUNTED_PART, is_fraction_token, midpoint, number_value, read_number
from .tagging import Token
from .words import FACTS, IS_MEASURE_WORD, MAY_START_NUMBER

_RANGE_WORDS = frozenset("- – — to or".split())
_SEPARATORS = frozenset("x × * by".split())
_FRACTION_PARTS = frozenset("half quarter quarters third thirds fifth fifths eighth eighths tenth tenths".split())
#: every lower-cased word that tag_measure_words may tag; "=" and ":" are symbols, lower == text
_MEASURE_WORDS = _SEPARATORS | frozenset(DIM_AFTER) | frozenset(DIM_NOUN) | frozenset(("around", "=", ":"))
#: words before a unit that make it a volume or an area ("16 fl oz", "100 square cm")
_MEASURE_PREFIXES = frozenset("fl fluid square sq cubic cu".split())
_QUOTES = frozenset(('"', "”", "″", "'", "’", "′", "#", "''", "’’", "′′"))  # '' is an inch mark (tagging.tokenize)
#: after a number, "in" is a preposition when one of these follows ("2 in the box", "7 in diameter")
_IN_IS_PREPOSITION_BEFORE = frozenset("the a an each all total it its one his her this that".split()) | frozenset(DIM_NOUN)
#: unit symbols that are units in an all-caps text only (see _unit_of)
_CAPITALS = frozenset(("M", "G", "ST"))
#: words that make the number after them negative ("minus 5 cm", as "-5 cm"); after "plus"
#: ("plus or minus 2 mm") "minus" is a tolerance's, as before
_SIGN_WORDS = frozenset(("minus", "negative"))
_TON_KINDS = frozenset(("metric", "short", "long"))


def _is_fraction_phrase(tok: Token) -> bool:
    """'a half', 'three quarters', '1/2': the tail of "an inch and three quarters"."""
    return tok.value is not None and 0 < tok.value < 1 and (
        "/" in tok.lower or any(w in _FRACTION_PARTS for w in tok.lower.split()))


def _in_unit_compound(toks: list[Token], k: int) -> bool:
    """A unit word toks[k] that is part of a name after no number: "a foot pump", "a pound cake"
    (`UNIT_COMPOUNDS`). A closed list, since the words alone cannot tell these from measures
    before a noun: "a kilo bag of rice", "a meter stick", "an inch cube"."""
    prev = toks[k - 1] if k else None
    nxt = toks[k + 1] if k + 1 < len(toks) else None
    if nxt is None or prev is not None and prev.tag == "CD":
        return False
    return (toks[k].lower, nxt.lemma) in UNIT_COMPOUNDS or (toks[k].lower, nxt.lower) in UNIT_COMPOUNDS


def _unit_of(toks: list[Token], i: int, all_caps: bool) -> tuple[str, float] | None:
    tok, prev = toks[i], toks[i - 1] if i else None
    nxt = toks[i + 1] if i + 1 < len(toks) else None
    if tok.text in _QUOTES:
        return unit_factor(tok.lower) if tok.lower in ("inch", "foot", "pound") else None
    if tok.lower in AFTER_NUMBER_UNITS:
        if prev is None or prev.tag != "CD":
            return None
        if tok.lower == "st" and prev.end == tok.start and prev.text.isdigit() and prev.text[-1:] == "1" \
                and prev.text[-2:] != "11":
            return None  # "1st", "21st": an ordinal (but "11st" is eleven stone)
        if tok.lower.startswith("stone") and not any(t.lower in WEIGHT_WORDS for t in toks[max(0, i - 4):i - 1]) \
                and (tok.lower == "stones" or nxt is not None and nxt.tag[:2] in ("NN", "JJ")):
            # "a 3 stone ring", "a ring with 3 stones" count stones; the unit's plural is "stone"
            # ("weighs 12 stone"), and "stones" is one only after a weight word ("weighs 3 stones")
            return None
        if tok.text in _CAPITALS:
            # the symbols are m and g; "M" and "G" are units only where the case says nothing,
            # in an all-caps text ("COFFEE BEANS 500G", "1.5 M LONG"), which reads as its lower
            # case would; elsewhere "64 G", "3M", "5G" are no metres or grams
            return unit_factor(tok.lower) if all_caps else None
        if tok.lower.startswith("in") and nxt is not None and (
                nxt.lower in _IN_IS_PREPOSITION_BEFORE or nxt.tag == "CD" or number_value(nxt.lower) is not None):
            return None
    return unit_factor(tok.text)


def _number_token(toks: list[Token], i: int, j: int, value: float | None, tag: str = "CD") -> Token:
    if j == i + 1:  # one word: the token itself becomes the number (nothing else refers to it yet)
        tok = toks[i]
        tok.lower = tok.lemma = tok.facts.lower
        tok.tag, tok.value = "CD", value
        return tok
    text = " ".join([t.text for t in toks[i:j]])
    lower = text.lower()
    return Token(text, lower, toks[i].start, toks[j - 1].end, FACTS[text], tag=tag, lemma=lower, value=value)


def merge_numbers(toks: list[Token]) -> list[Token]:
    """Collapse number phrases into one CD token: "fifteen and half" -> CD(15.5), "an inch" -> CD(1) inch;
    also "metric tons" after a number into one word (a unit of lexicon.EXTRA_MASS_G)."""
    words = [t.lower for t in toks]
    out: list[Token] = []
    i, n = 0, len(toks)
    while i < n:
        w = words[i]
        facts = toks[i].facts
        if facts.may_start_number if facts.lower == w else MAY_START_NUMBER[w]:
            if w in ("a", "an") and i + 1 < n and words[i + 1] not in AFTER_NUMBER_UNITS \
                    and unit_factor(toks[i + 1].text) and not _in_unit_compound(toks, i + 1):
                out.append(_number_token(toks, i, i + 1, 1.0))
                i += 1
                continue
            r = read_number(words, i)
            if r is not None:
                value, j = r
                if j - 1 > i and words[j - 1] in COUNTED_PART and toks[j - 1].glued:
                    # "three quarter-inch bolts": the hyphen binds "quarter" to its unit, so three
                    # counts things - if it is a count right before "quarter"; in "a quarter-inch"
                    # and "one and a quarter-inch" the words before it are part of the number
                    count = read_number(words[:j - 1], i)
                    if count is not None and count[1] == j - 1:
                        value, j = count
                if out and out[-1].lower in _SIGN_WORDS and "plus" not in words[max(0, i - 3):i - 1]:
                    # "minus 5 cm" is "-5 cm" (dropped with a warning, measures.py), not 5 cm
                    out.pop()
                    i, value = i - 1, -abs(value)
                out.append(_number_token(toks, i, j, value))
                i = j
                continue
        if w in _TON_KINDS and i + 1 < n and words[i + 1] in ("ton", "tons") and out and out[-1].tag == "CD":
            out.append(_number_token(toks, i, i + 2, None, "NN"))
            i += 2
            continue
        tok = toks[i]
        if tok.tag == "CD":  # "15.5.2019", a lone "HUNDRED": the tagger's CD, but no value we can read
            tok.tag = "NN"
        out.append(tok)
        i += 1
    return out


def tag_units(toks: list[Token], all_caps: bool | None = None) -> None:
    """Mark unit words (NNU/NNM/NNV) and fold "and a half" into the preceding measure.

    all_caps: whether the text has no lower-case letter (see `_unit_of`); None: whether this
    sentence has none."""
    n = len(toks)
    has_and = False
    for i, tok in enumerate(toks):
        lower = tok.lower
        facts = tok.facts
        if not (facts.measure_word if facts.lower == lower else IS_MEASURE_WORD[lower]):  # fast path: most words are no measure word in any spelling or case
            has_and = has_and or lower == "and"
            continue
        prev = toks[i - 1] if i else None
        nxt = toks[i + 1] if i + 1 < n else None
        if all_caps is None and tok.text in _CAPITALS:  # only these need it: decided once, when met
            all_caps = " ".join([t.text for t in toks]).isupper()
        u = _unit_of(toks, i, bool(all_caps))
        if u is not None and _in_unit_compound(toks, i):
            continue  # "a foot pump": no unit, none to lend to "30 long" either
        if u is not None:
            tok.unit, tok.factor = u
            tok.tag = "NNU" if u[0] == "length" else "NNM"
            if prev is not None and prev.lower in _MEASURE_PREFIXES:
                tok.tag, tok.unit = "NNV", "other"  # "16 fl oz", "100 square cm"
            elif _is_power(tok, nxt, toks[i + 2] if i + 2 < n else None):
                tok.tag, tok.unit = "NNV", "other"  # cm², cm3
                nxt.tag, nxt.value = "SYM", None
        elif prev is not None and prev.tag == "CD" and (
                tok.lower in OTHER_UNITS or tok.text in ("M", "G") and tok.start > prev.end):
            tok.tag, tok.unit = "NNV", "other"  # also "64 G" (of storage) in a mixed-case text
    # "an inch and a half", "a pound and a quarter" ("a half" is already one CD token); only
    # positions two before an "and" can match, and nothing here changes a token's lower form
    for i in [k - 2 for k in range(2, n - 1) if toks[k].lower == "and"] if has_and else ():
        if (toks[i].tag == "CD" and toks[i + 1].tag in ("NNU", "NNM") and toks[i + 2].lower == "and"
                and toks[i + 3].tag == "CD" and _is_fraction_phrase(toks[i + 3])
                and math.isfinite(toks[i].value) and toks[i].value == int(toks[i].value) and (i + 4 >= n or toks[i + 4].tag not in ("NNU", "NNM"))):
            toks[i].value += toks[i + 3].value
            for t in toks[i + 2:i + 4]:
                t.keep, t.tag = False, "DROP"


def _is_power(unit: Token, nxt: Token | None, after: Token | None) -> bool:
    """Whether the digit glued after a unit is its power: "cm2", "m³". Only a length unit has
    one; after a foot mark or before another unit the digit is a number ("5'2\"", "5ft3in")."""
    if nxt is None or nxt.start != unit.end or nxt.text not in ("2", "3", "²", "³"):
        return False
    if unit.unit != "length" or unit.text in _QUOTES:
        return False
    return after is None or after.start != nxt.end or not IS_MEASURE_WORD[after.lower]


def _is_compound(unit: Token, nxt: Token, small: Token, separated: bool) -> bool:
    """Whether "<number> unit [and|,] nxt small" is one measure: the same quantity in a smaller
    unit of the same system, less than one of the larger ("5 ft 3 in", "1 lb, 4 oz", "1 m 20 cm");
    not "10 cm and 5 cm", "15 cm 6 in" (a conversion) or "2 lb 40 oz". Metric measures are
    written with decimals, so a metric pair with "and" or "," is a list of sides: "20 cm, 10
    cm and 5 mm"."""
    if small.tag != unit.tag or nxt.tag != "CD" or nxt.value is None or not small.factor < unit.factor:
        return False
    metric = _is_metric(unit.factor)
    return 0 <= nxt.value * small.factor < unit.factor and metric == _is_metric(small.factor) and not (
        metric and separated)


def _is_metric(factor: float) -> bool:
    # metric units are powers of ten of the cm and the g; inches, feet, ounces, pounds are not
    return abs(math.log10(factor) - round(math.log10(factor))) < 1e-9


def merge_compounds(toks: list[Token]) -> list[Token]:
    """'5 ft 3 in', '5 feet and 3 inches', '1 lb, 4 oz', "5'2\"" -> one number in the first unit
    (5.25 ft); the first unit token then spans the whole measure."""
    out: list[Token] = []
    i, n = 0, len(toks)
    while i < n:
        tok = toks[i]
        out.append(tok)
        if tok.tag == "CD" and tok.value is not None and i + 2 < n and toks[i + 1].tag in ("NNU", "NNM") \
                and math.isfinite(tok.value):
            unit = toks[i + 1]
            separated = toks[i + 2].lower in ("and", ",")
            k = i + 3 if separated else i + 2  # the second number
            if k + 1 < n and _is_compound(unit, toks[k], toks[k + 1], separated):
                tok.value += toks[k].value * toks[k + 1].factor / unit.factor
                unit.end = toks[k + 1].end
                out.append(unit)
                i = k + 2
                continue
            # not separated, the smaller unit may be left out: "5'2" (inches), "1m20" (centimetres)
            after = toks[k + 1] if k + 1 < n else None
            per = None if separated else 12 if _inches_after_foot_mark(unit, toks[k], after) else \
                100 if _centimetres_after_metre(tok, unit, toks[k], after) else None
            if per is not None:
                tok.value += toks[k].value / per
                unit.end = toks[k].end
                out.append(unit)
                i = k + 1
                continue
        i += 1
    return out


def _inches_after_foot_mark(unit: Token, nxt: Token, after: Token | None) -> bool:
    """"5'2 tall": a whole number under 12 glued to a foot mark, with no unit of its own."""
    return (unit.text in _QUOTES and unit.lower == "foot" and nxt.tag == "CD" and nxt.start == unit.end
            and nxt.value is not None and nxt.value == int(nxt.value) and 0 <= nxt.value < 12
            and (after is None or after.tag not in ("NNU", "NNM")))


def _centimetres_after_metre(number: Token, unit: Token, nxt: Token, after: Token | None) -> bool:
    """"1m20": whole metres glued to "m" glued to two digits of centimetres with no unit of their
    own (the European way of writing 1.20 m). Spaced ("1m 20") it is left alone: the number may
    count something ("a 5m 60 LED strip")."""
    return (unit.text == "m" and unit.start == number.end and nxt.start == unit.end
            and number.value == int(number.value) and nxt.tag == "CD" and len(nxt.text) == 2
            and nxt.text.isdigit() and (after is None or after.tag not in ("NNU", "NNM")))


def merge_ranges(toks: list[Token]) -> list[Token]:
    """'10-12 cm', '10 to 12 cm', 'between 10 and 12 cm', '15 cm to 20 cm' -> one CD (midpoint).

    '1-1/2' is the mixed number 1.5. A range may be written high to low ('12-10 cm') with a dash
    or 'to', between comparable values (the second at least half the first); but 'Model 300 - 25
    cm', 'size 10 or 8 cm' and two measures with their units ('15 cm - 10 cm') stay apart.
    """
    out: list[Token] = []
    i, n = 0, len(toks)
    while i < n:
        tok = toks[i]
        if tok.tag == "CD" and tok.value is not None:
            between = bool(out) and out[-1].lower in ("between", "from")
            j = i + 1
            unit_tok = None
            if j < n and toks[j].tag in ("NNU", "NNM"):
                unit_tok, j = toks[j], j + 1
            if j + 1 < n and toks[j + 1].tag == "CD" and toks[j + 1].value is not None and (
                    toks[j].lower in _RANGE_WORDS or (between and toks[j].lower == "and")):
                second = toks[j + 1]
                k = j + 2
                second_unit = toks[k] if k < n and toks[k].tag in ("NNU", "NNM") else None
                v2 = second.value
                if unit_tok is not None and second_unit is not None:
                    if second_unit.unit != unit_tok.unit:
                        out.append(tok)
                        i += 1
                        continue
                    v2 = v2 * second_unit.factor / unit_tok.factor
                elif unit_tok is not None:  # "15 cm to 20" is no range
                    out.append(tok)
                    i += 1
                    continue
                if unit_tok is not None and second_unit.factor != unit_tok.factor:
                    pass  # "15 cm or 6 inches": a conversion, the first value stands
                elif toks[j].lower == "-" and is_fraction_token(second.text) and 0 < v2 < 1 and unit_tok is None:
                    tok.value = tok.value + v2  # 1-1/2
                elif v2 > tok.value >= 0 or (unit_tok is None and toks[j].lower != "or"
                                             and tok.value >= v2 >= tok.value / 2):
                    # high to low ("12-10 cm") only between comparable values: "Model 300 - 25 cm"
                    # and "size 10 or 8 cm" are a number and a measure
                    tok.value = midpoint(tok.value, v2)
                else:
                    out.append(tok)
                    i += 1
                    continue
                tok.text = f"{tok.text} {toks[j].text} {second.text}"
                tok.facts = FACTS[tok.text]
                if between:
                    out[-1].keep = False
                out.append(tok)
                if unit_tok is not None:
                    out.append(unit_tok)
                    i = k + 1  # the second unit is folded into the first
                else:
                    i = j + 2
                continue
        out.append(tok)
        i += 1
    return out


def tag_measure_words(toks: list[Token]) -> None:
    """Mark "x"/"by" between numbers (XBY) and dimension words (JJD after a measure, NND nouns)."""
    # the tail folded into "an inch and a half" is no neighbour: "thick" follows the measure
    toks = [t for t in toks if t.tag != "DROP"]
    n = len(toks)
    for i, tok in enumerate(toks):
        if tok.lower not in _MEASURE_WORDS and tok.lemma not in DIM_NOUN:
            continue  # no branch below applies
        prev = toks[i - 1] if i else None
        nxt = toks[i + 1] if i + 1 < n else None
        if tok.lower in _SEPARATORS and prev is not None and nxt is not None and \
                prev.tag in ("CD", "NNU") and nxt.tag == "CD":
            tok.tag = "XBY"
        elif tok.lower in DIM_AFTER and prev is not None and prev.tag in ("CD", "NNU"):
            tok.tag, tok.kind = "JJD", DIM_AFTER[tok.lower]
        elif tok.lower == "around" and prev is not None and prev.tag == "NNU" and (nxt is None or nxt.tag != "CD"):
            tok.tag, tok.kind = "JJD", "circumference"  # "nine inches around" (not "around 10 cm")
        elif tok.lemma in DIM_NOUN or tok.lower in DIM_NOUN:
            tok.tag, tok.kind = "NND", DIM_NOUN.get(tok.lemma) or DIM_NOUN[tok.lower]
        elif tok.text in ("=", ":"):
            tok.tag = "EQ"


def annotate(toks: list[Token], all_caps: bool | None = None) -> list[Token]:
    """All domain tagging of one (POS-tagged) sentence, in order. all_caps: whether the whole
    text is in capitals (`str.isupper`); None: whether this sentence is."""
    toks = merge_numbers(toks)
    tag_units(toks, all_caps)
    toks = merge_compounds(toks)
    toks = merge_ranges(toks)
    tag_measure_words(toks)
    return toks
