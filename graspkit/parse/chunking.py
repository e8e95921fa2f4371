"""Algorithm 1's regular-expression chunking, with an nltk.RegexpParser grammar.

The paper's single pattern

    <JJ.?>*<IN>*<CD.?><CD.?>*<CC.?>*<CD.?>*<NN.?>*<RB.?>*<JJ.?>*<IN>*<NN.?>*<JJ.?>*<NN.?>?

reads "about fifteen and half centimeters long" or "made of plastic" as one chunk. Here the
number phrase is already one CD token (numbers.py) and units and dimension words carry their
own Penn-compatible tags (quantities.py), so the same idea becomes a short cascade: a measure
(QTY), a triple "15 x 8 x 2 cm" (SIZE), a measure bound to a dimension word on either side
(DIM), and noun phrases (NP) for the object's label.

Speed: nltk 3.10 runs every rule through a ReDoS wall-clock guard (`nltk.redos`), ~20 µs per
rule and call, which made chunking 80 % of parse time. Our grammars are fixed, so
`CompiledGrammar` takes the regular expressions nltk.RegexpParser compiles from them and
applies them, in nltk's order and with nltk's chunk-string rules, with the standard `re`
module; sentences are chunked in windows of at most `MAX_CHUNK_TOKENS` tokens, which bounds
the work on pathological input. A chunk rule's rewrite is a function, not a template (a
template is expanded in Python on every match), and chunks are `Chunk` lists, not nltk Trees
(whose constructor checks cost more than the rest). The one-rule NP grammar is matched by a
loop proven equal to the regex (`noun_phrases`). tests/test_parse_chunking.py checks all of it
against RegexpParser.parse on random tag sequences.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from functools import lru_cache, partial

from nltk.tree import Tree

from .tagging import Token

QUANT_GRAMMAR = r"""
QTY:  {<CD><NNU|NNM|NNV>}                # 15 cm, 500 ml; "5 ft 3 in" is one CD (quantities.merge_compounds)
SIZE: {<CD|QTY><XBY><CD|QTY>(<XBY><CD|QTY>)?}   # 15 x 8 x 2 cm, 10 by 12 in
DIM:  {<QTY|SIZE><JJD>}                  # 15 cm long, 10 cm square
      {<QTY|SIZE><IN|DT><DT>?<NND>}      # 7 cm in diameter, 5 cm on each side
      {<QTY|SIZE><JJ><NND>}              # 3.8 in outer diameter
      {<NND><IN|EQ>?<RB>?<QTY|SIZE>}     # a length of 15 cm, diameter = 7 cm, diameter roughly 6 cm
      {<QTY|SIZE><NND>}                  # a 3 cm radius; after the rule above, for length 10 cm width 5 cm
      {<CD><JJD>}                        # 8 wide (the unit comes from the sentence)
      {<CD><IN><NND>}                    # 7 in diameter
"""

NP_GRAMMAR = r"""
NP: {<JJ|JJR|JJS|VBN|VBG|NN|NNS|NNP|NNPS|FW>*<NN|NNS|NNP|NNPS|FW>}
"""

#: longest run of tokens chunked at once; descriptions have far shorter sentences
MAX_CHUNK_TOKENS = 200
_BRACES = re.compile(r"[{}]")
#: the zero-width tail nltk appends to every chunk rule (not inside a chunk already)
_IN_STRIP_PATTERN = r"(?=[^\}]*(\{|$))"


class CompiledGrammar:
    """An nltk.RegexpParser grammar whose rules run on the standard `re` module."""

    def __init__(self, grammar: str):
        from nltk import RegexpParser

        self.nltk_parser = RegexpParser(grammar)
        #: per stage: its label and per rule (regexp or None, rewrite, tags all required, tag sets
        #: one of each required); the regexp is set for plain chunk rules (see _chunk_rule)
        self.stages: list[tuple[str, list[tuple[re.Pattern[str] | None, Callable[[str], str],
                                                frozenset[str], tuple[frozenset[str], ...]]]]] = []
        for stage in self.nltk_parser._stages:
            rules = []
            for rule in stage.rules():
                # merge and split rules have two patterns: no requirement, they always run
                required = _required_tags(getattr(rule, "_pattern", ""))
                single = frozenset(tag for alternatives in required if len(alternatives) == 1 for tag in alternatives)
                rx = re.compile(rule._regexp.pattern, rule._regexp.flags)
                rules.append((rx if _chunk_rule(rule) else None, partial(rx.sub, rule._repl), single,
                              tuple(set(a for a in required if len(a) > 1))))
            self.stages.append((stage._chunk_label, rules))

    def parse(self, leaves: list[tuple[object, str]]) -> Tree:
        """Same result as ``RegexpParser(grammar).parse(leaves)``."""
        return Tree("S", [p.to_tree() if type(p) is Chunk else p for p in self.chunk(leaves)])

    def chunk(self, leaves: list, tags: list[str] | None = None) -> list:
        """The children of `parse`'s tree: leaves and Chunks, in order (may be `leaves` itself).

        leaves: (word, tag) pairs, or any objects when `tags` gives their tags.

        As nltk, each stage writes its pieces' tags as "<CD><NNU>...", each rule rewrites that
        string, chunks are braced: "{<CD><NNU>}". A plain chunk rule's rewrite is "{" + match +
        "}" (its regexp is ``(?P<chunk>...)(?=...)``: the group is the whole match), made by
        `mark`, which also notes where the chunk starts (the "<" before it) and how many tags it
        holds: the stage then cuts its pieces at those spans instead of re-reading the string.
        Chunks never overlap (a match cannot cross a brace, the lookahead keeps it out of one).
        """
        pieces: list = leaves
        if tags is None:  # the leaves' tags
            tags = [leaf[1] for leaf in leaves]
        present = set(tags)
        spans: list[tuple[int, int]] = []

        def mark(match: re.Match[str]) -> str:
            group = match.group()
            if not group:
                return ""  # nltk drops empty chunks ("{}")
            spans.append((match.string.count("<", 0, match.start()), group.count("<")))
            return "{" + group + "}"

        for label, rules in self.stages:
            s = None
            plain = True
            for rx, rewrite, single, alternatives in rules:
                # a rule whose mandatory tags are absent cannot match: skip the regex
                if not single <= present:
                    continue
                for one_of in alternatives:
                    if present.isdisjoint(one_of):
                        break
                else:
                    if s is None:
                        s = "<" + "><".join(tags) + ">"
                    if rx is not None:
                        s = rx.sub(mark, s)
                    else:
                        s, plain = rewrite(s).replace("{}", ""), False
            if s is None or "{" not in s:
                spans.clear()
                continue
            if not plain:  # a chink, split or merge rule moved braces: read them from the string
                spans[:] = _spans(s)
            spans.sort()
            out: list = []
            out_tags: list[str] = []
            index = 0
            for start, length in spans:
                if start > index:
                    out += pieces[index:start]
                    out_tags += tags[index:start]
                chunk = Chunk(pieces[start:start + length])
                chunk.label = label
                out.append(chunk)
                out_tags.append(label)
                index = start + length
            out += pieces[index:]
            out_tags += tags[index:]
            pieces, tags = out, out_tags
            present = set(tags)
            spans.clear()
        return pieces


def _spans(s: str) -> list[tuple[int, int]]:
    """(first tag, number of tags) of each braced chunk of a chunk string."""
    spans, index, in_chunk = [], 0, False
    for part in _BRACES.split(s):
        length = part.count("<")
        if in_chunk:
            spans.append((index, length))
        index += length
        in_chunk = not in_chunk
    return spans


def _chunk_rule(rule) -> bool:
    """A rule whose rewrite is "{" + match + "}": nltk's ChunkRule, ``(?P<chunk>...)(?=...)``."""
    pattern = rule._regexp.pattern
    return rule._repl == r"{\g<chunk>}" and pattern.startswith("(?P<chunk>") and pattern.endswith(
        ")" + _IN_STRIP_PATTERN)


class Chunk(list):
    """A chunk: its children (leaves and chunks) and its label - an nltk Tree without the
    constructor checks, which cost more than the rest of making one."""

    __slots__ = ("label",)

    def leaves(self) -> list:
        out = []
        for child in self:
            if type(child) is Chunk:
                out += child.leaves()
            else:
                out.append(child)
        return out

    def to_tree(self) -> Tree:
        return Tree(self.label, [c.to_tree() if type(c) is Chunk else c for c in self])


def _required_tags(pattern: str) -> tuple[frozenset[str], ...]:
    """For each mandatory top-level element of a tag pattern, its literal tags ({"CD", "QTY"}).

    Elements inside groups or followed by ?, * are optional; an element with regex characters
    (e.g. <NN.*>) could match anything and gives no requirement.
    """
    out, depth, i = [], 0, 0
    while i < len(pattern):
        ch = pattern[i]
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif ch == "<":
            j = pattern.index(">", i)
            body = pattern[i + 1:j]
            optional = j + 1 < len(pattern) and pattern[j + 1] in "?*"
            if depth == 0 and not optional and re.fullmatch(r"[A-Z|$]+", body):
                out.append(frozenset(body.split("|")))
            i = j
        i += 1
    return tuple(out)


@lru_cache(maxsize=1)
def quant_parser() -> CompiledGrammar:
    return CompiledGrammar(QUANT_GRAMMAR)


@lru_cache(maxsize=1)
def np_parser() -> CompiledGrammar:
    return CompiledGrammar(NP_GRAMMAR)


def chunk_quantities(tokens: list[Token]) -> list[Chunk | int]:
    """Top-level chunks and leaves over the kept tokens of one sentence; a leaf is the index of
    its token (its tag is the token's), so chunks map back to tokens for free."""
    leaves = [i for i, t in enumerate(tokens) if t.keep]
    tags = [tokens[i].tag for i in leaves]
    parser = quant_parser()
    if len(leaves) <= MAX_CHUNK_TOKENS:
        return parser.chunk(leaves, tags)
    out: list[Chunk | int] = []
    k = 0
    while k < len(leaves):
        end = _window_end(tags, k)
        out += parser.chunk(leaves[k:end], tags[k:end])
        k = end
    return out


def _window_end(tags: list[str], k: int) -> int:
    """End of the chunking window that starts at tags[k]: at most MAX_CHUNK_TOKENS tags, cut next
    to a tag no chunk rule names ("NN", ","), so that no chunk is split. Rules match runs of
    their tags only, so chunking each side of such a tag alone gives the same chunks."""
    end = min(len(tags), k + MAX_CHUNK_TOKENS)
    if end == len(tags):
        return end
    named = _quant_tags()

    def free(cut: int) -> bool:
        return tags[cut - 1] not in named or tags[cut] not in named

    # the latest cut in the window, else the first after it (a longer window, never a split)
    return next((c for c in range(end, k, -1) if free(c)), None) or next(
        (c for c in range(end + 1, len(tags)) if free(c)), len(tags))


@lru_cache(maxsize=1)
def _quant_tags() -> frozenset[str]:
    """Every tag QUANT_GRAMMAR's rules name (its chunk labels included)."""
    bodies = re.findall(r"<([^<>]+)>", QUANT_GRAMMAR)
    tags = frozenset(tag for body in bodies for tag in body.split("|"))
    if not all(re.fullmatch(r"[A-Z]+", t) for t in tags):  # a regex tag (<NN.*>) would match more
        raise ValueError(f"QUANT_GRAMMAR must name its tags literally, got {sorted(tags)}")
    return tags


@lru_cache(maxsize=1)
def _np_rule() -> tuple[frozenset[str], frozenset[str]]:
    """(A, N) of NP_GRAMMAR, whose single rule is {<A>*<N>} with N a subset of A."""
    stages = np_parser().nltk_parser._stages
    rules = [r for stage in stages for r in stage.rules()]
    m = re.fullmatch(r"<([A-Z$|]+)>\*<([A-Z$|]+)>", rules[0]._pattern) if len(rules) == 1 else None
    if m is None or type(rules[0]).__name__ != "ChunkRule":
        raise ValueError(f"NP_GRAMMAR must be one chunk rule {{<A>*<N>}}, got {NP_GRAMMAR!r}")
    mods, heads = frozenset(m.group(1).split("|")), frozenset(m.group(2).split("|"))
    if not heads <= mods or "STOP" in mods:
        raise ValueError("NP_GRAMMAR's head tags must be among its modifier tags")
    return mods, heads


def noun_phrases(tokens: list[Token]) -> list[list[int]]:
    """Token indices of each noun phrase of one sentence, in order: the chunks of NP_GRAMMAR.

    Removed stop words stay as "STOP" leaves: "a plum the size" is two phrases. For a rule
    {<A>*<N>} with N in A, RegexpParser's leftmost greedy match starts at the first tag of each
    maximal run of A-tags and backtracks to the run's last N-tag; a run without an N-tag, and any
    later position in a run, starts no match. So the chunks are the maximal A-runs cut after their
    last N-tag, which `iter_noun_phrases` finds directly (the regex costs ~4 µs a sentence, the
    loop ~1 µs). tests/test_parse_chunking.py checks it against RegexpParser on random tags.
    """
    return list(iter_noun_phrases(tokens))


def iter_noun_phrases(tokens: list[Token]) -> Iterator[list[int]]:
    """`noun_phrases`, one at a time (the label reader usually needs the first only)."""
    mods, heads = _np_rule()
    n = len(tokens)
    for k in range(0, n, MAX_CHUNK_TOKENS):  # windows, as chunk_quantities
        i, end = k, min(n, k + MAX_CHUNK_TOKENS)
        while i < end:
            tok = tokens[i]
            if not tok.keep or tok.tag not in mods:  # a removed stop word is a "STOP" leaf
                i += 1
                continue
            j, last = i, -1
            while j < end:
                tok = tokens[j]
                if not tok.keep or tok.tag not in mods:
                    break
                if tok.tag in heads:
                    last = j
                j += 1
            if last >= 0:
                yield list(range(i, last + 1))
            i = j
