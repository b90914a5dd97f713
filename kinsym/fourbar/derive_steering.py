"""Steering condition, eqs. (1)-(3), derived in sympy.

From triangles AIE and DIE of Fig. 1 (eq. 1):
``(b + DE)/a = cot(theta_e)`` and ``DE/a = cot(theta_i)``; eliminating DE gives
eq. (2), ``cot(theta_e) - cot(theta_i) = b/a``. Writing it in the bounded wheel
angles phi1, phi2 and clearing the sines gives eq. (3a).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from kinsym.symbols import a, b, phi1, phi2, rho, theta_e, theta_i

__all__ = ["steering_condition_cot", "steering_condition", "phi2_of_phi1"]


@cache  # sympy expressions are immutable: one derivation per process
def steering_condition_cot() -> sp.Expr:
    """Eq. (2) as ``expr = 0``, obtained by eliminating DE from eq. (1)."""
    DE = sp.Symbol("DE", positive=True)
    eq_e = sp.Eq((b + DE) / a, sp.cot(theta_e))
    eq_i = sp.Eq(DE / a, sp.cot(theta_i))
    de = sp.solve(eq_i, DE)[0]
    expr = eq_e.lhs.subs(DE, de) - eq_e.rhs
    # multiply by -1 so that it reads cot(theta_e) - cot(theta_i) - b/a = 0
    return sp.expand(-expr)


def steering_condition() -> sp.Expr:
    """Eq. (3a): ``sin(phi2 - phi1) - rho sin(phi1) sin(phi2) = 0``.

    Derived from eq. (2) in the form ``cot(phi1) - cot(phi2) = rho`` (the
    wheel at A is the outer one for phi > 0, the paper's sign convention)
    multiplied by ``sin(phi1) sin(phi2)``, which removes the unbounded
    cotangents.
    """
    cot_form = steering_condition_cot().subs(
        {theta_e: phi1, theta_i: phi2, b: rho * a}
    )
    expr = sp.expand_trig(sp.expand(cot_form * sp.sin(phi1) * sp.sin(phi2)))
    return sp.simplify(sp.trigsimp(expr))


def phi2_of_phi1() -> sp.Expr:
    """Closed-form solution of (3a): ``phi2 = acot(cot(phi1) - rho)``.

    Returned as ``atan2(sin(phi1), cos(phi1) - rho sin(phi1))`` which is
    continuous through phi1 = 0; valid on the branch |phi2| < pi/2.
    """
    return sp.atan2(sp.sin(phi1), sp.cos(phi1) - rho * sp.sin(phi1))
