"""Symbolic identities of the focal six-bar derivation (eqs. 19a-20)."""

import sympy as sp

from kinsym.focal import derivation as der


def test_19a_is_the_coefficient_matching():
    derived = set(sp.expand(e) for e in der.conditions_19a().values())
    printed = [sp.expand(e) for e in der.printed_19a()]
    # each printed ratio is one derived coefficient up to a nonzero factor in d
    for pe in printed:
        assert any(sp.cancel(pe / de).free_symbols <= {der.d} for de in derived)
    assert len(derived) == 4


def test_19b_and_20_follow_from_constant_SF():
    sol = der.sf_conditions()
    assert sol["residual"] == 0
    s_ = sol["s"]
    assert sp.simplify(s_ / (der.d - s_) - der.m * der.p / (der.n * der.q)) == 0
    assert sp.simplify(sol["r2"] - der.printed_20()) == 0


def test_focal_point_closes_triangle():
    F = der.focal_point()
    # on the focal curve g = 0, |F - P| = p: check at a numeric point of the curve
    P = der.m * der.u
    num = sp.numer(sp.together(der._abs2(P - F) - der.p**2))
    g = der.focal_closure()
    assert sp.simplify(sp.cancel(num / sp.expand(g * der.u * der.v))).free_symbols <= {
        der.p, der.q, der.u, der.v}


def test_quadratic_in_lambda():
    poly = der.lambda_quadratic()
    a, b, c, d, mu, lam = der.a, der.b, der.c, der.d, der.mu, der.lambda_
    E = a**2 + b**2 - c**2 + d**2
    expected = (d**2 * lam**2 - (E + mu * b**2 + a**2 / mu) * lam
                + a**2 + b**2 + mu * b**2 + a**2 / mu)
    assert sp.simplify(poly.as_expr() - expected) == 0


def test_lengths_satisfy_19a_19b():
    L = der.link_lengths()
    vals = {der.a: sp.Rational(24502, 10000), der.b: sp.Rational(24502, 10000),
            der.c: sp.Rational(28543, 10000), der.d: 1, der.s: sp.Rational(1, 2)}
    mu = vals[der.s] / (1 - vals[der.s])
    for root in der.lambda_roots():
        lam = sp.N(root.subs(der.mu, mu).subs(vals), 40)
        sub = {k: sp.N(v.subs(der.lambda_, lam).subs(vals), 40) for k, v in L.items()}
        m, n, p, q = sub["m"], sub["n"], sub["p"], sub["q"]
        for e in der.printed_19a():
            val = e.subs({der.m: m, der.n: n, der.p: p, der.q: q,
                          der.lambda_: lam}).subs(vals)
            assert abs(sp.N(val, 30)) < 1e-25
        assert abs(m * p / (n * q) - mu) < 1e-25


def test_equilateral_condition():
    e = der.equilateral_condition()
    assert e["varphi1"] == sp.pi / 6
    assert sp.simplify(e["mu_g_value"] - 2 / sp.sqrt(3)) == 0
