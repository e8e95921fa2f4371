"""Qualitative chunks to categories (Algorithm 1's ParseToCategorical) and the object's label.

Material: each mention of a material word is ranked by what it says about the object; the
highest rank wins, the earliest mention among equals:

1. "made of X" (also "made from", "constructed of", "cast iron", ...), unless a part is made of
   it ("a steel bottle with a cap made of plastic": the cap ranks as a minor part, below);
2. the material of a container or wrapping that holds the object - what the hand touches:
   "a bar of soap in its paper wrapper" is paper, "glass cleaner in a plastic bottle" plastic;
3. a material word inside the object's noun phrase ("a wooden spoon");
4. the material of a main part - head, body, blade, shaft, shell, frame: "a claw hammer with a
   wooden handle and a steel head" is metal;
5. any other mention;
6. the material of a minor part - handle, grip, cap, lid, strap, button, ...: "a steel knife with
   a wooden handle" is metal.

Not read as materials: negated mentions ("not glass", "not made of glass"; but "No. 2" is a
number sign); objects named after a material ("a paper clip", "wood screws"); "iron" and "wire"
as a head noun ("a steam iron", "a charging wire"; but "an iron pan", "a wire hanger"); "silver"
and "card" outside "made of" or "sterling silver" (mostly a colour, "silver duct tape", or an
object, "a playing card"); resemblance words ("a rubbery feel"). Nylon is fabric in a textile
object ("running shorts in nylon", `TEXTILE_NOUNS`), plastic otherwise.
A substance that is the object itself ("a bar of soap", "a kitchen sponge") is its material
(other), as the knowledge base records it; after "a"/"an" it is also the label ("a sponge",
"a stone", "a glass"). Texture, rigidity and fragility: the first mention,
with "not fragile" -> sturdy and "slightly rough" -> medium.
"""

from __future__ import annotations

from dataclasses import dataclass

from .chunking import iter_noun_phrases
from .dimensions import ShapeCues
from .lexicon import (
    COLLECTIVE_NOUNS,
    COLOUR_MATERIALS,
    CONTAINER_NOUNS,
    CUBE_WORDS,
    FRAGILITY,
    GENERIC_NOUNS,
    HEAVY_WORDS,
    LIGHT_NOT_MASS,
    LIGHT_WORDS,
    LONG_ROUND_WORDS,
    MAIN_PART_NOUNS,
    MATERIAL_BIGRAMS,
    MATERIAL_INTRO,
    MATERIALS,
    MODIFIER_MATERIALS,
    NEGATED,
    NEGATIONS,
    PART_NOUNS,
    RIGIDITY,
    ROUND_WORDS,
    SHAPE,
    SOFTENERS,
    SPHERE_WORDS,
    TEXTILE_NOUNS,
    TEXTILE_SYNTHETICS,
    TEXTURE,
    VAGUE_ADJECTIVES,
    unit_factor,
)
from .tagging import Token

#: nouns that head a header or a property, not an object ("Dimensions: ...", "weight 2 kg")
_META_NOUNS = frozenset("""
dimension dimensions size sizes weight mass measurement measurements material materials colour color
texture shape length width height depth diameter thickness radius side approx item_weight body
""".split()) | PART_NOUNS
#: object nouns that carry a shape on their own
_SHAPE_NOUNS = {"ball": "radial", "sphere": "radial", "globe": "radial", "orb": "radial",
                "cube": "compact", "dice": "compact", "die": "compact", "rod": "long", "stick": "long",
                "dowel": "long", "pole": "long", "baton": "long", "skewer": "long"}
#: plurals whose singular is a material but which name something else ("glasses" = spectacles)
_PLURAL_NOT_MATERIAL = frozenset("glasses irons papers woods tins cards".split())
_MADE_SUFFIXES = frozenset("coated covered framed bodied based cased clad made lined handled topped plated".split())
#: the label is looked for in the first sentences only
_LABEL_SENTENCES = 4
#: first words of the material bigrams and single material words: the tokens worth a closer look
_MATERIAL_CUES = frozenset(MATERIALS) | frozenset(first for first, _ in MATERIAL_BIGRAMS)
#: material words that cannot be an object's name ("card" and "silver" can: "a plastic card")
_LABEL_MATERIALS = frozenset(MATERIALS) - COLOUR_MATERIALS
_CONTRASTS = frozenset("but instead rather".split())
_FALSE_MATERIALS = frozenset({("paper", "clip"), ("paper", "clips"), ("wood", "screw"), ("wood", "screws"),
                              ("glass", "cleaner"), ("tin", "opener"), ("paper", "weight")})


@dataclass(frozen=True)
class Qualities:
    label: str | None
    shape: str | None
    material: str | None
    texture: str | None
    rigidity: str | None
    fragility: str | None
    mass_hint: str | None  # "light" | "heavy" | None
    cues: ShapeCues


def _negated(tokens: list[Token], i: int) -> bool:
    return any(_is_negation(tokens, k) for k in range(max(0, i - 2), i))


def _is_negation(tokens: list[Token], k: int) -> bool:
    # "No. 2", "No 10 envelope": before a number "no" is the number sign; "not only made of
    # steel but also..." affirms
    tok = tokens[k]
    nxt = tokens[k + 1] if k + 1 < len(tokens) else None
    number_sign = tok.lower == "no" and nxt is not None and nxt.tag == "CD"
    return tok.lower in NEGATIONS and not number_sign and not (nxt is not None and nxt.lower in ("only", "just"))


def _negated_intro(tokens: list[Token], intro_at: int, i: int) -> bool:
    """Whether the intro ("made") of the material at i is negated: "not made of glass"; a contrast
    word between them ends the negation ("not made of glass but of plastic")."""
    return _negated(tokens, intro_at) and not any(t.lower in _CONTRASTS for t in tokens[intro_at:i])


def _unit_after_number(tokens: list[Token], i: int) -> bool:
    # "a box 1.000,5 g": the unit of an unreadable number is no part of the object's name; after
    # a number read, quantities.tag_units decided ("a 3 stone ring" counts stones)
    return i > 0 and tokens[i - 1].facts.has_digit and unit_factor(tokens[i].text) is not None and (
        tokens[i - 1].tag != "CD" or tokens[i].tag in ("NNU", "NNM", "NNV"))


def _find_label(sentences: list[list[Token]]) -> tuple[str | None, set[int], int]:
    """First noun phrase that names an object; returns (label, its token ids, sentence no.).
    When none does, a part or a generic noun with a word before it names the object after all
    ("a plastic cap", "a lid", "wood piece": a description that only names a part is of that part)."""
    found = _first_label(sentences, strict=True)
    return found if found[0] is not None else _first_label(sentences, strict=False)


def _label_word(tokens: list[Token], i: int) -> str:
    # "3M tape", "5G phone": letters glued to a number name something with it
    prev = tokens[i - 1] if i else None
    if prev is not None and prev.end == tokens[i].start and prev.text.isdigit():
        return prev.text + tokens[i].lower
    return tokens[i].lower


def _names_no_object(words: list[Token], strict: bool, counted: bool = False) -> bool:
    """Whether a noun phrase names no object. counted: it follows "a"/"an", which makes a lone
    material word a thing ("a sponge", "a glass", "a stone", "a wire": not "the plastic")."""
    head = words[-1]
    if strict:  # single letters are dimension names: "(L x W x H)", "H 10cm W 5cm"
        return head.lemma in GENERIC_NOUNS or head.lower in GENERIC_NOUNS or all(
            w.lower in _META_NOUNS or w.lemma in _META_NOUNS or w.lower in _LABEL_MATERIALS
            or w.lower in GENERIC_NOUNS or len(w.lower) == 1 for w in words)
    if head.lower in PART_NOUNS or head.lemma in PART_NOUNS:  # "a plastic cap", "a lid"
        return False
    if counted and all(w.lower in MATERIALS for w in words):
        return False
    if head.lower in GENERIC_NOUNS or head.lemma in GENERIC_NOUNS:  # "wood piece", not "heavy piece"
        before = words[-2] if len(words) > 1 else None
        return before is None or not (before.lower in _LABEL_MATERIALS or before.tag.startswith("NN"))
    return True


def _first_label(sentences: list[list[Token]], strict: bool) -> tuple[str | None, set[int], int]:
    for s_no, tokens in enumerate(sentences[:_LABEL_SENTENCES]):
        if not any(t.tag.startswith("NN") for t in tokens):
            continue
        phrases = iter_noun_phrases(tokens)
        for idx in phrases:
            words = [tokens[i] for i in idx if tokens[i].facts.has_alpha
                     and not (i > 0 and tokens[i - 1].facts.has_digit and _unit_after_number(tokens, i))]
            while words and (words[0].lower in VAGUE_ADJECTIVES or words[0].lower in _LABEL_MATERIALS
                             and len(words) > 1 and words[1].lower in VAGUE_ADJECTIVES):
                words = words[1:] if words[0].lower in VAGUE_ADJECTIVES else [words[0]] + words[2:]
            if not words:
                continue
            head = words[-1]
            counted = idx[0] > 0 and tokens[idx[0] - 1].lower in ("a", "an")
            if _names_no_object(words, strict, counted):
                continue
            position = {id(tokens[i]): i for i in idx}
            label_words = [_label_word(tokens, position[id(w)]) for w in words]
            ids = set(idx)
            # "a pack of (12) pencils"
            nxt = next(phrases, None) if head.lemma in COLLECTIVE_NOUNS else None
            if nxt is not None:
                between = [t for t in tokens[idx[-1] + 1:nxt[0]] if t.keep]
                if between and between[0].lower == "of" and all(t.tag == "CD" for t in between[1:]):
                    label_words += ["of"] + [tokens[i].lower for i in nxt]
                    ids |= set(nxt)
            return " ".join(label_words), ids, s_no
    return None, set(), -1


#: ranks of a material mention (see the module docstring), highest first
_MADE_OF, _CONTAINER, _IN_LABEL, _MAIN_PART, _MENTION, _MINOR_PART = 6, 5, 4, 3, 2, 1
#: words before a container that say it holds the object ("in its paper wrapper")
_INSIDE = frozenset("in inside within wrapped packed packaged".split())


def _material(sentences: list[list[Token]], label_ids: set[int], label_sentence: int, words: set[str],
              joined: str) -> str | None:
    # joined: the words joined by spaces; "-" or "paper" in it is necessary for the any() to hold
    if words.isdisjoint(_MATERIAL_CUES) and not (("-" in joined or "paper" in joined)
                                                 and any("-" in w or w.endswith("paper") for w in words)):
        return None
    best: tuple[int, int, str] | None = None  # (rank, -order, material)
    label_tokens = [sentences[label_sentence][i] for i in label_ids] if 0 <= label_sentence < len(sentences) else []
    label_words = {t.lemma for t in label_tokens} | {t.lower for t in label_tokens}
    before = 0  # tokens in the sentences before this one
    for s_no, tokens in enumerate(sentences):
        n = len(tokens)
        # the tokens any branch below can read as a material (not the unit of "weighs 2 stone"),
        # and the material intros ("made" is matched as a word: its lemma is "make")
        candidates = [i for i, t in enumerate(tokens) if t.tag != "NNM" and (
            t.lower in _MATERIAL_CUES or t.lemma in MATERIALS or "-" in t.lower or "paper" in t.lower)]
        if not candidates:
            before += n
            continue
        intros = [i for i, t in enumerate(tokens) if t.lower in MATERIAL_INTRO or t.lemma in MATERIAL_INTRO]
        for i in candidates:
            tok = tokens[i]
            lower = tok.lower
            intro_at = max([k for k in intros if k <= i], default=-10)
            order = before + i + 1
            nxt = tokens[i + 1] if i + 1 < n else None
            if nxt is not None and not _FALSE_MATERIALS.isdisjoint(((lower, nxt.lower), (lower, nxt.lemma))):
                continue  # "a paper clip", "wood screws": named after a material, not made of it
            material = None
            if nxt is not None and (lower, nxt.lower) in MATERIAL_BIGRAMS:
                material = MATERIAL_BIGRAMS[(lower, nxt.lower)]
            elif lower in MATERIALS:
                material = MATERIALS[lower]
            elif tok.lemma in MATERIALS and tok.tag in ("NNS", "NNPS") and lower not in _PLURAL_NOT_MATERIAL:
                material = MATERIALS[tok.lemma]  # "sponges"
            elif lower.endswith("paper") and lower.isalpha():
                material = "paper"  # sandpaper, wallpaper
            elif "-" in lower and lower.split("-")[0] in MATERIALS and lower.split("-")[1] in _MADE_SUFFIXES:
                material = MATERIALS[lower.split("-")[0]]  # "plastic-coated", "steel-framed"
            made_of = 0 <= i - intro_at <= 3
            if material is None or _negated(tokens, i) or made_of and _negated_intro(tokens, intro_at, i):
                continue
            if not made_of and (lower in COLOUR_MATERIALS or lower in MODIFIER_MATERIALS
                                and (nxt is None or not nxt.tag.startswith("NN"))):
                continue  # "silver tape" (a colour), "a steam iron" (the object itself)
            # the noun this material word modifies: skip further material/adjective words
            j = i + 1
            while j < n and (tokens[j].lower in MATERIALS or tokens[j].tag in ("JJ", "CC", ",")):
                j += 1
            head = tokens[j].lemma if j < n else ""
            if made_of:
                # what is made of it: a part ("a cap made of plastic") ranks as that part
                subject = next((t.lemma for t in reversed(tokens[max(0, intro_at - 3):intro_at]) if t.keep), "")
                rank = _MAIN_PART if subject in MAIN_PART_NOUNS else _MINOR_PART if subject in PART_NOUNS else _MADE_OF
            elif head in CONTAINER_NOUNS and any(t.lower in _INSIDE for t in tokens[max(0, i - 3):i]):
                rank = _CONTAINER
            elif head in MAIN_PART_NOUNS:
                rank = _MAIN_PART
            elif head in PART_NOUNS:
                rank = _MINOR_PART
            elif s_no == label_sentence and i in label_ids:
                rank = _IN_LABEL
            else:
                rank = _MENTION
            if lower in TEXTILE_SYNTHETICS and (head in TEXTILE_NOUNS or label_words & TEXTILE_NOUNS):
                material = "fabric"  # "running shorts in lightweight nylon"
            cand = (rank, -order, material)
            if best is None or cand > best:
                best = cand
        before += n
    return best[2] if best else None


def _first_category(sentences: list[list[Token]], table: dict[str, str], feature: str, words: set[str]) -> str | None:
    if words.isdisjoint(table):
        return None
    for tokens in sentences:
        for i, tok in enumerate(tokens):
            word = tok.lower
            if word not in table:
                continue
            if _negated(tokens, i):
                neg = NEGATED.get(word)
                if neg is not None and neg[0] == feature:
                    return neg[1]
                continue
            if feature == "texture" and table[word] == "rough" and i and tokens[i - 1].lower in SOFTENERS:
                return "medium"
            return table[word]
    return None


def _fragile_phrase(sentences: list[list[Token]], words: set[str]) -> bool:
    # "breaks easily", "easy to break", "handle with care"
    if words.isdisjoint(("care", "broken", "break", "breaks")):
        return False
    for tokens in sentences:
        words = [t.lower for t in tokens]
        text = " ".join(words)
        if "handle with care" in text or "easily broken" in text or "breaks easily" in text \
                or "easy to break" in text or "easily break" in text:
            return True
    return False


def _shape(sentences: list[list[Token]], label: str | None, words: set[str]) -> str | None:
    if not words.isdisjoint(SHAPE) or "long" in words:
        for tokens in sentences:
            for tok in tokens:
                if tok.lower in SHAPE and tok.tag != "JJD":
                    return SHAPE[tok.lower]
                if tok.lower == "long" and tok.tag in ("JJ", "RB"):
                    return "long"
    if label:
        head = label.split()[-1]
        return _SHAPE_NOUNS.get(head)
    return None


def _mass_hint(sentences: list[list[Token]], words: set[str]) -> str | None:
    if words.isdisjoint(LIGHT_WORDS) and words.isdisjoint(HEAVY_WORDS):
        return None
    for tokens in sentences:
        for i, tok in enumerate(tokens):
            nxt = tokens[i + 1].lower if i + 1 < len(tokens) else ""
            if tok.lower in LIGHT_WORDS and nxt not in LIGHT_NOT_MASS and not _negated(tokens, i):
                return "light"
            if tok.lower in HEAVY_WORDS and not _negated(tokens, i):
                return "heavy"
    return None


def _cues(nouns: set[str], label: str | None, joined: str) -> ShapeCues:
    sphere = not nouns.isdisjoint(SPHERE_WORDS) or (
        "ball" in joined and any(w.endswith("ball") and w.isalpha() for w in nouns))
    # the label's words decide whether the object is long and round, else all words do
    long_round = not LONG_ROUND_WORDS.isdisjoint(label.split() if label else nouns)
    return ShapeCues(sphere, not nouns.isdisjoint(CUBE_WORDS), sphere or not nouns.isdisjoint(ROUND_WORDS),
                     long_round)


def read_qualities(sentences: list[list[Token]]) -> Qualities:
    # every word and lemma once: most descriptions mention few category words, so each reader
    # below can skip its scan when none of its words occurs
    words = {t.lower for s in sentences for t in s}
    words.update([t.lemma for s in sentences for t in s if t.lemma is not t.lower])
    joined = " ".join(words)
    label, ids, s_no = _find_label(sentences)
    fragility = _first_category(sentences, FRAGILITY, "fragility", words)
    if fragility is None and _fragile_phrase(sentences, words):
        fragility = "fragile"
    return Qualities(
        label=label,
        shape=_shape(sentences, label, words),
        material=_material(sentences, ids, s_no, words, joined),
        texture=_first_category(sentences, TEXTURE, "texture", words),
        rigidity=_first_category(sentences, RIGIDITY, "rigidity", words),
        fragility=fragility,
        mass_hint=_mass_hint(sentences, words),
        cues=_cues(words, label, joined),
    )
