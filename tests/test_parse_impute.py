"""graspkit.parse.impute: knowledge-base priors and DataImputation."""

import math

import pandas as pd
import pytest

from graspkit.features import ObjectFeatures
from graspkit.parse.impute import default_priors, impute, infer_shape, priors_from_kb


def toy_kb():
    rows = []
    # thin objects: b/a = 0.5, c/b = 0.1, densities with median 0.5 g/cm³ and distinct quartiles (so
    # "light" and "heavy" differ); long: b/a = 0.1, c/b = 1, density 2
    for i, rho in enumerate((0.25, 0.4, 0.5, 0.5, 0.6, 0.75)):
        a = 10.0 + i
        rows.append(dict(id=f"t{i}", a_cm=a, b_cm=a / 2, c_cm=a / 20, mass_g=rho * a * a / 2 * a / 20,
                         shape="thin", material="plastic", texture="smooth", rigidity="rigid",
                         fragility="sturdy", annotated=""))
        rows.append(dict(id=f"l{i}", a_cm=a, b_cm=a / 10, c_cm=a / 10, mass_g=2.0 * a * (a / 10) ** 2,
                         shape="long", material="metal", texture="smooth", rigidity="rigid",
                         fragility="sturdy", annotated=""))
    # an object whose size was annotated must not shape the priors
    rows.append(dict(id="x", a_cm=100.0, b_cm=100.0, c_cm=100.0, mass_g=1.0, shape="thin", material="plastic",
                     texture="rough", rigidity="floppy", fragility="fragile", annotated="a_cm;b_cm;c_cm"))
    return pd.DataFrame(rows)


def test_priors_come_from_the_kb():
    p = priors_from_kb(toy_kb())
    assert p.ratio_ba["thin"] == pytest.approx(0.5) and p.ratio_cb["thin"] == pytest.approx(0.1)
    assert p.ratio_ba["long"] == pytest.approx(0.1) and p.ratio_cb["long"] == pytest.approx(1.0)
    assert p.density["material:plastic"][1] == pytest.approx(0.5)
    assert p.density["material:metal"][1] == pytest.approx(2.0)
    assert p.modes[("rigidity", "plastic")] == "rigid"


def test_impute_dimensions_and_mass():
    p = priors_from_kb(toy_kb())
    f, names = impute(ObjectFeatures(a_cm=20.0, shape="long", material="metal"), p)
    assert (f.b_cm, f.c_cm) == (pytest.approx(2.0), pytest.approx(2.0))
    assert f.mass_g == pytest.approx(2.0 * 20 * 2 * 2, rel=0.01)
    assert names == ("b_cm", "c_cm", "mass_g", "rigidity", "texture", "fragility")


def test_impute_shape_from_three_stated_dims():
    p = priors_from_kb(toy_kb())
    assert infer_shape(30, 3, 3, p) == "long"
    f, names = impute(ObjectFeatures(a_cm=20.0, b_cm=10.0, c_cm=1.0), p)
    assert f.shape == "thin" and "shape" in names


def test_impute_size_from_mass_and_light_heavy():
    p = priors_from_kb(toy_kb())
    f, names = impute(ObjectFeatures(mass_g=100.0, material="plastic", shape="thin"), p)
    assert f.a_cm * f.b_cm * f.c_cm * 0.5 == pytest.approx(100.0, rel=0.02)
    assert {"a_cm", "b_cm", "c_cm"} <= set(names)
    stated = ObjectFeatures(a_cm=10.0, b_cm=5.0, c_cm=1.0)  # shape inferred: thin
    light, default, heavy = (impute(stated, p, mass_hint=hint)[0] for hint in ("light", None, "heavy"))
    assert p.density["shape:thin"] == pytest.approx((0.425, 0.5, 0.575))
    assert light.shape == "thin" and light.mass_g < default.mass_g < heavy.mass_g
    assert default.mass_g == pytest.approx(50 * 0.5, rel=0.01)


def test_a_stated_mass_sizes_the_missing_dimensions_too():
    """A long metal object of 20 cm and 8 g (density prior 2 g/cm³: 4 cm³) cannot be 2 x 2 cm
    across as the ratios alone say (80 cm³): b and c shrink together to a b c = m / rho."""
    p = priors_from_kb(toy_kb())
    f, names = impute(ObjectFeatures(a_cm=20.0, mass_g=8.0, shape="long", material="metal"), p)
    assert f.a_cm * f.b_cm * f.c_cm * 2.0 == pytest.approx(8.0, rel=0.02)
    assert f.b_cm == pytest.approx(f.c_cm) and names[:2] == ("b_cm", "c_cm")
    two = impute(ObjectFeatures(a_cm=20.0, b_cm=2.0, mass_g=8.0, shape="long", material="metal"), p)[0]
    assert two.c_cm == pytest.approx(0.1)  # the one missing dimension takes the whole volume
    # a stated mass too heavy for the stated length: b grows, but never past a
    heavy = impute(ObjectFeatures(a_cm=5.0, mass_g=5000.0, shape="long", material="metal"), p)[0]
    assert heavy.a_cm >= heavy.b_cm >= heavy.c_cm and heavy.b_cm == pytest.approx(5.0)


def test_nothing_stated_nothing_imputed():
    f, names = impute(ObjectFeatures(), priors_from_kb(toy_kb()))
    assert f == ObjectFeatures() and names == ()


def test_order_kept_after_rounding():
    p = priors_from_kb(toy_kb())
    for a in (6.4749, 6.4751, 9.996, 0.0123):
        f, _ = impute(ObjectFeatures(a_cm=a), p)
        assert f.a_cm >= f.b_cm >= f.c_cm > 0


def test_default_priors_use_the_shipped_kb():
    p = default_priors()
    assert p.n_objects > 100
    assert set(p.ratio_ba) >= {"*", "thin", "prism", "long", "compact"}
    assert all(0 < v <= 1 for v in p.ratio_ba.values()) and all(0 < v <= 1 for v in p.ratio_cb.values())
    assert all(math.isfinite(q) and q > 0 for qs in p.density.values() for q in qs)
