"""graspkit.parse.words: per-text facts (tags, kind, digits) are what the sentence-level code would compute."""

from hypothesis import given, settings
from hypothesis import strategies as st

from graspkit.parse.lexicon import OTHER_UNITS, unit_factor
from graspkit.parse.numbers import NUMBER_STARTERS, number_value
from graspkit.parse.words import FACTS, TOKEN_RE, WordCache, _pattern_parser

_WORDS = ["A", "a", "The", "calculator", "Calculator", "plastic", "can", "weighs", "15", "15.5", "1,200", "½",
          "cm", "CM", "inches", "Inches", "x", "-", ",", ".", "(", "'", '"', "USB", "iPhone", "running", "quickly",
          "3-hole", "twenty-five", "Stainless", "steel", "hi-fi", "made", "of", "soap", "2.5e1", "E", "über", "é"]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.sampled_from(_WORDS) | st.text(min_size=1, max_size=8), min_size=1, max_size=25))
def test_tags_per_word_equal_tagging_the_sentence(words):
    """PatternTagger tags a word from the word alone (and whether it is first): caching per text is exact."""
    theirs = [tag for _, tag in _pattern_parser().find_tags(list(words))]
    ours = [FACTS[w].first_tag if i == 0 else FACTS[w].tag for i, w in enumerate(words)]
    assert ours == theirs


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=60) | st.lists(st.sampled_from(_WORDS), max_size=20).map(" ".join))
def test_kind_of_a_token_text_is_the_group_it_matched(text):
    for m in TOKEN_RE.finditer(text):
        assert FACTS[m.group()].kind == m.lastgroup


@given(st.sampled_from(_WORDS) | st.text(max_size=6))
def test_facts_of_a_text(text):
    f = FACTS[text]
    lower = text.lower().replace("\u2044", "/")  # the fraction slash reads as "/"
    assert f.lower == lower
    assert f.has_digit == any(ch.isdigit() for ch in text) and f.has_alpha == any(ch.isalpha() for ch in text)
    assert f.may_start_number == (lower in NUMBER_STARTERS or number_value(lower) is not None)
    assert f.measure_word == (unit_factor(lower) is not None or lower in OTHER_UNITS)


def test_word_cache_is_bounded_and_recomputes_after_clearing():
    calls = []
    cache = WordCache(lambda w: calls.append(w) or len(w), maxsize=3)
    assert [cache[w] for w in ("a", "bb", "a", "ccc")] == [1, 2, 1, 3]
    assert calls == ["a", "bb", "ccc"] and len(cache) == 3
    assert cache["dddd"] == 4 and len(cache) == 1  # full: emptied, then the new word
    assert cache["a"] == 1 and calls[-1] == "a"
