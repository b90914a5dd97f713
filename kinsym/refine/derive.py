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

import functools
import inspect
import random
from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym import symbols
from kinsym.derived import Derivation, PointCheck, check_form, load
from kinsym.fourbar import f_xy
from kinsym.symbols import phi1, phi2, x, y

__all__ = ["Sensitivities", "derive_sensitivities", "sensitivities",
           "check_implicit", "check_sensitivities"]

_NAMES = ("f", "f_x", "f_y", "f_phi2", "dphi2_dx", "dphi2_dy")


@dataclass(frozen=True)
class Sensitivities(Derivation):
    """f of eq. (9a), its partials ``f_x, f_y, f_phi2`` and the slopes
    ``dphi2_dx, dphi2_dy`` = -f_(x, y) / f_phi2 (implicit function theorem)."""

    SYMBOLS = (phi1, phi2, x, y)

    f: sp.Expr
    f_x: sp.Expr
    f_y: sp.Expr
    f_phi2: sp.Expr
    dphi2_dx: sp.Expr
    dphi2_dy: sp.Expr

    def residuals(self) -> dict[str, bool | PointCheck]:
        """Each held to its derived form (arithmetic, sin and cos only), then
        exactly at two random rational points whose coordinates and angles
        take both signs: f against the loop closure of the linkage (eq. 9a
        from Fig. 3), its partials against f differentiated, the slopes as
        -f_(x, y) / f_phi2."""
        e = {n: getattr(self, n) for n in _NAMES}
        f = e["f"]
        want = {"f_x": sp.diff(f, x), "f_y": sp.diff(f, y),
                "f_phi2": sp.diff(f, phi2), "dphi2_dx": -e["f_x"] / e["f_phi2"],
                "dphi2_dy": -e["f_y"] / e["f_phi2"]}
        out: dict[str, bool | PointCheck] = {
            f"form of {n}": _form_holds(n, e[n]) for n in _NAMES}
        out["f (eq. 9a)"] = functools.partial(_at_points, f, None)
        out.update({n: functools.partial(_at_points, e[n], w)
                    for n, w in want.items()})
        return out


def _form_holds(name: str, ex: sp.Expr) -> bool:
    try:
        check_form(name, ex, {phi1, phi2, x, y}, (sp.sin, sp.cos))
    except ArithmeticError:
        return False
    return True


def _at_points(got: sp.Expr, want: sp.Expr | None, rng: random.Random) -> bool:
    """got = want exactly at two random rational points (each coordinate and
    angle of both signs); ``want`` None: f of the linkage's loop closure."""
    from kinsym.fourbar import freudenstein_geometric, random_rational, rational_unit

    signs = [rng.choice((-1, 1)) for _ in range(4)]
    for k in (1, -1):
        X, Y, t1, t2 = (k * g * abs(random_rational(rng)) for g in signs)
        (c1, s1), (c2, s2) = rational_unit(t1), rational_unit(t2)
        at = {sp.cos(phi1): c1, sp.sin(phi1): s1, sp.cos(phi2): c2,
              sp.sin(phi2): s2}

        def val(ex, at=at, X=X, Y=Y):
            return ex.xreplace(at).xreplace({x: X, y: Y})

        ref = (freudenstein_geometric(X, Y, c1, s1, c2, s2) if want is None
               else val(want))
        if val(got) != ref:
            return False
    return True


def derive_sensitivities() -> Sensitivities:
    """Steps (no cache): f, its partials, and d phi2/dx, d phi2/dy.

    1. f from eq. (9a) as derived (polynomial in x, y; trigonometric in phi).
    2. Partials f_x, f_y, f_phi2 (sympy ``diff``).
    3. Implicit differentiation: d phi2/d(x, y) = -f_(x, y) / f_phi2.
    """
    f = f_xy()
    fx, fy, fp = (sp.diff(f, v) for v in (x, y, phi2))
    return Sensitivities(f=f, f_x=fx, f_y=fy, f_phi2=fp, dphi2_dx=-fx / fp,
                         dphi2_dy=-fy / fp)


check_sensitivities = Sensitivities.check_loaded  # the loaded-data check


@cache
def sensitivities() -> Sensitivities:
    """:func:`derive_sensitivities`, through the derivation cache (a loaded
    file is checked at random points)."""
    from kinsym.refine import derive as this

    return load(Sensitivities, "refine-sensitivities", derive_sensitivities,
                (symbols, inspect.getmodule(f_xy), this))


def check_implicit(var: sp.Symbol = x) -> sp.Expr:
    """Total derivative d/dvar of f(phi1, phi2(var), x, y) with phi2' taken from
    the derivation; identically 0 (a test asserts it) for var in (x, y)."""
    s = sensitivities()
    p2 = sp.Function("p2")(var)
    slope = s.dphi2_dx if var == x else s.dphi2_dy
    total = sp.diff(s.f.subs(phi2, p2), var)
    total = total.subs(sp.Derivative(p2, var), slope.subs(phi2, p2))
    return sp.simplify(total.subs(p2, phi2))
