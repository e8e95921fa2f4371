"""``graspkit scrape``: object facts from retailer product pages.

    graspkit scrape tests/pages/amazon_mouse.html              readable summary per page
    graspkit scrape --json page1.html page2.html               one JSON object per page, per line
    graspkit scrape --json https://shop.example/p/123          fetched politely (robots.txt, delay)

JSON keys: page, url, is_product, name, a_cm, b_cm, c_cm (cm, sorted), mass_g, material, found
(each field's value, source: json-ld/microdata/rdfa/table/text/heading/title, raw text and
label), conflicts (a less trusted source that disagrees), missing ({field: reason}), notes.

Exit status: 0 when every page gave at least one fact (name, dimensions, mass or material);
1 when a page is HTML but gives none (e.g. not a product page): its result is still printed,
and stderr names the page and the reason; 2 when a page cannot be read as a page at all (no
such file, a bad URL, a failed fetch, an empty file, one that is not HTML): it gives
{"page": ..., "error": ...} and stderr names it. The other pages are scraped all the same.
"""

from __future__ import annotations

import argparse
import json
import sys

from .exceptions import GraspkitError
from .scrape.fetch import USER_AGENT  # light: the HTML stack (bs4, lxml, extruct) is imported in run()


def _seconds(text: str, *, zero_ok: bool) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    # written so that NaN fails too: a NaN delay would silently disable the rate limit
    if not (0 <= value if zero_ok else 0 < value) or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number {'>=' if zero_ok else '>'} 0, got {text!r}")
    return value


def delay_seconds(text: str) -> float:
    """argparse type of --delay: a finite number >= 0."""
    return _seconds(text, zero_ok=True)


def timeout_seconds(text: str) -> float:
    """argparse type of --timeout: a finite number > 0."""
    return _seconds(text, zero_ok=False)


EXIT_STATUS = ("exit status: 0 every page gave a fact; 1 some page is HTML but gives no fact (its result is "
               "printed all the same); 2 some page cannot be read as an HTML page (missing, empty or not HTML, "
               "a bad URL or fetch); the other pages are scraped all the same")

#: what `graspkit.scrape.extract` reports for a page whose bytes are no HTML page at all
NOT_A_PAGE = ("empty page", "not an HTML document")


def not_a_page(result) -> str | None:
    """Why a scraped page is no HTML page at all (empty, binary, no markup), or None."""
    if result.is_product or not result.notes:
        return None
    problem = result.notes[-1]
    return problem if problem.startswith(NOT_A_PAGE) else None


def nothing_found(result) -> bool:
    """Whether a page gave none of the facts the scraper looks for."""
    return all(getattr(result, f) is None for f in ("name", "dimensions", "mass_g", "material"))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.epilog = EXIT_STATUS
    parser.add_argument("pages", nargs="+", metavar="FILE_OR_URL", help="saved HTML pages or http(s) URLs")
    parser.add_argument("--json", action="store_true", help="one JSON object per page, one per line")
    parser.add_argument("--delay", type=delay_seconds, default=2.0, metavar="SECONDS",
                        help="least time between two requests to one site (default 2; robots.txt may ask more)")
    parser.add_argument("--timeout", type=timeout_seconds, default=10.0, metavar="SECONDS",
                        help="per request (default 10)")
    parser.add_argument("--user-agent", default=USER_AGENT, help="User-Agent sent (default: names graspkit)")


def _show(value, unit: str = "") -> str:
    return "-" if value is None else f"{value:.4g}{unit}" if isinstance(value, float) else str(value)


def summary(result) -> str:
    """Readable lines for one page (a ScrapeResult)."""
    lines = [f"{result.page}" + ("" if result.is_product else "  (not a product page)")]
    dims = " x ".join(f"{v:.4g}" for v in result.dimensions.value) + " cm" if result.dimensions else "-"
    shown = [("name", _show(result.value("name")), result.name), ("dimensions", dims, result.dimensions),
             ("mass", _show(result.value("mass_g"), " g"), result.mass_g),
             ("material", _show(result.value("material")), result.material)]
    for label, text, found in shown:
        where = f"  [{found.source}{': ' + found.label if found.label else ''}]" if found else ""
        lines.append(f"  {label:<10} {text}{where}")
    for c in result.conflicts:
        lines.append(f"  conflict   {c.field}: kept {c.kept.source} {c.kept.raw!r}, {c.other.source} says {c.other.raw!r}")
    for m in result.missing:
        lines.append(f"  missing    {m.field}: {m.reason}")
    lines += [f"  note       {n}" for n in result.notes]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from .scrape import scrape
    from .scrape.fetch import PoliteFetcher

    fetcher = PoliteFetcher(user_agent=args.user_agent, delay_s=args.delay, timeout_s=args.timeout)
    out = sys.stdout
    if hasattr(out, "reconfigure"):
        out.reconfigure(errors="backslashreplace")
    status = 0
    for page in args.pages:
        try:
            result = scrape(page, fetcher=fetcher)
            problem = not_a_page(result)
            if problem:
                raise GraspkitError(f"{page}: {problem}")
        except GraspkitError as exc:
            status = 2
            print(f"graspkit scrape: error: {exc}", file=sys.stderr)
            if args.json:
                out.write(json.dumps({"page": page, "error": str(exc)}, ensure_ascii=False) + "\n")
            continue
        if nothing_found(result):
            why = next((m.reason for m in result.missing), "no name, dimensions, weight or material found")
            print(f"graspkit scrape: {page}: nothing found: {why}", file=sys.stderr)
            status = max(status, 1)
        out.write((json.dumps(_tidy(result.to_dict()), ensure_ascii=False, allow_nan=False) if args.json
                   else summary(result)) + "\n")
    out.flush()
    return status


def _tidy(value):
    """Floats to 12 significant digits: unit conversions leave binary noise (27.432000000000002)."""
    if isinstance(value, float):
        return float(f"{value:.12g}")
    if isinstance(value, dict):
        return {k: _tidy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_tidy(v) for v in value]
    return value

