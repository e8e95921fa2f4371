"""graspkit.parse.tagging: tokens, Penn tags from TextBlob's bundled tagger, lemmas, stop words."""

import os
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from graspkit.parse.tagging import lemmatize, mark_stop_words, pos_tag, tag_sentence, tokenize


def words(text):
    return [[t.text for t in s] for s in tokenize(text)]


def test_tokenize_measures():
    assert words("15cm x8x2 cm") == [["15", "cm", "x", "8", "x", "2", "cm"]]
    assert words("a 6-inch, 30-cm-long ruler") == [["a", "6", "inch", ",", "30", "cm", "long", "ruler"]]
    assert words("a 3-hole punch, 12-pack, 4-in-1") == [["a", "3-hole", "punch", ",", "12-pack", ",", "4-in-1"]]
    assert words("1½ in, 1,200 g") == [["1½", "in", ",", "1,200", "g"]]
    assert words("15cmx8cm") == [["15", "cm", "x", "8", "cm"]]


def test_tokenize_attached_marks_and_signs():
    toks = tokenize('5\' 3" tall, -5 g, 10-12 cm')[0]
    assert [t.lower for t in toks[:4]] == ["5", "foot", "3", "inch"]
    assert any(t.text == "-5" for t in toks)
    assert [t.text for t in toks][-4:] == ["10", "-", "12", "cm"]
    # a quote that is not glued to a number is punctuation
    assert tokenize('the "big" one')[0][1].lower == '"'


def test_sentences_and_abbreviations():
    assert len(tokenize("It is 15 cm. It weighs 2 kg.")) == 2
    assert len(tokenize("approx. 15 cm, 6 in. long")) == 1
    assert len(tokenize("line one\nline two")) == 2


def test_pos_tags_are_pattern_taggers():
    from textblob.en.taggers import PatternTagger

    sentence = "A scientific calculator with plastic body"
    ours = pos_tag(sentence.split())
    theirs = [tag for _, tag in PatternTagger().tag(sentence, tokenize=False)]
    assert ours == theirs == ["DT", "JJ", "NN", "IN", "NN", "NN"]


def test_lemmatize():
    assert lemmatize("centimeters", "NNS") == "centimeter"
    assert lemmatize("handles", "NNS") == "handle"
    assert lemmatize("weighs", "VBZ") == "weigh"
    assert lemmatize("is", "VBZ") == "be"
    assert lemmatize("plastic", "NN") == "plastic"


def test_stop_words_keep_what_matters():
    sent = tokenize("It is about 15 cm long and appears to be more than 1 cm thick, the can")[0]
    tag_sentence(sent)
    mark_stop_words(sent)
    kept = [t.lower for t in sent if t.keep]
    assert "it" not in kept and "is" not in kept and "the" not in kept and "appears" not in kept
    for word in ("about", "15", "cm", "long", "and", "more", "than", "thick", "can"):
        assert word in kept


def test_no_nltk_data_needed(tmp_path):
    """The parser runs with an empty NLTK_DATA and with nltk.data.find/load disabled."""
    code = (
        "import nltk.data\n"
        "def boom(*a, **k):\n    raise AssertionError('nltk.data was used')\n"
        "nltk.data.find = boom\nnltk.data.load = boom\n"
        "from graspkit.parse import parse\n"
        "r = parse('A wooden spoon, thirty centimetres long, weighs 50 g.')\n"
        "assert (r.label, r.stated.a_cm, r.stated.mass_g, r.stated.material) == ('wooden spoon', 30.0, 50.0, 'wood'), r\n"
    )
    env = dict(os.environ, NLTK_DATA=str(tmp_path))
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


_SOUP = ["15", "cm", "15cm", "x8x2", "6-inch", "3-hole", "-5", "5'", '3"', "approx.", "in.", "1½", "1,200", ".",
         ";", "\n", " ", "  ", "It", "is", "can", "e.g.", "2.5e1", "über", "😀", "—", "(", ")", "1m20", "2x4", "500G"]


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=80) | st.lists(st.sampled_from(_SOUP), max_size=30).map("".join)
       | st.lists(st.sampled_from(_SOUP), max_size=30).map(" ".join))
def test_tokens_sit_where_their_text_is(text):
    """tokenize finds each token by its text after the previous one: starts and ends must be exact."""
    tokens = [t for s in tokenize(text) for t in s]
    for t in tokens:
        assert text[t.start:t.start + len(t.text)] == t.text, (t, text)
    starts = [t.start for t in tokens]
    assert starts == sorted(set(starts))
    # every character but white space is in a token (hyphens between the parts of "6-inch" excepted)
    covered = {k for t in tokens for k in range(t.start, t.end)}
    assert all(k in covered for k, ch in enumerate(text) if not ch.isspace() and ch != "-"), text


@settings(max_examples=100, deadline=None)
@given(st.lists(st.sampled_from(["A", "scientific", "calculator", "with", "plastic", "body", "It", "can", "soup",
                                 "stick", "handle", "weighs", "15", "cm", "The", "USB", "not", "be"]),
                min_size=1, max_size=15))
def test_pos_tag_equals_pattern_tagger_on_any_sentence(words):
    from textblob.en.taggers import PatternTagger

    assert pos_tag(words) == [tag for _, tag in PatternTagger().tag(" ".join(words), tokenize=False)]


def test_tokenize_fractions_glued_to_units():
    assert words("a 1/2-inch, ½-in, 1½-ft, 1-1/2-inch dowel") == [
        ["a", "1/2", "inch", ",", "½", "in", ",", "1½", "ft", ",", "1", "-", "1/2", "inch", "dowel"]]
    assert words("a 1/2-price, 1-1/2-in-1") == [["a", "1/2-price", ",", "1-1/2-in-1"]]  # not a unit after it
    assert words("12 cm², 5 in³") == [["12", "cm", "²", ",", "5", "in", "³"]]


def test_two_foot_marks_are_an_inch_mark():
    assert words("a 7'' plate, 3’’ x 5′′") == [["a", "7", "''", "plate", ",", "3", "’’", "x", "5", "′′"]]
    sent = tokenize("a 7'' plate")[0]
    assert sent[2].lower == "inch" and (sent[2].start, sent[2].end) == (3, 5)


def test_a_range_dash_between_units_stays():
    assert words("10cm-12cm, 10 cm-12 cm") == [["10", "cm", "-", "12", "cm", ",", "10", "cm", "-", "12", "cm"]]
    assert words("a half-inch TI-84") == [["a", "half", "inch", "TI-84"]]


def test_the_fraction_slash_is_a_fraction():
    sent = tokenize("2⁄3 inch, a 1⁄2-inch dowel")[0]
    assert [t.text for t in sent] == ["2⁄3", "inch", ",", "a", "1⁄2", "inch", "dowel"]
    assert sent[0].lower == "2/3" and sent[4].lower == "1/2"


def tags(text):
    sent = tokenize(text)[0]
    tag_sentence(sent)
    return {t.text: t.tag for t in sent}


def test_a_word_read_as_an_adjective_or_verb_that_ends_a_noun_phrase_is_a_noun():
    assert tags("a key")["key"] == "NN" and tags("a hand saw")["saw"] == "NN"
    assert tags("a brass key with a ring")["key"] == "NN" and tags("the remote, 20 cm")["remote"] == "NN"
    assert tags("A brass key 5 cm long")["key"] == "NN" and tags("a t-shirt.")["t-shirt"] == "NN"
    # not a head: a predicate, a list of adjectives, a verb, a modifier of a later noun
    assert tags("a bit rough")["rough"] == "JJ" and tags("a bit awkward to hold")["awkward"] == "JJ"
    assert tags("a shiny, smooth ball")["shiny"] == "JJ" and tags("the man saw a bird")["saw"] == "VBD"
    assert tags("a whopping 5 kg dumbbell")["whopping"] == "JJ" and tags("an orange ball")["orange"] == "JJ"
    assert tags("an extra 5 cm of cord")["extra"] == "JJ" and tags("a remote 20 cm")["remote"] == "NN"


@pytest.mark.parametrize("text", ["A remote, black plastic", "a remote, black plastic, 20 cm long",
                                  "A remote, matte black and silver", "a key, shiny brass"])
def test_a_misread_head_before_a_comma_and_its_material_is_a_noun(text):
    """After the comma, adjectives ending in a material describe the word before it: it is the
    head, not the first adjective of a list ("a shiny, smooth ball", "a cordless, rechargeable drill")."""
    first = text.split(",")[0].split()[-1]
    assert tags(text)[first] == "NN"


@pytest.mark.parametrize("text", ["a cordless, rechargeable drill", "A cordless, black plastic drill"])
def test_a_list_of_adjectives_before_a_comma_stays_one(text):
    assert tags(text)["cordless"] == "JJ"
