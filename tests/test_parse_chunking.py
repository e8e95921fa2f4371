"""graspkit.parse.chunking: the compiled grammar gives nltk.RegexpParser's trees."""

from hypothesis import given, settings
from hypothesis import strategies as st
from nltk import RegexpParser
from nltk.tree import Tree

from graspkit.parse.chunking import (
    MAX_CHUNK_TOKENS,
    NP_GRAMMAR,
    QUANT_GRAMMAR,
    Chunk,
    CompiledGrammar,
    chunk_quantities,
    noun_phrases,
)
from graspkit.parse.quantities import annotate
from graspkit.parse.tagging import Token, mark_stop_words, tag_sentence, tokenize

TAGS = ["CD", "NNU", "NNM", "NNV", "XBY", "JJD", "NND", "IN", "DT", "EQ", "JJ", "NN", "NNS", "VBZ", ",", "."]
_QUANT, _NP = CompiledGrammar(QUANT_GRAMMAR), CompiledGrammar(NP_GRAMMAR)
_QUANT_NLTK, _NP_NLTK = RegexpParser(QUANT_GRAMMAR), RegexpParser(NP_GRAMMAR)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(TAGS), min_size=1, max_size=40))
def test_same_trees_as_nltk(tags):
    leaves = list(enumerate(tags))
    assert _QUANT.parse(leaves) == _QUANT_NLTK.parse(leaves)
    assert _NP.parse(leaves) == _NP_NLTK.parse(leaves)


_NP_TAGS = TAGS + ["STOP", "VBN", "VBG", "JJR", "FW", "NNP", "NNPS", "CD|NN", "NN|JJ"]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(_NP_TAGS), max_size=40), st.sampled_from([3, 7, MAX_CHUNK_TOKENS]))
def test_noun_phrases_equal_nltk_chunks(tags, window):
    """The flat loop finds exactly RegexpParser's NP chunks, window by window."""
    import graspkit.parse.chunking as chunking

    tokens = [Token(str(i), str(i), i, i + 1, None, tag=("NN" if t == "STOP" else t), keep=t != "STOP")
              for i, t in enumerate(tags)]
    expected = []
    for k in range(0, len(tags), window):
        tree = _NP_NLTK.parse(list(enumerate(tags))[k:k + window])
        expected += [[i for i, _ in st.leaves()] for st in tree if isinstance(st, Tree)]
    saved, chunking.MAX_CHUNK_TOKENS = chunking.MAX_CHUNK_TOKENS, window
    try:
        assert noun_phrases(tokens) == expected
    finally:
        chunking.MAX_CHUNK_TOKENS = saved


_CHINK_GRAMMAR = r"""
NP: {<DT|JJ|NN|CD>+}
    }<CD>{
    <JJ>{}<NN>
"""


@settings(max_examples=150, deadline=None)
@given(st.lists(st.sampled_from(["DT", "JJ", "NN", "CD", "VB", "IN"]), max_size=25))
def test_grammars_with_chink_and_merge_rules_equal_nltk(tags):
    leaves = list(enumerate(tags))
    assert CompiledGrammar(_CHINK_GRAMMAR).parse(leaves) == RegexpParser(_CHINK_GRAMMAR).parse(leaves)


def chunks(text):
    sent = annotate(_tagged(text))
    mark_stop_words(sent)
    return [(node.label, [sent[i].text for i in node.leaves()])
            for node in chunk_quantities(sent) if isinstance(node, Chunk)]


def _tagged(text):
    sent = tokenize(text)[0]
    tag_sentence(sent)
    return sent


def test_paper_sentence():
    got = chunks("It is about fifteen and half centimeters long, 8 centimeters wide and appears to be "
                 "more than one and half centimeters thick")
    assert got == [("DIM", ["fifteen and half", "centimeters", "long"]), ("DIM", ["8", "centimeters", "wide"]),
                   ("DIM", ["one and half", "centimeters", "thick"])]


def test_triples_and_prefixed_dimensions():
    assert chunks("15 x 8 x 2 cm")[0][0] == "SIZE"
    assert chunks("a length of 15 cm")[0] == ("DIM", ["length", "of", "15", "cm"])
    assert chunks("7 cm in diameter")[0] == ("DIM", ["7", "cm", "in", "diameter"])
    # a compound measure is one number before chunking (quantities.merge_compounds): 5.25 ft
    assert chunks("5 ft 3 in") == [("QTY", ["5", "ft"])]


def test_counts_are_not_chunked():
    assert chunks("a pack of 12 pencils") == []


_MEASURE_TAGS = ["CD", "NNU", "NNM", "NNV", "XBY", "JJD", "NND", "IN", "DT", "EQ", "JJ", "RB"]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.lists(st.sampled_from(_MEASURE_TAGS), max_size=14),  # longer than a window too
                          st.sampled_from(["NN", ",", "VBZ"])), max_size=30))
def test_windows_never_split_a_chunk(runs):
    """Windows are cut next to a tag no rule names, so chunking by windows is chunking it all at once."""
    import graspkit.parse.chunking as chunking

    tags = [t for run, sep in runs for t in run + [sep]]
    tokens = [Token(str(i), str(i), i, i + 1, None, tag=t) for i, t in enumerate(tags)]

    def shape(nodes):
        return [(n.label, n.leaves()) if isinstance(n, Chunk) else n for n in nodes]

    whole = shape(_QUANT.chunk(list(range(len(tags))), tags))
    saved, chunking.MAX_CHUNK_TOKENS = chunking.MAX_CHUNK_TOKENS, 10
    try:
        assert shape(chunk_quantities(tokens)) == whole
    finally:
        chunking.MAX_CHUNK_TOKENS = saved


def test_a_measure_before_a_dimension_noun_is_bound_to_it():
    assert chunks("a ball with a 3 cm radius") == [("DIM", ["3", "cm", "radius"])]
    assert chunks("a 2 cm thickness, 1 m long") == [("DIM", ["2", "cm", "thickness"]), ("DIM", ["1", "m", "long"])]
    # a noun before a measure binds first: each noun keeps its own measure
    assert chunks("length 10 cm width 5 cm") == [("DIM", ["length", "10", "cm"]), ("DIM", ["width", "5", "cm"])]
