"""graspkit.acquire: metrics against straightforward reference formulas on small synthetic KBs,
missing-feature handling, ties, probabilities, the label-aware hybrid, evaluation helpers and
the grouped RFE."""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from graspkit.acquire import (
    METRICS,
    RECORD_KEYS,
    EncodedKB,
    HybridMatcher,
    Matcher,
    NameIndex,
    NoUsableFeatureError,
    as_query,
    top_k,
)
from graspkit.acquire.evaluate import perturb, physically_similar, recall_top1, robustness_sweep
from graspkit.acquire.names import name_tokens, singular
from graspkit.acquire.ranking import (
    PAPER_RANKING,
    GroupedRFE,
    accuracy_by_n_features,
    bootstrap_ranks,
    most_frequent_class,
    rank_agreement,
)
from graspkit.exceptions import FeatureError
from graspkit.features import (
    CATEGORICAL,
    FEATURE_SLICES,
    FEATURES,
    N_ENCODED,
    NUMERIC,
    VOCABULARY,
    ObjectFeatures,
    encode,
    encode_frame,
)
from graspkit.taxonomy import CLASSES

NAMES = ["tennis ball", "water bottle", "mustard bottle", "wood block", "coffee mug", "scissors",
         "calculator", "cardboard box", "soup can", "marker"]


def synthetic_kb(n: int = 40, seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(n):
        dims = sorted(rng.uniform(0.5, 40.0, 3), reverse=True)
        rows.append({
            "id": f"obj-{i}", "name": f"{NAMES[i % len(NAMES)]} {i}", "aliases": f"thing {i};alias{i}",
            "a_cm": dims[0], "b_cm": dims[1], "c_cm": dims[2], "mass_g": rng.uniform(2.0, 2000.0),
            **{f: VOCABULARY[f][rng.integers(len(VOCABULARY[f]))] for f in CATEGORICAL},
            "source": "test", "source_ref": f"ref {i}", "annotated": "",
        })
    return pd.DataFrame(rows)


def random_query(rng, kb: pd.DataFrame, p_missing: float = 0.4) -> ObjectFeatures:
    row = kb.iloc[rng.integers(len(kb))]
    values = {}
    for f in FEATURES:
        if rng.random() < p_missing:
            continue
        if f in NUMERIC:
            values[f] = float(row[f]) * rng.uniform(0.7, 1.3)
        else:
            values[f] = VOCABULARY[f][rng.integers(len(VOCABULARY[f]))]
    if not values:
        values["material"] = "plastic"
    dims = [values.pop(d, None) for d in ("a_cm", "b_cm", "c_cm")]
    return ObjectFeatures.from_unsorted([d for d in dims if d is not None], **values)


def reference_distances(metric: str, X: np.ndarray, q: np.ndarray, p: float = 3.0) -> np.ndarray:
    """Textbook formulas over the stated encoded columns, one object at a time."""
    cols = np.flatnonzero(~np.isnan(q))
    out = []
    span = X[:, :4].max(axis=0) - X[:, :4].min(axis=0)
    for x in X:
        diff = x[cols] - q[cols]
        if metric == "jpd":
            out.append(sum(math.log(1 + abs(d)) for d in diff))
        elif metric in ("euclidean", "kdtree"):
            out.append(math.sqrt(sum(d * d for d in diff)))
        elif metric == "minkowski":
            out.append(sum(abs(d) ** p for d in diff) ** (1 / p))
        elif metric == "cosine":
            a, b = x[cols], q[cols]
            out.append(1 - a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
        elif metric == "gower":
            terms = []
            for f in FEATURES:
                sl = FEATURE_SLICES[f]
                if np.isnan(q[sl]).any():
                    continue
                if f in NUMERIC:
                    terms.append(abs(x[sl.start] - q[sl.start]) / span[sl.start])
                else:
                    terms.append(float(not np.array_equal(x[sl], q[sl])))
            out.append(sum(terms) / len(terms))
    return np.array(out)


@pytest.fixture(scope="module")
def kb():
    return synthetic_kb()


@pytest.fixture(scope="module")
def X(kb):
    return encode_frame(kb)


# --- metrics -------------------------------------------------------------------------------

@pytest.mark.parametrize("metric", METRICS)
def test_metric_matches_reference_formula(metric, kb, X):
    nn = Matcher(metric).fit(kb)
    rng = np.random.default_rng(1)
    for _ in range(25):
        q = random_query(rng, kb)
        got = nn.distances(q)
        want = reference_distances(metric, X, encode(q))
        np.testing.assert_allclose(got, want, rtol=2e-6, atol=1e-6)


@pytest.mark.parametrize("metric", METRICS)
def test_kneighbors_agree_with_brute_force_sort(metric, kb, X):
    nn = Matcher(metric).fit(kb)
    rng = np.random.default_rng(2)
    for _ in range(20):
        q = random_query(rng, kb, p_missing=0.2)
        want = reference_distances(metric, X, encode(q))
        res = nn.kneighbors(q, k=5)
        np.testing.assert_allclose(res.distances, np.sort(want)[:5], rtol=2e-6, atol=1e-6)
        assert res.ids == tuple(kb["id"].iloc[res.indices])


def test_jpd_is_the_papers_formula_without_normalization():
    kb = synthetic_kb(5)
    nn = Matcher("jpd").fit(kb)
    row = kb.iloc[3]
    q = ObjectFeatures(mass_g=row["mass_g"] + 10.0)
    assert nn.distances(q)[3] == pytest.approx(math.log(11.0), rel=1e-6)
    other = next(v for v in VOCABULARY["material"] if v != row["material"])
    d = nn.distances(ObjectFeatures(material=other))
    assert d[3] == pytest.approx(2 * math.log(2.0))  # one-hot mismatch: two columns differ by 1
    same = kb["material"] == other
    np.testing.assert_allclose(d[same.to_numpy()], 0.0)


def test_jpd_float64_fallback_for_huge_queries(kb, X):
    q = ObjectFeatures(a_cm=1e35, mass_g=1e30, shape="thin")
    got = Matcher("jpd").fit(kb).distances(q)
    np.testing.assert_allclose(got, reference_distances("jpd", X, encode(q)), rtol=1e-9)
    assert np.isfinite(got).all()


@settings(max_examples=60, deadline=None)
@given(st.lists(st.one_of(st.none(), st.floats(0.1, 5000.0)), min_size=4, max_size=4),
       st.lists(st.one_of(st.none(), st.integers(0, 7)), min_size=5, max_size=5))
@example(nums=[None, None, None, 1666.0], cats=[None] * 5)  # a mass within 1 g of one in the KB (float32 cancellation)
def test_jpd_fast_path_equals_log_sum(nums, cats):
    kb = synthetic_kb(30, seed=5)
    values = {f: (None if c is None else VOCABULARY[f][c % len(VOCABULARY[f])]) for f, c in zip(CATEGORICAL, cats)}
    q = ObjectFeatures.from_unsorted([v for v in nums[:3] if v is not None], mass_g=nums[3], **values)
    if not q.present():
        with pytest.raises(NoUsableFeatureError):
            Matcher("jpd").fit(kb).distances(q)
        return
    # the fast path multiplies in float32 (metrics.py): a product of up to 9 terms and its log
    # carry a relative error of a few float32 epsilons (1.2e-7 each); 1e-5 is ~80 of them
    np.testing.assert_allclose(Matcher("jpd").fit(kb).distances(q),
                               reference_distances("jpd", encode_frame(kb), encode(q)), rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("metric", METRICS)
def test_missing_features_are_skipped_not_zero(metric, kb):
    q = ObjectFeatures(shape="prism", material="metal")
    before = Matcher(metric).fit(kb).distances(q)
    changed = kb.copy()
    changed["mass_g"] *= 7.0  # a feature the query does not state cannot move the distances
    changed["a_cm"] *= 3.0
    np.testing.assert_allclose(Matcher(metric).fit(changed).distances(q), before)


def test_minkowski_p2_is_euclidean_and_p_is_checked(kb):
    q = ObjectFeatures(a_cm=10.0, mass_g=300.0, texture="rough")
    np.testing.assert_allclose(Matcher("minkowski", p=2).fit(kb).distances(q), Matcher("euclidean").fit(kb).distances(q))
    with pytest.raises(ValueError, match="p must be >= 1"):
        Matcher("minkowski", p=0.5)


def test_kdtree_equals_euclidean_neighbours(kb):
    rng = np.random.default_rng(4)
    e, t = Matcher("euclidean").fit(kb), Matcher("kdtree").fit(kb)
    for _ in range(10):
        q = random_query(rng, kb, p_missing=0.1)
        a, b = e.kneighbors(q, 4), t.kneighbors(q, 4)
        np.testing.assert_allclose(a.distances, b.distances)
        np.testing.assert_allclose(a.probabilities, b.probabilities)
        np.testing.assert_array_equal(e.best(q), t.best(q))


# --- probabilities, ties, k ------------------------------------------------------------------

@pytest.mark.parametrize("metric", METRICS)
def test_probabilities_are_normalized_over_the_kb(metric, kb):
    nn = Matcher(metric).fit(kb)
    q = ObjectFeatures(a_cm=12.0, b_cm=6.0, material="plastic")
    res = nn.kneighbors(q, k=len(kb))
    assert res.probabilities.sum() == pytest.approx(1.0)
    assert np.all(np.diff(res.distances) >= -1e-12)
    assert np.all(np.diff(res.probabilities) <= 1e-12)


def test_jpd_probability_is_the_normalized_joint_probability(kb, X):
    q = ObjectFeatures(a_cm=20.0, mass_g=150.0, shape="long")
    v = encode(q)
    cols = np.flatnonzero(~np.isnan(v))
    joint = np.prod(1.0 / (1.0 + np.abs(X[:, cols] - v[cols])), axis=1)
    res = Matcher("jpd").fit(kb).kneighbors(q, k=3)
    np.testing.assert_allclose(res.probabilities, (joint / joint.sum())[res.indices], rtol=1e-5)


def test_ties_are_listed_lowest_row_first_and_counted():
    kb = synthetic_kb(12)
    for i in (2, 5, 9):  # three objects identical in every feature
        kb.loc[i, list(FEATURES)] = kb.loc[7, list(FEATURES)].to_numpy()
    q = ObjectFeatures.from_mapping(kb.iloc[7])
    for metric in METRICS:
        res = Matcher(metric).fit(kb).kneighbors(q, k=3)
        assert res.n_tied == 4, metric
        if metric != "kdtree":
            assert list(res.indices) == [2, 5, 7], metric
        assert list(Matcher(metric).fit(kb).best(q)) == [2, 5, 7, 9], metric


def test_top_k_resolves_ties_at_the_cut_off_by_row():
    key = np.array([3.0, 1.0, 2.0, 1.0, 2.0, 2.0, 0.5])
    assert list(top_k(key, 3)) == [6, 1, 3]
    assert list(top_k(key, 4)) == [6, 1, 3, 2]
    assert list(top_k(key, 10)) == [6, 1, 3, 2, 4, 5, 0]


def test_k_is_checked_and_clipped(kb):
    nn = Matcher().fit(kb)
    q = ObjectFeatures(mass_g=100.0)
    assert len(nn.kneighbors(q, k=1000).indices) == len(kb)
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="k must be"):
            nn.kneighbors(q, k=bad)


def test_deterministic_and_same_from_frame_or_array(kb, X):
    q = ObjectFeatures(a_cm=9.0, c_cm=None, material="wood", rigidity="rigid")
    a = Matcher().fit(kb).kneighbors(q, 5)
    b = Matcher().fit(X).kneighbors(q, 5)
    c = Matcher().fit(kb).kneighbors(encode(q), 5)
    for other in (b, c):
        np.testing.assert_array_equal(a.indices, other.indices)
        np.testing.assert_array_equal(a.distances, other.distances)


def test_records_have_the_issue_keys(kb):
    nn = Matcher().fit(kb)
    recs = nn.records(nn.kneighbors(ObjectFeatures(a_cm=10.0), 3))
    assert [tuple(r) for r in recs] == [RECORD_KEYS] * 3
    assert recs[0]["id"] == nn.kneighbors(ObjectFeatures(a_cm=10.0), 1).ids[0]
    assert isinstance(recs[0]["a_cm"], float) and isinstance(recs[0]["probability"], float)


# --- bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize("metric", METRICS)
def test_a_query_with_no_feature_is_refused(metric, kb):
    nn = Matcher(metric).fit(kb)
    with pytest.raises(NoUsableFeatureError, match="states no feature"):
        nn.kneighbors(ObjectFeatures(), 5)
    with pytest.raises(NoUsableFeatureError):
        nn.kneighbors(np.full(N_ENCODED, np.nan), 5)
    with pytest.raises(NoUsableFeatureError):
        nn.best({})


def test_malformed_queries_and_kbs_name_the_problem(kb, X):
    with pytest.raises(FeatureError, match="shape"):
        as_query(np.zeros(5))
    v = encode(ObjectFeatures(material="wood"))
    v[FEATURE_SLICES["material"].start] = np.nan
    with pytest.raises(FeatureError, match="material is partly missing"):
        as_query(v)
    bad = X.copy()
    bad[3, FEATURE_SLICES["mass_g"]] = np.nan
    with pytest.raises(FeatureError, match=r"row 4 \(id '3'\), mass_g"):
        EncodedKB.from_encoded(bad)
    bad = X.copy()
    bad[6, FEATURE_SLICES["texture"]] = [1, 1, 0]
    with pytest.raises(FeatureError, match="row 7.*texture"):
        Matcher().fit(bad)
    with pytest.raises(FeatureError, match="lacks the feature column"):
        Matcher().fit(kb.drop(columns=["fragility"]))
    with pytest.raises(ValueError, match="unknown metric 'manhattan'"):
        Matcher("manhattan")
    with pytest.raises(RuntimeError, match="fit"):
        Matcher().kneighbors(ObjectFeatures(a_cm=1.0))


def test_an_empty_knowledge_base_is_refused(kb):
    for matcher in (Matcher(), Matcher("euclidean"), HybridMatcher()):
        with pytest.raises(FeatureError, match="has no objects"):
            matcher.fit(kb.iloc[0:0])


# --- names and the hybrid --------------------------------------------------------------------

def test_name_tokens_and_singular():
    assert name_tokens("The Tennis Balls of a kid") == ("tennis", "ball", "kid")
    assert [singular(w) for w in ("boxes", "batteries", "glass", "scissors", "cups", "bus")] == \
        ["box", "battery", "glass", "scissor", "cup", "bus"]
    assert name_tokens(None) == () and name_tokens("") == ()


def test_name_similarity_weights_rare_words():
    idx = NameIndex().fit(["water bottle", "mustard bottle", "wine bottle", "coffee mug"], [(), ("yellow bottle",), (), ("cup",)])
    s = idx.similarity("mustard bottle")
    assert s[1] == pytest.approx(1.0) and s[3] == 0.0
    assert 0 < s[0] < 0.5  # shares only the common word
    assert idx.similarity("cups")[3] == pytest.approx(1.0)  # alias, plural
    assert idx.similarity("zebra").max() == 0.0
    assert idx.similarity("bottle")[0] == pytest.approx(idx.similarity("bottle")[2])


def test_hybrid_uses_the_label_to_break_feature_ties():
    kb = synthetic_kb(20)
    kb.loc[13, list(FEATURES)] = kb.loc[4, list(FEATURES)].to_numpy()  # 4 and 13 look alike
    q = ObjectFeatures.from_mapping(kb.iloc[4])
    assert Matcher().fit(kb).kneighbors(q, 1).n_tied == 2
    hy = HybridMatcher().fit(kb)
    res = hy.kneighbors(q, 2, label=kb["name"].iloc[13])
    assert res.indices[0] == 13 and res.n_tied == 1 and not res.label_only
    assert res.used[-1] == "label" and res.metric == "jpd+label"
    assert list(hy.best(q, label=kb["name"].iloc[4])) == [4]
    # no label, or beta = 0: the feature metric's ranking
    np.testing.assert_array_equal(hy.kneighbors(q, 5).indices, Matcher().fit(kb).kneighbors(q, 5).indices)
    zero = HybridMatcher(beta=0.0).fit(kb).kneighbors(q, 5, label="mustard bottle")
    np.testing.assert_allclose(zero.distances, Matcher().fit(kb).kneighbors(q, 5).distances)


def test_hybrid_label_only_match_says_so_and_unmatched_labels_are_refused():
    kb = synthetic_kb(20)
    hy = HybridMatcher().fit(kb)
    res = hy.kneighbors(ObjectFeatures(), 3, label="alias7")
    assert res.label_only and res.metric == "label" and res.used == ("label",)
    assert res.ids[0] == "obj-7" and res.distances[0] == pytest.approx(0.0)
    with pytest.raises(NoUsableFeatureError, match="shares no word"):
        hy.kneighbors(ObjectFeatures(), 3, label="zebra crossing")
    with pytest.raises(NoUsableFeatureError, match="no label was given"):
        hy.kneighbors(ObjectFeatures(), 3)
    with pytest.raises(FeatureError, match="'aliases' column"):
        HybridMatcher().fit(kb.drop(columns=["aliases"]))


# --- evaluation helpers ----------------------------------------------------------------------

def test_recall_gives_fair_credit_for_ties():
    kb = synthetic_kb(10)
    kb.loc[8, list(FEATURES)] = kb.loc[1, list(FEATURES)].to_numpy()
    nn = Matcher().fit(kb)
    queries = [ObjectFeatures.from_mapping(kb.iloc[i]) for i in (1, 2, 3)] + [ObjectFeatures()]
    rep = recall_top1(nn, queries, [1, 2, 0, 5])
    np.testing.assert_allclose(rep.credit, [0.5, 1.0, 0.0, 0.0])
    assert list(rep.chosen) == [1, 2, 3, -1] and list(rep.n_tied) == [2, 1, 1, 0]
    assert rep.recall == pytest.approx(1.5 / 4) and rep.n_unusable == 1
    assert list(rep.missed) == [2]


def test_perturb(kb, X):
    rng = np.random.default_rng(0)
    np.testing.assert_array_equal(perturb(X, rng), X)
    Q = perturb(X, rng, noise=0.3, n_missing=4)
    present = np.array([[not np.isnan(q[FEATURE_SLICES[f]]).any() for f in FEATURES] for q in Q])
    assert (present.sum(axis=1) == 5).all()
    dims = Q[:, :3]
    ok = np.isnan(dims).any(axis=1)
    assert np.all(np.diff(dims[~ok], axis=1) <= 0)  # still a >= b >= c
    assert np.all(Q[:, :4][~np.isnan(Q[:, :4])] > 0)
    np.testing.assert_array_equal(perturb(X, np.random.default_rng(3), noise=0.2),
                                  perturb(X, np.random.default_rng(3), noise=0.2))
    with pytest.raises(ValueError):
        perturb(X, rng, n_missing=9)


def test_physically_similar():
    kb = synthetic_kb(3)
    kb.loc[1, list(FEATURES)] = kb.loc[0, list(FEATURES)].to_numpy()
    kb.loc[1, "a_cm"] = kb.loc[0, "a_cm"] * 1.2
    kb.loc[1, "mass_g"] = kb.loc[0, "mass_g"] * 5  # mass is not part of the definition
    kb.loc[2, list(FEATURES)] = kb.loc[0, list(FEATURES)].to_numpy()
    kb.loc[2, "c_cm"] = kb.loc[0, "c_cm"] * 0.7
    assert list(physically_similar(kb, np.array([0, 0, 0]), np.array([0, 1, 2]))) == [True, True, False]


def test_robustness_sweep_shape_and_exact_queries(kb, X):
    matchers = {m: Matcher(m).fit(kb) for m in ("jpd", "gower")}
    rows = np.arange(len(kb))
    out = robustness_sweep(matchers, X, rows, noise_levels=[0.0, 0.5], missing_counts=[0, 6],
                           missing_noise=0.0, repeats=2, seed=1)
    assert len(out) == 2 * 2 * 2 * 2
    exact = out[(out.sweep == "noise") & (out.level == 0.0)]
    assert (exact.recall == 1.0).all()  # the KB's own values recall the object itself
    noisy = out[(out.sweep == "noise") & (out.level == 0.5) & (out.metric == "jpd")]
    assert (noisy.recall < 1.0).all()  # 50 % noise on raw grams moves JPD past other objects


# --- ranking ---------------------------------------------------------------------------------

def _ranking_data(n=100, seed=0):
    kb = synthetic_kb(n, seed=seed)
    X = encode_frame(kb)
    y = np.where(kb["shape"].isin(["thin", "compact"]), "rp.c", "wh.bc")  # depends on shape only
    return X, y


def test_grouped_rfe_finds_the_informative_feature():
    X, y = _ranking_data()
    for importance in ("impurity", "permutation"):
        rfe = GroupedRFE(n_estimators=20, seed=0, importance=importance, n_repeats=2).fit(X, y)
        assert rfe.ranked()[0] == "shape", importance
        assert sorted(rfe.ranking_.values()) == list(range(1, 10))
    with pytest.raises(ValueError, match="importance"):
        GroupedRFE(importance="gini").fit(X, y)


def test_bootstrap_ranks_and_accuracy_curve():
    X, y = _ranking_data(80)
    ranks = bootstrap_ranks(X, y, n_boot=2, seed=2, n_estimators=15)
    assert list(ranks.columns) == list(FEATURES) and len(ranks) == 2
    assert (ranks["shape"] == 1).all()
    pd.testing.assert_frame_equal(ranks, bootstrap_ranks(X, y, n_boot=2, seed=2, n_estimators=15))
    curve = accuracy_by_n_features(X, y, ("shape", *[f for f in FEATURES if f != "shape"]), n_splits=3,
                                   n_estimators=20)
    assert curve["accuracy"].iloc[0] > 0.95


def test_most_frequent_class_and_agreement():
    labels = pd.DataFrame([[0] * 9, [0] * 9], columns=list(CLASSES))
    labels.iloc[0, 3] = 4
    labels.iloc[1, [1, 5]] = 2  # a tie goes to the first class
    assert list(most_frequent_class(labels)) == [CLASSES[3], CLASSES[1]]
    assert rank_agreement(PAPER_RANKING) == pytest.approx(1.0)
    assert rank_agreement(tuple(reversed(PAPER_RANKING))) == pytest.approx(-1.0)


def test_bootstrap_mean_ci_resamples_whole_groups():
    from graspkit.acquire.evaluate import bootstrap_mean_ci

    lo, hi = bootstrap_mean_ci(np.ones(10), list("aabbccddee"), n_boot=200)
    assert lo == hi == 1.0
    values = np.array([1.0] * 9 + [0.0] * 9)
    groups = ["x"] * 9 + [f"y{i}" for i in range(9)]  # one object described nine times
    lo, hi = bootstrap_mean_ci(values, groups, n_boot=2000, seed=1)
    assert hi - lo > 0.6  # 18 independent queries would give about 0.46
    assert bootstrap_mean_ci(values, groups, seed=3) == bootstrap_mean_ci(values, groups, seed=3)


def test_description_queries_parse_and_check_ids():
    pytest.importorskip("graspkit.parse.result", reason="the parser is not built yet")
    from graspkit.acquire.evaluate import description_queries
    from graspkit.exceptions import DataValidationError

    kb = synthetic_kb(5)
    desc = pd.DataFrame({"object_id": ["obj-3", "obj-1"], "text": ["a wooden box 10 cm long", "a plastic cup"],
                         "style": ["x", "y"]})
    q = description_queries(desc, kb)
    assert list(q["target"]) == [3, 1] and list(q["style"]) == ["x", "y"]
    assert q["stated"].iloc[0].a_cm == pytest.approx(10.0) and q["stated"].iloc[0].material == "wood"
    with pytest.raises(DataValidationError, match=r"row 2, column 'object_id': unknown object id 'nope'"):
        description_queries(desc.assign(object_id=["obj-3", "nope"]), kb, path="d.csv")
    with pytest.raises(DataValidationError, match="'text': missing column"):
        description_queries(desc.drop(columns=["text"]), kb)
