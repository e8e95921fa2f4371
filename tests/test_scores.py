import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from graspkit.scores import (
    bootstrap,
    chosen,
    human_modes,
    paired_bootstrap,
    per_object,
    ratio_bootstrap,
    score,
    score_with_intervals,
)
from graspkit.taxonomy import CLASSES

CALCULATOR = [0, 0, 5, 2, 0, 0, 0, 0, 2]  # paper Table III: rp.b 5, rp.c 2, wt.c 2
TENNIS = [1, 1, 2, 1, 4, 0, 0, 0, 0]


def one_hot(name, weight=0.9):
    p = np.full(9, (1 - weight) / 8)
    p[CLASSES.index(name)] = weight
    return p


def test_feasible_and_match():
    truth = np.array([CALCULATOR] * 3)
    pred = np.stack([one_hot("rp.b"), one_hot("wt.c"), one_hot("rc.ab")])
    v = per_object(truth, pred)
    assert v["f_l"].tolist() == [1, 1, 0]
    assert v["f_m"].tolist() == [1, 0, 0]


def test_scores_can_fail_completely():
    # a clear first and second choice, neither used by the humans (the other seven tie below:
    # with them tied for second, a random pick would find a mode 1 time in 8)
    first, second = np.stack([one_hot("wh.c"), one_hot("wp.bc")]), np.stack([one_hot("wp.bc"), one_hot("wh.c")])
    s = score(np.array([CALCULATOR, TENNIS]), 0.8 * first + 0.2 * second)
    assert (s.f_l, s.f_m, s.top2) == (0.0, 0.0, 0.0)
    assert s.cross_entropy > 2.0


def test_ties_in_the_human_maximum_all_match():
    truth = np.array([[0, 0, 3, 3, 0, 0, 0, 0, 1]] * 2)
    pred = np.stack([one_hot("rp.b"), one_hot("rp.c")])
    assert per_object(truth, pred)["f_m"].tolist() == [1, 1]
    assert human_modes(truth)[0].tolist() == [False, False, True, True, False, False, False, False, False]


def test_counts_and_distributions_score_the_same():
    truth = np.array([CALCULATOR, TENNIS])
    pred = np.stack([one_hot("rp.c"), one_hot("wc.abc")])
    a, b = score(truth, pred), score(truth / truth.sum(axis=1, keepdims=True), pred)
    assert a == b
    assert (a.f_l, a.f_m) == (1.0, 0.5)


def test_top2():
    p = one_hot("wt.c", 0.5)
    p[CLASSES.index("rp.b")] = 0.3
    assert per_object(np.array([CALCULATOR]), p[None])["top2"].tolist() == [1]
    q = one_hot("wt.c", 0.5)
    q[CLASSES.index("rp.c")] = 0.3
    assert per_object(np.array([CALCULATOR]), q[None])["top2"].tolist() == [0]


def test_cross_entropy_is_the_papers_loss():
    truth = np.array([CALCULATOR], dtype=float)
    dist = truth / truth.sum()
    pred = np.array([[0.05, 0.05, 0.4, 0.2, 0.05, 0.05, 0.05, 0.05, 0.1]])
    expected = -(dist * np.log(pred)).sum()
    assert per_object(truth, pred)["cross_entropy"][0] == pytest.approx(expected)
    # a perfect prediction costs the entropy of the humans' distribution, and no less
    entropy = -(dist[dist > 0] * np.log(dist[dist > 0])).sum()
    assert per_object(truth, dist)["cross_entropy"][0] == pytest.approx(entropy)


def test_argmax_ties_pick_the_first_class_to_execute():
    assert chosen(np.full((1, 9), 1 / 9)).tolist() == [0]


def test_a_tied_prediction_gets_the_expected_credit_of_a_random_pick():
    """Two classes tied for the top, one of them the humans' mode: half a match, whichever
    comes first in the class order; top-2 holds both, so a full top-2."""
    truth = np.zeros((2, 9))
    truth[:, 4] = 5.0  # mode: class 4
    truth[:, 0] = 1.0  # class 0 used once
    pred = np.zeros((2, 9))
    pred[0, [0, 4]] = 0.5  # the mode's tie partner comes first
    pred[1, [4, 8]] = 0.5  # ... or last
    out = per_object(truth, pred)
    assert out["f_m"].tolist() == [0.5, 0.5] and out["f_l"].tolist() == [1.0, 0.5] and out["top2"].tolist() == [1.0, 1.0]
    # a single top class and three tied for second, one of them a mode: top-2 holds it with 1/3
    flat = np.full((1, 9), 0.05)
    flat[0, 1], flat[0, [3, 4, 6]] = 0.4, 0.15
    assert per_object(truth[:1], flat)["top2"][0] == pytest.approx(1 / 3)
    assert per_object(truth[:1], np.full((1, 9), 1 / 9))["top2"][0] == pytest.approx(2 / 9)  # 1 - 8/9 * 7/8
    # no tie: the plain argmax rule
    pred[0, 4] = 0.6
    assert per_object(truth[:1], pred[:1])["f_m"][0] == 1.0


@pytest.mark.parametrize("truth,pred,message", [
    (np.ones((2, 8)), np.ones((2, 9)), "human labels"),
    (np.ones((2, 9)), np.ones((3, 9)), "predictions must have shape"),
    (-np.ones((2, 9)), np.ones((2, 9)), "non-negative"),
    (np.zeros((1, 9)), np.ones((1, 9)), "no human grasp record"),
    (np.ones((1, 9)), np.full((1, 9), np.nan), "NaN"),
    (np.ones((1, 9)), np.zeros((1, 9)), "positive sum"),
])
def test_bad_input(truth, pred, message):
    with pytest.raises(ValueError, match=message):
        score(truth, pred)


@settings(max_examples=60, deadline=None)
@given(arrays(np.int64, (5, 9), elements=st.integers(0, 6)), arrays(np.float64, (5, 9), elements=st.floats(0, 1)))
def test_match_never_exceeds_feasibility(counts, pred):
    counts[:, 0] += 1  # every object has a record
    pred = pred + 1e-9
    v = per_object(counts, pred)
    assert np.all(v["f_m"] <= v["f_l"])
    assert np.all(v["f_m"] <= v["top2"])


def test_bootstrap_intervals():
    rng = np.random.default_rng(0)
    x = (rng.random(200) < 0.7).astype(float)
    iv = bootstrap(x, seed=1)
    assert iv.lo < iv.value < iv.hi
    assert iv.hi - iv.lo == pytest.approx(2 * 1.96 * np.sqrt(0.7 * 0.3 / 200), abs=0.03)
    assert bootstrap(x, seed=1) == iv  # seeded
    const = bootstrap(np.ones(10))
    assert (const.lo, const.value, const.hi) == (1.0, 1.0, 1.0)
    with pytest.raises(ValueError):
        bootstrap(np.array([]))
    with pytest.raises(ValueError, match="one value per object"):  # not silently cut to the first's length
        bootstrap({"a": np.zeros(10), "b": np.r_[np.zeros(10), np.ones(10)]})


def test_paired_bootstrap_detects_a_real_difference():
    rng = np.random.default_rng(0)
    a = (rng.random(300) < 0.8).astype(float)
    b = a * (rng.random(300) < 0.7)  # b fails wherever a fails, and more
    d = paired_bootstrap(a, b)
    assert d.lo > 0
    assert paired_bootstrap(a, a).value == 0
    with pytest.raises(ValueError, match="same objects"):
        paired_bootstrap(a, b[:10])


def test_ratio_bootstrap_pools_objects_with_unequal_trials():
    rng = np.random.default_rng(0)
    trials = rng.integers(1, 6, 150).astype(float)
    successes = rng.binomial(trials.astype(int), 0.4).astype(float)
    iv = ratio_bootstrap(successes, trials, seed=1)
    assert iv.value == successes.sum() / trials.sum()  # the pooled rate, not the mean of per-object rates
    assert iv.lo < iv.value < iv.hi and iv.hi - iv.lo < 0.2
    assert ratio_bootstrap(successes, trials, seed=1) == iv
    same = ratio_bootstrap(trials, trials)
    assert (same.lo, same.value, same.hi) == (1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="one numerator and one denominator"):
        ratio_bootstrap(successes, trials[:5])
    with pytest.raises(ValueError, match="denominator > 0"):
        ratio_bootstrap(successes, np.zeros_like(trials))
    with pytest.raises(ValueError, match="object 0 has 0"):  # a resample of it alone would have no rate
        ratio_bootstrap([1, 0], [0, 1])

def test_score_with_intervals_has_every_metric():
    truth = np.array([CALCULATOR, TENNIS] * 10)
    pred = np.stack([one_hot("rp.b"), one_hot("rp.b")] * 10)
    iv = score_with_intervals(truth, pred, n_boot=200)
    assert set(iv) == {"f_l", "f_m", "top2", "cross_entropy"}
    assert iv["f_l"].value == 1.0 and iv["f_m"].value == 0.5
