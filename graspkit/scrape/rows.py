"""Scraped pages -> knowledge-base rows (the columns of `graspkit.kb.KB_COLUMNS`).

A row holds what the page gives (dimensions, mass, material) with ``source`` = the page and
``source_ref`` = the product's name. The knowledge base needs all nine features, so the rest
are, in this order: given by the user (``annotations``), filled by the parser's DataImputation
from knowledge-base priors (`graspkit.parse.impute`: missing dimensions, mass, shape, and the
material's usual rigidity/texture/fragility), and, if ``recall`` is on, taken from the most
similar knowledge-base object (`graspkit.acquire.Matcher`, Joint Probability Distance on the
known features). Every feature not read from the page is listed in ``annotated``.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Iterable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import pandas as pd

from ..exceptions import FeatureError
from ..features import CATEGORICAL, FEATURES, NUMERIC, ObjectFeatures
from ..kb import KB_COLUMNS, load_kb, slugify, validate_kb
from .result import ScrapeResult

ID_PREFIX = "web-"
_MAX_ID = 64


def check_annotations(annotations: Mapping[str, Any] | None) -> dict[str, Any]:
    """Validate user annotations {feature: value}; raises FeatureError naming the bad one."""
    annotations = dict(annotations or {})
    for key in annotations:
        if key not in FEATURES:
            raise FeatureError(f"{key!r} is not a feature; choose from {', '.join(FEATURES)}")
    ObjectFeatures.from_mapping(annotations)  # checks values (numbers positive, categories known)
    return annotations


class RowBuilder:
    """Turns ScrapeResults into KB rows against one knowledge base (for priors, recall, ids)."""

    def __init__(self, kb: pd.DataFrame | None = None, recall: bool = True,
                 reference: pd.DataFrame | None = None):
        """kb: the knowledge base the rows join (ids and sources must stay unique; default the
        shipped one). reference: the one imputation priors and recall draw on (default kb)."""
        from ..parse.impute import priors_from_kb

        self.kb = load_kb() if kb is None else kb
        self.reference = self.kb if reference is None else reference
        try:
            self.priors = priors_from_kb(self.reference) if len(self.reference) else None
        except ValueError:  # no object with measured dimensions to learn priors from
            self.priors = None
        self.recall = recall and len(self.reference) > 0
        self._matcher = None
        self.ids = set(self.kb["id"])
        self.sources = dict(zip(self.kb["source"], self.kb["id"]))

    def _nearest(self, features: ObjectFeatures) -> pd.Series:
        if self._matcher is None:
            from ..acquire import Matcher

            self._matcher = Matcher("jpd").fit(self.reference)
        return self.reference.iloc[int(self._matcher.kneighbors(features, k=1).indices[0])]

    def _new_id(self, name: str) -> str:
        ascii_name = unicodedata.normalize("NFKD", name).encode("ascii", "ignore").decode() or name
        base = (ID_PREFIX + slugify(ascii_name))[:_MAX_ID].rstrip("-")
        oid, k = base, 2
        while oid in self.ids:
            oid, k = f"{base}-{k}", k + 1
        return oid

    def row(self, result: ScrapeResult, annotations: Mapping[str, Any] | None = None
            ) -> tuple[dict[str, Any] | None, str | None]:
        """(row, None) or (None, the reason the page gives no row)."""
        if not result.is_product:
            # extract appends the reason last; earlier notes are about decoding the bytes
            return None, result.notes[-1] if result.notes else "not a product page"
        source = result.url or result.page
        if source in self.sources:
            return None, f"already in the knowledge base as {self.sources[source]!r}"
        scraped = result.features()
        if scraped.a_cm is None and scraped.mass_g is None:
            return None, "the page gives neither dimensions nor a weight"
        if result.name is None:
            return None, "the page gives no product name"
        given = check_annotations(annotations)
        stated = replace(scraped, **{k: v for k, v in given.items() if getattr(scraped, k) is None})
        stated = ObjectFeatures.from_unsorted([stated.a_cm, stated.b_cm, stated.c_cm],
                                              **{f: getattr(stated, f) for f in FEATURES[3:]})
        features = stated
        if self.priors is not None and features.missing():
            from ..parse.impute import impute

            features, _ = impute(features, self.priors)
        if self.recall and features.missing():
            near = self._nearest(features)
            features = replace(features, **{f: near[f] for f in CATEGORICAL if getattr(features, f) is None})
        if features.missing():
            return None, (f"missing {', '.join(features.missing())}: give them as annotations "
                          "(kb add --set FEATURE=VALUE)")
        annotated = [f for f in FEATURES if getattr(scraped, f) is None]
        name = result.name.value
        oid = self._new_id(name)
        self.ids.add(oid)
        self.sources[source] = oid
        row = {"id": oid, "name": name, "aliases": "", "source": source, "source_ref": name,
               "annotated": ";".join(annotated)}
        for f in FEATURES:
            value = getattr(features, f)
            row[f] = round(float(value), 3) if f in NUMERIC else value
        return {c: row[c] for c in KB_COLUMNS}, None


def rows_frame(rows: list[dict[str, Any]]) -> pd.DataFrame:
    return pd.DataFrame(rows, columns=list(KB_COLUMNS))


def validate_rows(rows: pd.DataFrame, kb: pd.DataFrame, path: str | Path = "<new rows>") -> pd.DataFrame:
    """Validate new rows together with the knowledge base they join (ids stay unique)."""
    combined = pd.concat([kb[list(KB_COLUMNS)].astype(str), rows.astype(str)], ignore_index=True)
    validate_kb(combined, path)
    return rows


def pages_to_rows(paths: Iterable[str | Path | ScrapeResult], kb: pd.DataFrame | None = None,
                  annotations: Mapping[str, Mapping[str, Any]] | None = None, recall: bool = True) -> pd.DataFrame:
    """Scrape saved pages and return the knowledge-base rows they give, validated against `kb`
    (default: the shipped knowledge base).

    annotations: {page path or stem: {feature: value}} for features a page does not give.
    Pages that give no row (not a product, no size or weight, ...) are listed with the reason
    in ``frame.attrs["skipped"]`` as (page, reason) pairs.
    """
    from .extract import scrape

    builder = RowBuilder(kb, recall=recall)
    rows, skipped = [], []
    for item in paths:
        result = item if isinstance(item, ScrapeResult) else scrape(item)
        key = result.page
        extra = (annotations or {}).get(key) or (annotations or {}).get(Path(key).stem)
        row, reason = builder.row(result, extra)
        if row is None:
            skipped.append((key, reason))
        else:
            rows.append(row)
    frame = validate_rows(rows_frame(rows), builder.kb)
    frame.attrs["skipped"] = skipped
    return frame
