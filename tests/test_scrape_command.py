"""``graspkit scrape``: one JSON object per page, readable summaries, clear errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from graspkit.cli import main

PAGES = Path(__file__).parent / "pages"


def test_json_gives_one_object_per_page_with_sources_and_gaps(capsys):
    pages = [PAGES / "walmart_conflict.html", PAGES / "ikea_box.html", PAGES / "empty.html"]
    assert main(["scrape", "--json", *map(str, pages)]) == 2  # the empty page is no page
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3
    colander, box, empty = (json.loads(line) for line in lines)
    assert colander["page"] == str(pages[0]) and colander["material"] == "metal"
    assert colander["found"]["mass_g"]["source"] == "json-ld"
    assert colander["found"]["dimensions"]["source"] == "table"
    assert [c["field"] for c in colander["conflicts"]] == ["mass_g"]
    assert box["a_cm"] == 45 and box["mass_g"] is None and "package" in box["missing"]["mass_g"]
    assert box["found"]["package_mass_g"]["value"] == 530
    assert empty == {"page": str(pages[2]), "error": f"{pages[2]}: empty page"}


def test_summary_names_sources_conflicts_and_missing_fields(capsys):
    assert main(["scrape", str(PAGES / "jsonld_conflict_text.html"), str(PAGES / "target_towel.html")]) == 0
    out = capsys.readouterr().out
    assert "20 x 17.5 x 0.8 cm  [json-ld: width/height/depth]" in out
    assert "conflict   mass_g: kept json-ld" in out
    assert "missing    c_cm: the page gives only 2 dimension(s)" in out


def test_missing_file_is_reported_and_the_rest_still_scraped(capsys, tmp_path):
    missing = tmp_path / "nope.html"
    assert main(["scrape", "--json", str(missing), str(PAGES / "amazon_mouse.html")]) == 2
    captured = capsys.readouterr()
    first, second = (json.loads(line) for line in captured.out.splitlines())
    assert first == {"page": str(missing), "error": f"{missing}: no such file"}
    assert second["name"] == "Logi Wireless Mouse M185, Compact, Grey"
    assert f"{missing}: no such file" in captured.err


def test_a_url_that_is_not_http_is_refused(capsys):
    assert main(["scrape", "ftp://shop.example/p"]) == 2
    assert "only http and https URLs can be fetched" in capsys.readouterr().err


@pytest.mark.parametrize("flag, value, message", [("--delay", "-5", ">= 0"), ("--delay", "nan", ">= 0"),
                                                  ("--timeout", "0", "> 0"), ("--timeout", "-1", "> 0")])
def test_bad_delay_or_timeout_is_an_argument_error(capsys, flag, value, message):
    with pytest.raises(SystemExit) as exc:
        main(["scrape", flag, value, str(PAGES / "amazon_mouse.html")])
    assert exc.value.code == 2
    assert f"argument {flag}: must be a finite number {message}, got '{value}'" in capsys.readouterr().err


def test_a_malformed_url_is_named_and_the_rest_still_scraped(capsys):
    assert main(["scrape", "--json", "http://[::1", str(PAGES / "amazon_mouse.html")]) == 2
    captured = capsys.readouterr()
    first, second = (json.loads(line) for line in captured.out.splitlines())
    assert first["error"] == "http://[::1: not a valid URL (Invalid IPv6 URL)"
    assert second["name"] == "Logi Wireless Mouse M185, Compact, Grey"


def test_json_numbers_carry_no_conversion_noise(capsys):
    assert main(["scrape", "--json", str(PAGES / "amazon_water_bottle.html")]) == 0
    out = capsys.readouterr().out
    assert json.loads(out)["a_cm"] == 27.432 and "27.432000000000002" not in out  # 10.8 in x 2.54


def test_a_file_that_is_not_html_is_an_error_naming_it(capsys, tmp_path):
    text, binary = tmp_path / "notes.txt", tmp_path / "photo.jpg"
    text.write_text("a plain text file, 20 x 10 x 5 cm\n")
    binary.write_bytes(bytes(range(256)) * 4)
    for path, problem in [(text, "not an HTML document (no markup)"), (binary, "not an HTML document (")]:
        assert main(["scrape", str(path)]) == 2
        captured = capsys.readouterr()
        assert f"graspkit scrape: error: {path}: {problem}" in captured.err and captured.out == ""
        assert main(["scrape", "--json", str(path), str(PAGES / "amazon_mouse.html")]) == 2
        first, second = (json.loads(line) for line in capsys.readouterr().out.splitlines())
        assert first["page"] == str(path) and first["error"].startswith(f"{path}: {problem}")
        assert second["name"] == "Logi Wireless Mouse M185, Compact, Grey"


def test_an_html_page_that_gives_nothing_exits_1_and_is_still_shown(capsys):
    blog = PAGES / "non_product_blog.html"
    assert main(["scrape", "--json", str(blog), str(PAGES / "amazon_mouse.html")]) == 1
    captured = capsys.readouterr()
    first = json.loads(captured.out.splitlines()[0])
    assert first["is_product"] is False and first["missing"]["name"].startswith("not a product page")
    assert f"graspkit scrape: {blog}: nothing found: not a product page" in captured.err
    assert main(["scrape", str(blog), str(PAGES / "missing.html")]) == 2  # an unreadable page outranks it
    assert main(["scrape", str(PAGES / "spa_shell.html")]) == 0  # a name alone is a fact
