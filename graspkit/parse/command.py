"""``graspkit parse``: a description to object features.

    graspkit parse "A wooden box, 20 x 10 x 5 cm"          readable summary
    graspkit parse --json "A wooden box, 20 x 10 x 5 cm"   one JSON object
    graspkit parse --jsonl < descriptions.txt             one JSON object per input line, in order

JSON keys: label, a_cm, b_cm, c_cm, mass_g, shape, material, texture, rigidity, fragility
(null when neither stated nor imputable) and imputed (the keys filled by imputation).
Warnings (dropped or ignored values) go to stderr.

An empty or blank description is an error (exit status 2), as in ``graspkit match`` and
``graspkit plan``; with --jsonl a blank line gets ``{"query": ..., "error": ...}`` in its place,
the other lines are still parsed, and the exit status is 2.
"""

from __future__ import annotations

import argparse
import io
import json
import sys

from ..exceptions import GraspkitError, ParseError
from ..features import FEATURES
from . import ParseResult, parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("text", nargs="?", help="the description (quote it); omit with --jsonl")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--json", action="store_true", help="print one JSON object")
    mode.add_argument("--jsonl", action="store_true",
                      help="read one description per line from stdin, write one JSON object per line (a blank "
                           "line gets {\"query\", \"error\"} and exit status 2; the other lines are still parsed)")
    parser.add_argument("--no-impute", action="store_true",
                        help="report only what the text states (no knowledge-base imputation)")


def summary(result: ParseResult) -> str:
    """Readable multi-line summary of a parse (the warnings go to stderr, see `run`)."""
    lines = [f"{'label':<10} {result.label if result.label is not None else '-'}"]
    for name in FEATURES:
        value = getattr(result.features, name)
        shown = "-" if value is None else (f"{value:g}" if isinstance(value, float) else value)
        note = "  (imputed)" if name in result.imputed else ""
        lines.append(f"{name:<10} {shown}{note}")
    return "\n".join(lines)


def _dumps(result: ParseResult) -> str:
    return json.dumps(result.to_json(), ensure_ascii=False, allow_nan=False)


EMPTY = "empty description: nothing to parse"


def _checked_parse(text: str, impute_missing: bool) -> ParseResult:
    """`parse`, refusing an empty or blank description (the parser itself only warns)."""
    if not text.strip():
        raise ParseError(EMPTY)
    return parse(text, impute_missing=impute_missing)


def _stdout() -> io.TextIOBase:
    out = sys.stdout
    if hasattr(out, "reconfigure"):
        out.reconfigure(errors="backslashreplace")  # a label with stray surrogates must not crash
    return out


def run(args: argparse.Namespace) -> int:
    impute_missing = not args.no_impute
    out = _stdout()
    if args.jsonl:
        if args.text is not None:
            raise ParseError("--jsonl reads descriptions from stdin; do not also give TEXT")
        from ..textio import stdin_lines  # undecodable bytes become U+FFFD instead of a crash

        status = 0
        for line_no, line in enumerate(stdin_lines("parse"), start=1):
            text = line.rstrip("\r\n")
            try:
                result = _checked_parse(text, impute_missing)
            except GraspkitError as exc:  # a bad line must not lose the lines after it
                print(f"graspkit parse: line {line_no}: {exc}", file=sys.stderr)
                out.write(json.dumps({"query": text, "error": str(exc)}, ensure_ascii=False) + "\n")
                status = 2
                continue
            for w in result.warnings:
                print(f"graspkit parse: line {line_no}: warning: {w}", file=sys.stderr)
            out.write(_dumps(result) + "\n")
        out.flush()
        return status
    if args.text is None:
        raise ParseError('give a description, e.g. graspkit parse "a 20 cm wooden spoon", or use --jsonl')
    result = _checked_parse(args.text, impute_missing)
    for w in result.warnings:
        print(f"graspkit parse: warning: {w}", file=sys.stderr)
    if args.json:
        out.write(_dumps(result) + "\n")
    else:
        out.write(summary(result) + "\n")
    return 0
