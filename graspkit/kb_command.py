"""``graspkit kb add``: grow a knowledge-base CSV with objects scraped from product pages.

    graspkit kb add tests/pages/amazon_mouse.html --kb my_objects.csv
    graspkit kb add page.html --kb my_objects.csv --set shape=prism --set texture=smooth
    graspkit kb add https://shop.example/p/123 --kb my_objects.csv --dry-run

Each page gives one row: its dimensions, mass and material as scraped, source = the page (its
canonical URL if it declares one), source_ref = the product name. The other features come from
``--set`` (applied to every page given), then from the parser's imputation from the knowledge
base's priors, then (unless ``--no-recall``) from the most similar knowledge-base object; all of
them are listed in the row's ``annotated`` column. The rows are validated with the knowledge base
before anything is written, and appended; a file that does not exist is created with only the
new rows (the shipped data/objects.csv is not copied into it), and the command says it created
it. Pages that give no row are reported with the reason; the exit status is then 1.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from .exceptions import DataValidationError, FeatureError, GraspkitError
from .features import FEATURES, NUMERIC
from .scrape_command import delay_seconds

# pandas and the HTML stack are imported where used, so that `graspkit --help` stays fast


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="kb_action", required=True)
    add = sub.add_parser("add", help="append rows scraped from product pages to a knowledge-base CSV",
                         description="append rows scraped from product pages to a knowledge-base CSV")
    add.add_argument("pages", nargs="+", metavar="PAGE", help="saved HTML pages or http(s) URLs")
    add.add_argument("--kb", required=True, type=Path, metavar="FILE",
                     help="knowledge-base CSV to append to; a missing file is created with a header and only the "
                          "new rows (nothing from data/objects.csv); its directory must exist")
    add.add_argument("--set", action="append", default=[], metavar="FEATURE=VALUE", dest="annotations",
                     help=f"annotate a feature the pages do not give (repeatable); features: {', '.join(FEATURES)}")
    add.add_argument("--no-recall", action="store_true",
                     help="do not fill features from the most similar knowledge-base object")
    add.add_argument("--dry-run", action="store_true", help="print the rows as CSV instead of writing them")
    add.add_argument("--delay", type=delay_seconds, default=2.0, metavar="SECONDS",
                     help="least time between two requests to one site (default %(default)g; robots.txt may ask more)")


def parse_annotations(items: list[str]) -> dict[str, object]:
    """["shape=prism", "mass_g=120"] -> {"shape": "prism", "mass_g": 120.0}; FeatureError if bad."""
    out: dict[str, object] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or not key or not value:
            raise FeatureError(f"--set wants FEATURE=VALUE, got {item!r}")
        if key in NUMERIC:
            try:
                out[key] = float(value)
            except ValueError:
                raise FeatureError(f"--set {key} must be a number, got {value!r}") from None
        else:
            out[key] = value.lower()
    from .scrape.rows import check_annotations

    return check_annotations(out)


#: a knowledge base smaller than this borrows the shipped one's priors and objects for imputation
MIN_REFERENCE_ROWS = 20


def check_target(path: Path) -> None:
    """Refuse a --kb in a directory that is not there, before any page is fetched (that work
    would be lost)."""
    parent = path.parent
    if not parent.exists():
        raise DataValidationError(path, None, None, f"directory {parent} does not exist")
    if not parent.is_dir():
        raise DataValidationError(path, None, None, f"{parent} is not a directory")


def _header(path: Path) -> list[str]:
    with path.open(newline="", encoding="utf-8-sig") as fh:
        return next((row for row in csv.reader(fh) if row), [])  # pandas skips blank lines too


def check_header(path: Path) -> None:
    """Refuse a file with columns beyond KB_COLUMNS (their cells would be left empty) or
    duplicated ones (a row could not be written into them unambiguously)."""
    from .kb import KB_COLUMNS

    header = _header(path)
    if sorted(header) != sorted(KB_COLUMNS):
        extra = sorted(set(header) - set(KB_COLUMNS))
        problem = f"extra column(s) {', '.join(repr(c) for c in extra)}" if extra else "duplicated column(s)"
        raise DataValidationError(path, None, None, f"{problem}; kb add writes only {', '.join(KB_COLUMNS)}, "
                                  "so it cannot append safely")


def _exists(path: Path) -> bool:
    """Whether the target has content; an empty file is treated as a new one."""
    return path.exists() and not (path.is_file() and path.stat().st_size == 0)


def _read_kb(path: Path):
    """(the target KB, whether the file exists, the KB that imputation and recall draw on)."""
    from .kb import load_kb

    kb = load_kb(path) if _exists(path) else None
    if kb is not None:
        check_header(path)
    if kb is not None and len(kb) >= MIN_REFERENCE_ROWS:
        return kb, True, kb
    shipped = load_kb()
    return (kb if kb is not None else shipped.iloc[0:0]), kb is not None, shipped


def _append(path: Path, rows: list[dict], exists: bool) -> None:
    from .kb import KB_COLUMNS

    # the file's own column order: writing KB_COLUMNS order under a reordered header would
    # put values in the wrong cells (check_header made sure they are the same columns)
    fields = _header(path) if exists else list(KB_COLUMNS)
    needs_newline = False
    if exists and path.stat().st_size > 0:
        with path.open("rb") as fh:
            fh.seek(-1, 2)
            needs_newline = fh.read(1) != b"\n"
    with path.open("a", newline="", encoding="utf-8") as fh:
        if exists and needs_newline:
            fh.write("\n")
        writer = csv.DictWriter(fh, fieldnames=fields, lineterminator="\n")
        if not exists:
            writer.writeheader()
        writer.writerows(rows)


def run(args: argparse.Namespace) -> int:
    from .scrape import scrape
    from .scrape.fetch import PoliteFetcher
    from .scrape.rows import RowBuilder, rows_frame, validate_rows

    annotations = parse_annotations(args.annotations)
    if not args.dry_run:
        check_target(args.kb)
    kb, exists, reference = _read_kb(args.kb)
    new_file = not args.kb.exists()  # an existing empty file is appended to (it gets a header)
    builder = RowBuilder(kb, recall=not args.no_recall, reference=reference)
    fetcher = PoliteFetcher(delay_s=args.delay)
    rows, skipped = [], 0
    for page in args.pages:
        try:
            result = scrape(page, fetcher=fetcher)
        except GraspkitError as exc:
            print(f"graspkit kb add: {exc}", file=sys.stderr)
            skipped += 1
            continue
        row, reason = builder.row(result, annotations)
        if row is None:
            print(f"graspkit kb add: {page}: skipped: {reason}", file=sys.stderr)
            skipped += 1
        else:
            rows.append(row)
    frame = rows_frame(rows)
    try:
        validate_rows(frame, kb, args.kb)
    except DataValidationError as exc:
        raise DataValidationError(args.kb, None, exc.column, f"a new row would break the file: {exc.problem}") from None
    if args.dry_run:
        frame.to_csv(sys.stdout, index=False, lineterminator="\n")
    elif rows:
        try:
            _append(args.kb, rows, exists)
        except OSError as exc:
            raise DataValidationError(args.kb, None, None, f"cannot be written ({exc.strerror or exc})") from None
    verb = "would add" if args.dry_run else "added"
    for row in rows:
        note = f" (annotated: {row['annotated'].replace(';', ', ')})" if row["annotated"] else ""
        print(f"{verb} {row['id']}{note}", file=sys.stderr)
    if new_file and rows:
        total = f"{'would create' if args.dry_run else 'created'} {args.kb} with {len(rows)} row(s)"
    elif new_file:
        total = f"no row to add: {args.kb} {'would not be' if args.dry_run else 'not'} created"
    else:
        total = f"{verb} {len(rows)} row(s) to {args.kb}"
    print(f"{total}; {skipped} page(s) skipped", file=sys.stderr)
    return 1 if skipped else 0
