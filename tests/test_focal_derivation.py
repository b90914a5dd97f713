"""Sec. 3 derivation: validated on the fresh and cached paths, and compared
with the printed eqs. (19a), (20) (references only)."""

import dataclasses

import _derivation_paths as paths
import pytest
import sympy as sp

from kinsym.derived import is_zero
from kinsym.focal import derivation as der
from kinsym.focal import derive_focal


@pytest.fixture(scope="module")
def fresh():
    return paths.fresh(der)


def test_cached_path_validates_and_equals_fresh(fresh, tmp_path, monkeypatch):
    paths.check_cached_path(der, "focal", fresh, tmp_path, monkeypatch)


def test_a_broken_identity_is_named(fresh):
    eq = dataclasses.replace(fresh.equivalent, r2=fresh.equivalent.r2 + der.d)
    with pytest.raises(ArithmeticError, match=r"\|SF\| = r"):
        eq.validate()
    bad = dataclasses.replace(fresh, sin_beta=fresh.sin_beta * 2)
    assert bad.failures() == ["FocalDerivation.eq. (6)"]
    g = fresh.general
    stray = dataclasses.replace(g, mu_eq=g.mu_eq * sp.Symbol("z"))
    assert "GeneralForm.mu_eq depends on ['z']" in stray.failures()


def test_19a_is_the_coefficient_matching():
    derived = [sp.expand(e) for e in der.derivation().equivalent.conditions]
    printed = [sp.expand(e) for e in der.printed_19a()]
    # each printed ratio is one derived coefficient up to a nonzero factor in d
    for pe in printed:
        assert any(sp.cancel(pe / de).free_symbols <= {der.d} for de in derived)
    assert len(derived) == 4


def test_19b_and_20_follow_from_constant_SF():
    eq = der.derivation().equivalent
    s_ = eq.s
    assert sp.simplify(s_ / (der.d - s_) - der.m * der.p / (der.n * der.q)) == 0
    assert sp.simplify(eq.r2 - der.printed_20()) == 0
    # |SF| = r at every harmonic with Step 4's s, kappa, r2: derived residuals
    sf = {k: r for k, r in eq.residuals().items() if k.startswith("|SF| = r")}
    assert len(sf) >= 3 and all(is_zero(r) for r in sf.values())
    wrong = dataclasses.replace(eq, r2=eq.r2 * 2).residuals()  # they can fail
    assert not all(is_zero(wrong[k]) for k in sf)


def test_quadratic_in_lambda():
    poly = sp.Poly(der.derivation().equivalent.quadratic, der.lambda_)
    a, b, c, d, mu, lam = der.a, der.b, der.c, der.d, der.mu, der.lambda_
    E = a**2 + b**2 - c**2 + d**2
    expected = (d**2 * lam**2 - (E + mu * b**2 + a**2 / mu) * lam
                + a**2 + b**2 + mu * b**2 + a**2 / mu)
    assert sp.simplify(poly.as_expr() - expected) == 0


def test_lengths_satisfy_printed_19a_19b(fresh):
    e = fresh.equivalent
    vals = {der.a: sp.Rational(24502, 10000), der.b: sp.Rational(24502, 10000),
            der.c: sp.Rational(28543, 10000), der.d: 1, der.s: sp.Rational(1, 2)}
    mu = vals[der.s] / (1 - vals[der.s])
    for root in e.lambda_roots:
        lam = sp.N(root.subs(der.mu, mu).subs(vals), 40)
        sub = {k: sp.N(x.subs(der.lambda_, lam).subs(vals), 40)
               for k, x in e.links().items()}
        for pe in der.printed_19a():
            val = pe.subs(sub).subs(der.lambda_, lam).subs(vals)
            assert abs(sp.N(val, 30)) < 1e-25
        assert abs(sub[der.m] * sub[der.p] / (sub[der.n] * sub[der.q]) - mu) < 1e-25
        r = sp.N(e.r.subs(der.lambda_, lam).subs(vals), 40)
        assert abs(r**2 - der.printed_20().subs(sub).subs(vals)) < 1e-25


def test_equilateral_condition():
    g = der.derivation().general
    assert g.varphi1_eq == sp.pi / 6
    assert sp.simplify(g.mu_g_eq - 2 / sp.sqrt(3)) == 0


def test_eq6_matches_section_2():
    sb = der.derivation().sin_beta
    assert sp.simplify(sb - (der.d - der.a3) / (2 * der.a)) == 0


def test_harmonics_cover_the_printed_ratios():
    assert len(derive_focal.HARMONICS) == len(der.printed_19a())


def test_node_by_node_value_is_sympys_float_value():
    """The spot check's evaluator (mpmath, node by node) against sympy's
    own 45-digit evaluation, on every node type it knows; a node it does
    not know goes through sympy."""
    import random as _random

    import sympy as sp

    from kinsym import derived

    x, y = sp.symbols("x y", real=True)
    at = {x: sp.Rational(7, 5), y: sp.Rational(-3, 11)}
    exprs = [x**3 * y - sp.Rational(2, 3) * x / y + sp.sqrt(x),
             sp.exp(sp.I * x) * sp.conjugate(sp.exp(sp.I * y)) + sp.pi * y,
             sp.atan2(y, x) + sp.atan(x) - sp.asin(y) + sp.acos(y / 2),
             sp.sin(x) ** 2 + sp.cos(x) ** 2 + sp.tan(y) * sp.cot(y),
             sp.re(sp.exp(sp.I * x)) + sp.im(x + sp.I * y) + sp.Abs(y) + sp.log(x),
             (x + y) ** sp.Rational(3, 2), sp.Float("0.25", 45) * x]
    for e in exprs:
        want = complex(sp.N(e.xreplace(at), 45))
        assert abs(complex(derived._at(e, at)) - want) <= 1e-40 * max(1, abs(want))
    floor = sp.floor(x) - 1  # not a node of the evaluator: sympy evaluates it
    assert derived._at(floor, at) == 0
    rng = _random.Random(0)
    assert derived._near_zero(sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1, rng, 2)
    assert not derived._near_zero(sp.sin(x) - sp.cos(x), rng, 2)
    assert not derived._near_zero(1 / (x - x), rng, 2)  # zoo, never "zero"
    assert not derived._near_zero(sp.log(x * 0), rng, 2)


def test_loaded_focal_and_spherical_spot_checks_catch_each_changed_identity():
    """The spot forms (no coefficient extraction, eq. 1 for eq. 2) refuse a
    loaded step whose field is off, naming the identity it breaks."""
    import dataclasses
    import random as _random

    import sympy as sp

    from kinsym.focal import derive_focal
    from kinsym.focal.derivation import derivation
    from kinsym.spherical.derivation import derivation as spherical

    eq = derivation().equivalent
    for field, bad in (("conditions", (eq.conditions[0] + derive_focal.u,
                                       *eq.conditions[1:])),
                       ("kappa", eq.kappa * 2), ("quadratic", eq.quadratic + 1),
                       ("lambda_roots", (eq.lambda_roots[0] * 2,
                                         eq.lambda_roots[1]))):
        lie = dataclasses.replace(eq, **{field: bad})
        assert lie.failures(_random.Random(1), nested=False), field
    veh = spherical().vehicle
    lie = dataclasses.replace(veh, cot_phi2=veh.cot_phi2 + sp.Rational(1, 9))
    bad = lie.failures(_random.Random(1), nested=False)
    assert "VehicleRotation.steering condition (eq. 1)" in bad
    assert not veh.failures(_random.Random(1), nested=False)
