import numpy as np
import pytest

from graspkit.baselines import MajorityClass, NearestNeighbour
from graspkit.evaluate import (
    compare,
    cross_val_proba,
    external_table3,
    grouped_folds,
    head_nouns,
    nested_cross_val_proba,
    records,
    resample_ceiling,
    select,
    similar_to,
    split_half_ceiling,
)
from graspkit.strategy import TABLE3_SOURCE, GraspStrategyNet, TrainingSet, synthetic_set


@pytest.fixture(scope="module")
def data():
    return synthetic_set(90, seed=4, records=(3, 20))


class Spy:
    """Records the training rows it sees (identified by their encoded bytes)."""

    seen: list[set[bytes]] = []

    def fit(self, X, Y):
        Spy.seen.append({row.tobytes() for row in X})
        self.prior = np.asarray(Y, float).sum(axis=0)
        return self

    def predict_proba(self, X):
        return np.tile(self.prior / self.prior.sum(), (len(X), 1))


class Worst:
    """Predicts each object's least used class: a deliberately bad candidate."""

    def fit(self, X, Y):
        self.prior = np.asarray(Y, float).sum(axis=0)
        return self

    def predict_proba(self, X):
        p = np.full((len(X), 9), 0.01)
        p[:, np.argmin(self.prior)] = 0.92
        return p


def test_grouped_folds_partition_the_groups():
    groups = np.array(["a", "a", "b", "c", "c", "c", "d", "e"])
    folds = grouped_folds(groups, k=3, seed=1)
    tests = np.concatenate([te for _, te in folds])
    assert sorted(tests.tolist()) == list(range(len(groups)))
    for tr, te in folds:
        assert not set(groups[tr]) & set(groups[te])
    assert [t.tolist() for _, t in grouped_folds(groups, 3, seed=1)] == [t.tolist() for _, t in folds]
    assert [t.tolist() for _, t in grouped_folds(groups, 3, seed=2)] != [t.tolist() for _, t in folds]
    with pytest.raises(ValueError):
        grouped_folds(groups, k=6)


def test_cross_val_never_trains_on_the_test_object(data):
    Spy.seen = []
    cross_val_proba(Spy, data, k=5)
    for (_, te), seen in zip(grouped_folds(data.groups, 5, 0), Spy.seen):
        assert not {data.encoded[i].tobytes() for i in te} & seen


def test_cross_val_on_the_labels_never_tests_on_a_training_input():
    """The labelled set holds identical-feature twins (the Yale glass container and glass jar):
    they fall in one fold, so no test row's features were trained on."""
    from graspkit.strategy.dataset import training_set

    labelled = training_set()
    Spy.seen = []
    for seed in (0, 1, 2):
        cross_val_proba(Spy, labelled, k=5, seed=seed)
    for i, (_, te) in enumerate(f for seed in (0, 1, 2) for f in grouped_folds(labelled.groups, 5, seed)):
        assert not {labelled.encoded[j].tobytes() for j in te} & Spy.seen[i]


def test_nested_selection_never_sees_the_outer_test_fold(data):
    Spy.seen = []
    proba, chosen = nested_cross_val_proba({"spy": Spy, "worst": Worst}, data, k=3, k_inner=3)
    assert not np.isnan(proba).any()
    assert chosen == ["spy"] * 3  # the bad candidate is never picked
    folds = grouped_folds(data.groups, 3, 0)
    per_outer = len(Spy.seen) // 3  # 3 inner fits + 1 refit of the winner per outer fold
    for j, (_, te) in enumerate(folds):
        test_rows = {data.encoded[i].tobytes() for i in te}
        for seen in Spy.seen[j * per_outer:(j + 1) * per_outer]:
            assert not test_rows & seen


def test_select_prefers_the_learning_model():
    data = synthetic_set(200, seed=6, records=(10, 25))
    sel = select({"majority": MajorityClass, "net": lambda: GraspStrategyNet(hidden=(16,), n_members=4)}, data, k=3)
    assert sel.best == "net"
    assert list(sel.table["candidate"]) == ["net", "majority"]


def test_compare_tables_and_paired_differences():
    data = synthetic_set(200, seed=6, records=(9, 25))
    cmp = compare({"majority": MajorityClass, "nn": NearestNeighbour,
                   "net": lambda: GraspStrategyNet(hidden=(16,), n_members=4)}, data, k=4, seeds=(0, 1))
    table = cmp.table("primary", n_boot=300)
    assert list(table.index) == ["majority", "nn", "net"]
    assert (table["f_m_lo"] <= table["f_m"]).all() and (table["f_m"] <= table["f_m_hi"]).all()
    assert cmp.proba["net"].shape == (2, len(data), 9)
    assert cmp.difference("net", "majority", "f_m", n_boot=300).lo > 0
    assert cmp.table("all", n_boot=100)["n"].iloc[0] == len(data)
    with pytest.raises(ValueError):
        cmp.mask("some")


def with_table3(data: TrainingSet, names: dict[int, str]) -> TrainingSet:
    sources = tuple(TABLE3_SOURCE if i < 5 else s for i, s in enumerate(data.sources))
    feats = data.features.copy()
    for i, name in names.items():
        feats.loc[i, "name"] = name
    feats["aliases"] = ""
    feats["source_ref"] = feats["name"]
    return TrainingSet(data.ids, tuple(feats["name"]), sources, data.encoded, data.counts, feats)


def test_external_test_trains_without_the_targets(data):
    d = with_table3(data, {0: "tennis ball", 1: "wood piece", 10: "small ball", 11: "piece of tape"})
    Spy.seen = []
    ext = external_table3(Spy, d)
    assert len(ext.names) == 5 and ext.proba.shape == (5, 9)
    assert not {d.encoded[i].tobytes() for i in range(5)} & Spy.seen[0]
    strict = external_table3(Spy, d, exclude_similar=True)
    assert strict.excluded == (d.ids[10],)  # a "ball" is a ball; a "piece" of tape is no wood piece
    assert set(ext.summary()) == {"f_l", "f_m", "top2", "cross_entropy"}


def test_an_object_with_a_targets_very_features_is_left_out_of_training(data):
    """A twin of a Table III object (identical encoded features, as the CV's groups keep
    together) would be the target itself to the model."""
    d = with_table3(data, {})
    encoded = d.encoded.copy()
    encoded[20] = encoded[0]  # object 20 becomes target 0's twin
    d = TrainingSet(d.ids, d.names, d.sources, encoded, d.counts, d.features)
    Spy.seen = []
    ext = external_table3(Spy, d)
    assert ext.excluded == (d.ids[20],) and encoded[0].tobytes() not in Spy.seen[0]


def test_head_nouns():
    assert head_nouns("small plastic squeeze bottle") == {"bottle"}
    assert head_nouns("block of wood") == {"block"}
    assert head_nouns("wood piece") == set()
    mask = similar_to(with_table3(synthetic_set(8, seed=1), {0: "water bottle", 6: "spray bottle"}),
                      np.array([True] * 5 + [False] * 3))
    assert mask.tolist() == [False] * 6 + [True, False]


def test_records_reconstruct_the_counts():
    assert records(np.array([0, 0, 2, 1, 0, 0, 0, 0, 0])).tolist() == [2, 2, 3]


def test_split_half_ceiling():
    unanimous = np.zeros((3, 9), int)
    unanimous[:, 4] = 20
    c = split_half_ceiling(unanimous, n_rep=20)
    assert (c.f_m.value, c.f_l.value, c.n_objects) == (1.0, 1.0, 3)
    split = np.zeros((40, 9), int)
    split[:, 0] = split[:, 1] = split[:, 2] = 4  # three equally used classes, 12 records
    c2 = split_half_ceiling(split, n_rep=50, seed=1)
    # halves of a fixed multiset are anti-correlated: the class over-represented in one half is
    # under-represented in the other, so agreement falls below the 1/3 of independent draws
    assert 0.15 < c2.f_m.value < 1 / 3 and c2.f_m.lo <= c2.f_m.value <= c2.f_m.hi
    assert split_half_ceiling(split, n_rep=50, seed=1) == c2
    with pytest.raises(ValueError, match="no object"):
        split_half_ceiling(split, min_records=100)


def test_resample_ceiling_brackets_the_split_half_one():
    rng = np.random.default_rng(0)
    counts = np.stack([rng.multinomial(int(n), rng.dirichlet(np.ones(9) * 0.5)) for n in rng.integers(9, 60, 50)])
    optimistic, pessimistic = resample_ceiling(counts, seed=2), split_half_ceiling(counts, seed=2)
    assert optimistic.f_m.value > pessimistic.f_m.value
    assert optimistic.n_objects == pessimistic.n_objects == 50
    unanimous = np.zeros((2, 9), int)
    unanimous[:, 3] = 12
    assert resample_ceiling(unanimous).f_m.value == 1.0
