"""Symbolic identities of every derivation step of Sec. 2, eqs. (2)-(18)."""

from __future__ import annotations

import random

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

from kinsym.fourbar import (
    derive_freudenstein,
    derive_linkage,
    derive_normality,
    derive_octic,
    derive_steering,
)
from kinsym.symbols import (
    DATA_NAMES,
    a,
    a1,
    a2,
    a3,
    a4,
    b,
    beta,
    moment_symbols,
    phi1,
    phi2,
    rho,
    sigma1,
    sigma2,
    theta_e,
    theta_i,
    x,
    y,
)

RNG = random.Random(20240607)


def _rand_q(lo: int = -9, hi: int = 9) -> sp.Rational:
    return sp.Rational(RNG.randint(lo, hi), RNG.randint(1, 7))


# -- eqs. (1)-(3): steering condition -------------------------------------


def test_eq2_from_triangles():
    expected = sp.cot(theta_e) - sp.cot(theta_i) - b / a
    assert sp.simplify(derive_steering.steering_condition_cot() - expected) == 0


def test_eq3a_is_printed_form():
    printed = sp.sin(phi2 - phi1) - rho * sp.sin(phi1) * sp.sin(phi2)
    assert sp.simplify(derive_steering.steering_condition() - printed) == 0


def test_eq3a_equivalent_to_cot_form():
    """(3a) = (cot(phi1) - cot(phi2) - rho) sin(phi1) sin(phi2): equivalent to
    cot(phi1) - cot(phi2) = rho wherever both sines are nonzero."""
    cot_form = (sp.cot(phi1) - sp.cot(phi2) - rho) * sp.sin(phi1) * sp.sin(phi2)
    diff = sp.expand_trig(sp.expand(cot_form) - derive_steering.steering_condition())
    assert sp.simplify(diff) == 0


def test_phi2_of_phi1_solves_eq3a():
    expr = derive_steering.phi2_of_phi1()
    cond = derive_steering.steering_condition()
    f = sp.lambdify((phi1, rho), cond.subs(phi2, expr), modules="mpmath")
    g = sp.lambdify((phi1, rho), expr, modules="mpmath")
    with mp.workdps(40):
        for _ in range(20):
            r = mp.mpf(RNG.uniform(0.05, 3.0))
            top = mp.acot(r)  # phi2 reaches 90 deg there
            p = mp.mpf(RNG.uniform(-1.5, float(top) - 1e-3))
            assert abs(f(p, r)) < mp.mpf(10) ** -35
            assert abs(g(p, r)) < mp.pi / 2  # the inner wheel stays on its branch
            if p != 0:
                assert abs(mp.cot(p) - mp.cot(g(p, r)) - r) < mp.mpf(10) ** -30


def test_mirror_maps_steering_condition_to_itself():
    """(phi1, phi2) -> (-phi2, -phi1) (turning the other way) keeps (3a) and
    every data function of (9b): the mirrored data set has the same moments."""
    swap = {phi1: -phi2, phi2: -phi1}
    cond = derive_steering.steering_condition()
    assert sp.simplify(cond.subs(swap, simultaneous=True) - cond) == 0
    for name, expr in derive_freudenstein.data_functions().items():
        assert sp.simplify(expr.subs(swap, simultaneous=True) - expr) == 0, name


# -- eqs. (4)-(7): Freudenstein equation -----------------------------------


def test_eq4_5_is_loop_closure_over_2a2a4():
    eq4 = derive_freudenstein.freudenstein().subs(derive_freudenstein.freudenstein_k())
    lc = derive_freudenstein.loop_closure()
    assert sp.simplify(sp.expand_trig(eq4 - lc / (2 * a2 * a4))) == 0


def test_eq6_a3_straight_ahead():
    a3_expr = derive_freudenstein.a3_straight_ahead()
    assert sp.simplify(a3_expr - (a1 - 2 * a2 * sp.sin(beta))) == 0
    # and it closes the loop in the straight-ahead configuration, a2 = a4
    lc = derive_freudenstein.loop_closure().subs(
        {a4: a2, sigma1: sp.pi / 2 - beta, sigma2: sp.pi / 2 + beta, a3: a3_expr})
    assert sp.simplify(lc) == 0


def test_eq7_sigma_of_phi():
    s = derive_freudenstein.sigma_of_phi()
    assert sp.simplify(s[sigma1] - (sp.pi / 2 - beta - phi1)) == 0
    assert sp.simplify(s[sigma2] - (sp.pi / 2 + beta - phi2)) == 0


# -- eq. (9): the derived f and the erratum ---------------------------------


def _f_derived():
    return sp.lambdify((phi1, phi2, x, y), derive_freudenstein.f_xy(), "numpy")


def _f_printed_9a():
    d = derive_freudenstein.data_functions()
    A, B, C, D = (d[k] for k in DATA_NAMES)
    expr = A * x**2 - A * y**2 + B * x + C * y + D * x * y
    return sp.lambdify((phi1, phi2, x, y), expr, "numpy")


def test_f_coefficients_reassemble_f_xy():
    c = derive_freudenstein.f_coefficients()
    d = derive_freudenstein.data_functions()
    combo = sum(c[k] * d[k] for k in DATA_NAMES)
    assert sp.simplify(sp.expand_trig(combo - derive_freudenstein.f_xy())) == 0
    assert sp.expand(c["A"] - (y**2 - x**2)) == 0  # printed (9a): x^2 - y^2
    assert (c["B"], c["C"], c["D"]) == (x, y, x * y)


def _linkage_phi2(xv: float, yv: float, phi1s: np.ndarray) -> np.ndarray:
    """phi2 of the linkage built from (x, y) by exact circle intersection.

    Fig. 3: A = 0, D = (1, 0) (a1 = 1), a2 = a4 = hypot(x, y), beta =
    atan2(x, y), |a3| = |1 - 2x|; B on the input crank, C = the intersection
    of circle(D, a4) and circle(B, |a3|) continued from straight ahead.
    """
    a2v = np.hypot(xv, yv)
    bv = np.arctan2(xv, yv)
    a3v = abs(1 - 2 * xv)
    Dp = np.array([1.0, 0.0])
    out = []
    prev = Dp + a2v * np.array([np.cos(np.pi / 2 + bv), np.sin(np.pi / 2 + bv)])
    for p1 in phi1s:  # phi1s start at 0 and march outward (continuation)
        s1 = np.pi / 2 - (bv + p1)
        Bp = a2v * np.array([np.cos(s1), np.sin(s1)])
        d = np.linalg.norm(Dp - Bp)
        u = (Dp - Bp) / d
        along = (d**2 + a3v**2 - a2v**2) / (2 * d)
        h = np.sqrt(a3v**2 - along**2)
        cands = [Bp + along * u + s * h * np.array([-u[1], u[0]]) for s in (1, -1)]
        C = min(cands, key=lambda c: np.linalg.norm(c - prev))
        prev = C
        s2 = np.arctan2(C[1], C[0] - 1.0)
        out.append(np.pi / 2 + bv - s2)
    return (np.array(out) + np.pi) % (2 * np.pi) - np.pi


@pytest.mark.parametrize("xv, yv", [(1.2293, 1.9231), (1.9517, 1.5066),
                                    (3.6218, 1.2529), (2.5, 3.0)])
def test_derived_f_vanishes_on_actual_linkage(xv, yv):
    f = _f_derived()
    f_printed = _f_printed_9a()
    for sign in (1, -1):  # turn right and turn left
        phi1s = sign * np.radians(np.linspace(0, 25, 60))
        phi2s = _linkage_phi2(xv, yv, phi1s)
        vals = f(phi1s, phi2s, xv, yv)
        assert np.max(np.abs(vals)) < 1e-13 * (1 + xv**2 + yv**2)
        # erratum evidence: the printed (9a) does not vanish on the same linkage
        printed = f_printed(phi1s, phi2s, xv, yv)
        assert np.max(np.abs(printed)) > 1e-3


# -- eqs. (10)-(13): design error and normality conditions ------------------


def _symbolic_data(n: int):
    data = [{k: sp.Symbol(f"{k}{i}", real=True) for k in DATA_NAMES} for i in range(n)]
    moments = {}
    for s, name in zip(moment_symbols(), _moment_pairs(), strict=True):
        moments[s] = sum(row[name[0]] * row[name[1]] for row in data)
    c = derive_freudenstein.f_coefficients()
    fs = [sum(c[k] * row[k] for k in DATA_NAMES) for row in data]
    return fs, moments


def _moment_pairs():
    return [(j, k) for i, j in enumerate(DATA_NAMES) for k in DATA_NAMES[i:]]


def test_z_moments_form_is_half_sum_of_squares_symbolic():
    fs, moments = _symbolic_data(2)
    z_direct = sum(f**2 for f in fs) / 2
    z_mom = derive_normality.design_error().subs(moments)
    assert sp.expand(z_direct - z_mom) == 0


def test_z_moments_form_numeric_random_data():
    rng = np.random.default_rng(3)
    z = sp.lambdify((x, y, moment_symbols()), derive_normality.design_error())
    f = _f_derived()
    d = derive_freudenstein.data_functions()
    data = sp.lambdify((phi1, phi2), [d[k] for k in DATA_NAMES])
    for _ in range(10):
        n = int(rng.integers(3, 50))
        p1, p2 = rng.uniform(-1.2, 1.2, n), rng.uniform(-1.2, 1.2, n)
        xv, yv = rng.uniform(-4, 4, 2)
        W = [np.asarray(w, float) for w in data(p1, p2)]
        M = [float(np.dot(W[i], W[j])) for i in range(4) for j in range(i, 4)]
        direct = 0.5 * float(np.sum(f(p1, p2, xv, yv) ** 2))
        assert z(xv, yv, M) == pytest.approx(direct, rel=1e-11, abs=1e-13)


def test_eq11_is_gradient_of_half_sum_of_squares():
    fs, moments = _symbolic_data(2)
    gx, gy = derive_normality.normality_conditions()
    ex = sum(f * sp.diff(f, x) for f in fs)
    ey = sum(f * sp.diff(f, y) for f in fs)
    assert sp.expand(gx.subs(moments) - ex) == 0
    assert sp.expand(gy.subs(moments) - ey) == 0


def test_eq12_13_degrees_in_y():
    p, q = derive_normality.cubic_coefficients()
    gx, gy = derive_normality.normality_conditions()
    for coeffs, g in ((p, gx), (q, gy)):
        for k, ck in enumerate(coeffs):
            assert x not in ck.free_symbols
            assert sp.Poly(ck, y).degree() == k  # p1 constant ... p4 cubic
        cubic = sum(ck * x ** (3 - i) for i, ck in enumerate(coeffs))
        assert sp.expand(cubic - g) == 0


# -- eqs. (14)-(16): elimination ------------------------------------------


def test_eq14_sylvester_times_powers():
    M = derive_octic.sylvester_matrix()
    p, q = derive_normality.cubic_coefficients()
    P = sum(ck * x ** (3 - i) for i, ck in enumerate(p))
    Q = sum(ck * x ** (3 - i) for i, ck in enumerate(q))
    powers = sp.Matrix([x**k for k in range(5, -1, -1)])
    expected = [x**2 * P, x**2 * Q, x * P, x * Q, P, Q]
    prod = M * powers
    for i in range(6):
        assert sp.expand(prod[i] - expected[i]) == 0, i
    # erratum: printed row 5 of (14) is (0 0 q1 p2 p3 p4); derived (0 0 p1 ...)
    assert list(M.row(4)) == [0, 0, *p]


def test_eq15_16_det_divisible_by_y_and_octic():
    det = derive_octic.determinant()
    ydeg = [m[0] for m in det.monoms()]
    assert min(ydeg) >= 1  # y divides det(14), eq. (15)
    assert max(ydeg) == 9  # nonic, so the quotient is an octic, eq. (16)
    r = derive_octic.octic_coefficients()
    assert len(r) == 9
    recon = sp.Poly(y * sum(rk * y ** (8 - i) for i, rk in enumerate(r)), y,
                    *moment_symbols(), domain="QQ")
    assert recon == det


def test_flint_determinant_equals_sympy_determinant():
    """det(14) by flint Laplace expansion == sympy's berkowitz det, at random
    rational moments (y kept symbolic, so the whole octic is compared)."""
    det = derive_octic.determinant().as_expr()
    M = derive_octic.sylvester_matrix()
    for _ in range(3):
        sub = {s: _rand_q() for s in moment_symbols()}
        ref = M.subs(sub).det(method="berkowitz")
        assert sp.expand(ref - det.subs(sub)) == 0


# -- eqs. (17)-(18): link lengths -------------------------------------------


def test_link_lengths():
    ll = derive_linkage.link_lengths()
    assert ll["beta"] == sp.atan2(x, y)
    assert sp.simplify(ll["a2"] - a1 * sp.sqrt(x**2 + y**2)) == 0
    assert sp.simplify(ll["a4"] - ll["a2"]) == 0
    assert sp.simplify(ll["a3"] - a1 * (1 - 2 * x)) == 0
    assert sp.simplify(ll["k2"] - 1 / sp.sqrt(x**2 + y**2)) == 0
    # consistency with eq. (8): x = (a2/a1) sin(beta), y = (a2/a1) cos(beta)
    f = sp.lambdify((x, y), [ll["a2"].subs(a1, 1) * sp.sin(ll["beta"]),
                             ll["a2"].subs(a1, 1) * sp.cos(ll["beta"])])
    for xv, yv in [(1.2373, 1.9117), (-0.7, 0.4), (3.5, -2.0)]:
        assert np.allclose(f(xv, yv), [xv, yv], rtol=1e-14)


def test_output_angle_form_reassembles_f():
    pqr = derive_linkage.output_angle_form()
    recon = pqr["P"] * sp.cos(phi2) + pqr["Q"] * sp.sin(phi2) + pqr["R"]
    assert sp.simplify(sp.expand_trig(recon - derive_freudenstein.f_xy())) == 0
    for key in "PQR":
        assert phi2 not in pqr[key].free_symbols


# -- the derivation object ------------------------------------------------------


def test_derivation_object_validates_on_the_fresh_path(monkeypatch):
    import dataclasses

    from kinsym.fourbar import derivation

    monkeypatch.setenv("KINSYM_NO_CACHE", "1")
    d = derivation.derive()
    d.validate()
    d.validate(seed=1)
    res = d.residuals()
    names = [f.name for f in dataclasses.fields(d)]
    # every field has its form checked; the identities are named by equation
    assert {f"form of {n}" for n in names} <= set(res)
    assert any("eqs. 14-16" in k for k in res)
    assert d.octic[0] == d.r8 and len(d.octic) == 9
    assert set(d.SYMBOLS) == {x, y, *moment_symbols(), phi1, phi2, rho, a1}
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.r8 = 0  # read-only


def test_derivation_object_validates_on_the_cached_path(tmp_path, monkeypatch):
    from kinsym import cache
    from kinsym.fourbar import derivation

    monkeypatch.setenv("KINSYM_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("KINSYM_NO_CACHE", raising=False)
    cache.cached_expressions("fourbar", lambda: derivation.derive().exprs(),
                             derivation._MODULES)

    def no_derivation():
        raise AssertionError("the warm cache must be used")

    checked = []
    loaded = cache.cached_expressions(
        "fourbar", no_derivation, derivation._MODULES,
        validate=lambda e: checked.append(derivation.check_equations(e)))
    assert checked == [None]  # validated once, on load
    derivation.FourBarDerivation.from_exprs(loaded).validate(seed=2)
    # the process-wide object (whatever its origin) is validated and complete
    obj = derivation.fourbar_derivation()
    obj.validate()
    assert obj.exprs() == loaded
