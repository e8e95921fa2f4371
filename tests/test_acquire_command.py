"""graspkit match: readable, --json and --jsonl output on the real knowledge base. Most tests
replace the parser by a stub (parsing is one function call), so they test the command itself;
the end-to-end tests at the bottom run the real parser."""

import io
import json

import pytest

from graspkit import acquire_command
from graspkit.acquire import RECORD_KEYS
from graspkit.acquire_command import Parsed
from graspkit.cli import main
from graspkit.features import ObjectFeatures
from graspkit.kb import load_kb

CALCULATOR = ObjectFeatures(a_cm=15.5, b_cm=8.0, c_cm=1.5, material="plastic")
STUB = {
    "A scientific calculator with plastic body": Parsed("scientific calculator", CALCULATOR, CALCULATOR,
                                                        CALCULATOR.to_dict()),
    "a tennis ball": Parsed("tennis ball", ObjectFeatures(), ObjectFeatures(), {}),
    "something": Parsed(None, ObjectFeatures(), ObjectFeatures(), {}),
    "imputed only": Parsed("zzz", ObjectFeatures(a_cm=6.4),
                           ObjectFeatures(a_cm=6.4, mass_g=5000.0), {"a_cm": 6.4}),
}


@pytest.fixture
def stub_parser(monkeypatch):
    monkeypatch.setattr(acquire_command, "parse_description", lambda text: STUB[text])


def run_cli(capsys, *argv, stdin=None, monkeypatch=None):
    if stdin is not None:
        monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
    code = main(["match", *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_readable_output_names_the_best_match(stub_parser, capsys):
    code, out, _ = run_cli(capsys, "A scientific calculator with plastic body")
    assert code == 0
    lines = out.splitlines()
    assert lines[0] == "query: A scientific calculator with plastic body"
    assert "metric: jpd" in out and "scientific calculator" in out
    first = next(line for line in lines if line.lstrip().startswith("1 "))
    assert "paper-calculator" in first
    assert sum(1 for line in lines if line[:2].strip().isdigit()) == 5


def test_json_output_has_the_issue_keys_best_first(stub_parser, capsys):
    code, out, _ = run_cli(capsys, "--json", "-k", "3", "A scientific calculator with plastic body")
    assert code == 0
    obj = json.loads(out)
    assert list(obj) == ["query", "features", "label_only", "matches"]
    assert obj["query"] == "A scientific calculator with plastic body"
    assert obj["features"] == CALCULATOR.to_dict() and obj["label_only"] is False
    assert [tuple(m) for m in obj["matches"]] == [RECORD_KEYS] * 3
    assert obj["matches"][0]["id"] == "paper-calculator"
    d = [m["distance"] for m in obj["matches"]]
    p = [m["probability"] for m in obj["matches"]]
    assert d == sorted(d) and p == sorted(p, reverse=True) and 0 < p[0] <= 1


def test_a_label_only_match_says_so(stub_parser, capsys):
    code, out, _ = run_cli(capsys, "--json", "a tennis ball")
    obj = json.loads(out)
    assert code == 0 and obj["label_only"] is True
    assert "tennis ball" in obj["matches"][0]["name"].lower()
    code, out, _ = run_cli(capsys, "a tennis ball")
    assert "LABEL-ONLY MATCH" in out


def test_no_feature_and_no_label_is_a_clear_error(stub_parser, capsys):
    code, out, err = run_cli(capsys, "something")
    assert code == 2 and out == ""
    assert "graspkit match: error:" in err and "no feature" in err


def test_imputed_features_only_with_the_flag(stub_parser, capsys):
    _, out, _ = run_cli(capsys, "--json", "imputed only")
    assert json.loads(out)["matches"][0]["distance"] == 0.0  # some KB object has a = 6.4 cm
    _, out, _ = run_cli(capsys, "--json", "--imputed", "imputed only")
    assert json.loads(out)["matches"][0]["distance"] > 1.0  # no 6.4 cm object weighs 5 kg
    _, out, _ = run_cli(capsys, "--imputed", "imputed only")
    assert "mass_g=5000" in out


def test_metric_option_swaps_the_distance(stub_parser, capsys):
    results = {}
    for metric in ("jpd", "gower", "hybrid"):
        _, out, _ = run_cli(capsys, "--json", "--metric", metric, "A scientific calculator with plastic body")
        results[metric] = json.loads(out)["matches"]
    assert results["jpd"][0]["distance"] != results["gower"][0]["distance"]
    assert results["hybrid"][0]["id"] == "paper-calculator"


def test_jsonl_one_line_out_per_line_in_in_order(stub_parser, capsys, monkeypatch):
    stdin = "a tennis ball\nsomething\n\nA scientific calculator with plastic body\n"
    code, out, err = run_cli(capsys, "--jsonl", "-k", "2", stdin=stdin, monkeypatch=monkeypatch)
    lines = [json.loads(line) for line in out.splitlines()]
    assert [o["query"] for o in lines] == ["a tennis ball", "something", "", "A scientific calculator with plastic body"]
    assert lines[0]["label_only"] and len(lines[3]["matches"]) == 2
    assert "error" in lines[1] and "error" in lines[2]
    assert code == 2 and "line 2:" in err and "line 3:" in err


def test_jsonl_undecodable_bytes_are_replaced_and_the_batch_goes_on(capsys, monkeypatch):
    monkeypatch.setattr(acquire_command, "parse_description", lambda text: STUB["a tennis ball"])
    raw = b"a tennis ball\n\xff\xfe tennis ball\r\nsomething\n"  # strict: as under en_US.UTF-8
    monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.BytesIO(raw), encoding="utf-8", errors="strict"))
    code, out, err = run_cli(capsys, "--jsonl", "-k", "1")
    queries = [json.loads(line)["query"] for line in out.splitlines()]
    assert code == 0 and queries == ["a tennis ball", "\ufffd\ufffd tennis ball", "something"]
    assert "line 2: warning: undecodable bytes replaced" in err


def test_bad_arguments(stub_parser, capsys, monkeypatch):
    for argv in (["-k", "0", "x"], ["-k", "two", "x"], ["--json", "--jsonl"]):
        with pytest.raises(SystemExit) as exc:
            main(["match", *argv])
        assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "-k: 0 is too small: -k values must be whole numbers >= 1" in err and "'two' is not a whole number" in err
    code, _, err = run_cli(capsys)
    assert code == 2 and "give a description" in err
    code, _, err = run_cli(capsys, "--jsonl", "a tennis ball", stdin="", monkeypatch=monkeypatch)
    assert code == 2 and "stdin" in err


def test_service_reuses_one_kb():
    service = acquire_command.MatchService(kb=load_kb())
    assert service.features is service.hybrid.features_


# --- end to end, with the real parser --------------------------------------------------------

def require_parser():
    try:
        from graspkit.parse import parse  # noqa: F401
    except ImportError:
        pytest.skip("the parser (graspkit.parse.parse) is not built yet")


def test_end_to_end_with_the_parser(capsys):
    require_parser()
    text = ("A scientific calculator with plastic body. It is about fifteen and half centimeters long, "
            "8 centimeters wide and appears to be more than one and half centimeters thick.")
    code, out, _ = run_cli(capsys, "--json", text)
    obj = json.loads(out)
    assert code == 0 and obj["query"] == text and not obj["label_only"]
    assert obj["matches"][0]["id"] == "paper-calculator"
    code, out, _ = run_cli(capsys, text)
    assert code == 0 and "paper-calculator" in out


def test_end_to_end_jsonl(capsys, monkeypatch):
    require_parser()
    stdin = "a tennis ball\na wooden block about 5 cm on each side\n"
    code, out, _ = run_cli(capsys, "--jsonl", stdin=stdin, monkeypatch=monkeypatch)
    lines = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and len(lines) == 2
    assert all(len(o["matches"]) == 5 for o in lines)


def test_what_the_parser_dropped_is_reported(capsys):
    require_parser()
    code, out, err = run_cli(capsys, "--json", "a box 10 m long")
    assert code == 0 and "parser warning: dropped implausible length '10 m'" in err
    code, out, _ = run_cli(capsys, "a box 10 m long")
    assert code == 0 and "parser warning: dropped implausible length" in out


def test_match_against_a_given_knowledge_base(capsys, tmp_path):
    import pandas as pd

    kb = pd.read_csv("data/objects.csv", dtype=str, keep_default_na=False)
    kb[kb["id"].isin(["paper-stapler", "paper-calculator"])].to_csv(tmp_path / "mine.csv", index=False)
    code, out, _ = run_cli(capsys, "--json", "--kb", str(tmp_path / "mine.csv"), "a plastic object, 15 x 8 x 1.5 cm")
    assert code == 0 and {m["id"] for m in json.loads(out)["matches"]} <= {"paper-stapler", "paper-calculator"}
    code, _, err = run_cli(capsys, "--kb", str(tmp_path / "absent.csv"), "a cup")
    assert code == 2 and "absent.csv" in err

