"""Object descriptions to features (the paper's Algorithm 1).

    >>> from graspkit.parse import parse
    >>> r = parse("A scientific calculator with plastic body. It is about fifteen and half "
    ...           "centimeters long, 8 centimeters wide and appears to be more than one and half "
    ...           "centimeters thick.")
    >>> r.label, r.stated.a_cm, r.stated.b_cm, r.stated.c_cm, r.stated.material
    ('scientific calculator', 15.5, 8.0, 1.5, 'plastic')

Pipeline: tokenize, POS-tag, lemmatize, stop words (tagging.py) -> numbers, units, ranges,
dimension words (quantities.py, numbers.py) -> chunking (chunking.py) -> quantitative chunks to
numbers (measures.py) and dimensions a >= b >= c (dimensions.py) -> qualitative chunks to
categories and the label (qualities.py) -> DataImputation from knowledge-base priors (impute.py).
"""

from __future__ import annotations

from operator import attrgetter

from ..exceptions import ParseError
from ..features import FEATURES, ObjectFeatures
from .dimensions import assign_dimensions
from .impute import Priors, default_priors, impute
from .measures import LENGTH_RANGE_CM, MASS_RANGE_G, choose_mass, read_measures
from .qualities import read_qualities
from .quantities import annotate
from .result import JSON_KEYS, ParseResult
from .tagging import MAX_CHARS, mark_stop_words, tag_sentence, tokenize

__all__ = ["JSON_KEYS", "ParseResult", "Priors", "parse", "prepare", "warm_up"]

_MAX_WARNINGS = 20
_all_features = attrgetter(*FEATURES)
#: effective densities (g/cm³) beyond these mean the stated mass and size disagree
_DENSITY_RANGE = (0.001, 25.0)


def prepare(text: str) -> list:
    """Algorithm 1's first steps on each sentence: tokenize, POS-tag, number and unit
    annotation, stop-word marking (the input of the measure and quality readers)."""
    sentences = []
    all_caps = text.isupper()  # "COFFEE BEANS 500G": "G" is the gram there only (quantities._unit_of)
    for sentence in tokenize(text):
        tag_sentence(sentence)
        sentence = annotate(sentence, all_caps)
        mark_stop_words(sentence)
        sentences.append(sentence)
    return sentences


def parse(text: str, *, impute_missing: bool = True, priors: Priors | None = None) -> ParseResult:
    """Parse one description into a `ParseResult`.

    impute_missing: fill missing features from knowledge-base priors (`priors`, default: the
    shipped knowledge base). Raises ParseError only when `text` is not a string.
    """
    if not isinstance(text, str):
        raise ParseError(f"a description must be text (str), got {type(text).__name__}: {text!r:.80}")
    warnings: list[str] = []
    if len(text) > MAX_CHARS:
        warnings.append(f"description is {len(text)} characters long; only the first {MAX_CHARS} were read")
        text = text[:MAX_CHARS]
    sentences = prepare(text)

    measures, measure_warnings = read_measures(text, sentences)
    warnings += measure_warnings
    qualities = read_qualities(sentences)
    a, b, c = assign_dimensions([m for m in measures if m.quantity == "length"], qualities.cues, warnings)
    mass = choose_mass(text, [m for m in measures if m.quantity == "mass"], warnings)
    # positional, in FEATURES order (a_cm, b_cm, c_cm, mass_g, shape, material, rigidity, texture, fragility)
    stated = ObjectFeatures(a, b, c, mass, qualities.shape, qualities.material, qualities.rigidity,
                            qualities.texture, qualities.fragility)
    if None not in (a, b, c, mass):
        rho = mass / (a * b * c)
        if not _DENSITY_RANGE[0] <= rho <= _DENSITY_RANGE[1]:
            warnings.append(f"stated mass and size disagree: {rho:.3g} g/cm³ is outside "
                            f"{_DENSITY_RANGE[0]:g}-{_DENSITY_RANGE[1]:g} g/cm³")
    if not text or text.isspace():  # nothing but white space (what str.strip removes)
        warnings.append("no text to parse")
    elif qualities.label is None and all(getattr(stated, f) is None for f in FEATURES):
        warnings.append(f"no object or feature found in {text[:60]!r}")
    features, imputed = stated, ()
    if impute_missing and None in _all_features(stated):  # stated.missing(), without a generator
        features, imputed = impute(stated, priors or default_priors(), qualities.mass_hint)
        warnings += _implausible_guesses(features, imputed)
    if len(warnings) > _MAX_WARNINGS:  # a pathological text must not yield a megabyte of warnings
        warnings = warnings[:_MAX_WARNINGS] + [f"... and {len(warnings) - _MAX_WARNINGS} more warnings"]
    return ParseResult(qualities.label, features, stated, imputed, tuple(warnings))


def _implausible_guesses(features: ObjectFeatures, imputed: tuple[str, ...]) -> list[str]:
    """An imputed size or mass outside the range a stated one must lie in (a stated one there
    is dropped): scaled from a huge stated size, the guess is no better than the statement."""
    out = []
    for name in imputed:
        lo, hi, unit = (*MASS_RANGE_G, "g") if name == "mass_g" else (*LENGTH_RANGE_CM, "cm")
        value = getattr(features, name)
        if name in ("a_cm", "b_cm", "c_cm", "mass_g") and value is not None and not lo <= value <= hi:
            out.append(f"imputed {name} {value:g} {unit} is outside the plausible {lo:g}-{hi:g} {unit}")
    return out


def warm_up() -> None:
    """Load the tagger lexicon, the grammars and the priors now instead of on the first call."""
    parse("A 10 cm long wooden box weighing 200 g.")
