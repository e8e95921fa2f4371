"""Facts about one token's text, computed once per distinct text and shared by all readers.

A token's Penn tag (TextBlob's bundled PatternTagger), its lower case, whether it has digits or
letters, may start a number phrase or is a measure word: each is a pure function of the text,
so `FACTS[text]` computes them once and every later token with that text reads attributes.

Speed: the readers used to look these up in separate caches (and functools.lru_cache relinks
its recency list on every hit). Right after other code has run - the benchmark's quantulum3
blocks, or any caller's own work - each of those lookups is a few cache misses, and tagging
became the costliest step of a parse; one lookup per token touches a few lines of memory instead.

    >>> f = FACTS["Mug"]  # a title-case word: NNP, but first in a sentence its lower form's tag
    >>> f.lower, f.tag, f.first_tag, f.has_digit
    ('mug', 'NNP', 'NN', False)
"""

from __future__ import annotations

import re
from collections.abc import Callable, Hashable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from .lexicon import OTHER_UNITS, unit_factor
from .numbers import NUMBER_STARTERS, number_value

_FRACS = "½¼¾⅓⅔⅛⅜⅝⅞⅕"
#: U+2044 FRACTION SLASH, as in "2⁄3": a token's lower form has "/" for it (so readers look for "/" only)
FRACTION_SLASH = "\u2044"
#: what a token is (tagging.tokenize); the group that matches is the token's kind
TOKEN_RE = re.compile(
    r"(?P<sci>\d+(?:\.\d+)?[eE][-+]?\d+)"  # "2.5e1" is one number, not 2.5, "e", 1
    # a number glued to a word: "6-inch", "3-hole"; also a fraction or mixed number, "1/2-inch",
    # "1½-inch", "½-inch", "1-1/2-inch" (tagging._split_compound splits off a unit)
    rf"|(?P<comp>(?:\d+(?:\.\d+)?|\d+(?:-\d+)?[/{FRACTION_SLASH}]\d+|\d*[{_FRACS}])-[^\W\d_][^\W_]*(?:-[^\W_]+)*)"
    rf"|(?P<num>\d+(?:[.,]\d+)*(?:[/{FRACTION_SLASH}]\d+)?[{_FRACS}]?|\.\d+|[{_FRACS}])"
    r"|(?P<word>[^\W\d_]+(?:['’][^\W\d_]+)*(?:-[^\W_]+)*)"
    r"|(?P<sym>\S)"
)

#: a WordCache is emptied when it holds this many words: far above the vocabulary of
#: descriptions, and it bounds memory on pathological input (a megabyte of distinct garbage)
MAX_WORDS = 1 << 15


class WordCache(dict):
    """``cache[word]`` is ``fn(word)`` for a pure `fn`, computed once per word.

    A hit is one dict lookup; when `maxsize` words are held the cache is emptied (the results
    never depend on what is cached, `fn` being pure).
    """

    __slots__ = ("fn", "maxsize")

    def __init__(self, fn: Callable[[Any], Any], maxsize: int = MAX_WORDS):
        super().__init__()
        self.fn, self.maxsize = fn, maxsize

    def __missing__(self, key: Hashable) -> Any:
        if len(self) >= self.maxsize:
            self.clear()
        value = self[key] = self.fn(key)
        return value


@lru_cache(maxsize=1)
def _pattern_parser():
    # Imported lazily: textblob pulls in nltk (slow import); the lexicon loads on first use.
    from textblob.en import parser

    return parser


# TextBlob's English parser calls pattern's find_tags without context rules or a language
# model, so each word's tag depends only on the word and on whether it is the sentence's first
# (only there is the lower-cased form looked up too): lexicon, else NNP for a title-case word,
# CD for digits, else the suffix rules. Tags can therefore be kept per word, not per sentence.
def first_word_tag(word: str) -> str:
    """PatternTagger's tag of `word` as the first word of a sentence."""
    return _pattern_parser().find_tags([word])[0][1]


def word_tag(word: str) -> str:
    """PatternTagger's tag of `word` anywhere but first in a sentence."""
    return _pattern_parser().find_tags(["", word])[1][1]


def may_start_number(lower: str) -> bool:
    """A lower-cased word numbers.read_number may start at ("a", "half", "15", "fifteen")."""
    return lower in NUMBER_STARTERS or number_value(lower) is not None


def is_measure_word(lower: str) -> bool:
    """A lower-cased word that is a unit in some spelling or case, or another measure word (ml)."""
    return unit_factor(lower) is not None or lower in OTHER_UNITS


@dataclass(frozen=True, slots=True)
class WordFacts:
    """What the readers need to know about one token text (see the module docstring).

    may_start_number and measure_word are of `lower`; a token whose lower form is not its
    text's (the inch of '6"') uses MAY_START_NUMBER / IS_MEASURE_WORD of its own lower form.
    """

    lower: str
    kind: str | None  # TOKEN_RE's group matching the whole text; None if the text is no token
    tag: str
    first_tag: str
    has_digit: bool  # str.isdigit of a character: also "²"
    has_alpha: bool
    may_start_number: bool
    measure_word: bool


def _kind(text: str) -> str | None:
    # A token's text, matched alone, matches the same group as it did in its description: an
    # earlier group failing there cannot match a prefix of the text, and the group that matched
    # takes the same path (TOKEN_RE has no lookaround or anchors).
    m = TOKEN_RE.match(text)
    return m.lastgroup if m is not None and m.end() == len(text) else None


def _facts(text: str) -> WordFacts:
    lower = text.lower().replace(FRACTION_SLASH, "/")
    if lower == text:
        lower = text  # the cache's own key: a token's lower form is then memory already read
    return WordFacts(lower, _kind(text), word_tag(text), first_word_tag(text), any(ch.isdigit() for ch in text),
                     any(ch.isalpha() for ch in text), may_start_number(lower), is_measure_word(lower))


FACTS = WordCache(_facts)
MAY_START_NUMBER = WordCache(may_start_number)
IS_MEASURE_WORD = WordCache(is_measure_word)
