"""Never lose a root: clustered real roots of the octic (16), decided three
ways (float path, FLINT certificate, sympy's exact Sturm count)."""

from __future__ import annotations

import math
from fractions import Fraction

import flint
import mpmath as mp
import numpy as np
import pytest
import sympy as sp

from kinsym.fourbar import roots as roots_mod
from kinsym.fourbar import synthesize
from kinsym.fourbar.certify import Certificate, certify_octic, exact_octic, to_fmpq
from kinsym.fourbar.data import make_problem, moments
from kinsym.fourbar.kernels import kernels
from kinsym.fourbar.roots import real_roots_float

RANGE, N = (-40.0, 31.1918), 40


def _moments(rho: float) -> list[float]:
    p = make_problem(rho, RANGE, N)
    return [float(m) for m in moments(*p.phi())]


def _sympy_real_count(M) -> int:
    coeffs = [sp.Rational(int(q.p), int(q.q)) for q in exact_octic(M)]
    poly = sp.Poly(coeffs, sp.Symbol("y"), domain=sp.QQ)
    n = poly.count_roots()
    assert n == len(poly.intervals())  # two exact methods agree
    return n


@pytest.fixture(scope="module")
def merge_rho() -> tuple[float, float]:
    """Adjacent floats (a, b) of rho where the certified real-root count of
    the golden range drops from 4 to 2: two real roots merge near rho = a."""
    a, b = 0.46, 0.6
    ca, cb = (certify_octic(_moments(v)).n_real for v in (a, b))
    assert (ca, cb) == (4, 2)
    for _ in range(80):
        m = 0.5 * (a + b)
        if m in (a, b):
            break
        if certify_octic(_moments(m)).n_real == 4:
            a = m
        else:
            b = m
    assert math.nextafter(a, 1) == b
    return a, b


@pytest.mark.parametrize("side, rel", [("four", 1e-6), ("four", 1e-10),
                                       ("four", 0.0), ("two", 0.0),
                                       ("two", 1e-10), ("two", 1e-6)])
def test_clustered_roots_counts_agree(merge_rho, side, rel):
    a, b = merge_rho
    rho = a * (1 - rel) if side == "four" else b * (1 + rel)
    M = _moments(rho)
    cert = certify_octic(M)
    assert cert.n_real == _sympy_real_count(M)
    r = np.array(kernels("numpy").octic(M), dtype=float)
    got = real_roots_float(r, M)
    assert len(got.y) == cert.n_real
    res = synthesize(rho, RANGE, N, digits=None, certify=True)
    # synthesize may raise precision next to the merge (its float residuals
    # stall there); it then solves the high-precision data set, whose own
    # certificate it must match -- and the float one when it stays in float64
    assert len({round(c.y, 9) for c in res.critical_points}) == \
        res.certificate.n_real
    if res.digits is None:
        assert res.certificate.n_real == cert.n_real
    if side == "four" and rel == 0.0:
        # the regression case really is clustered
        ys = sorted(0.5 * (lo + hi) for lo, hi, _ in cert.intervals)
        assert min(np.diff(ys)) < 1e-5
        assert got.method == "certified"


def test_clustered_roots_certify_true_consistent(merge_rho):
    a, _ = merge_rho
    res = synthesize(a, RANGE, N, digits=None, certify=True)
    assert res.certificate.n_real == len(res.critical_points) == 4
    kinds = sorted(c.kind for c in res.critical_points)
    assert kinds == ["minimum", "minimum", "saddle", "saddle"]


# -- synthetic octics, certification stubbed with sympy's exact isolation ----


def _sympy_certificate(coeffs: list[Fraction]) -> Certificate:
    poly = sp.Poly([sp.Rational(c.numerator, c.denominator) for c in coeffs],
                   sp.Symbol("y"), domain=sp.QQ)
    ivs = poly.intervals(eps=sp.Rational(1, 10**12))
    real = [(float(lo), float(hi), int(m)) for (lo, hi), m in ivs]
    return Certificate(method="sympy stub", degree=poly.degree(), n_real=len(real),
                       n_complex=poly.degree() - sum(m for *_, m in real),
                       intervals=real, r0_is_zero=coeffs[-1] == 0)


def _octic(real_roots: list[Fraction], quads: list[tuple[Fraction, Fraction]]):
    """Exact coefficients (high -> low) of prod (y - r) prod ((y - u)^2 + v)."""
    y = sp.Symbol("y")
    expr = sp.Integer(1)
    for r in real_roots:
        expr *= y - sp.Rational(r.numerator, r.denominator)
    for u, v in quads:
        expr *= (y - sp.Rational(u.numerator, u.denominator)) ** 2 + sp.Rational(
            v.numerator, v.denominator)
    coeffs = sp.Poly(sp.expand(expr), y).all_coeffs()
    return [Fraction(int(c.p), int(c.q)) for c in coeffs]


CASES = {
    # near-double real pair (separation 1e-9), four more reals, a complex pair
    "near_double": ([Fraction(1), Fraction(1) + Fraction(1, 10**9), Fraction(-2),
                     Fraction(3), Fraction(-4), Fraction(5)],
                    [(Fraction(1, 2), Fraction(4))], 6),
    # near-real complex pair (Im = 1e-6) among six simple real roots
    "near_real_pair": ([Fraction(-1), Fraction(5, 2), Fraction(4), Fraction(-3),
                        Fraction(6), Fraction(-5)],
                       [(Fraction(2), Fraction(1, 10**12))], 6),
    # both at once, plus a true double root
    "both": ([Fraction(3, 2), Fraction(3, 2) + Fraction(1, 10**8), Fraction(7, 3),
              Fraction(7, 3)], [(Fraction(-1), Fraction(1, 10**14)),
                                (Fraction(0), Fraction(1))], 3),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_real_roots_float_synthetic(monkeypatch, name):
    reals, quads, expected = CASES[name]
    coeffs = _octic(reals, quads)
    assert len(coeffs) == 9
    monkeypatch.setattr(roots_mod, "certify_octic",
                        lambda _M: _sympy_certificate(coeffs))
    r = np.array([float(c) for c in coeffs])
    got = real_roots_float(r, M=None)
    assert got.method == "certified"  # the doubt was noticed
    assert len(got.y) == expected == _sympy_certificate(coeffs).n_real
    distinct = sorted(set(reals))
    for yv in got.y:
        assert min(abs(yv - float(t)) for t in distinct) < 1e-7


def test_real_roots_float_well_separated_stays_float(monkeypatch):
    coeffs = _octic([Fraction(k) for k in (-3, -1, 1, 2, 4, 6)],
                    [(Fraction(0), Fraction(1))])
    monkeypatch.setattr(roots_mod, "certify_octic", lambda _M: pytest.fail("doubt"))
    got = real_roots_float(np.array([float(c) for c in coeffs]), M=None)
    assert got.method == "float"
    assert np.allclose(got.y, [-3, -1, 1, 2, 4, 6], rtol=1e-12)


# -- exact conversion ---------------------------------------------------------


def test_to_fmpq_floats_exact():
    for v in (0.1, -0.1, -1.5, 3.0, -2.0**-60, 1e300, -0.0):
        q = to_fmpq(v)
        assert Fraction(int(q.p), int(q.q)) == Fraction(v)


def test_exact_octic_equals_sympy_evaluation():
    from kinsym.fourbar import derivation
    from kinsym.symbols import moment_symbols

    M = _moments(0.46)
    sub = {s: sp.Rational(Fraction(m)) for s, m in zip(moment_symbols(), M,
                                                       strict=True)}
    ref = [derivation.bundle()[f"r{k}"].subs(sub) for k in range(8, -1, -1)]
    got = exact_octic(M)
    assert all(isinstance(q, flint.fmpq) for q in got)
    assert [sp.Rational(int(q.p), int(q.q)) for q in got] == ref


def test_to_fmpq_negative_mpf():
    """Regression (fixed in 23d2a0a): the mpf sign was dropped, 3/2 for -1.5."""
    for v in ("-1.5", "-0.026005381257247124", "-3", "-1e-40"):
        with mp.workdps(50):
            q = to_fmpq(mp.mpf(v))
            assert mp.mpf(int(q.p)) / int(q.q) == mp.mpf(v)
    q = to_fmpq(mp.mpf(-1.5))
    assert (int(q.p), int(q.q)) == (-3, 2)


def test_certify_mpf_moments_same_as_float_moments():
    """Regression (23d2a0a): mpf moments gave 6 real roots instead of 4."""
    M = _moments(0.46)
    assert certify_octic([mp.mpf(m) for m in M]).n_real == certify_octic(M).n_real
