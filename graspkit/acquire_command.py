"""``graspkit match``: recall the knowledge-base objects most similar to a description.

    graspkit match "A scientific calculator with plastic body, about 15 cm long"
    graspkit match -k 3 --json "a wooden block, 5 by 5 by 10 cm"
    graspkit match --jsonl < descriptions.txt        # one description per line, in order

The description is parsed (`graspkit.parse`), and the features it *states* are the query (the
paper "used the subset features to query"; ``--imputed`` adds the parser's rule-based
guesses). The metric is the paper's Joint Probability Distance unless ``--metric`` says
otherwise; ``--metric hybrid`` also weighs the description's noun phrase against KB names and
aliases (beyond the paper). A description that states no feature is matched on its noun phrase
alone, and the output says so (``"label_only": true``); with no usable noun phrase either, it
is an error. JSON output per description:
``{"query", "features" (as parse gives them), "label_only", "matches": [{"id", "name",
"source", "source_ref", "a_cm", "b_cm", "c_cm", "mass_g", "material", "distance",
"probability"}, ...]}``, best first.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from typing import Any

from .acquire import METRICS, HybridMatcher, Matcher
from .cli import whole_number
from .exceptions import GraspkitError, NoUsableFeatureError
from .features import ObjectFeatures
from .textio import stdin_lines

DEFAULT_K = 5


@dataclass(frozen=True)
class Parsed:
    """What matching needs from the parser: the noun phrase, stated and imputed features,
    and the parser's own JSON view of the features (echoed in the output)."""

    label: str | None
    stated: ObjectFeatures
    features: ObjectFeatures
    features_json: Any
    #: what the parser dropped or ignored and why ("dropped implausible length ...")
    warnings: tuple[str, ...] = ()


def parse_description(text: str) -> Parsed:
    """Parse one description with `graspkit.parse.parse` (the one call into the parser)."""
    from .parse import parse

    result = parse(text)
    view = result.to_json()
    if isinstance(view, str):
        view = json.loads(view)
    return Parsed(result.label, result.stated, result.features, view, tuple(result.warnings))


class MatchService:
    """The fitted matchers for one run (the KB is loaded once, also for --jsonl)."""

    def __init__(self, metric: str = "jpd", k: int = DEFAULT_K, imputed: bool = False, kb: Any = None) -> None:
        from .kb import load_kb

        self.metric, self.k, self.imputed = metric, k, imputed
        self.kb = load_kb() if kb is None else kb
        self.hybrid = HybridMatcher().fit(self.kb)
        self.features = self.hybrid.features_ if metric in ("jpd", "hybrid") else Matcher(metric).fit(self.kb)

    def match(self, text: str) -> dict[str, Any]:
        if not isinstance(text, str) or not text.strip():
            raise NoUsableFeatureError("empty description: nothing to match")
        parsed = parse_description(text)
        query = parsed.features if self.imputed else parsed.stated
        if self.metric == "hybrid" or not query.present():
            res = self.hybrid.kneighbors(query, self.k, label=parsed.label)
            records = self.hybrid.records(res)
        else:
            res = self.features.kneighbors(query, self.k)
            records = self.features.records(res)
        return {"query": text, "features": parsed.features_json, "label_only": bool(res.label_only),
                "matches": records, "_neighbors": res, "_parsed": parsed, "_query": query}


def public(obj: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in obj.items() if not k.startswith("_")}


def _fmt(value: Any, digits: int = 4) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)


def readable(obj: dict[str, Any]) -> str:
    """A terminal view of one match result."""
    res, parsed, query = obj["_neighbors"], obj["_parsed"], obj["_query"]
    stated = ", ".join(f"{f}={_fmt(getattr(query, f))}" for f in query.present()) or "none"
    lines = [f"query: {obj['query']}",
             f"noun phrase: {parsed.label or '-'};  features used: {stated}"]
    lines.extend(f"parser warning: {w}" for w in parsed.warnings)
    if res.label_only:
        lines.append("LABEL-ONLY MATCH: the description states no feature; ranked by name similarity alone")
    else:
        lines.append(f"metric: {res.metric}")
    if res.n_tied > 1:
        hint = "" if "label" in res.metric else " (--metric hybrid also weighs the noun phrase)"
        lines.append(f"note: {res.n_tied} knowledge-base objects tie at the best distance; "
                     f"the stated features do not tell them apart{hint}")
    width = max([34] + [len(str(m["id"])) for m in obj["matches"]])  # ids in full: they are what users type next
    lines.append(f"{'#':>2}  {'id':<{width}} {'name':<30} {'a x b x c cm':<17} {'mass g':>8}  "
                 f"{'material':<9} {'distance':>8} {'p':>6}")
    for i, m in enumerate(obj["matches"], 1):
        dims = "x".join(_fmt(m[d]) for d in ("a_cm", "b_cm", "c_cm"))
        lines.append(f"{i:>2}  {str(m['id']):<{width}} {str(m['name'])[:30]:<30} {dims:<17} "
                     f"{_fmt(m['mass_g']):>8}  {_fmt(m['material']):<9} {_fmt(m['distance']):>8} "
                     f"{m['probability']:>6.3f}")
    return "\n".join(lines)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("text", nargs="?", help="the object description (omit with --jsonl)")
    parser.add_argument("-k", type=whole_number(1, "-k values"), default=DEFAULT_K, help=f"matches to show (default {DEFAULT_K})")
    out = parser.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print one JSON object")
    out.add_argument("--jsonl", action="store_true",
                     help="read one description per line from stdin, write one JSON object per line, in order")
    parser.add_argument("--metric", choices=(*METRICS, "hybrid"), default="jpd",
                        help="distance (default jpd, the paper's); hybrid = jpd plus the noun phrase vs KB names")
    parser.add_argument("--imputed", action="store_true",
                        help="query with the parser's imputed features too, not only the stated ones")
    parser.add_argument("--kb", metavar="FILE.csv", help="match against this knowledge base (e.g. one grown with "
                                                          "`graspkit kb add`) instead of data/objects.csv")


def _warn(obj: dict[str, Any], where: str) -> None:
    """What the parser dropped (an implausible size, say) goes to stderr: the match used none of it."""
    for w in obj["_parsed"].warnings:
        print(f"graspkit match: {where}parser warning: {w}", file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    if args.jsonl and args.text is not None:
        raise GraspkitError("--jsonl reads descriptions from stdin; do not also pass TEXT")
    if not args.jsonl and args.text is None:
        raise GraspkitError("give a description, e.g. graspkit match \"a plastic cup, 9 cm tall\", or use --jsonl")
    kb = None
    if args.kb:
        from .kb import load_kb

        kb = load_kb(args.kb)
    service = MatchService(args.metric, args.k, args.imputed, kb=kb)
    if not args.jsonl:
        obj = service.match(args.text)
        if args.json:  # the readable view lists them itself
            _warn(obj, "")
        print(json.dumps(public(obj)) if args.json else readable(obj))
        return 0
    status = 0
    for lineno, line in enumerate(stdin_lines("match"), 1):
        text = line.rstrip("\n")
        try:
            obj = service.match(text)
            _warn(obj, f"line {lineno}: ")
            out = public(obj)
        except GraspkitError as exc:
            print(f"graspkit match: line {lineno}: {exc}", file=sys.stderr)
            out, status = {"query": text, "error": str(exc)}, 2
        print(json.dumps(out), flush=True)
    return status
