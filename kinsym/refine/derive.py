"""Sensitivities of the linkage's output angle, by implicit differentiation (sympy).

The linkage's own phi2 solves f(phi1, phi2; x, y) = 0 (eq. 9a, as derived in
:func:`kinsym.fourbar.derive_freudenstein.f_xy`). At fixed phi1, the implicit
function theorem gives

    d phi2 / dx = -f_x / f_phi2,    d phi2 / dy = -f_y / f_phi2,

valid wherever f_phi2 != 0 (f_phi2 = 0 is a dead centre, where the linkage
stops assembling). These are the Jacobian columns of the structural-error
residual phi2_linkage - phi2_steering (the steering side does not depend on
x, y). f_phi2 is also the first-order weight that links the two errors:
f(phi1, phi2_steering) ~ f_phi2 * (phi2_steering - phi2_linkage), so the
design error (10a) is a *weighted* structural error with weight f_phi2^2.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from kinsym import cache as _cache
from kinsym import symbols
from kinsym.fourbar import derive_freudenstein
from kinsym.symbols import phi2, x, y

__all__ = ["derive_sensitivities", "sensitivities", "check_implicit"]


def derive_sensitivities() -> dict[str, sp.Expr]:
    """Steps (no cache): f, its partials, and d phi2/dx, d phi2/dy.

    1. f from eq. (9a) as derived (polynomial in x, y; trigonometric in phi).
    2. Partials f_x, f_y, f_phi2 (sympy ``diff``).
    3. Implicit differentiation: d phi2/d(x, y) = -f_(x, y) / f_phi2.
    """
    f = derive_freudenstein.f_xy()
    fx, fy, fp = (sp.diff(f, v) for v in (x, y, phi2))
    return {"f": f, "f_x": fx, "f_y": fy, "f_phi2": fp,
            "dphi2_dx": -fx / fp, "dphi2_dy": -fy / fp}


@cache
def sensitivities() -> dict[str, sp.Expr]:
    """:func:`derive_sensitivities`, from the disk cache when it is warm."""
    from kinsym.refine import derive as this

    return _cache.cached_expressions(
        "refine-sensitivities", derive_sensitivities,
        (symbols, derive_freudenstein, this))


def check_implicit(var: sp.Symbol = x) -> sp.Expr:
    """Total derivative d/dvar of f(phi1, phi2(var), x, y) with phi2' taken from
    the derivation; identically 0 (a test asserts it) for var in (x, y)."""
    s = sensitivities()
    p2 = sp.Function("p2")(var)
    slope = s["dphi2_dx" if var == x else "dphi2_dy"]
    total = sp.diff(s["f"].subs(phi2, p2), var)
    total = total.subs(sp.Derivative(p2, var), slope.subs(phi2, p2))
    return sp.simplify(total.subs(p2, phi2))
