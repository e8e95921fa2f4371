"""graspkit.scrape on the saved product pages in tests/pages (every test is offline)."""

from __future__ import annotations

import json
import random
import urllib.error
from email.message import Message
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from graspkit.exceptions import DataValidationError
from graspkit.features import VOCABULARY
from graspkit.kb import load_kb
from graspkit.scrape import (
    ScrapeError,
    evaluate_pages,
    field_summary,
    map_material,
    pages_to_rows,
    scrape,
    scrape_file,
    scrape_html,
)
from graspkit.scrape.evaluate import load_truth
from graspkit.scrape.fetch import PoliteFetcher
from graspkit.scrape.labels import classify_label
from graspkit.scrape.quantity import find_dimensions, find_length_cm, find_mass_g, parse_number

PAGES = Path(__file__).parent / "pages"
SCORED = ["a_cm", "b_cm", "c_cm", "mass_g", "material"]


@pytest.fixture(scope="module")
def evaluation():
    return evaluate_pages(PAGES)


# --- the target: field accuracy over the saved pages -------------------------------------------

def test_enough_pages_each_with_ground_truth():
    pages = sorted(PAGES.glob("*.html"))
    truths = sorted(PAGES.glob("*.truth.json"))
    assert len(pages) >= 30
    assert [p.with_suffix(".truth.json") for p in pages] == truths
    for path in truths:
        truth = json.loads(path.read_text(encoding="utf-8"))
        dims = [truth[k] for k in ("a_cm", "b_cm", "c_cm") if truth[k] is not None]
        assert dims == sorted(dims, reverse=True), path.name
        assert truth["material"] is None or truth["material"] in VOCABULARY["material"], path.name


def test_field_accuracy_at_least_95_percent_and_no_crash(evaluation):
    frame, accuracy = evaluation
    assert frame["crashed"].isna().all(), frame[frame["crashed"].notna()][["page", "crashed"]]
    scored = frame[frame["field"].isin(SCORED) & frame["present"]]
    assert len(scored) >= 200  # enough present fields for the percentage to mean something
    wrong = scored[~scored["correct"]][["page", "field", "truth", "scraped"]]
    assert accuracy >= 0.95, f"accuracy {accuracy:.3f}; wrong:\n{wrong.to_string()}"
    summary = field_summary(frame)
    assert (summary.loc[SCORED, "accuracy"] >= 0.9).all(), summary


def test_few_values_invented_for_fields_a_page_does_not_give(evaluation):
    frame, _ = evaluation
    absent = frame[frame["field"].isin(SCORED) & ~frame["present"]]
    assert len(absent) >= 30
    spurious = absent[absent["spurious"]]
    assert len(spurious) <= 0.05 * len(absent), spurious[["page", "field", "scraped"]].to_string()


def test_contradictions_are_reported_and_structured_data_wins(evaluation):
    frame, _ = evaluation
    expected = frame[frame["conflict_expected"]]
    assert len(expected) >= 4
    assert expected["conflict_reported"].all(), expected[["page", "field"]]
    walmart = scrape_file(PAGES / "walmart_conflict.html")
    (conflict,) = [c for c in walmart.conflicts if c.field == "mass_g"]
    assert conflict.kept.source == "json-ld" and conflict.other.source == "table"
    assert walmart.mass_g.value == pytest.approx(1.2 * 453.59237)
    spork = scrape_file(PAGES / "microdata_table_conflict.html")
    assert spork.material.value == "metal" and spork.material.source == "microdata"
    assert any(c.field == "material" and c.other.value == "plastic" for c in spork.conflicts)


# --- item vs package, broken and non-product pages ------------------------------------------

def test_package_dimensions_are_not_the_items():
    only = scrape_file(PAGES / "walmart_shipping_only.html")
    assert only.dimensions is None and only.mass_g is None
    assert only.package_dimensions is not None and only.package_mass_g is not None
    reasons = {m.field: m.reason for m in only.missing}
    assert "package" in reasons["a_cm"] and "package" in reasons["mass_g"]
    both = scrape_file(PAGES / "amazon_water_bottle.html")
    assert both.dims_cm == pytest.approx((27.432, 9.144, 9.144))
    assert max(both.package_dimensions.value) == pytest.approx(11.6 * 2.54)


@pytest.mark.parametrize("name, reason", [("empty", "empty page"), ("binary_junk", "not an HTML document"),
                                          ("non_product_blog", "not a product page"),
                                          ("non_product_404", "not a product page")])
def test_unreadable_pages_give_empty_results_with_reasons(name, reason):
    result = scrape_file(PAGES / f"{name}.html")
    assert not result.is_product
    assert result.dimensions is None and result.mass_g is None and result.material is None
    assert {m.field for m in result.missing} == {"name", "a_cm", "b_cm", "c_cm", "mass_g", "material"}
    assert any(reason in n for n in result.notes)


def test_broken_pages_give_partial_results_with_reasons():
    truncated = scrape_file(PAGES / "broken_truncated.html")
    assert truncated.mass_g.value == pytest.approx(200) and truncated.material.value == "rubber"
    assert any("json-ld block 1 is not valid JSON" in n for n in truncated.notes)
    spoons = scrape_file(PAGES / "broken_jsonld.html")  # one block with a trailing comma, one cut off
    assert spoons.mass_g.source == "json-ld" and spoons.dims_cm == pytest.approx((30, 6, 1.2))
    assert any("json-ld block 2" in n for n in spoons.notes)


def test_missing_fields_say_why():
    towel = scrape_file(PAGES / "target_towel.html")
    reasons = {m.field: m.reason for m in towel.missing}
    assert set(reasons) == {"c_cm"} and "only 2" in reasons["c_cm"]
    jar = scrape_file(PAGES / "missing_dims.html")
    assert {m.field for m in jar.missing} == {"a_cm", "b_cm", "c_cm", "mass_g"}


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(ScrapeError, match="no such file"):
        scrape_file(tmp_path / "nope.html")


@pytest.mark.parametrize("content, message", [(b"\xff\xfe{}", "not UTF-8 JSON"), (None, "is a directory"),
                                              (b"[1, 2]", "must be a JSON object"),
                                              (b'{"name": "x", "a_cm": true, "b_cm": null, "c_cm": null, '
                                               b'"mass_g": null, "material": null}', "got True")])
def test_bad_ground_truth_files_are_clear_errors(tmp_path, content, message):
    path = tmp_path / "page.truth.json"
    if content is None:
        path.mkdir()
    else:
        path.write_bytes(content)
    with pytest.raises(DataValidationError, match=message) as info:
        load_truth(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("kwargs, message", [({"delay_s": -1}, "delay_s"), ({"delay_s": float("nan")}, "delay_s"),
                                             ({"timeout_s": 0}, "timeout_s"), ({"max_bytes": 0}, "max_bytes")])
def test_fetcher_settings_are_checked_with_a_clear_error(kwargs, message):
    with pytest.raises(ScrapeError, match=f"{message} must be"):
        PoliteFetcher(**kwargs)
    with pytest.raises(ValueError):  # as bad settings always were
        PoliteFetcher(**kwargs)


def test_a_malformed_url_is_a_scrape_error_that_names_it():
    with pytest.raises(ScrapeError, match=r"http://\[::1: not a valid URL"):
        scrape("http://[::1", fetcher=PoliteFetcher(opener=lambda *a: pytest.fail("fetched")))


def test_scraping_is_deterministic():
    page = PAGES / "jsonld_conflict_text.html"
    assert scrape_file(page).to_dict() == scrape_file(page).to_dict()


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(st.binary(max_size=300), st.text(max_size=300),
                 st.lists(st.sampled_from(["<div>", "</div>", "<table><tr><td>Weight", "<td>", ": 3 x 4 cm",
                                           '<script type="application/ld+json">{"@type":"Product",', "</script>",
                                           "1,5 kg", "Ø", "½", "<li><b>Material:</b>", "steel", "x", "\x00"]),
                          max_size=25).map("".join)))
def test_no_input_crashes_the_scraper(data):
    result = scrape_html(data, "fuzz")
    assert result.to_dict()["page"] == "fuzz"
    json.dumps(result.to_dict(), allow_nan=False)


def test_mutated_saved_pages_never_crash():
    rng = random.Random(8)
    for name in ("amazon_water_bottle", "etsy_jsonld_inches", "ikea_box", "microdata_product"):
        data = (PAGES / f"{name}.html").read_bytes()
        for _ in range(12):
            cut = bytearray(data[:rng.randrange(len(data))])
            for _ in range(8):
                i = rng.randrange(len(cut) + 1)
                cut[i:i + rng.randrange(0, 20)] = rng.choice([b"<", b'"', b"}", b" x ", b"\xff", b"</td>", b""])
            scrape_html(bytes(cut), name).to_dict()


def test_saved_pages_constant_points_at_the_pages():
    from graspkit.scrape import SAVED_PAGES

    assert SAVED_PAGES.resolve() == PAGES.resolve()


# --- structured data, units, numbers, materials, labels --------------------------------------

@pytest.mark.parametrize("code, value, cm", [("CMT", 20, 20), ("MMT", 85, 8.5), ("INH", 3, 7.62), ("FOT", 2, 60.96),
                                             ("MTR", 1.2, 120)])
def test_length_unit_codes(code, value, cm):
    html = ('<script type="application/ld+json">{"@type":"Product","name":"X","width":{"@type":"QuantitativeValue",'
            f'"value":{value},"unitCode":"{code}"}}}}</script>')
    assert scrape_html(html).dims_cm[0] == pytest.approx(cm)


@pytest.mark.parametrize("code, value, grams", [("GRM", 950, 950), ("KGM", 2.3, 2300), ("ONZ", 9, 255.146),
                                                ("LBR", 1.2, 544.311), ("MGM", 500, 0.5)])
def test_mass_unit_codes(code, value, grams):
    html = ('<script type="application/ld+json">{"@type":"Product","name":"X","weight":{"@type":"QuantitativeValue",'
            f'"value":{value},"unitCode":"{code}"}}}}</script>')
    assert scrape_html(html).mass_g.value == pytest.approx(grams, rel=1e-4)


def test_quantitative_value_without_unit_is_reported_not_guessed():
    html = '<script type="application/ld+json">{"@type":"Product","name":"X","weight":{"value":3}}</script>'
    result = scrape_html(html)
    assert result.mass_g is None and any("no unit" in n for n in result.notes)


@pytest.mark.parametrize("text, expected", [
    ("6.1 x 3.1 x 0.6 inches; 4.1 Ounces", (15.494, 7.874, 1.524)),
    ("4.5 Inches (H) x 5.3 Inches (W) x 3.6 Inches (D)", (13.462, 11.43, 9.144)),
    ('3.6"L x 3.6"W x 10.8"H', (27.432, 9.144, 9.144)),
    ("15.5*7.6*1.1cm", (15.5, 7.6, 1.1)),
    ("Ø 10.5 cm x 17 cm", (17, 10.5, 10.5)),
    ('4 1/2" x 3 1/2" x 1/2"', (11.43, 8.89, 1.27)),
    ("12,5 x 8,8 x 8,2 cm", (12.5, 8.8, 8.2)),
    ("W 26 x D 37 x H 17.5 cm", (37, 26, 17.5)),
    ("40 × 20 cm", (40, 20)),
    ("1.2 m x 60 cm x 75 cm", (120, 75, 60)),
])
def test_dimension_strings(text, expected):
    assert find_dimensions(text).values_cm == pytest.approx(expected)


@pytest.mark.parametrize("text", ["8x10 photos", "3x USB-A", "12 x 8", "size 10"])
def test_numbers_without_length_units_are_not_dimensions(text):
    assert find_dimensions(text) is None


@pytest.mark.parametrize("text, grams", [(".85 Pounds", 385.554), ("1 lb 2 oz", 510.291), ("0.03kg", 30),
                                         ("1,250 g", 1250), ("0,245 kg", 245), ("3 1/4 oz", 92.136),
                                         ("weighs twelve ounces", 340.194)])
def test_masses(text, grams):
    assert find_mass_g(text) == pytest.approx(grams, rel=1e-4)


def test_fluid_ounces_are_not_a_mass():
    assert find_mass_g("25 fl oz") is None and find_mass_g("12 fluid ounces") is None


def test_numbers():
    assert parse_number("12,5") == 12.5 and parse_number("1,250") == 1250
    assert parse_number("1,250", decimal_comma=True) == 1.25  # a page that writes "0,245 kg"
    assert parse_number("5½") == 5.5 and parse_number("1-1/2") == 1.5 and parse_number(".75") == 0.75
    assert find_length_cm("4 ft 6 in") == pytest.approx(137.16)
    assert find_length_cm("about six inches long") == pytest.approx(15.24)


@pytest.mark.parametrize("text, material", [
    ("stainless steel", "metal"), ("100% cotton", "fabric"), ("ceramic", "other"), ("Feldspar porcelain", "other"),
    ("Food-grade silicone", "rubber"), ("rubberwood", "wood"), ("olivewood", "wood"), ("Fiberglass", "plastic"),
    ("Solid oak with glass front", "wood"), ("20% cotton, 80% polyester", "fabric"), ("Tempered glass", "glass"),
    ("recycled paper", "paper"), ("ABS + PC", "plastic"), ("See description", None), ("Imported", None),
])
def test_material_strings_map_to_the_vocabulary(text, material):
    assert map_material(text) == material


@pytest.mark.parametrize("label, kind, axis, package, unit", [
    ("Item Weight", "mass", None, False, None), ("Shipping Weight", "mass", None, True, None),
    ("Assembled Product Dimensions (L x W x H)", "dimensions", None, False, None),
    ("Package Dimensions", "dimensions", None, True, None), ("Product Depth (in.)", "axis", "depth", False, "in"),
    ("Overall Height - Top to Bottom", "axis", "height", False, None), ("Item Dimensions LxWxH", "dimensions", None,
                                                                         False, None),
    ("Handle Length (in.)", None, None, False, "in"), ("Head Weight (oz.)", None, None, False, "oz"),
    ("Maximum Weight Capacity", None, None, False, None), ("Fabric Weight", None, None, False, None),
    ("Capacity (Volume)", None, None, False, None), ("Material Type", "material", None, False, None),
    ("Handle Material", "part_material", None, False, None), ("Overall diameter", "axis", "diameter", False, None),
])
def test_labels(label, kind, axis, package, unit):
    got = classify_label(label)
    assert (got.kind, got.axis, got.package, got.unit_hint) == (kind, axis, package, unit)


# --- knowledge-base rows --------------------------------------------------------------------

def test_pages_to_rows_gives_valid_rows_with_annotations_marked():
    pages = [PAGES / f"{n}.html" for n in ("shopify_jsonld_cm", "amazon_mouse", "empty", "missing_dims")]
    rows = pages_to_rows(pages)
    assert list(rows["source"]) == ["https://oakandember.example/products/walnut-serving-board",
                                    "https://www.amazon.example/Logi-Wireless-Mouse-M185/dp/B004YAVF8I"]
    board, mouse = rows.iloc[0], rows.iloc[1]
    assert (board.a_cm, board.b_cm, board.c_cm, board.mass_g, board.material) == (40, 20, 1.9, 950, "wood")
    assert board.source_ref == "Walnut Serving Board"
    assert "material" not in board.annotated and "shape" in board.annotated
    assert {"material", "shape"} <= set(mouse.annotated.split(";")) and "mass_g" not in mouse.annotated
    assert dict(rows.attrs["skipped"]) == {str(PAGES / "empty.html"): "empty page",
                                           str(PAGES / "missing_dims.html"):
                                               "the page gives neither dimensions nor a weight"}
    kb = load_kb()
    assert not set(rows["id"]) & set(kb["id"])


# --- polite fetching (offline: a fake transport) ----------------------------------------------

class _Response:
    def __init__(self, body: bytes, ctype: str = "text/html; charset=utf-8", url: str = ""):
        self.body, self.url = body, url
        self.headers = Message()
        self.headers["Content-Type"] = ctype

    def read(self, n=-1):
        return self.body if n < 0 else self.body[:n]

    def geturl(self):
        return self.url

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def _fake_site(robots: str | None):
    requests = []

    def opener(request, timeout):
        requests.append((request.full_url, request.get_header("User-agent"), timeout))
        if request.full_url.endswith("/robots.txt"):
            if robots is None:
                raise urllib.error.HTTPError(request.full_url, 404, "Not Found", Message(), None)
            return _Response(robots.encode(), "text/plain")
        return _Response((PAGES / "amazon_mouse.html").read_bytes(), url=request.full_url)
    return opener, requests


def test_fetch_obeys_robots_txt_and_identifies_itself():
    opener, requests = _fake_site("User-agent: *\nDisallow: /private/\n")
    fetcher = PoliteFetcher(opener=opener, delay_s=0)
    with pytest.raises(ScrapeError, match="robots.txt does not allow"):
        fetcher.fetch("https://shop.example/private/p1")
    response = fetcher.fetch("https://shop.example/p/1")
    assert b"Logi Wireless Mouse" in response.body and response.charset == "utf-8"
    assert all(ua.startswith("graspkit/") for _, ua, _ in requests)
    assert [u for u, _, _ in requests].count("https://shop.example/robots.txt") == 1
    assert all(t == 10.0 for *_, t in requests)


def test_fetch_waits_between_requests_to_one_site():
    opener, _ = _fake_site(None)  # no robots.txt: everything allowed
    now, slept = [100.0], []
    fetcher = PoliteFetcher(opener=opener, delay_s=2.0, clock=lambda: now[0], sleep=slept.append)
    fetcher.fetch("https://shop.example/p/1")
    fetcher.fetch("https://shop.example/p/2")
    assert slept and all(s == pytest.approx(2.0) for s in slept)


def test_fetch_respects_crawl_delay_and_rejects_non_http():
    opener, _ = _fake_site("User-agent: *\nCrawl-delay: 7\n")
    slept = []
    fetcher = PoliteFetcher(opener=opener, delay_s=1.0, clock=lambda: 0.0, sleep=slept.append)
    fetcher.fetch("https://shop.example/a")
    fetcher.fetch("https://shop.example/b")
    assert slept[-1] == pytest.approx(7.0)
    with pytest.raises(ScrapeError, match="only http"):
        fetcher.fetch("file:///etc/passwd")


# --- decoding: BOM, declarations, then UTF-8, before the binary check --------------------------

_GRINDER = PAGES / "utf16_bom_grinder.html"
_GRINDER_TEXT = _GRINDER.read_bytes()[2:].decode("utf-16-le")


def _grinder_ok(result) -> None:
    assert result.is_product, result.notes
    assert result.name.value.startswith("Café Moulin")
    assert result.dims_cm == pytest.approx((22, 13.5, 13.5)) and result.mass_g.value == pytest.approx(1150)
    assert result.material.value == "wood"
    assert not any("binary" in n or "undecodable" in n for n in result.notes)


def test_saved_utf16_page_with_bom_is_read_not_called_binary():
    assert _GRINDER.read_bytes()[:2] == b"\xff\xfe"
    result = scrape_file(_GRINDER)
    _grinder_ok(result)
    assert "decoded as utf-16-le (by bom)" in result.notes


@pytest.mark.parametrize("encoding, bom, how", [
    ("utf-16-be", b"\xfe\xff", "bom"), ("utf-32-le", b"\xff\xfe\x00\x00", "bom"),
    ("utf-8", b"\xef\xbb\xbf", None), ("utf-16-le", b"", "zero bytes"), ("utf-16-be", b"", "zero bytes")])
def test_unicode_encodings_are_recognised(encoding, bom, how):
    result = scrape_html(bom + _GRINDER_TEXT.encode(encoding), "grinder")
    _grinder_ok(result)
    assert (f"decoded as {encoding} (by {how})" in result.notes) if how else not result.notes


def test_declared_charsets_are_used_and_a_wrong_one_is_skipped():
    legacy = _GRINDER_TEXT.replace('charset="utf-16"', 'charset="windows-1252"').replace(
        "charset=utf-16", "charset=windows-1252")
    data = legacy.encode("cp1252")  # "×", "é", "€" as single bytes, which are invalid UTF-8
    _grinder_ok(scrape_html(data, "legacy"))
    latin = legacy.replace("windows-1252", "ISO-8859-1").translate(str.maketrans("€–—“”›", "E--\"\">"))
    result = scrape_html(latin.encode("latin-1"), "latin")
    _grinder_ok(result)
    assert "decoded as iso8859-1 (by meta)" in result.notes
    # the HTTP header declares a charset the bytes are not in: the meta declaration is next
    _grinder_ok(scrape_html(data, "legacy", charset="utf-8"))
    # an unknown charset name is ignored, and a BOM overrides any declaration
    _grinder_ok(scrape_html(_GRINDER.read_bytes(), "bom", charset="no-such-codec"))
    _grinder_ok(scrape_html(_GRINDER.read_bytes(), "bom", charset="iso-8859-1"))


def test_undeclared_bad_bytes_fall_back_and_real_binary_is_still_refused():
    data = _GRINDER_TEXT.replace('charset="utf-16"', "").replace("charset=utf-16", "").encode("utf-8")
    _grinder_ok(scrape_html(data, "utf8"))
    undeclared = _GRINDER_TEXT.replace('charset="utf-16"', "").replace("charset=utf-16", "")
    _grinder_ok(scrape_html(undeclared.encode("cp1252"), "cp1252"))  # not UTF-8: the legacy default
    one_byte = data.replace("é".encode(), "é".encode("cp1252"))
    mixed = scrape_html(one_byte, "mixed")  # UTF-8 with a few stray bytes: replaced, the rest kept
    assert mixed.name.value.startswith("Caf\ufffd Moulin") and mixed.dims_cm == pytest.approx((22, 13.5, 13.5))
    assert "6 undecodable byte sequence(s) replaced" in mixed.notes
    junk = scrape_file(PAGES / "binary_junk.html")
    assert any("not an HTML document" in n for n in junk.notes) and not junk.is_product


def test_fetched_utf16_page_is_decoded_by_its_bom_over_the_header(monkeypatch):
    from graspkit.scrape import extract
    from graspkit.scrape.fetch import Response

    class _Fetcher:
        def fetch(self, url):
            return Response(url, _GRINDER.read_bytes(), "utf-8")  # a server that mislabels the file

    result = extract.scrape("https://shop.example/grinder", fetcher=_Fetcher())
    _grinder_ok(result)
    assert result.url == "https://shop.example/grinder"
