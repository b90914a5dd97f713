"""From (x, y) back to the linkage, eqs. (17)-(18), and the exact output angle.

Everything here is derived from eqs. (6) and (8) and from the derived f of
eq. (9a); the printed (17)-(18) disagree (see the errata): eq. (8) gives
tan(beta) = x / y, and eq. (6) gives a3 = a1 - 2 a2 sin(beta) = a1 (1 - 2 x).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from kinsym.fourbar.derive_freudenstein import a3_straight_ahead, f_xy
from kinsym.symbols import a1, a2, beta, k2, phi2, x, y

__all__ = ["link_lengths", "output_angle_form"]


@cache
def link_lengths() -> dict[str, sp.Expr]:
    """k2, beta, a2 (= a4) and a3 as functions of x, y and a1.

    Inverts eq. (8): x^2 + y^2 = 1/k2^2 and x / y = tan(beta); beta is taken
    as atan2(x, y) so that y > 0 gives |beta| < 90 deg. Then a2 = a1 / k2
    (eq. 5) and a3 follows from eq. (6) with a2 sin(beta) = a1 x.
    """
    k2_pos = sp.Symbol("k2", positive=True)  # a2 > 0 by convention
    sols = sp.solve(sp.Eq(x**2 + y**2, 1 / k2_pos**2), k2_pos)
    (k2_expr,) = [s for s in sols if s.subs({x: 1, y: 1}) > 0]
    a2_expr = sp.simplify(a1 / k2_expr)
    beta_expr = sp.atan2(x, y)
    a3_expr = a3_straight_ahead().subs(sp.sin(beta), x * k2).subs(k2, k2_expr)
    a3_expr = sp.simplify(a3_expr.subs(a2, a2_expr))
    return {"k2": k2_expr, "beta": beta_expr, "a2": a2_expr, "a4": a2_expr,
            "a3": a3_expr}


@cache
def output_angle_form() -> dict[str, sp.Expr]:
    """f of eq. (9a) written as ``P cos(phi2) + Q sin(phi2) + R = 0``.

    P, Q, R depend on phi1, x, y only, so the exact output angle of the
    linkage is ``phi2 = atan2(Q, P) + s acos(-R / sqrt(P^2 + Q^2))`` with a
    fixed assembly sign s; the linkage cannot assemble where R^2 > P^2 + Q^2.
    """
    c, s = sp.symbols("c s")
    f = sp.expand(sp.expand_trig(f_xy()))
    f = f.subs({sp.cos(phi2): c, sp.sin(phi2): s})
    poly = sp.Poly(f, c, s)
    if poly.total_degree() != 1:
        raise ArithmeticError("f is not linear in cos(phi2), sin(phi2)")
    P = poly.coeff_monomial(c)
    Q = poly.coeff_monomial(s)
    R = poly.coeff_monomial(1)
    return {"P": sp.expand(P), "Q": sp.expand(Q), "R": sp.expand(R)}
