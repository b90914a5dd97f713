"""The steering four-bar's input-output equation, eqs. (4)-(9), derived.

Step 1 (eq. 4-5): loop closure |C - B| = a3 with A = (0, 0), D = (a1, 0),
B = A + a2 e(sigma1), C = D + a4 e(sigma2) gives the Freudenstein equation.
Step 2 (eq. 6): a2 = a4 and the straight-ahead configuration
sigma1 = pi/2 - beta, sigma2 = pi/2 + beta fix a3 = a1 - 2 a2 sin(beta).
Step 3 (eq. 7): sigma1 = pi/2 - (beta + phi1), sigma2 = pi/2 + (beta - phi2).
Step 4 (eq. 8): x = (a2/a1) sin(beta), y = (a2/a1) cos(beta); multiplying the
equation by a2^2/a1^2 makes it a polynomial in x, y.
Step 5 (eq. 9): the coefficients of that polynomial are identified, exactly,
as integer/rational combinations of the paper's data functions A, B, C, D.
The derivation, not the print, decides every sign (see the errata).
"""

from __future__ import annotations

import random
from functools import cache

import sympy as sp

from kinsym.symbols import (
    a1,
    a2,
    a3,
    a4,
    beta,
    k1,
    k2,
    k3,
    phi1,
    phi2,
    sigma1,
    sigma2,
    x,
    y,
)

__all__ = [
    "loop_closure",
    "freudenstein",
    "freudenstein_k",
    "a3_straight_ahead",
    "sigma_of_phi",
    "data_functions",
    "data_functions_stable",
    "f_xy",
    "f_coefficients",
]


def _e(angle: sp.Expr) -> sp.Matrix:
    return sp.Matrix([sp.cos(angle), sp.sin(angle)])


def loop_closure() -> sp.Expr:
    """``|C - B|^2 - a3^2`` for the four-bar ABCD of Fig. 3 (expr = 0)."""
    A = sp.Matrix([0, 0])
    D = sp.Matrix([a1, 0])
    B = A + a2 * _e(sigma1)
    C = D + a4 * _e(sigma2)
    d = C - B
    return sp.expand(d.dot(d) - a3**2)


def freudenstein_k() -> dict[sp.Symbol, sp.Expr]:
    """k1, k2, k3 of eq. (5)."""
    return {
        k1: (a1**2 + a2**2 - a3**2 + a4**2) / (2 * a2 * a4),
        k2: a1 / a2,
        k3: a1 / a4,
    }


def freudenstein() -> sp.Expr:
    """Eq. (4), ``k1 + k2 cos(sigma2) - k3 cos(sigma1) - cos(sigma1 - sigma2)``.

    Proved here: with eq. (5) substituted it equals the loop closure divided by
    ``2 a2 a4``; an ArithmeticError is raised if the identity failed.
    """
    eq4 = k1 + k2 * sp.cos(sigma2) - k3 * sp.cos(sigma1) - sp.cos(sigma1 - sigma2)
    diff = eq4.subs(freudenstein_k()) - loop_closure() / (2 * a2 * a4)
    if not _is_zero_trig(sp.together(diff) * 2 * a2 * a4):
        raise ArithmeticError("eq. (4)-(5) do not follow from the loop closure")
    return eq4


@cache
def a3_straight_ahead() -> sp.Expr:
    """Eq. (6): a3 from the symmetric straight-ahead configuration, a2 = a4.

    Solves the loop closure at sigma1 = pi/2 - beta, sigma2 = pi/2 + beta for
    the signed a3 that tends to a1 as beta -> 0 (a3 < 0: crossed linkage).
    """
    lc = loop_closure().subs({a4: a2, sigma1: sp.pi / 2 - beta,
                              sigma2: sp.pi / 2 + beta})
    sols = sp.solve(sp.simplify(lc), a3)
    # the signed root equal to +a1 at beta = 0
    (sol,) = [s for s in sols if sp.simplify(s.subs(beta, 0) - a1) == 0]
    return sp.simplify(sol)


def sigma_of_phi() -> dict[sp.Symbol, sp.Expr]:
    """Eq. (7): the Freudenstein angles in terms of the wheel angles."""
    return {sigma1: sp.pi / 2 - (beta + phi1), sigma2: sp.pi / 2 + (beta - phi2)}


def data_functions() -> dict[str, sp.Expr]:
    """The paper's data functions A, B, C, D of eq. (9b), as defined there."""
    return {
        "A": 1 - sp.cos(phi1 - phi2),
        "B": 2 - sp.cos(phi1) - sp.cos(phi2),
        "C": sp.sin(phi2) - sp.sin(phi1),
        "D": 2 * sp.sin(phi1 - phi2),
    }


def data_functions_stable() -> dict[str, sp.Expr]:
    """A, B, C, D of eq. (9b) in product form, proved equal to the definitions.

    ``1 - cos(u)`` loses all its digits in float64 when u is small (a narrow
    steering range); ``2 sin(u/2)^2`` keeps them. Each identity is checked by
    simplification here, so the numeric kernels evaluate the same functions.
    """
    half = sp.Rational(1, 2)
    stable = {
        "A": 2 * sp.sin(half * (phi1 - phi2)) ** 2,
        "B": 2 * sp.sin(half * phi1) ** 2 + 2 * sp.sin(half * phi2) ** 2,
        "C": 2 * sp.cos(half * (phi1 + phi2)) * sp.sin(half * (phi2 - phi1)),
        "D": 2 * sp.sin(phi1 - phi2),
    }
    for name, expr in data_functions().items():
        if not _is_zero_trig(stable[name] - expr):
            raise ArithmeticError(f"stable form of {name} differs from eq. (9b)")
    return stable


@cache
def f_xy() -> sp.Expr:
    """Eq. (9a) as derived: the Freudenstein equation times a2^2/a1^2 in x, y.

    Returns a polynomial in x, y whose coefficients are trigonometric in
    phi1, phi2 (not yet identified with A..D; see :func:`f_coefficients`).
    """
    k = freudenstein_k()
    eq = freudenstein().subs(k).subs({a4: a2, a3: a3_straight_ahead()})
    eq = eq.subs(sigma_of_phi())
    eq = sp.expand(sp.expand_trig(eq * a2**2 / a1**2))
    # eq. (8): a2 sin(beta) = a1 x, a2 cos(beta) = a1 y, (a2/a1)^2 = x^2 + y^2
    eq = eq.subs({sp.sin(beta): a1 * x / a2, sp.cos(beta): a1 * y / a2})
    eq = sp.expand(eq).subs(a2, a1 * sp.sqrt(x**2 + y**2))
    return sp.expand(eq)


def _is_zero_trig(expr: sp.Expr) -> bool:
    """Exact zero test for a trigonometric polynomial: written in exponentials
    it is a Laurent polynomial, which expansion decides."""
    return sp.expand(sp.expand_trig(expr).rewrite(sp.exp)) == 0


def _identify(expr: sp.Expr, basis: dict[str, sp.Expr]) -> dict[str, sp.Rational]:
    """Exact rational weights w with expr == sum(w_J * J); verified symbolically.

    The weights are found from a linear system at random rational sample
    angles and then *proved* exactly: the difference vanishes identically.
    """
    names = list(basis)
    w = sp.symbols(f"w0:{len(names)}")
    rng = random.Random(7)
    eqs = []
    for _ in range(len(names) + 3):
        pt = {phi1: sp.Rational(rng.randint(-90, 90), 100),
              phi2: sp.Rational(rng.randint(-90, 90), 100)}
        lhs = sum(wi * basis[n].subs(pt) for wi, n in zip(w, names, strict=True))
        eqs.append(sp.N(lhs - expr.subs(pt), 40))
    sol = sp.solve_linear_system(
        sp.Matrix([[e.coeff(wi) for wi in w] + [-e.subs(dict.fromkeys(w, 0))]
                   for e in eqs][: len(names)]), *w)
    weights = {n: sp.nsimplify(sol[wi], rational=True, tolerance=1e-25)
               for wi, n in zip(w, names, strict=True)}
    combo = sum(weights[n] * basis[n] for n in names)
    if not _is_zero_trig(combo - expr):
        raise ArithmeticError(f"cannot express {expr} through {names}")
    return weights


@cache
def f_coefficients() -> dict[str, sp.Expr]:
    """The derived f as ``sum_J c_J(x, y) J`` over J in (A, B, C, D).

    Returns ``{"A": c_A, "B": c_B, "C": c_C, "D": c_D}`` with polynomial c_J.
    Every term is identified exactly; this is where the printed (9a) and the
    derivation part ways (errata).
    """
    basis = data_functions()
    poly = sp.Poly(f_xy(), x, y)
    coeffs = dict.fromkeys(basis, sp.Integer(0))
    for monom, trig in poly.terms():
        weights = _identify(trig, basis)
        for n, wn in weights.items():
            coeffs[n] += wn * x ** monom[0] * y ** monom[1]
    return {n: sp.expand(c) for n, c in coeffs.items()}
