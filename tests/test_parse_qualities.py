"""graspkit.parse.qualities: categories and the label."""

import pytest

from graspkit.parse import prepare
from graspkit.parse.qualities import read_qualities


def q(text):
    return read_qualities(prepare(text))


@pytest.mark.parametrize("text, label", [
    ("A scientific calculator with plastic body. It is 15 cm long.", "scientific calculator"),
    ("It is made of wood. The wedge is 6 cm long.", "wedge"),
    ("A small red mug", "red mug"),
    ("A pack of 12 pencils", "pack of pencils"),
    ("Dimensions: 15 x 8 cm. A box.", "box"),
    ("Something made of plastic, 15 cm long", None),
    ("It is about ten centimetres long", None),
    ("A plastic plum the size of a golf ball", "plastic plum"),
    ("", None),
    # a description that names only a part (or a material's piece) is of that part: the paper's objects
    ("plastic cap", "plastic cap"),
    ("a lid", "lid"),
    ("Wood piece, 6 cm long", "wood piece"),
    ("A hammer with a rubber grip", "hammer"),  # a part after the object does not replace it
    ("a piece of wood", None),  # a piece and a material alone still name nothing
    ("Weight: 2 kg", None),
    ("A remote, black plastic", "remote"),  # the head before the comma, not "black plastic"
])
def test_label(text, label):
    assert q(text).label == label


@pytest.mark.parametrize("text, material", [
    ("A steel knife with a wooden handle", "metal"),
    ("A mug made of ceramic with a metal handle", "other"),
    ("a wooden spoon", "wood"),
    ("stainless steel water bottle", "metal"),
    ("a cast iron pan", "metal"),
    ("a cardboard box", "paper"),
    ("a felt pad", "fabric"),
    ("a neoprene-coated dumbbell", "rubber"),
    ("Windex glass cleaner in a plastic bottle", "plastic"),
    ("a pair of glasses with plastic frames", "plastic"),
    ("a sheet of sandpaper", "paper"),
    ("it is not glass", None),
    ("a red ball", None),
    ("A remote, black plastic", "plastic"),
])
def test_material(text, material):
    assert q(text).material == material


def test_texture_rigidity_fragility_and_negation():
    r = q("A fragile glass, smooth and rigid")
    assert (r.fragility, r.texture, r.rigidity) == ("fragile", "smooth", "rigid")
    assert q("it is not fragile").fragility == "sturdy"
    assert q("slightly rough surface").texture == "medium"
    assert q("soft and squeezable").rigidity == "squeezable"
    assert q("a floppy cloth").rigidity == "floppy"
    assert q("easy to break").fragility == "fragile"


def test_shape_and_mass_hints():
    assert q("a long thin stick").shape in ("long", "thin")
    assert q("a flat plate").shape == "thin"
    assert q("a tennis ball").shape == "radial"
    assert q("it is 15 cm long").shape is None  # "long" after a measure is a dimension word
    assert q("a lightweight box").mass_hint == "light"
    assert q("a light blue box").mass_hint is None
    assert q("quite heavy").mass_hint == "heavy"


def test_shape_cues():
    assert q("a softball").cues.sphere
    assert q("a Rubik's cube").cues.cube
    assert q("a bottle").cues.long_round and q("a bottle").cues.round
    assert not q("a box").cues.round


# -- material rules (see the qualities module docstring); each case fails without its rule ------

@pytest.mark.parametrize("text, material", [
    ("a gold necklace, 45 cm long", "metal"),  # fuller metal lexicon
    ("a platinum ring", "metal"),
    ("a gold-plated pen", "metal"),  # "-plated" states the material like "-coated"
    ("a carbon fiber rod", "other"),  # a two-word material with no one-word material in the text
])
def test_metal_lexicon_and_bigrams(text, material):
    assert q(text).material == material


@pytest.mark.parametrize("text, material", [
    ("wire coat hanger, 16 inches wide", "metal"),  # modifier: the hanger is wire
    ("a wire basket", "metal"),
    ("a charging wire, 1 m long", None),  # head noun: a cable, its material unstated
    ("an iron pan", "metal"),
    ("a pan made of iron", "metal"),
    ("steam iron, roughly 27 cm long", None),  # head noun: the appliance, not its material
    ("a curling iron", None),
])
def test_iron_and_wire_are_materials_only_as_modifiers(text, material):
    assert q(text).material == material


@pytest.mark.parametrize("text, material", [
    ("Silver duct tape, one roll", None),  # a colour
    ("a sterling silver spoon", "metal"),
    ("a spoon made of silver", "metal"),
])
def test_silver_is_a_colour_unless_stated_as_material(text, material):
    assert q(text).material == material


@pytest.mark.parametrize("text, material", [
    ("Mini football, 14cm diameter, rubbery feel.", None),  # a feel, not a material
    ("a plastic case with a metallic finish", "plastic"),
    ("a glassy surface", None),
])
def test_resemblance_words_are_not_materials(text, material):
    assert q(text).material == material


@pytest.mark.parametrize("text, material", [
    ("A bar of soap still in its paper wrapper", "paper"),  # the wrapper is what the hand touches
    ("A bar of soap with a paper wrapper", "other"),  # not "in" it: the soap's own material wins
    ("a bar of soap", "other"),  # a substance that is the object itself
    ("pills in a plastic bottle", "plastic"),
])
def test_a_container_holding_the_object_gives_its_material(text, material):
    assert q(text).material == material


@pytest.mark.parametrize("text", [
    "A claw hammer with a wooden handle and a steel head, about 1.5 lb.",
    "A claw hammer with a steel head and a wooden handle",
    "a knife with a plastic handle and a steel blade",
])
def test_main_part_material_wins_over_minor_part(text):
    assert q(text).material == "metal"


def test_material_in_the_name_wins_over_a_main_part():
    assert q("a wooden spoon with a steel head").material == "wood"


@pytest.mark.parametrize("text, material", [
    ("a plastic toy made of wood", "wood"),  # "made" (lemma "make") introduces the material
    ("An empty jam jar with a metal lid, made of glass", "glass"),
    ("A steel water bottle with a cap made of plastic", "metal"),  # a part is made of it
    ("A brush whose head is made of nylon, with a wooden handle", "plastic"),  # the main part
])
def test_made_of(text, material):
    assert q(text).material == material


@pytest.mark.parametrize("text, material, label", [
    ("a little box made of card, 18 x 12.5 x 4 cm", "paper", "box"),
    ("Plastic card, 8.5 cm x 5.4 cm", "plastic", "plastic card"),  # an object, and still a label
    ("a playing card, 9 x 6 cm", None, "playing card"),
])
def test_card_is_a_material_only_when_stated_as_one(text, material, label):
    got = q(text)
    assert (got.material, got.label) == (material, label)


@pytest.mark.parametrize("text, material", [
    ("Running shorts in lightweight nylon, 45 cm long", "fabric"),
    ("nylon webbing strap, 1 m", "fabric"),
    ("a nylon spatula, 30 cm", "plastic"),
])
def test_nylon_is_fabric_in_textile_objects(text, material):
    assert q(text).material == material


# -- review fixes, second round --------------------------------------------------------------

@pytest.mark.parametrize("text, material", [
    ("it is not made of glass", None),  # the negation is before "made", not before the material
    ("it is not made of plastic, it is made of metal", "metal"),
    ("a box that isn't made of wood", None),
    ("not made of glass but of plastic", "plastic"),
    ("a No. 2 wooden pencil", "wood"),  # "No." is the number sign, not a negation
    ("no wooden parts", None),
    ("a paper clip", None),  # the exclusion holds for the "...paper" words too
    ("a box of paper clips", None),
    ("a sheet of wallpaper", "paper"),
    ("a knife not only made of steel but also sharp", "metal"),  # "not only" affirms
])
def test_negations_and_false_materials(text, material):
    assert q(text).material == material


def test_no_before_a_number_does_not_negate_other_qualities():
    assert q("a No. 2 fragile pencil").fragility == "fragile"


@pytest.mark.parametrize("text, label", [
    ("a key", "key"), ("a brass key", "brass key"), ("a saw", "saw"), ("a remote", "remote"),
    ("an orange", "orange"), ("a t-shirt", "t-shirt"), ("a house key", "house key"), ("an allen key", "allen key"),
    ("a hand saw", "hand saw"), ("The TV remote is 19 by 6 by 2.5 centimetres", "tv remote"),
])
def test_a_head_noun_the_tagger_reads_as_an_adjective_or_verb_is_the_label(text, label):
    assert q(text).label == label


@pytest.mark.parametrize("text, label, material", [
    ("a sponge", "sponge", "other"), ("a glass", "glass", "glass"), ("a marble", "marble", "other"),
    ("a stone", "stone", "other"), ("a wire", "wire", None), ("a sponge, 10 cm long", "sponge", "other"),
    ("The plastic is hard and smooth.", None, "plastic"),  # "the": the material, not a thing
])
def test_a_thing_named_by_a_material_noun_after_a_or_an(text, label, material):
    got = q(text)
    assert (got.label, got.material) == (label, material)
