"""graspkit parse: the CLI (summary, --json, --jsonl)."""

import io
import json
import subprocess
import sys

from graspkit.cli import main
from graspkit.parse import JSON_KEYS


def test_summary(capsys):
    assert main(["parse", "A wooden box, 20 x 10 x 5 cm"]) == 0
    out = capsys.readouterr().out
    assert "label      wooden box" in out and "a_cm       20" in out and "(imputed)" in out


def test_json(capsys):
    assert main(["parse", "--json", "a 10 km pencil, 15 cm long"]) == 0
    captured = capsys.readouterr()
    j = json.loads(captured.out)
    assert tuple(j) == JSON_KEYS and j["a_cm"] == 15.0 and j["label"] == "pencil"
    assert "implausible" in captured.err


def test_jsonl_keeps_order_and_blank_lines(monkeypatch, capsys):
    lines = "a mug 9 cm tall\n\n15 x 8 x 2 cm box\n\xff bad bytes 3 kg\n".encode("utf-8", "surrogateescape")
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(lines + b"\xff\xfe\n")))
    assert main(["parse", "--jsonl"]) == 2  # the blank line
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert len(rows) == 5
    assert rows[0]["label"] == "mug" and rows[2]["a_cm"] == 15.0
    assert rows[1] == {"query": "", "error": "empty description: nothing to parse"}
    assert all(tuple(r) == JSON_KEYS for i, r in enumerate(rows) if i != 1)


def test_usage_errors(capsys, monkeypatch):
    assert main(["parse"]) == 2
    assert "give a description" in capsys.readouterr().err
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    assert main(["parse", "--jsonl", "text"]) == 2


def test_python_dash_m():
    proc = subprocess.run([sys.executable, "-m", "graspkit", "parse", "--json", "a 2 kg steel bar"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["mass_g"] == 2000.0


def test_warnings_go_to_stderr_in_every_mode(capsys):
    assert main(["parse", "a pin 3/4 in long, 1/0 in wide"]) == 0
    captured = capsys.readouterr()
    assert "zero denominator" in captured.err and "warning" not in captured.out
    assert main(["parse", "--json", "a box 1.000,5 g"]) == 0
    captured = capsys.readouterr()
    assert tuple(json.loads(captured.out)) == JSON_KEYS and "1.000,5 g" in captured.err


def test_jsonl_blank_lines_are_error_objects_with_their_line_number(monkeypatch, capsys):
    # as in graspkit match/plan --jsonl: the line gets {"query", "error"}, the rest are parsed, status 2
    monkeypatch.setattr(sys, "stdin", io.StringIO("a mug 9 cm tall\n\n   \na cup 200 g\n"))
    assert main(["parse", "--jsonl"]) == 2
    captured = capsys.readouterr()
    rows = [json.loads(line) for line in captured.out.splitlines()]
    assert [r.get("label") for r in rows] == ["mug", None, None, "cup"]
    assert [r.get("query") for r in rows[1:3]] == ["", "   "] and all("error" in r for r in rows[1:3])
    assert "line 2: empty description: nothing to parse" in captured.err and "line 3: empty description" in captured.err


def test_an_empty_description_is_an_error_as_in_match_and_plan(capsys):
    for text in ("", "   ", "\t\n"):
        assert main(["parse", text]) == 2
        captured = capsys.readouterr()
        assert "graspkit parse: error: empty description: nothing to parse" in captured.err and captured.out == ""
        assert main(["parse", "--json", text]) == 2
        assert capsys.readouterr().out == ""


def test_jsonl_non_utf8_stdin_gives_no_surrogates():
    data = b"a b\xffox 10 cm long\n\xff\xfe 3 kg\n"
    proc = subprocess.run([sys.executable, "-m", "graspkit", "parse", "--jsonl"], input=data,
                          capture_output=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout.decode("utf-8")  # strict: fails on lone surrogates or bad bytes
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == 2 and rows[1]["mass_g"] == 3000.0
    assert not any("\ud800" <= ch <= "\udfff" for line in out.splitlines() for ch in line)


def test_jsonl_line_ends_are_universal():
    data = b"a mug 9 cm tall\r\na cup 200 g\ra box 5 cm long\n"  # CRLF, a lone CR, LF
    proc = subprocess.run([sys.executable, "-m", "graspkit", "parse", "--jsonl"], input=data,
                          capture_output=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert [json.loads(line)["label"] for line in proc.stdout.decode().splitlines()] == ["mug", "cup", "box"]
