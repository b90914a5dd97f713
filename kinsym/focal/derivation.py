"""Sec. 3's derivation as one validated object (cached on disk).

:func:`derivation` returns a :class:`FocalDerivation`: ``equivalent``
(Sec. 3.1, :mod:`kinsym.focal.derive_focal`), ``general`` (Sec. 3.2,
:mod:`kinsym.focal.derive_general`) and ``sin_beta`` (eq. 6 of Sec. 2 solved
for sin(beta) in the link names of Fig. 7).  It is validated once, whether it
was derived or loaded; its results are read by name, e.g.
``derivation().equivalent.r2`` (eq. 20).  The printed forms are references
for comparison only.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym import symbols
from kinsym.derived import Derivation, load
from kinsym.focal import derive_focal, derive_general
from kinsym.focal.derive_focal import (
    a,
    b,
    c,
    d,
    kappa,
    lambda_,
    m,
    mu,
    n,
    p,
    printed_19a,
    printed_20,
    q,
    s,
    u,
    v,
)
from kinsym.fourbar import derive_freudenstein

__all__ = [
    "a", "b", "c", "d", "s", "m", "n", "p", "q", "lambda_", "mu", "kappa", "u", "v",
    "a3", "FocalDerivation", "derivation", "printed_19a", "printed_20",
]

a3 = sp.Symbol("a3", real=True)  # signed coupler (Sec. 2): -c crossed, +c open


@dataclass(frozen=True)
class FocalDerivation(Derivation):
    """Sec. 3 derived: the focal equivalent, its general form and eq. (6)."""

    SYMBOLS = (a, a3, d)

    equivalent: derive_focal.FocalEquivalent
    general: derive_general.GeneralForm
    sin_beta: sp.Expr  # in (a, a3, d)

    def residuals(self):
        eq6 = derive_freudenstein.a3_straight_ahead().subs(
            {symbols.a1: d, symbols.a2: a})
        return {"eq. (6)": eq6.subs(sp.sin(symbols.beta), self.sin_beta) - a3}

    def spot_residuals(self):
        # eq. (6) without solving it again: the loop closure holds in the
        # symmetric straight-ahead pose (sigma1 = pi/2 - beta, sigma2 = pi/2 +
        # beta, a2 = a4), on the root that has beta = 0 at a3 = a1 (the
        # closure alone fixes a3 only up to sign)
        s1, s2, be = (symbols.sigma1, symbols.sigma2, symbols.beta)
        lc = derive_freudenstein.loop_closure().subs(
            {symbols.a4: symbols.a2, s1: sp.pi / 2 - be, s2: sp.pi / 2 + be})
        lc = sp.expand_trig(lc).subs({symbols.a1: d, symbols.a2: a,
                                      symbols.a3: a3})
        sb = self.sin_beta
        return {"eq. (6)": lc.subs({sp.sin(be): sb,
                                    sp.cos(be): sp.sqrt(1 - sb**2)}),
                "eq. (6): beta = 0 at a3 = a1": sb.subs(a3, d)}


def _derive() -> FocalDerivation:
    eq6 = derive_freudenstein.a3_straight_ahead().subs({symbols.a1: d, symbols.a2: a})
    (sb,) = sp.solve(sp.Eq(eq6.subs(sp.sin(symbols.beta), symbols.x), a3), symbols.x)
    return FocalDerivation(derive_focal.derive(), derive_general.derive(), sb)


@cache
def derivation() -> FocalDerivation:
    """The validated Sec. 3 derivation (from the disk cache when warm)."""
    return load(FocalDerivation, "focal", _derive,
                (symbols, derive_freudenstein, derive_focal, derive_general,
                 sys.modules[__name__]))

