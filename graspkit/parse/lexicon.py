"""Domain words of object descriptions: units, dimension words and category synonyms.

Units come from `graspkit.units` (one table for the parser and the scraper); this module adds
only what a free-text reader needs on top: which words are *not* size/mass units (volumes,
electrical units), a few spellings units.py does not list (yards, "mtr"), and the vocabulary
that maps words to the categories of `graspkit.features.VOCABULARY`.
"""

from __future__ import annotations

from functools import lru_cache

from ..units import LENGTH_CM, MASS_G, canonical_unit

#: length spellings absent from graspkit.units (cm per unit)
EXTRA_LENGTH_CM: dict[str, float] = {
    "yard": 91.44, "yards": 91.44, "yd": 91.44, "yds": 91.44, "mtr": 100.0, "mtrs": 100.0,
    "km": 100_000.0, "kms": 100_000.0, "kilometre": 100_000.0, "kilometres": 100_000.0,
    "kilometer": 100_000.0, "kilometers": 100_000.0, "mile": 160_934.4, "miles": 160_934.4,
    "micron": 1e-4, "microns": 1e-4, "cm's": 1.0, "millimetre's": 0.1, "inche": 2.54, "inchs": 2.54,
}
_STONE_G, _SHORT_TON_G, _LONG_TON_G = 6350.29318, 907_184.74, 1_016_046.9088  # 14, 2000, 2240 lb
#: mass spellings absent from graspkit.units (g per unit); the two-word tons are one token
#: (quantities.merge_numbers). Nothing one can grasp weighs a ton: tons are read so that the
#: plausibility check drops such a mass with its warning (a stone, 6.35 kg, may be plausible)
EXTRA_MASS_G: dict[str, float] = {
    "grm": 1.0, "grms": 1.0, "kilogramme's": 1000.0, "lb's": 453.59237,
    "tonne": 1e6, "tonnes": 1e6, "metric ton": 1e6, "metric tons": 1e6,
    "short ton": _SHORT_TON_G, "short tons": _SHORT_TON_G, "long ton": _LONG_TON_G, "long tons": _LONG_TON_G,
    "stone": _STONE_G, "stones": _STONE_G, "st": _STONE_G,
    # a bare ton is the US short ton (2000 lb), the usual "ton" of American English, whose customary
    # units the parser reads; it may also be the UK long ton (2240 lb, 12 % more) or a tonne, so a
    # ton mass that is kept gets a warning (measures.py, AMBIGUOUS_UNITS)
    "ton": _SHORT_TON_G, "tons": _SHORT_TON_G,
}
#: units whose size depends on the country: a mass stated in them is read with a warning
AMBIGUOUS_UNITS = frozenset(("ton", "tons"))
#: units read only right after a number: "in" (the preposition), "m" and "g" (letters), "st"
#: ("St. Ives"), "stone" (a material), and the tons, which after "a" are a figure of speech
#: ("it weighs a ton")
AFTER_NUMBER_UNITS = frozenset("in in. m g st stone stones ton tons tonne tonnes".split()) | frozenset(
    w for w in EXTRA_MASS_G if " " in w)

#: measurement words that are not sizes or masses: their numbers must not become dimensions
OTHER_UNITS: frozenset[str] = frozenset("""
ml mls millilitre millilitres milliliter milliliters cl dl l ltr litre litres liter liters
gallon gallons gal quart quarts qt pint pints pt cc fl floz mah wh kwh w watt watts v volt volts
a amp amps mhz ghz hz gb mb tb kb mp px dpi rpm psi bar kpa db % percent degree degrees ° °c °f
sheet sheets page pages ct count pcs pc piece pieces pack packs
""".split())

#: single-letter units and "st" are read only in lower case ("3M tape" is a brand, not 3
#: metres; "St" is a saint or a street); quantities._unit_of reads them in an all-caps text
_CASE_SENSITIVE = {"m", "g", "st"}


@lru_cache(maxsize=8192)
def unit_factor(word: str) -> tuple[str, float] | None:
    """('length', cm per unit) or ('mass', g per unit) for a unit spelling, else None."""
    w = word.strip()
    if w.lower().rstrip(".") in _CASE_SENSITIVE and w.rstrip(".") != w.lower().rstrip("."):
        return None
    lw = w.lower()
    if lw in EXTRA_LENGTH_CM:
        return "length", EXTRA_LENGTH_CM[lw]
    if lw in EXTRA_MASS_G:
        return "mass", EXTRA_MASS_G[lw]
    u = canonical_unit(w)
    if u in LENGTH_CM:
        return "length", LENGTH_CM[u]
    if u in MASS_G:
        return "mass", MASS_G[u]
    return None


#: dimension words that follow a measure ("15 cm long") -> kind
DIM_AFTER: dict[str, str] = {
    "long": "length", "wide": "width", "broad": "width", "thick": "thickness", "deep": "depth",
    "tall": "height", "high": "height", "across": "across", "square": "square", "diameter": "diameter",
    "lengthwise": "length", "dia": "diameter", "diam": "diameter", "ø": "diameter", "⌀": "diameter",
}
#: dimension nouns ("a length of 15 cm", "15 cm in diameter", "on each side")
DIM_NOUN: dict[str, str] = {
    "length": "length", "width": "width", "breadth": "width", "thickness": "thickness",
    "depth": "depth", "height": "height", "diameter": "diameter", "diam": "diameter", "dia": "diameter",
    "radius": "radius", "circumference": "circumference", "girth": "circumference", "side": "side",
    "edge": "side", "ø": "diameter", "⌀": "diameter",
}
#: which of a >= b >= c a dimension word usually names (None: no preference)
SLOT_PREFERENCE: dict[str, int | None] = {
    "length": 0, "height": 0, "width": 1, "across": 1, "diameter": 1, "thickness": 2, "depth": 2,
    "side": None, "square": None, "radius": 1, "circumference": 1,
}

#: nouns that make one diameter stand for all three dimensions
SPHERE_WORDS = frozenset("ball balls sphere spheres spherical globe orb marble spheroid".split())
#: nouns that make one edge stand for all three dimensions
CUBE_WORDS = frozenset("cube cubes cubic die dice cube-shaped".split())
#: round objects longer than they are wide: a lone diameter names b and c, not a and b
LONG_ROUND_WORDS = frozenset("""
bottle can tin tube pipe rod roll candle marker pen pencil flashlight torch cylinder jar baton bat
screwdriver stick dowel tumbler glass mug cup thermos flask vase canister shaker biro crayon chalk
""".split())
#: round objects: "across" means the diameter
ROUND_WORDS = SPHERE_WORDS | LONG_ROUND_WORDS | frozenset("""
round circular cylindrical disc disk discs disks ring coin wheel plate lid cap bowl puck pot dish
cylinder-shaped knob doorknob apple orange peach plum lemon lime tomato melon grapefruit egg donut
coaster frisbee
""".split())

MATERIALS: dict[str, str] = {}
for _material, _words in {
    "fabric": "fabric cloth cotton felt wool woolen woollen textile polyester linen silk denim canvas "
              "fleece knit knitted terry velvet suede plush yarn microfiber microfibre burlap satin",
    "glass": "glass crystal pyrex borosilicate",
    "metal": "metal steel stainless aluminium aluminum iron cast-iron brass copper tin chrome chromed "
             "titanium zinc bronze nickel alloy pewter tungsten gold platinum silver wire",
    "paper": "paper cardboard carton paperboard cardstock papier-mache corrugated newsprint card",
    "plastic": "plastic plastics polypropylene polyethylene polycarbonate acrylic abs pvc vinyl nylon "
               "polystyrene styrofoam melamine resin hdpe peva eva ldpe perspex plexiglass plexiglas celluloid",
    "rubber": "rubber silicone latex neoprene elastomer",
    "wood": "wood wooden timber bamboo oak pine beech birch maple walnut plywood mdf hardwood "
            "softwood balsa cedar teak cherry-wood driftwood",
    "other": "ceramic ceramics porcelain stoneware earthenware terracotta clay stone marble granite "
             "concrete wax leather cork foam sponge carbon-fiber carbon-fibre fiberglass fibreglass "
             "soap",
}.items():
    for _w in _words.split():
        MATERIALS[_w] = _material
#: two-word materials, read before single words ("stainless steel", "cast iron")
MATERIAL_BIGRAMS: dict[tuple[str, str], str] = {
    ("stainless", "steel"): "metal", ("cast", "iron"): "metal", ("sheet", "metal"): "metal",
    ("carbon", "fiber"): "other", ("carbon", "fibre"): "other", ("memory", "foam"): "other",
    ("tin", "foil"): "metal", ("aluminium", "foil"): "metal", ("aluminum", "foil"): "metal",
    ("sterling", "silver"): "metal",
}
# Not material words: "rubbery", "glassy", "metallic" say what something is like ("a rubbery
# feel", "a metallic finish"), not what it is made of.
#: material words that state the material only as a noun's modifier ("an iron pan", "a wire
#: hanger"); as the head noun they name the object ("a steam iron", "a charging wire")
MODIFIER_MATERIALS = frozenset("iron wire".split())
#: material words that mostly name something else - a colour or finish ("silver duct tape"), an
#: object ("a playing card") - and are a material only after "made of" or in a bigram ("sterling
#: silver", "made of card"). "gold" stays a material: "a gold ring" ("gold-tone" and
#: "gold-coloured" are hyphenated words, not read as materials).
COLOUR_MATERIALS = frozenset("silver card".split())
#: synthetics that are woven into fabric for textile objects ("running shorts in nylon") and
#: are plastic otherwise ("a nylon spatula")
TEXTILE_SYNTHETICS = frozenset("nylon".split())
#: objects made of fabric: a synthetic in their description is a fabric
TEXTILE_NOUNS = frozenset("""
shorts shirt t-shirt tee jacket coat trousers pants jeans skirt dress sock socks glove gloves mitten
hat scarf bag backpack rucksack tote pouch strap webbing rope tent sheet pillowcase towel apron
jersey hoodie sweater vest tights leggings swimsuit belt lanyard
""".split())
#: nouns after a material word that make it a part's material, not the body's; those also in
#: MAIN_PART_NOUNS are main parts, the rest minor parts (see graspkit.parse.qualities)
PART_NOUNS = frozenset("""
handle handles lid lids cap caps grip grips strap straps base trim tip tips blade blades button buttons
cover label sleeve rim knob knobs clip clips cord string hinge hinges ring band insert window feet leg
legs wheel wheels top bottom spout nozzle bristles bristle head shaft screws zipper lining coating
""".split())
#: parts that carry the object's material: its body ("a hammer with a wooden handle and a steel
#: head" is metal); the other PART_NOUNS are minor parts (handle, grip, cap, lid, strap, ...)
MAIN_PART_NOUNS = frozenset("head heads blade blades shaft shafts body shell casing housing barrel frame frames".split())
#: what holds or wraps the object: the material the hand touches ("soap in its paper wrapper")
CONTAINER_NOUNS = frozenset("""
wrapper wrapping wrap packaging package packet pack box carton bottle jar tube bag pouch sachet tin can
case container tub envelope sheath
""".split())
#: vessels for drinks and other liquids: "oz" before one is a fluid ounce, the vessel's capacity
#: ("a 32 oz water bottle"); boxes and bags (CONTAINER_NOUNS) hold dry goods weighed in ounces
VESSEL_NOUNS = frozenset("""
bottle jar cup mug tumbler glass flask thermos jug pitcher carafe canteen can tin tub container
kettle beaker decanter growler
""".split())
#: words that introduce the body material ("made of", "made from")
MATERIAL_INTRO = frozenset("made constructed built crafted moulded molded formed manufactured cast".split())

TEXTURE: dict[str, str] = {w: "smooth" for w in
                           "smooth glossy polished sleek slick slippery shiny silky glazed lacquered".split()}
TEXTURE.update({w: "rough" for w in
                "rough coarse textured gritty grainy bumpy ribbed ridged knurled fuzzy furry hairy abrasive "
                "scratchy grooved jagged bristly".split()})
TEXTURE.update({w: "medium" for w in "matte matt semi-gloss satin-finish".split()})

RIGIDITY: dict[str, str] = {w: "rigid" for w in "rigid hard stiff firm inflexible unbending".split()}
RIGIDITY.update({w: "squeezable" for w in
                 "squeezable soft squishy squashy spongy compressible springy flexible bendy pliable "
                 "elastic stretchy deformable bendable pliant".split()})
RIGIDITY.update({w: "floppy" for w in "floppy limp drapey droopy flaccid".split()})

FRAGILITY: dict[str, str] = {w: "fragile" for w in "fragile delicate breakable brittle flimsy".split()}
FRAGILITY.update({w: "sturdy" for w in
                  "sturdy robust durable tough strong unbreakable shatterproof shatter-proof heavy-duty "
                  "indestructible rugged".split()})

SHAPE: dict[str, str] = {w: "thin" for w in "flat thin slim sheet planar wafer flattened".split()}
SHAPE.update({w: "compact" for w in "compact chunky stubby squat blocky cube-like".split()})
SHAPE.update({w: "prism" for w in "prism prismatic rectangular box-shaped boxy cuboid brick-shaped".split()})
SHAPE.update({w: "long" for w in "elongated slender rod-like stick-like lanky".split()})
SHAPE.update({w: "radial" for w in "spherical sphere ball-shaped globular spheroidal".split()})

#: modifiers that soften a texture word to "medium" ("slightly rough")
SOFTENERS = frozenset("slightly somewhat moderately fairly lightly mildly bit little partly semi".split())
#: "not fragile" -> sturdy; negation of other words is left unread
NEGATED: dict[str, tuple[str, str]] = {
    "fragile": ("fragility", "sturdy"), "delicate": ("fragility", "sturdy"),
    "breakable": ("fragility", "sturdy"), "rigid": ("rigidity", "squeezable"),
    "hard": ("rigidity", "squeezable"), "soft": ("rigidity", "rigid"), "flexible": ("rigidity", "rigid"),
    "smooth": ("texture", "rough"), "rough": ("texture", "smooth"),
}
NEGATIONS = frozenset("not no non never isn't aren't wasn't n't".split())

LIGHT_WORDS = frozenset("light lightweight featherweight light-weight weightless".split())
HEAVY_WORDS = frozenset("heavy hefty weighty heavyweight".split())
#: after "light", these words mean a colour or another thing, not a low mass
LIGHT_NOT_MASS = frozenset("""
blue green grey gray brown pink yellow red purple colour color colored coloured wood bulb source
beam switch light weight
""".split())

#: a mass after these words is what the object carries, not what it weighs
#: (unit word, noun) compounds that name a thing, not a measure: "a foot pump", "a pound cake"
UNIT_COMPOUNDS = frozenset({
    ("foot", "pump"), ("foot", "pedal"), ("foot", "rest"), ("foot", "stool"), ("foot", "bath"),
    ("foot", "switch"), ("foot", "massager"), ("foot", "file"), ("foot", "brush"), ("foot", "cream"),
    ("pound", "cake"), ("pound", "sign"), ("gram", "scale"), ("inch", "worm"), ("meter", "reader"),
    ("metre", "reader"), ("yard", "sale"), ("yard", "stick"), ("ton", "bag"),
})
CAPACITY_WORDS = frozenset("capacity holds hold holding supports support load max maximum rated up carries".split())
WEIGHT_WORDS = frozenset("weigh weighs weighed weighing weight mass heavy".split())

#: head nouns that do not name an object
GENERIC_NOUNS = frozenset("""
thing things object objects item items something stuff one piece it this that product unit
""".split())
#: leading adjectives dropped from a label ("a small red mug" -> "red mug")
VAGUE_ADJECTIVES = frozenset("""
small large big little tiny huge typical ordinary standard regular simple plain normal nice old new
common basic cheap generic usual everyday medium-sized medium sized mid-sized average
""".split())
#: "a pack of pencils": the label continues past "of"
COLLECTIVE_NOUNS = frozenset("pack set box bag bunch pair roll stack bundle packet case jar bottle tube can bar sheet".split())

#: function words removed before chunking; prepositions, "and", "not" and measure words stay
STOP_WORDS = frozenset("""
a an the this that these those it its it's itself is are was were be been being am 's has have had
having do does did i me my we our you your he she they them their his her which who whom what there
here just very really quite so also too can could would should will may might must shall appear
appears appeared seem seems seemed look looks looked feel feels felt come comes came get gets got
like as if then because while when where how all both only own same such pretty rather something
basically probably maybe perhaps actually overall total totally
""".split())
