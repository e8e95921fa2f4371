"""Field accuracy of the scraper on saved pages with ground truth.

Each page ``NAME.html`` has ``NAME.truth.json`` beside it: ``name``, ``a_cm``, ``b_cm``, ``c_cm``
(the item's, sorted), ``mass_g``, ``material`` (a `features.VOCABULARY` class), null where the
page does not give the field, and ``conflicts``: the fields on which the page contradicts itself.
A field counts as correct when the scraped value is within 2 % (dimensions, mass) or equal
(material); accuracy is over the fields the truth has. Values scraped for fields the page does
not give are counted separately as spurious.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from ..exceptions import DataValidationError
from ..paths import REPO_ROOT
from .extract import scrape_file
from .result import ScrapeResult

#: the saved product pages (with ground truth) shipped with the repository
SAVED_PAGES = REPO_ROOT / "tests" / "pages"
#: the fields scored against the target (name is reported, not scored)
SCORED: tuple[str, ...] = ("a_cm", "b_cm", "c_cm", "mass_g", "material")
TOLERANCE = 0.02
_TRUTH_KEYS = ("name", "a_cm", "b_cm", "c_cm", "mass_g", "material")


def load_truth(path: Path) -> dict:
    """Read and check a ``.truth.json`` file."""
    try:
        truth = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DataValidationError(path, None, None, "no ground-truth file for this page") from None
    except IsADirectoryError:
        raise DataValidationError(path, None, None, "is a directory, not a ground-truth file") from None
    except OSError as exc:
        raise DataValidationError(path, None, None, f"cannot be read ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        raise DataValidationError(path, None, None, f"not UTF-8 JSON ({exc.reason} at byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise DataValidationError(path, None, None, f"not valid JSON: {exc}") from None
    if not isinstance(truth, dict):
        raise DataValidationError(path, None, None, f"must be a JSON object, got {type(truth).__name__}")
    for key in _TRUTH_KEYS:
        if key not in truth:
            raise DataValidationError(path, None, key, "missing key")
    for key in ("a_cm", "b_cm", "c_cm", "mass_g"):
        value = truth[key]  # a JSON true/false is an int to Python, not a size
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float)) or value <= 0):
            raise DataValidationError(path, None, key, f"must be a positive number or null, got {truth[key]!r}")
    return truth


def is_correct(field: str, truth, scraped) -> bool:
    if field == "material" or field == "name":
        return scraped is not None and str(scraped).casefold() == str(truth).casefold()
    return scraped is not None and abs(scraped - truth) <= TOLERANCE * abs(truth)


def page_paths(directory: str | Path) -> list[Path]:
    directory = Path(directory)
    if not directory.is_dir():
        raise DataValidationError(directory, None, None, "not a directory of saved pages")
    return sorted(directory.glob("*.html"))


def evaluate_pages(directory: str | Path) -> tuple[pd.DataFrame, float]:
    """Scrape every ``*.html`` in a directory and score it against its ``.truth.json``.

    Returns (frame, accuracy): one row per page and field (``page``, ``field``, ``truth``,
    ``scraped``, ``source``, ``present``: the truth has it, ``correct``, ``spurious``: scraped
    though the page does not give it, ``crashed``: the scraper raised), and the share of present
    scored fields that are correct.
    """
    rows = []
    for path in page_paths(directory):
        truth = load_truth(path.with_suffix(".truth.json"))
        try:
            result, crash = scrape_file(path), None
        except Exception as exc:  # noqa: BLE001 - a crash is what is being measured
            result, crash = ScrapeResult(str(path)), f"{type(exc).__name__}: {exc}"
        expected = set(truth.get("conflicts", []))
        reported = {c.field for c in result.conflicts}
        for field in _TRUTH_KEYS:
            t, s = truth[field], result.value(field)
            found = result.dimensions if field in ("a_cm", "b_cm", "c_cm") else getattr(result, field)
            rows.append({
                "page": path.stem, "field": field, "truth": t, "scraped": s,
                "source": found.source if found is not None and s is not None else None,
                "present": t is not None, "correct": bool(t is not None and is_correct(field, t, s)),
                "spurious": bool(t is None and s is not None), "crashed": crash,
                "conflict_expected": (field if field != "a_cm" else "dimensions") in expected,
                "conflict_reported": (field if field != "a_cm" else "dimensions") in reported,
            })
    frame = pd.DataFrame(rows)
    if frame.empty:
        return frame, float("nan")
    scored = frame[frame["field"].isin(SCORED) & frame["present"]]
    return frame, float(scored["correct"].mean()) if len(scored) else float("nan")


def field_summary(frame: pd.DataFrame) -> pd.DataFrame:
    """Per field: pages that give it, correct, accuracy, spurious values."""
    out = frame.groupby("field", sort=False).agg(
        present=("present", "sum"), correct=("correct", "sum"), spurious=("spurious", "sum"))
    out["accuracy"] = out["correct"] / out["present"].where(out["present"] > 0)
    return out
