import json

import numpy as np
import pandas as pd
import pytest
import torch

from graspkit.baselines import MajorityClass
from graspkit.exceptions import FeatureError, ModelError
from graspkit.features import N_ENCODED, ObjectFeatures, encode
from graspkit.scores import score
from graspkit.strategy import (
    INPUT_COLUMNS,
    FeatureTransform,
    GraspStrategyNet,
    NetConfig,
    data_hash,
    synthetic_set,
    training_set,
)
from graspkit.strategy.__main__ import main as strategy_main
from graspkit.strategy.default import default_model, model_path, train_default
from graspkit.taxonomy import CLASSES

FAST = {"hidden": (8,), "epochs": 80, "n_members": 2}
CALCULATOR = ObjectFeatures(15.4, 7.9, 1.5, 116, "thin", "plastic", "rigid", "medium", "medium")


@pytest.fixture(scope="module")
def data():
    return synthetic_set(160, seed=3, records=(5, 25))


@pytest.fixture(scope="module")
def fitted(data):
    return GraspStrategyNet(**FAST).fit(data.encoded, data.counts)


def test_probabilities(fitted, data):
    p = fitted.predict_proba(data.encoded)
    assert p.shape == (len(data), 9)
    np.testing.assert_allclose(p.sum(axis=1), 1.0)
    assert (p > 0).all()
    assert fitted.predict(data.encoded[:5]).tolist() == [CLASSES[i] for i in p[:5].argmax(axis=1)]


def test_learns_something_held_out():
    data = synthetic_set(300, seed=5, records=(10, 30))
    tr, te = data.subset(np.arange(220)), data.subset(np.arange(220, 300))
    net = GraspStrategyNet(hidden=(16,), epochs=200, n_members=4).fit(tr.encoded, tr.counts)
    ours = score(te.counts, net.predict_proba(te.encoded))
    majority = score(te.counts, MajorityClass().fit(tr.encoded, tr.counts).predict_proba(te.encoded))
    assert ours.f_m > majority.f_m + 0.2
    assert ours.cross_entropy < majority.cross_entropy


def test_same_seed_same_probabilities(data):
    a = GraspStrategyNet(**FAST, seed=7).fit(data.encoded, data.counts).predict_proba(data.encoded)
    b = GraspStrategyNet(**FAST, seed=7).fit(data.encoded, data.counts).predict_proba(data.encoded)
    c = GraspStrategyNet(**FAST, seed=8).fit(data.encoded, data.counts).predict_proba(data.encoded)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_training_restores_torch_settings(data):
    threads, det = torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()
    GraspStrategyNet(**FAST).fit(data.encoded, data.counts)
    assert (torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()) == (threads, det)


def test_input_forms_agree(fitted):
    as_array = fitted.predict_proba(encode(CALCULATOR))
    frame = pd.DataFrame([CALCULATOR.to_dict()])
    for x in (CALCULATOR, CALCULATOR.to_dict(), [CALCULATOR], frame, encode(CALCULATOR)[None]):
        np.testing.assert_array_equal(fitted.predict_proba(x), as_array)


def test_partial_features_still_predict(fitted):
    p = fitted.predict_proba(ObjectFeatures(a_cm=20.0, material="metal"))
    assert np.isfinite(p).all() and p.sum() == pytest.approx(1.0)


def test_bad_inputs(fitted, data):
    with pytest.raises(FeatureError, match="columns"):
        fitted.predict_proba(np.ones((2, N_ENCODED - 1)))
    frame = pd.DataFrame([CALCULATOR.to_dict(), {**CALCULATOR.to_dict(), "shape": "blob"}])
    with pytest.raises(FeatureError, match=r"row 1, column 'shape'"):
        fitted.predict_proba(frame)
    with pytest.raises(FeatureError, match="lacks column"):
        fitted.predict_proba(frame.drop(columns=["mass_g"]))
    good = encode(CALCULATOR)
    for col, value, rule in ((3, -5.0, "positive"), (0, np.inf, "positive"), (N_ENCODED - 1, 2.0, "one-hot")):
        bad = np.vstack([good, good])
        bad[1, col] = value  # without the check a negative mass became NaN and was imputed as missing
        with pytest.raises(FeatureError, match=rf"row 1, column .*{rule}"):
            fitted.predict_proba(bad)
    missing = good.copy()
    missing[3] = np.nan  # NaN is a missing feature, still accepted
    assert np.isfinite(fitted.predict_proba(missing)).all()
    with pytest.raises(ValueError, match="shape"):
        GraspStrategyNet(**FAST).fit(data.encoded, data.counts[:-1])
    with pytest.raises(ValueError, match="all zero"):
        GraspStrategyNet(**FAST).fit(data.encoded[:2], np.zeros((2, 9)))
    with pytest.raises(ValueError, match="needs record counts"):
        GraspStrategyNet(**FAST, smoothing=2.0).fit(data.encoded, data.distributions)
    with pytest.raises(ValueError, match="weighting"):
        GraspStrategyNet(weighting="loudest")
    with pytest.raises(ModelError, match="not fitted"):
        GraspStrategyNet().predict_proba(encode(CALCULATOR))


def test_smoothing_and_weighting_change_the_fit(data):
    base = GraspStrategyNet(**FAST).fit(data.encoded, data.counts).predict_proba(data.encoded)
    for kw in ({"smoothing": 5.0}, {"weighting": "reliability"}, {"weighting": "records"}):
        other = GraspStrategyNet(**FAST, **kw).fit(data.encoded, data.counts).predict_proba(data.encoded)
        assert not np.allclose(base, other)


def test_transform_is_logs_ratios_and_density():
    enc = np.stack([encode(CALCULATOR), encode(ObjectFeatures(10, 5, 2, 50, "prism", "wood", "rigid",
                                                              "rough", "sturdy"))])
    t = FeatureTransform.fit(enc)
    z = t.transform(enc) * t.std + t.mean
    assert len(INPUT_COLUMNS) == z.shape[1]
    a, b, c, m = 15.4, 7.9, 1.5, 116
    np.testing.assert_allclose(z[0, :7], np.log([a, b, c, m, b / a, c / b, m / (a * b * c)]))
    np.testing.assert_array_equal(z[:, 7:], enc[:, 4:])
    np.testing.assert_allclose(t.transform(enc).mean(axis=0), 0.0, atol=1e-12)
    # a missing value is imputed with the training median (numeric) or frequencies (categorical)
    missing = t.transform(ObjectFeatures(a_cm=12.0)) * t.std + t.mean
    assert missing[0, 1] == pytest.approx(np.median(np.log([7.9, 5])))
    assert missing[0, 7:12].sum() == pytest.approx(1.0)


def test_imputed_dimensions_keep_the_order_a_b_c():
    """A stated b above the median a must not make b / a > 1 (no training object has it)."""
    enc = np.stack([encode(CALCULATOR), encode(ObjectFeatures(10, 5, 2, 50, "prism", "wood", "rigid",
                                                              "rough", "sturdy"))])
    t = FeatureTransform.fit(enc)  # medians: a 12.4, b 6.3, c 1.7 cm (geometric means of two)

    def dims(**stated):
        z = t.transform(ObjectFeatures(**stated)) * t.std + t.mean
        return np.exp(z[0, :3])

    np.testing.assert_allclose(dims(b_cm=30.0), [30.0, 30.0, np.sqrt(1.5 * 2)])
    np.testing.assert_allclose(dims(b_cm=0.5), [np.sqrt(15.4 * 10), 0.5, 0.5])
    np.testing.assert_allclose(dims(a_cm=1.0), [1.0, 1.0, 1.0])
    np.testing.assert_allclose(dims(a_cm=20.0, c_cm=8.0), [20.0, 8.0, 8.0])
    np.testing.assert_allclose(dims(), np.sqrt([15.4 * 10, 7.9 * 5, 1.5 * 2]))  # nothing stated: the medians


def test_save_load_and_hash_check(tmp_path, fitted, data):
    path = fitted.save(tmp_path / "m.pt", {"note": "test"})
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["data_hash"] == data.hash == data_hash(data.encoded, data.counts)
    assert meta["note"] == "test"
    with pytest.raises(ValueError, match="data_hash"):  # the readable file may not contradict the model
        fitted.save(tmp_path / "other.pt", {"data_hash": "made up"})
    before = path.read_bytes()
    with pytest.raises(ValueError, match="data_hash"):
        fitted.save(path, {"data_hash": "made up"})
    assert not (tmp_path / "other.pt").exists() and path.read_bytes() == before  # refused before writing
    loaded = GraspStrategyNet.load(path, expected_hash=data.hash)
    np.testing.assert_array_equal(loaded.predict_proba(data.encoded), fitted.predict_proba(data.encoded))
    assert loaded.config == fitted.config
    changed = data.counts.copy()
    changed[0, 0] += 1
    with pytest.raises(ModelError, match="stale"):
        GraspStrategyNet.load(path, expected_hash=data_hash(data.encoded, changed))
    with pytest.raises(ModelError, match="no trained model"):
        GraspStrategyNet.load(tmp_path / "missing.pt")
    (tmp_path / "junk.pt").write_bytes(b"not a model")
    with pytest.raises(ModelError, match="not a readable"):
        GraspStrategyNet.load(tmp_path / "junk.pt")


def test_config_validation():
    assert NetConfig(hidden=[4, 4]).hidden == (4, 4)
    for bad in ({"epochs": 0}, {"hidden": (0,)}, {"lr": 0}, {"smoothing": -1}, {"activation": "sine"}):
        with pytest.raises(ValueError):
            NetConfig(**bad)


def test_train_default_quick(tmp_path, data):
    model = train_default(tmp_path / "q.pt", data, quick=True, log=lambda *_: None)
    meta = json.loads((tmp_path / "q.json").read_text())
    # the selected configuration is the best by the criterion, cross-entropy breaking ties
    best = max(meta["selection_table"], key=lambda row: (row["criterion"], -row["cross_entropy"]))
    assert meta["selected"] == best["candidate"] and len(meta["selection_table"]) >= 2
    assert GraspStrategyNet.load(tmp_path / "q.pt", expected_hash=data.hash).data_hash_ == model.data_hash_


def test_train_command_quick(tmp_path):
    assert strategy_main(["train", "--quick", "--out", str(tmp_path / "c.pt")]) == 0
    assert GraspStrategyNet.load(tmp_path / "c.pt", expected_hash=training_set().hash).n_train_ == len(training_set())


def test_shipped_model_is_current():
    assert model_path().exists(), "data/models/grasp_strategy.pt missing: python -m graspkit.strategy train"
    model = default_model()
    assert default_model() is model  # loaded once
    p = model.predict_proba(CALCULATOR)
    assert p.shape == (1, 9) and p.sum() == pytest.approx(1.0)
    meta = json.loads(model_path().with_suffix(".json").read_text())
    assert meta["data_hash"] == training_set().hash
