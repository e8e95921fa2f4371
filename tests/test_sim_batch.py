"""Parallel trials: joblib workers give exactly the serial results, in spec order; failures
stay outcomes; the KB sweep keeps only objects that fit the hand."""

import pandas as pd
import pytest

from graspkit.sim import TrialSpec, eligibility, eligible_objects, run_trials, sweep_kb


def specs():
    out = [TrialSpec(object_id=f"b{i}", dims_cm=(6.0, 3.0 + 0.5 * i, 2.5), mass_g=60.0 + 20 * i, grasp_class="rp.b",
                     material="plastic", hand="parallel", seed=i) for i in range(3)]
    out.append(TrialSpec(object_id="bad", dims_cm=(0.0, 1.0, 1.0), mass_g=10.0, grasp_class="rp.b", hand="parallel"))
    return out


@pytest.fixture(scope="module")
def serial():
    return run_trials(specs())


def test_parallel_equals_serial(serial):
    parallel = run_trials(specs(), n_jobs=2, backend="loky")
    assert [o.spec.object_id for o in parallel] == ["b0", "b1", "b2", "bad"]
    assert all(p.same_as(s) for p, s in zip(parallel, serial))
    assert serial[-1].outcome == "invalid_object"


def test_eligibility_reasons():
    ok = {"rigidity": "rigid", "a_cm": 10, "b_cm": 5, "c_cm": 2, "mass_g": 100}
    assert eligibility(ok) == ""
    assert "rigid" in eligibility({**ok, "rigidity": "floppy"})
    assert "wider" in eligibility({**ok, "b_cm": 20})
    assert "thinner" in eligibility({**ok, "c_cm": 0.05})
    assert "longer" in eligibility({**ok, "a_cm": 120})
    assert "heavier" in eligibility({**ok, "mass_g": 5000})
    # NaN compares False with every limit: an unknown size or mass must not pass as eligible
    assert eligibility({**ok, "b_cm": float("nan"), "mass_g": None}) == "b_cm, mass_g not known"


def test_every_reason_an_object_is_not_eligible_is_listed():
    from graspkit.sim.batch import ineligibility_reasons

    ok = {"rigidity": "rigid", "a_cm": 10, "b_cm": 5, "c_cm": 2, "mass_g": 100}
    assert ineligibility_reasons(ok) == []
    bar = ineligibility_reasons({**ok, "rigidity": "squeezable", "a_cm": 61, "mass_g": 1361})
    assert len(bar) == 3 and "rigid" in bar[0] and "longer" in bar[1] and "heavier" in bar[2]
    assert eligibility({**ok, "rigidity": "squeezable", "a_cm": 61}) == bar[0]  # the first, as before


def test_sweep_over_a_small_kb():
    kb = pd.DataFrame([
        {"id": "cube", "name": "cube", "a_cm": 4, "b_cm": 4, "c_cm": 4, "mass_g": 60, "shape": "compact",
         "material": "wood", "texture": "medium", "rigidity": "rigid"},
        {"id": "towel", "name": "towel", "a_cm": 40, "b_cm": 30, "c_cm": 1, "mass_g": 200, "shape": "thin",
         "material": "fabric", "texture": "medium", "rigidity": "floppy"},
    ])
    assert list(eligible_objects(kb)["id"]) == ["cube"]
    sweep = sweep_kb(kb, {"cube": "rc.bc"}, seeds=(0, 1), hand="parallel")
    assert len(sweep.table) == 2 and set(sweep.table["object_id"]) == {"cube"}
    assert sweep.success_rate() == 1.0
    assert sweep.success_rate(by="grasp_class").to_dict() == {"rc.bc": 1.0}
    assert "material" in sweep.table.columns and sweep.outcomes[0].trace is None
