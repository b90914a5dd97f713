"""The steering range from the maximum inner-wheel angle (sympy only).

This is the one derivation of the range used by ``kinsym design`` and
``kinsym chart``. Steps, from the steering condition (3a) S(phi1, phi2) = 0 as
derived in :func:`kinsym.fourbar.derive_steering.steering_condition`:

1. Symmetry: S(-phi2, -phi1) = S(phi1, phi2) identically, so if (phi1, phi2)
   satisfies (3a) so does (-phi2, -phi1): the left turn is the mirror image
   of the right turn with the wheels' roles swapped.
2. Inner wheel: for phi1 > 0 (a right turn, Sec. 4.1) cot(phi2) = cot(phi1)
   - rho < cot(phi1), so phi2 > phi1: wheel 2 (at D) is the inner one. On a
   left turn (phi1 < 0) wheel 1 is inner, by step 1.
3. phi1 from phi2: (3a) is linear in tan(phi1); solving it gives
   phi1 = atan2(sin phi2, cos phi2 + rho sin phi2), i.e. cot(phi1) =
   cot(phi2) + rho.
4. Range for a maximum inner angle delta: hi = phi1(phi2 = delta) from step 3;
   lo = -delta (step 1: the left-turn end is (phi1, phi2) = (-delta, -hi)).
   Hence 0 < hi < acot(rho) for 0 < delta < 90 deg.

The vehicle enters only through rho = b_k / l_w (kingpin track over
wheelbase, eq. 3b), with the vehicle symbols of :mod:`kinsym.symbols`.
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
from kinsym.fourbar import steering_condition, steering_reference
from kinsym.symbols import kingpin_track, max_inner, phi1, phi2, rho, wheelbase

__all__ = ["SteeringRange", "derive_range", "range_expressions", "range_ends",
           "symmetry_residual", "delta", "check_range"]

delta = max_inner  # maximum inner-wheel angle (rad)


def symmetry_residual() -> sp.Expr:
    """S(-phi2, -phi1) - S(phi1, phi2), simplified: 0 (step 1)."""
    S = steering_condition()
    mirrored = S.subs({phi1: -phi2, phi2: -phi1}, simultaneous=True)
    return sp.simplify(sp.expand_trig(mirrored - S))


_FORMS = {"phi1_of_phi2": ({phi2, rho}, (sp.atan2, sp.sin, sp.cos)),
          "tan_phi1": ({phi2, rho}, (sp.sin, sp.cos)),
          "hi": ({delta, rho}, (sp.atan2, sp.sin, sp.cos)),
          "lo": ({delta}, ()), "rho_of_vehicle": ({kingpin_track, wheelbase}, ())}
_TOL = 1e-30


@dataclass(frozen=True)
class SteeringRange(Derivation):
    """Steps 3-4: ``phi1_of_phi2`` (3a solved for phi1), ``tan_phi1`` its
    tangent, the range ends ``hi`` = phi1(delta) and ``lo`` = -delta, and
    ``rho_of_vehicle`` = b_k / l_w (eq. 3b)."""

    SYMBOLS = (phi2, rho, delta, kingpin_track, wheelbase)

    phi1_of_phi2: sp.Expr
    tan_phi1: sp.Expr
    hi: sp.Expr
    lo: sp.Expr
    rho_of_vehicle: sp.Expr

    def residuals(self) -> dict[str, bool | PointCheck]:
        """Each expression held to its derived form (arithmetic and the
        functions it needs, so no branch can hide between the points), then
        its defining identity at random points, phi2 of both signs:
        phi1(phi2) on the steering condition (3a) and on its branch (phi1 in
        (-pi, pi], on the side of phi2); tan_phi1 its tangent; hi =
        phi1(delta); lo = -delta; rho = b_k / l_w (40 digits)."""
        e = {n: getattr(self, n) for n in _FORMS}
        out: dict[str, bool | PointCheck] = {
            f"form of {n}": _form_holds(n, e[n]) for n in _FORMS}
        out.update({n: functools.partial(_holds, n, e) for n in (
            "phi1(phi2) on (3a)", "phi1(phi2) on its branch", "tan_phi1",
            "hi = phi1(delta)", "lo = -delta", "rho = b_k / l_w")})
        return out


def _form_holds(name: str, ex: sp.Expr) -> bool:
    syms, funcs = _FORMS[name]
    try:
        check_form(name, ex, syms, funcs)
    except ArithmeticError:
        return False
    return True


def _holds(name: str, e: dict[str, sp.Expr], rng: random.Random) -> bool:
    """The identity ``name`` of :meth:`SteeringRange.residuals` at two random
    points (phi2 of either sign)."""
    S = steering_reference()  # eq. (2), expr = 0
    for sign in (1, -1):
        p2 = sign * sp.Rational(rng.randint(1, 1560), 1000)
        d = sp.Rational(rng.randint(1, 1560), 1000)
        r = sp.Rational(rng.randint(1, 10_000), 1000)
        v = sp.N(e["phi1_of_phi2"].xreplace({phi2: p2, rho: r}), 40)
        if name == "phi1(phi2) on its branch":
            if not (v.is_number and v.is_real and abs(v) <= sp.pi
                    and sp.sign(v) == sign):
                return False
            continue
        if name == "phi1(phi2) on (3a)":
            c = S.xreplace({symbols.theta_e: v, symbols.theta_i: p2,
                            symbols.b: r * symbols.a})
        elif name == "tan_phi1":
            c = sp.tan(v) - e["tan_phi1"].xreplace({phi2: p2, rho: r})
        elif name == "hi = phi1(delta)":
            c = (e["hi"].xreplace({delta: d, rho: r})
                 - e["phi1_of_phi2"].xreplace({phi2: d, rho: r}))
        elif name == "lo = -delta":
            c = e["lo"].xreplace({delta: d}) + d
        else:  # rho = b_k / l_w
            c = e["rho_of_vehicle"].xreplace({kingpin_track: d, wheelbase: r}) - d / r
        c = sp.N(c, 40)
        if not (c.is_number and abs(c) <= _TOL):
            return False
    return True


def derive_range() -> SteeringRange:
    """Steps 3-4 (no cache): phi1 of phi2, and the range ends for delta."""
    S = sp.expand_trig(steering_condition())
    T = sp.Symbol("T", real=True)  # tan(phi1)
    lin = sp.expand(S.subs(sp.sin(phi1), T * sp.cos(phi1)) / sp.cos(phi1))
    (t_sol,) = sp.solve(lin, T)
    num, den = sp.fraction(sp.together(t_sol))
    if sp.simplify(den.subs(phi2, 0)) < 0:  # keep phi1 = 0 at phi2 = 0
        num, den = -num, -den
    phi1_of_phi2 = sp.atan2(num, den)
    return SteeringRange(phi1_of_phi2=phi1_of_phi2, tan_phi1=t_sol,
                         hi=phi1_of_phi2.subs(phi2, delta), lo=-delta,
                         rho_of_vehicle=kingpin_track / wheelbase)


check_range = SteeringRange.check_loaded  # the loaded-data check


@cache
def range_expressions() -> SteeringRange:
    """:func:`derive_range`, through the derivation cache (keyed by the
    deriving source; a loaded file is checked at a random point)."""
    from kinsym.design import derive as this

    return load(SteeringRange, "design-range", derive_range,
                (symbols, inspect.getmodule(steering_condition), this))


def range_ends() -> tuple[sp.Expr, sp.Expr]:
    """(lo, hi) of the phi1 range (rad) for the maximum inner angle delta."""
    e = range_expressions()
    return e.lo, e.hi
