"""``graspkit kb add``: validated rows appended to a knowledge-base CSV."""

from __future__ import annotations

from pathlib import Path

import pytest

from graspkit.cli import main
from graspkit.kb import KB_COLUMNS, load_kb, read_csv_text

PAGES = Path(__file__).parent / "pages"


def test_add_creates_then_appends_and_the_file_stays_valid(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    assert main(["kb", "add", str(PAGES / "shopify_jsonld_cm.html"), "--kb", str(kb)]) == 0
    assert f"created {kb} with 1 row(s)" in capsys.readouterr().err  # not silently a one-row knowledge base
    assert main(["kb", "add", str(PAGES / "ikea_bowl.html"), str(PAGES / "empty.html"), "--kb", str(kb),
                 "--set", "texture=smooth"]) == 1  # the empty page is skipped
    err = capsys.readouterr().err
    assert "empty.html: skipped: empty page" in err and f"added 1 row(s) to {kb}" in err and "created" not in err
    frame = load_kb(kb)
    assert list(frame.columns) == list(KB_COLUMNS) and len(frame) == 2
    board, bowl = frame.iloc[0], frame.iloc[1]
    assert board.source == "https://oakandember.example/products/walnut-serving-board"
    assert board.source_ref == "Walnut Serving Board" and board.material == "wood"
    assert "material" not in board.annotated.split(";") and "mass_g" not in board.annotated.split(";")
    assert bowl.id == "web-fargrik-bowl-white" and bowl.texture == "smooth"
    assert (bowl.a_cm, bowl.b_cm, bowl.c_cm) == (15, 15, 7)
    assert set(bowl.annotated.split(";")) >= {"mass_g", "texture"}  # IKEA gives no item weight
    assert not set(bowl.annotated.split(";")) & {"a_cm", "b_cm", "c_cm", "material"}


def test_a_skipped_page_names_why_not_how_it_was_decoded(tmp_path, capsys):
    kb, blog = tmp_path / "objects.csv", tmp_path / "blog.html"
    blog.write_bytes("<html><body><h1>Caf\u00e9 notes</h1><p>No product here.</p></body></html>".encode("cp1252"))
    assert main(["kb", "add", str(blog), "--kb", str(kb)]) == 1
    err = capsys.readouterr().err
    assert f"{blog}: skipped: not a product page" in err, err


def test_the_same_page_is_not_added_twice(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    page = str(PAGES / "amazon_mouse.html")
    assert main(["kb", "add", page, "--kb", str(kb)]) == 0
    assert main(["kb", "add", page, "--kb", str(kb)]) == 1
    assert "already in the knowledge base" in capsys.readouterr().err
    assert len(load_kb(kb)) == 1


def test_dry_run_writes_nothing(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(kb), "--dry-run"]) == 0
    assert not kb.exists()
    captured = capsys.readouterr()
    assert captured.out.startswith(",".join(KB_COLUMNS)) and f"would create {kb} with 1 row(s)" in captured.err


def test_no_row_creates_no_file_and_says_so(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    assert main(["kb", "add", str(PAGES / "empty.html"), "--kb", str(kb)]) == 1
    assert f"no row to add: {kb} not created" in capsys.readouterr().err and not kb.exists()


def test_help_says_a_missing_file_is_created_and_shows_the_delay_default():
    from graspkit.cli import build_parser

    kb = next(a for a in build_parser()._actions if a.dest == "command").choices["kb"]
    add = next(a for a in kb._actions if a.dest == "kb_action").choices["add"]
    text = " ".join(add.format_help().split())
    assert "a missing file is created with a header and only the new rows" in text
    assert "(default 2;" in text


def test_appending_keeps_the_existing_rows_byte_for_byte(tmp_path):
    kb = tmp_path / "objects.csv"
    shipped = read_csv_text(Path(__file__).parent.parent / "data" / "objects.csv").head(25)
    shipped.to_csv(kb, index=False)
    before = kb.read_text()
    assert main(["kb", "add", str(PAGES / "bestbuy_specs.html"), "--kb", str(kb), "--no-recall",
                 "--set", "material=plastic"]) == 0
    after = kb.read_text()
    assert after.startswith(before) and len(load_kb(kb)) == 26


@pytest.mark.parametrize("setting, message", [("colour=red", "'colour' is not a feature"),
                                              ("shape=blob", "shape must be one of"),
                                              ("mass_g=heavy", "mass_g must be a number"),
                                              ("shape", "FEATURE=VALUE")])
def test_bad_annotations_are_clear_errors(tmp_path, capsys, setting, message):
    kb = tmp_path / "objects.csv"
    assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(kb), "--set", setting]) == 2
    assert message in capsys.readouterr().err and not kb.exists()


def test_a_broken_knowledge_base_is_not_appended_to(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    kb.write_text(",".join(KB_COLUMNS) + "\nx,thing,,1,2,3,4,prism,plastic,smooth,rigid,sturdy,s,r,\n")
    assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(kb)]) == 2
    assert "a >= b >= c" in capsys.readouterr().err
    assert kb.read_text().count("\n") == 2


def _shipped_head(n: int = 25):
    return read_csv_text(Path(__file__).parent.parent / "data" / "objects.csv").head(n)


def test_rows_are_written_in_the_files_own_column_order(tmp_path):
    kb = tmp_path / "objects.csv"
    order = ["name", "id", *(c for c in KB_COLUMNS if c not in ("id", "name"))]
    _shipped_head()[order].to_csv(kb, index=False)
    assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(kb)]) == 0
    last = load_kb(kb).iloc[-1]
    assert last["id"] == "web-logi-wireless-mouse-m185-compact-grey"
    assert last["name"] == "Logi Wireless Mouse M185, Compact, Grey"


def test_a_file_with_extra_columns_is_not_appended_to(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    _shipped_head().assign(colour="red").to_csv(kb, index=False)
    before = kb.read_text()
    assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(kb)]) == 2
    assert "extra column(s) 'colour'" in capsys.readouterr().err and kb.read_text() == before


def test_an_empty_file_is_a_new_knowledge_base_and_blank_lines_are_an_error(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    kb.touch()
    assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(kb)]) == 0
    assert len(load_kb(kb)) == 1
    kb.write_text("\n\n")
    assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(kb)]) == 2
    assert "empty file" in capsys.readouterr().err and kb.read_text() == "\n\n"


def test_a_bad_target_is_refused_before_any_page_is_scraped(tmp_path, capsys, monkeypatch):
    from graspkit.scrape import extract

    monkeypatch.setattr(extract, "scrape_file", lambda page: pytest.fail("scraped before checking --kb"))
    afile = tmp_path / "afile"
    afile.touch()
    (tmp_path / "dir.csv").mkdir()
    for target, message in [(tmp_path / "nodir" / "x.csv", "does not exist"), (afile / "x.csv", "is not a directory"),
                            (tmp_path / "dir.csv", "is a directory")]:
        assert main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(target)]) == 2
        assert f"{target}: " in (err := capsys.readouterr().err) and message in err


@pytest.mark.parametrize("delay", ["-1", "nan"])
def test_a_bad_delay_is_an_argument_error(tmp_path, capsys, delay):
    with pytest.raises(SystemExit) as exc:
        main(["kb", "add", str(PAGES / "amazon_mouse.html"), "--kb", str(tmp_path / "x.csv"), "--delay", delay])
    assert exc.value.code == 2 and f"--delay: must be a finite number >= 0, got '{delay}'" in capsys.readouterr().err


def test_a_malformed_url_is_reported_and_the_other_pages_still_added(tmp_path, capsys):
    kb = tmp_path / "objects.csv"
    assert main(["kb", "add", "http://[::1", str(PAGES / "amazon_mouse.html"), "--kb", str(kb)]) == 1
    assert "http://[::1: not a valid URL" in capsys.readouterr().err and len(load_kb(kb)) == 1
