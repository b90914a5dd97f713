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

import random
from functools import cache

import sympy as sp

from kinsym import cache as _cache
from kinsym import symbols
from kinsym.derived import check_form
from kinsym.fourbar import derive_steering
from kinsym.fourbar.derivation import steering_reference
from kinsym.symbols import kingpin_track, max_inner, phi1, phi2, rho, wheelbase

__all__ = ["derive_range", "range_expressions", "range_ends", "symmetry_residual",
           "delta", "check_range"]

delta = max_inner  # maximum inner-wheel angle (rad)


def symmetry_residual() -> sp.Expr:
    """S(-phi2, -phi1) - S(phi1, phi2), simplified: 0 (step 1)."""
    S = derive_steering.steering_condition()
    mirrored = S.subs({phi1: -phi2, phi2: -phi1}, simultaneous=True)
    return sp.simplify(sp.expand_trig(mirrored - S))


def derive_range() -> dict[str, sp.Expr]:
    """Steps 3-4 (no cache): phi1 of phi2, and the range ends for delta."""
    S = sp.expand_trig(derive_steering.steering_condition())
    T = sp.Symbol("T", real=True)  # tan(phi1)
    lin = sp.expand(S.subs(sp.sin(phi1), T * sp.cos(phi1)) / sp.cos(phi1))
    (t_sol,) = sp.solve(lin, T)
    num, den = sp.fraction(sp.together(t_sol))
    if sp.simplify(den.subs(phi2, 0)) < 0:  # keep phi1 = 0 at phi2 = 0
        num, den = -num, -den
    phi1_of_phi2 = sp.atan2(num, den)
    return {"phi1_of_phi2": phi1_of_phi2, "tan_phi1": t_sol,
            "hi": phi1_of_phi2.subs(phi2, delta), "lo": -delta,
            "rho_of_vehicle": kingpin_track / wheelbase}


_FORMS = {"phi1_of_phi2": ({phi2, rho}, (sp.atan2, sp.sin, sp.cos)),
          "tan_phi1": ({phi2, rho}, (sp.sin, sp.cos)),
          "hi": ({delta, rho}, (sp.atan2, sp.sin, sp.cos)),
          "lo": ({delta}, ()), "rho_of_vehicle": ({kingpin_track, wheelbase}, ())}
_TOL = 1e-30


def check_range(e: dict[str, sp.Expr], seed: int | None = None) -> None:
    """Every range expression against its defining identity at random points,
    phi2 of both signs (raise ArithmeticError): phi1(phi2) on the steering
    condition (3a) and on its branch (phi1 in (-pi, pi], on the side of
    phi2); tan_phi1 its tangent; hi = phi1(delta); lo = -delta;
    rho = b_k / l_w. Each is first held to its derived form
    (:func:`kinsym.derived.check_form`), so no branch can hide between the
    points. A fresh point per call unless ``seed`` is given."""
    if set(e) != set(_FORMS):
        raise ArithmeticError("the range expressions are not the derived set")
    for name, (syms, funcs) in _FORMS.items():
        check_form(name, e[name], syms, funcs)
    rng = random.Random(seed)
    S = steering_reference()  # eq. (2), expr = 0
    for sign in (1, -1):
        p2 = sign * sp.Rational(rng.randint(1, 1560), 1000)
        d = sp.Rational(rng.randint(1, 1560), 1000)
        r = sp.Rational(rng.randint(1, 10_000), 1000)
        v = sp.N(e["phi1_of_phi2"].xreplace({phi2: p2, rho: r}), 40)
        checks = {
            "phi1(phi2) on (3a)": S.xreplace({symbols.theta_e: v, symbols.theta_i: p2,
                                              symbols.b: r * symbols.a}),
            "tan_phi1": sp.tan(v) - e["tan_phi1"].xreplace({phi2: p2, rho: r}),
            "hi = phi1(delta)": e["hi"].xreplace({delta: d, rho: r})
            - e["phi1_of_phi2"].xreplace({phi2: d, rho: r}),
            "lo = -delta": e["lo"].xreplace({delta: d}) + d,
            "rho = b_k / l_w": e["rho_of_vehicle"].xreplace(
                {kingpin_track: d, wheelbase: r}) - d / r}
        bad = [k for k, c in checks.items() if not abs(sp.N(c, 40)) <= _TOL]
        if not (v.is_real and abs(v) <= sp.pi and sp.sign(v) == sign):
            bad.append("phi1(phi2) on its branch")
        if bad:
            raise ArithmeticError("range expressions fail: " + ", ".join(bad))


@cache
def range_expressions() -> dict[str, sp.Expr]:
    """:func:`derive_range`, through the derivation cache (keyed by the
    deriving source; loaded data pass :func:`check_range`)."""
    from kinsym.design import derive as this

    return _cache.cached_expressions("design-range", derive_range,
                                     (symbols, derive_steering, this),
                                     validate=check_range)


def range_ends() -> tuple[sp.Expr, sp.Expr]:
    """(lo, hi) of the phi1 range (rad) for the maximum inner angle delta."""
    e = range_expressions()
    return e["lo"], e["hi"]
