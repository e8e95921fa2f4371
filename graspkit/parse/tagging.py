"""Algorithm 1, first steps: tokenize, Penn Treebank POS tags, lemmatize, stop-word removal.

The tagger is TextBlob's bundled PatternTagger (Brill lexicon + suffix rules, from pattern.en),
called on our own tokens; it ships inside the textblob wheel, so nothing is downloaded and
`nltk.data` is never consulted. Our tokenizer differs from pattern's in the places that matter
for measures: "15cm" and "6-inch" are split, "3-hole" and "12-pack" stay one word, '6"' is 6
inches, "1½" and "1,200" are single numbers.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from .lexicon import (
    DIM_AFTER,
    FRAGILITY,
    HEAVY_WORDS,
    LIGHT_WORDS,
    MATERIALS,
    RIGIDITY,
    SHAPE,
    SOFTENERS,
    STOP_WORDS,
    TEXTURE,
    VAGUE_ADJECTIVES,
    unit_factor,
)
from .numbers import number_value
from .words import FACTS, TOKEN_RE, WordCache, WordFacts

#: texts longer than this are cut (with a warning): a description is a few sentences
MAX_CHARS = 100_000

#: the texts of all tokens of a text, in order (TOKEN_RE without its groups: findall gives strings)
_TOKEN_TEXT_RE = re.compile(re.sub(r"\(\?P<\w+>", "(?:", TOKEN_RE.pattern))
assert _TOKEN_TEXT_RE.groups == 0  # else findall gives tuples
_TOKEN_TEXTS = _TOKEN_TEXT_RE.findall
_SENTENCE_END = frozenset(".!?;")
#: a period after these words is part of the word ("approx. 15 cm", "6 in. long")
_ABBREVIATIONS = frozenset("approx appr ca dia diam in ft lb lbs oz no vs etc mm cm kg gr gm yd fl sq cu e.g i.e".split())
#: marks glued to a number that are units: 6" = 6 inches, 5' = 5 feet, 5# = 5 pounds
_ATTACHED_UNITS = {'"': "inch", "”": "inch", "″": "inch", "'": "foot", "’": "foot", "′": "foot", "#": "pound"}
_MINUS = frozenset("-\u2212")
_FOOT_MARKS = frozenset(mark for mark, unit in _ATTACHED_UNITS.items() if unit == "foot")


@dataclass(slots=True)
class Token:
    """One token of a description; `value` is set on numbers, `unit`/`factor` on measure words."""

    text: str
    lower: str
    start: int
    end: int
    facts: WordFacts  # FACTS[text]; kept in step with `text` by whoever changes it
    tag: str = ""
    lemma: str = ""
    value: float | None = None
    unit: str | None = None  # "length" | "mass" | "other"
    factor: float | None = None  # cm or g per unit
    kind: str | None = None  # dimension word kind ("length", "diameter", ...)
    keep: bool = True  # survives stop-word removal
    glued: bool = False  # joined to the next token by a hyphen ("quarter-inch")


def _token(text: str, lower: str, start: int, end: int) -> Token:
    return Token(text, lower, start, end, FACTS[text])


def _hyphen_parts(parts: list[str], start: int) -> list[Token]:
    """Tokens for the parts of a hyphenated word starting at character ``start``."""
    out, pos = [], start
    for p in parts:
        out.append(_token(p, FACTS[p].lower, pos, pos + len(p)))
        out[-1].glued = True
        pos += len(p) + 1
    out[-1].glued = False
    return out


def _split_compound(text: str, start: int) -> list[Token]:
    """'6-inch' -> 6, inch; '30-cm-long' -> 30, cm, long; '1-1/2-inch' -> 1, -, 1/2, inch;
    '3-hole', '4-in-1' stay one word."""
    parts = text.split("-")
    mixed = "/" in FACTS[parts[1]].lower  # "1-1/2-inch": TOKEN_RE's comp puts a fraction only there
    rest = parts[2:] if mixed else parts[1:]
    if unit_factor(rest[0]) is not None and not any(ch.isdigit() for p in rest for ch in p):
        out = _hyphen_parts(parts, start)
        if mixed:  # the hyphen of a mixed number stays: quantities.merge_ranges reads "1 - 1/2" as 1.5
            out.insert(1, _token("-", "-", out[0].end, out[0].end + 1))
        return out
    return [_token(text, text.lower(), start, start + len(text))]


def _split_word(text: str, start: int) -> list[Token]:
    """'half-inch' -> half, inch; 'six-foot-long' -> six, foot, long; other hyphenated words stay.

    A part in digits follows a range dash, which stays: '10 cm-12 cm' -> cm, -, 12 and
    '10cm-12cm' -> cm, -, 12, cm (quantities.merge_ranges reads "10 cm - 12 cm")."""
    parts = text.split("-")
    if not any(unit_factor(p) for p in parts) or not all(
            unit_factor(p) or number_value(p) is not None or p.lower() in _SPLIT_PARTS or _number_and_unit(p)
            for p in parts):
        return [_token(text, text.lower(), start, start + len(text))]
    out = []
    for tok in _hyphen_parts(parts, start):
        number_unit = _number_and_unit(tok.text)
        if tok.text[0].isdigit() and out:
            out[-1].glued = False
            out.append(_token("-", "-", tok.start - 1, tok.start))
        if number_unit:
            number, unit = number_unit
            out += [_token(number, number, tok.start, tok.start + len(number)),
                    _token(unit, unit.lower(), tok.start + len(number), tok.end)]
        else:
            out.append(tok)
    return out


def _number_and_unit(part: str) -> tuple[str, str] | None:
    """'12cm' -> ('12', 'cm'): digits glued to a unit, a part of a hyphenated word."""
    m = _NUMBER_AND_UNIT.fullmatch(part)
    return m.groups() if m is not None and unit_factor(m.group(2)) else None


_NUMBER_AND_UNIT = re.compile(r"(\d+(?:\.\d+)?)([^\W\d_]+)")


_SPLIT_PARTS = frozenset("and a an quarter half long wide thick tall high deep".split())


def tokenize(text: str) -> list[list[Token]]:
    """Split text into sentences of tokens (sentence ends: . ! ? ; and line breaks)."""
    sentences: list[list[Token]] = []
    current: list[Token] = []
    has_newline = "\n" in text
    find = text.find
    e = 0
    # findall gives the tokens' texts; between two tokens there is only white space (any other
    # character is a "sym" token), so each starts where its text is next found; its kind is the
    # pattern group it matched, a property of the text alone (WordFacts.kind)
    for tok_text in _TOKEN_TEXTS(text):
        prev_end = e
        s = find(tok_text, prev_end)
        e = s + len(tok_text)
        if has_newline and current and "\n" in text[prev_end:s]:
            sentences.append(current)
            current = []
        facts = FACTS[tok_text]
        kind = facts.kind
        if kind == "word":
            if "-" in tok_text:
                current.extend(_split_word(tok_text, s))
                continue
            lower = facts.lower
            if (lower[-1] == "x" and len(tok_text) > 1 and e < len(text) and text[e].isdigit()
                    and unit_factor(tok_text[:-1])):
                current.append(_token(tok_text[:-1], lower[:-1], s, e - 1))
                current.append(_token("x", "x", e - 1, e))
            elif lower[-1] in "²³" and len(tok_text) > 1 and unit_factor(tok_text[:-1]):
                # "cm²" as "cm2": the unit and its power (quantities.tag_units makes it an area)
                current.append(_token(tok_text[:-1], lower[:-1], s, e - 1))
                current.append(_token(tok_text[-1], tok_text[-1], e - 1, e))
            else:
                current.append(Token(tok_text, lower, s, e, facts))
            continue
        if kind == "comp":
            current.extend(_split_compound(tok_text, s))
            continue
        if kind in ("num", "sci"):
            # a minus glued to the number and not after another number is a sign: "-5 g"
            if (current and current[-1].text in _MINUS and current[-1].end == s
                    and (len(current) < 2 or current[-2].end < current[-1].start or current[-2].tag != "num")):
                sign = current.pop()
                tok = _token("-" + tok_text, "-" + facts.lower, sign.start, e)
            else:
                tok = Token(tok_text, facts.lower, s, e, facts)
            tok.tag = "num"  # provisional, replaced by the tagger
            current.append(tok)
            continue
        # symbols
        if tok_text in _ATTACHED_UNITS and current and current[-1].tag == "num" and current[-1].end == s:
            current.append(Token(tok_text, _ATTACHED_UNITS[tok_text], s, e, facts))
            continue
        if tok_text in _FOOT_MARKS and current and current[-1].lower == "foot" and current[-1].end == s \
                and current[-1].text in _FOOT_MARKS:
            # two foot marks are an inch mark ("7''"), as two primes are a double prime (″)
            mark = current[-1].text + tok_text
            current[-1] = Token(mark, "inch", current[-1].start, e, FACTS[mark])
            continue
        if tok_text == "." and current and current[-1].lower in _ABBREVIATIONS and _next_is_lower(text, e):
            current[-1].end = e
            continue
        current.append(Token(tok_text, tok_text, s, e, facts))
        if tok_text in _SENTENCE_END:
            sentences.append(current)
            current = []
    if current:
        sentences.append(current)
    return sentences


def _next_is_lower(text: str, pos: int) -> bool:
    m = TOKEN_RE.search(text, pos)
    return bool(m) and not m.group()[0].isupper()


def pos_tag(words: list[str]) -> list[str]:
    """Penn Treebank tags of one sentence's words, exactly as TextBlob's PatternTagger gives them."""
    if not words:
        return []
    tags = [FACTS[w].tag for w in words]
    tags[0] = FACTS[words[0]].first_tag
    return tags


_NOUN_CONTEXT = frozenset("DT JJ NN NNP CD PRP$ POS".split())
_VERB_LEMMAS = {
    "is": "be", "are": "be", "was": "be", "were": "be", "am": "be", "been": "be", "being": "be",
    "weighs": "weigh", "weighed": "weigh", "weighing": "weigh", "measures": "measure",
    "measured": "measure", "measuring": "measure", "made": "make", "makes": "make", "holds": "hold",
    "held": "hold", "supports": "support", "has": "have", "had": "have", "does": "do", "did": "do",
    "feels": "feel", "felt": "feel", "stands": "stand", "stood": "stand", "comes": "come", "came": "come",
}


@lru_cache(maxsize=8192)
def lemmatize(lower: str, tag: str) -> str:
    """Lemma of a lower-cased word: plural nouns singularized, common verbs to their infinitive."""
    if tag in ("NNS", "NNPS") and len(lower) > 3 and lower.isalpha():
        from textblob.en.inflect import singularize

        return singularize(lower)
    if tag.startswith("VB"):
        if lower in _VERB_LEMMAS:
            return _VERB_LEMMAS[lower]
        if tag == "VBZ" and lower.endswith("s") and len(lower) > 3:
            return lower[:-2] + "y" if lower.endswith("ies") else lower[:-1]
    return lower


#: tags whose words lemmatize may change (plural nouns, verbs); for the others the lemma is the word
_LEMMATIZED = WordCache(lambda tag: tag in ("NNS", "NNPS") or tag.startswith("VB"))


def tag_sentence(tokens: list[Token]) -> None:
    """Fill tag and lemma of each token in place (POS tagging + lemmatization)."""
    n = len(tokens)
    prev = ""
    for i, tok in enumerate(tokens):
        tag = tok.facts.tag if i else tok.facts.first_tag  # pos_tag of the texts
        # The lexicon-only tagger (no Brill context rules) reads "can", "handle", "stick" as verbs
        # everywhere; after a determiner, adjective or noun they are nouns ("a soup can", "a USB
        # stick"). "can" before a verb or "not" stays a modal.
        if prev in _NOUN_CONTEXT:
            if tag == "MD" and tok.lower == "can":
                nxt = tokens[i + 1].facts.tag if i + 1 < n else ""
                if nxt != "VB" and (i + 1 >= n or tokens[i + 1].lower not in ("not", "n't", "also")):
                    tag = "NN"
            elif tag == "VB":
                tag = "NN"
        tok.tag = prev = tag
        tok.lemma = lemmatize(tok.lower, tag) if _LEMMATIZED[tag] else tok.lower
    for i, tok in enumerate(tokens):
        if tok.tag in _MISREAD_HEAD_TAGS and tok.lower not in _PREDICATE_WORDS and _heads_noun_phrase(tokens, i):
            tok.tag, tok.lemma = "NN", tok.lower


# The lexicon gives many object names only an adjective or past-tense reading ("key", "remote",
# "orange", "t-shirt" JJ; "saw" VBD). Such a word is the noun it names when it ends a noun phrase
# that a determiner opens: "a key", "a house key", "a brass key with a ring", "a saw, 30 cm".
# A quality or dimension word there is a predicate ("a bit rough", "a little heavy").
_MISREAD_HEAD_TAGS = frozenset("JJ VBD VBP".split())
_PREDICATE_WORDS = frozenset(TEXTURE) | frozenset(RIGIDITY) | frozenset(FRAGILITY) | frozenset(SHAPE) | \
    LIGHT_WORDS | HEAVY_WORDS | frozenset(DIM_AFTER) | VAGUE_ADJECTIVES
#: tags of the words between a determiner and the head of its noun phrase
_MODIFIER_TAGS = frozenset("JJ JJR JJS NN NNS NNP NNPS VBN VBG CD".split())
#: tags of a word that cannot continue a noun phrase: a preposition or a verb
_AFTER_PHRASE_TAGS = frozenset("IN TO VBZ VBD VBP MD".split())
_AFTER_PHRASE_MARKS = frozenset(".!?;:()[]-–—")
#: after a comma, these continue a list of adjectives: "a shiny, smooth ball"
_LIST_GOES_ON_TAGS = frozenset("JJ JJR JJS RB VBN VBG CC".split())


def _heads_noun_phrase(tokens: list[Token], i: int) -> bool:
    """Whether tokens[i] ends a noun phrase a determiner opens (see _MISREAD_HEAD_TAGS)."""
    k = i - 1
    while k >= 0 and tokens[k].tag in _MODIFIER_TAGS:
        if tokens[k].lower in SOFTENERS:  # "a bit awkward"
            return False
        k -= 1
    if k < 0 or tokens[k].tag not in ("DT", "PRP$"):
        return False
    n = len(tokens)
    if i + 1 == n:
        return True
    nxt = tokens[i + 1]
    if nxt.tag in _AFTER_PHRASE_TAGS or nxt.text in _AFTER_PHRASE_MARKS:
        return True
    if nxt.text == ",":
        return i + 2 == n or tokens[i + 2].tag not in _LIST_GOES_ON_TAGS or _names_material(tokens, i + 2)
    # "a key 5 cm long", "a remote 20 cm": the head's size; not "a whopping 5 kg dumbbell", "an
    # extra 5 cm of cord", where the measure and the word before it modify what follows
    if nxt.tag != "CD" or i + 2 == n or unit_factor(tokens[i + 2].text) is None:
        return False
    return i + 3 == n or tokens[i + 3].lower in DIM_AFTER or tokens[i + 3].text in _AFTER_PHRASE_MARKS \
        or tokens[i + 3].text == ","


def _names_material(tokens: list[Token], k: int) -> bool:
    """Whether the words from tokens[k] on are adjectives ending in a material noun: "(a remote,)
    black plastic", which describes the thing before the comma, not another noun of a list of
    adjectives ("a shiny, smooth ball")."""
    head = None  # the phrase's last noun
    while k < len(tokens) and (tokens[k].tag in _LIST_GOES_ON_TAGS or tokens[k].tag.startswith("NN")):
        if tokens[k].tag.startswith("NN"):
            head = tokens[k]
        k += 1
    return head is not None and head.lower in MATERIALS


def mark_stop_words(tokens: list[Token]) -> None:
    """Stop-word removal that keeps what matters: numbers, units, dimension words, "more than",
    "about", prepositions and nouns ("can" the noun stays, "can" the modal goes)."""
    n = len(tokens)
    for i, tok in enumerate(tokens):
        if tok.lower not in STOP_WORDS or tok.tag in ("CD", "NNU", "NNM", "NNV", "JJD", "NND"):
            continue
        if tok.tag.startswith("NN") and tok.lower not in ("it", "this", "that", "something", "'s"):
            continue
        if tok.lower in ("a", "an") and i + 1 < n and tokens[i + 1].lemma == "side":
            continue  # "5 cm a side"
        tok.keep = False
