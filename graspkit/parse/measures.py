"""Quantitative chunks to numbers (Algorithm 1's ParseToNumber): lengths in cm, masses in g.

A number becomes a dimension or a mass only through a unit - its own, the one of its triple
("15 x 8 x 2 cm") or, for "8 wide", the nearest length unit of the text. Counts, volumes and
model numbers ("a pack of 12", "500 ml", "3-hole") therefore never become sizes. Conversions
given in brackets ("15 cm (6 in)") are read once; capacities ("holds up to 5 kg", the fluid
ounces of "a 32 oz water bottle") are no masses; implausible values are dropped with a warning.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ..units import canonical_unit
from .chunking import Chunk, chunk_quantities
from .lexicon import (
    AMBIGUOUS_UNITS,
    CAPACITY_WORDS,
    DIM_AFTER,
    DIM_NOUN,
    VESSEL_NOUNS,
    WEIGHT_WORDS,
    unit_factor,
)
from .tagging import Token

#: plausible sizes of a graspable object (cm) and masses (g); outside: dropped with a warning
LENGTH_RANGE_CM = (0.01, 500.0)
MASS_RANGE_G = (0.01, 200_000.0)
_CONVERSION_GAP = frozenset("( ) [ ] / or = , ~ ≈ about approx approximately roughly around ca circa i.e. ie".split())
_CONVERSION_TOLERANCE = 0.12
#: a quantitative chunk needs one of these besides a number (see chunking.QUANT_GRAMMAR)
_CHUNK_TAGS = frozenset("NNU NNM NNV XBY JJD NND".split())
_ZERO_DENOMINATOR = re.compile(r"[-\u2212]?\d+/0+")
#: right after a mass, these make it a capacity ("a 5 kg capacity scale", "5 kg max")
_CAPACITY_AFTER = frozenset("capacity max maximum load limit".split())
#: looking back from a mass for a capacity word stops at these
_WEIGH_VERBS = frozenset("weigh weighs weighed weighing".split())
_CLAUSE_BREAKS = frozenset(", ; ( )".split())
#: a number right after these (or a word or two later: "weighs about 3") is meant to be a mass
_MASS_SLOT_WORDS = _WEIGH_VERBS | frozenset(("weight", "mass"))
#: tags of a word after a number that is read already: a unit or a dimension word
_MEASURE_TAGS = frozenset("NNU NNM NNV JJD NND XBY".split())
#: tags of the words of a noun phrase after a measure ("32 oz wide mouth bottle")
_NOUN_PHRASE_TAGS = frozenset("JJ JJR JJS NN NNS NNP NNPS VBG VBN".split())


@dataclass(frozen=True)
class Measure:
    """One stated length (cm) or mass (g); `dim` is the dimension word bound to it, if any."""

    quantity: str  # "length" | "mass"
    value: float  # cm or g
    dim: str | None
    group: int  # measures of one "A x B x C" share a group; -1 otherwise
    start: int  # character span in the text
    end: int
    text: str


class _Reader:
    """Reads the measures of a whole text; keeps state for unit inheritance and warnings."""

    def __init__(self, text: str, sentences: list[list[Token]]):
        self.text, self.sentences = text, sentences
        self.warnings: list[str] = []
        self.measures: list[Measure] = []
        self._group = 0
        #: all length units of the text, each with whether it measures a number, when first needed
        self._units: list[tuple[Token, bool]] | None = None
        self._consumed: set[int] = set()  # id() of the tokens inside a quantitative chunk

    # -- units ---------------------------------------------------------------------------------
    def _inherited_unit(self, tokens: list[Token], at: int, free: bool = False) -> Token | None:
        """Nearest length unit: first in the same sentence, then anywhere in the text.

        free: only a unit that measures no number of its own, a header such as "(cm)" or "all
        sizes in cm": "20 x 10 x 5 cm" shares its unit, but "a 2x4 board 8 ft long" does not
        lend the feet of "8 ft" to "2x4", another measure."""
        here = [t for k, t in enumerate(tokens) if t.tag == "NNU" and not (free and _measures_a_number(tokens, k))]
        pos = tokens[at].start
        if not here and self._units is None:
            self._units = [(t, _measures_a_number(s, k)) for s in self.sentences for k, t in enumerate(s)
                           if t.tag == "NNU"]
        pool = here or [t for t, measuring in self._units if not (free and measuring)]
        return min(pool, key=lambda t: abs(t.start - pos)) if pool else None

    def _add(self, quantity: str, value: float, dim: str | None, group: int, toks: list[Token]) -> bool:
        """Keep a measure if it is plausible (and say so), else drop it with a warning."""
        lo, hi = LENGTH_RANGE_CM if quantity == "length" else MASS_RANGE_G
        start, end = toks[0].start, toks[-1].end
        snippet = self.text[start:end]
        if lo <= value <= hi:  # false for nan; infinities are out of range
            self.measures.append(Measure(quantity, value, dim, group, start, end, snippet))
            return True
        unit = "cm" if quantity == "length" else "g"
        if not math.isfinite(value):
            self.warnings.append(f"dropped {quantity} {snippet!r}: not a finite number")
        elif value < 0:  # "-5 cm", "minus 5 cm": a sign is never dropped to make it plausible
            self.warnings.append(f"dropped implausible {quantity} {snippet!r} = {value:g} {unit}: "
                                 f"a {'size' if quantity == 'length' else 'mass'} cannot be negative")
        else:
            self.warnings.append(
                f"dropped implausible {quantity} {snippet!r} = {value:g} {unit} (plausible: {lo:g}-{hi:g} {unit})")
        return False

    # -- chunks --------------------------------------------------------------------------------
    def _qty(self, tokens: list[Token], node: Chunk, dim: str | None, group: int = -1) -> None:
        # a number and its unit (the grammar's first stage); "5 ft 3 in" is one number already
        num, unit = [tokens[i] for i in node]
        toks = [num, unit]
        if unit.unit == "length":
            self._add("length", num.value * unit.factor, dim, group, toks)
        elif unit.unit == "mass" and self._add("mass", num.value * unit.factor, None, group, toks) \
                and unit.lower in AMBIGUOUS_UNITS:  # only a kept mass: a dropped one is implausible in any ton
            self.warnings.append(f"read {self.measures[-1].text!r} as US short tons (907.185 kg); a ton may "
                                 "also be a UK long ton (1016.05 kg) or a metric tonne (1000 kg)")

    def _bare(self, tokens: list[Token], i: int, dim: str | None, group: int, span: list[Token]) -> None:
        unit = self._inherited_unit(tokens, i)
        if unit is None and any(t.lower == "in" for t in span):
            # "2.25 in diameter" with no other unit in the text: "in" is the inch
            self._add("length", tokens[i].value * 2.54, dim, group, span)
            return
        if unit is None:
            self.warnings.append(f"ignored {self.text[span[0].start:span[-1].end]!r}: a size without a unit")
            return
        self._add("length", tokens[i].value * unit.factor, dim, group, span)

    def _size(self, tokens: list[Token], node: Chunk, dim: str | None) -> None:
        self._group += 1
        group = self._group
        parts = [p for p in node if type(p) is Chunk or tokens[p].tag != "XBY"]
        units = [tokens[p.leaves()[-1]] for p in parts if type(p) is Chunk]
        unitless = []
        for k, p in enumerate(parts):
            if type(p) is Chunk:
                self._qty(tokens, p, None, group)
                continue
            i = p
            later = [tokens[q.leaves()[-1]] for q in parts[k + 1:] if type(q) is Chunk]
            unit = later[0] if later else (units[-1] if units else self._inherited_unit(tokens, i, free=True))
            if unit is None or unit.unit != "length":
                unitless.append(tokens[i].text)
                continue
            self._add("length", tokens[i].value * unit.factor, None, group, [tokens[i]])
        if unitless:  # one warning for the triple, quoting it whole
            leaves = node.leaves()
            triple = self.text[tokens[leaves[0]].start:tokens[leaves[-1]].end]
            which = "" if len(unitless) == len(parts) else f"{', '.join(map(repr, unitless))} in "
            self.warnings.append(f"ignored {which}{triple!r}: a size without a unit")

    def _dim(self, tokens: list[Token], node: Chunk) -> None:
        # the dimension word is a leaf of the DIM itself (QTY and SIZE hold none)
        dim = None
        for p in node:
            if type(p) is int and (tokens[p].tag == "JJD" or tokens[p].tag == "NND"):
                dim = tokens[p].kind
                break
        for part in node:
            if type(part) is Chunk:
                label = part.label
                if label == "QTY":
                    self._qty(tokens, part, dim)
                elif label == "SIZE":
                    self._size(tokens, part, None)
            elif tokens[part].tag == "CD":
                span = [tokens[i] for i in node.leaves()]
                self._bare(tokens, part, dim, -1, span)

    def read(self) -> None:
        for tokens in self.sentences:
            tags = {t.tag for t in tokens}
            if "CD" not in tags or tags.isdisjoint(_CHUNK_TAGS):
                continue  # no number, or no unit/dimension word/"x": no chunk can form
            for node in chunk_quantities(tokens):
                if type(node) is int:
                    continue  # a leaf outside any chunk
                label = node.label
                n_before = len(self.measures)
                if label == "QTY":
                    self._qty(tokens, node, None)
                elif label == "SIZE":
                    self._size(tokens, node, None)
                elif label == "DIM":
                    self._dim(tokens, node)
                leaves = node.leaves()
                self._consumed.update([id(tokens[i]) for i in leaves])
                for m in self.measures[n_before:]:
                    if m.quantity == "mass" and _is_capacity(tokens, leaves[0], leaves[-1]):
                        self.warnings.append(f"ignored {m.text!r}: a capacity, not the object's mass")
                        self.measures.remove(m)

    def check_unread(self) -> None:
        """Warn on numbers no chunk read: "1/0 in", "1.000,5 g", a number and unit left over."""
        consumed = self._consumed
        for tokens in self.sentences:
            last = len(tokens) - 1
            for i, tok in enumerate(tokens):
                if "/" in tok.lower and _ZERO_DENOMINATOR.fullmatch(tok.lower):
                    self.warnings.append(f"ignored {tok.text!r}: a fraction with a zero denominator")
                    continue
                if id(tok) in consumed:
                    continue
                if tok.tag == "CD" and tok.value is not None and (i == last or tokens[i + 1].tag not in _MEASURE_TAGS):
                    self._check_unit(tokens, i)
                if i >= last or not tok.facts.has_digit:
                    continue
                nxt = tokens[i + 1]
                unreadable = tok.value is None and nxt.lower != "in" and unit_factor(nxt.text) is not None
                if nxt.tag in ("NNU", "NNM") or unreadable:
                    self.warnings.append(f"ignored {self.text[tok.start:nxt.end]!r}: "
                                         f"{'an unreadable number' if tok.value is None else 'a measure'}"
                                         " that fits no size or mass")

    def _check_unit(self, tokens: list[Token], i: int) -> None:
        """Warn on an unread number where a size or a mass belongs, whose unit is no unit we
        know: "3 zorks long", "3 zorks in diameter", "weighs 3 zorks", "weighs about 3". Only
        there: elsewhere a number before a word mostly counts things ("a 12 pack", "2 AA
        batteries", "a 3 seater sofa") and is rightly no feature."""
        words = [t.lower for t in tokens[i + 1:i + 4]] + ["", "", ""]
        nxt = tokens[i + 1] if i + 1 < len(tokens) else None
        word = nxt is not None and nxt.facts.has_alpha and not nxt.facts.has_digit and nxt.tag != "CD"
        if word and (words[1] in DIM_AFTER or words[1] == "in" and words[2] in DIM_NOUN):
            last = tokens[i + 2 if words[1] in DIM_AFTER else i + 3]
            self.warnings.append(f"ignored {self.text[tokens[i].start:last.end]!r}: "
                                 f"{nxt.text!r} is no unit of length the parser knows")
            return
        weigh = next((t for t in tokens[max(0, i - 3):i] if t.lower in _MASS_SLOT_WORDS), None)
        if weigh is None or nxt is not None and nxt.tag == "CD":
            return
        if word:
            self.warnings.append(f"ignored {self.text[weigh.start:nxt.end]!r}: "
                                 f"{nxt.text!r} is no unit of mass the parser knows")
        else:
            self.warnings.append(f"ignored {self.text[weigh.start:tokens[i].end]!r}: a mass without a unit")


def _measures_a_number(tokens: list[Token], k: int) -> bool:
    """Whether the unit tokens[k] is a number's, as in "8 ft" (not a header: "(cm)", "in cm")."""
    return k > 0 and tokens[k - 1].tag == "CD"


def _is_capacity(tokens: list[Token], first: int, last: int) -> bool:
    """Whether the mass of tokens[first:last + 1] is a capacity: "5 kg capacity", "holds up to 5 kg".

    Looking back, a weighing verb, a clause break or another number ends the search ("a 5 kg
    capacity scale weighing 1 kg"), and a capacity word right after a mass is that mass's.
    """
    if last + 1 < len(tokens) and tokens[last + 1].lower in _CAPACITY_AFTER:
        return True
    if canonical_unit(tokens[last].lower) == "oz" and _names_vessel(tokens, last + 1):
        return True
    for k in range(first - 1, max(0, first - 4) - 1, -1):
        t = tokens[k]
        if t.lower in CAPACITY_WORDS:
            return not (k and tokens[k - 1].tag == "NNM")
        if t.tag == "CD" or t.lower in _WEIGH_VERBS or t.lower in _CLAUSE_BREAKS:
            return False
    return False


def _names_vessel(tokens: list[Token], k: int) -> bool:
    """Whether the noun phrase at tokens[k] is headed by a vessel (its last noun): "a 32 oz water
    bottle", "a 16 oz cup" - not "a 16 oz jar of honey", where the ounces weigh the contents."""
    head = None
    while k < len(tokens) and tokens[k].tag in _NOUN_PHRASE_TAGS:
        if tokens[k].tag.startswith("NN"):
            head = k
        k += 1
    if head is None or head + 1 < len(tokens) and tokens[head + 1].lower == "of":
        return False
    return tokens[head].lemma in VESSEL_NOUNS or tokens[head].lower in VESSEL_NOUNS


def _same_values(a: list[float], b: list[float]) -> bool:
    if len(a) != len(b):
        return False
    return all(abs(x - y) <= _CONVERSION_TOLERANCE * max(x, y) for x, y in zip(sorted(a), sorted(b)))


def drop_conversions(text: str, measures: list[Measure]) -> list[Measure]:
    """Remove a measure that repeats the previous one in other units: "15 cm (6 in)", "2 lb / 0.9 kg"."""
    if len(measures) < 2:
        return list(measures)
    # one item per measure or per "A x B x C" group
    items: list[list[Measure]] = []
    for m in measures:
        if m.group >= 0 and items and items[-1][0].group == m.group:
            items[-1].append(m)
        else:
            items.append([m])
    kept: list[list[Measure]] = []
    for item in items:
        prev = kept[-1] if kept else None
        if prev is not None and prev[0].quantity == item[0].quantity:
            gap = text[prev[-1].end:item[0].start]
            words = gap.replace("(", " ( ").replace(")", " ) ").replace("/", " / ").split()
            if words and all(w.lower() in _CONVERSION_GAP for w in words) and \
                    any(w in ("(", "/", "or", "=", "[", "≈") for w in words) and \
                    _same_values([m.value for m in prev], [m.value for m in item]):
                continue
        kept.append(item)
    return [m for item in kept for m in item]


def read_measures(text: str, sentences: list[list[Token]]) -> tuple[list[Measure], list[str]]:
    """All plausible lengths and masses of a text, conversions removed, plus the warnings."""
    reader = _Reader(text, sentences)
    reader.read()
    reader.check_unread()
    return drop_conversions(text, reader.measures), reader.warnings


def choose_mass(sentences_text: str, masses: list[Measure], warnings: list[str]) -> float | None:
    """The object's mass: the one next to a weight word ("weighs", "weight"), else the first."""
    if not masses:
        return None
    if len(masses) == 1:  # the rules below can only choose it, and there are no others to warn about
        return masses[0].value
    lowered = sentences_text.lower()

    def near_weight_word(m: Measure) -> bool:
        before = lowered[max(0, m.start - 30):m.start].split()[-4:]
        return any(w.strip(":,()") in WEIGHT_WORDS for w in before)

    preferred = [m for m in masses if near_weight_word(m)] or masses
    chosen = preferred[0]
    others = {round(m.value, 3) for m in masses} - {round(chosen.value, 3)}
    if others:
        warnings.append(f"several masses stated; used {chosen.text!r}")
    return chosen.value
