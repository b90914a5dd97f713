"""The general focal six-bar, eqs. (21)-(29), derived (Sec. 3.2).

Complex frame A = 0, D = d, S = s.  A spiral similarity about A, z1 =
mu_g e^{i varphi1}, sends S to S' = z1 s (eqs. 21-22, 24); the one about D,
z2 = nu e^{i varphi2}, must send S to the same S': d + z2 (s - d) = S', whence
z2, nu (eq. 27) and varphi2.  Equilateral example: S' on the perpendicular
bisector of AD (s = d/2) and S'F' = S'F'' = F'F''.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from kinsym.derived import Derivation
from kinsym.focal.derive_focal import d, s

__all__ = ["mu_g", "varphi1", "GeneralForm", "derive"]

mu_g, varphi1 = sp.symbols("mu_g varphi1", real=True)


@dataclass(frozen=True)
class GeneralForm(Derivation):
    """``S1`` = S' and ``z2`` = nu e^{i varphi2} in (mu_g, varphi1, s, d);
    the equilateral example: ``mu_eq`` = mu_g(varphi1) on the bisector,
    ``nu_eq`` and ``phi2_eq`` there, ``varphi1_eq`` and ``mu_g_eq`` at 60 deg."""

    SYMBOLS = (mu_g, varphi1, s, d)

    S1: sp.Expr
    z2: sp.Expr
    mu_eq: sp.Expr
    nu_eq: sp.Expr
    phi2_eq: sp.Expr
    varphi1_eq: sp.Expr
    mu_g_eq: sp.Expr

    def residuals(self):
        on_bisector = {s: d / 2, mu_g: self.mu_eq}
        z2 = sp.expand_complex(self.z2.subs(on_bisector))
        return {
            "common S' (eq. 27)": d + self.z2 * (s - d) - self.S1,
            "S' on the bisector": sp.re(sp.expand_complex(self.S1.subs(on_bisector)))
            - d / 2,
            "nu = |z2|": self.nu_eq**2 - (sp.re(z2) ** 2 + sp.im(z2) ** 2),
            "tan varphi2 = Im z2 / Re z2": sp.tan(self.phi2_eq) * sp.re(z2)
            - sp.im(z2),
            "Re z2 = 1 > 0": sp.re(z2) - 1,
            "angle F'S'F'' = 60 deg": self.varphi1_eq
            - self.phi2_eq.subs(varphi1, self.varphi1_eq) - sp.pi / 3,
            "mu_g at varphi1": self.mu_g_eq - self.mu_eq.subs(varphi1, self.varphi1_eq),
        }


def derive() -> GeneralForm:
    """Eqs. (22)-(29) and the equilateral example from their definitions."""
    S1 = mu_g * sp.exp(sp.I * varphi1) * s
    z2s = sp.Symbol("z2")
    (z2,) = sp.solve(sp.Eq(d + z2s * (s - d), S1), z2s)
    z2 = sp.simplify(z2)
    (mu_eq,) = sp.solve(sp.Eq(sp.re(sp.expand_complex(S1.subs(s, d / 2))), d / 2),
                        mu_g)
    z2_eq = sp.expand_complex(z2.subs({s: d / 2, mu_g: mu_eq}))
    nu_eq = sp.simplify(sp.sqrt(sp.re(z2_eq) ** 2 + sp.im(z2_eq) ** 2))
    # Re z2 > 0, so varphi2 = atan(Im/Re); atan(tan x) = x for |varphi1| < 90 deg
    phi2_eq = sp.atan(sp.simplify(sp.im(z2_eq) / sp.re(z2_eq))).replace(
        sp.atan(sp.tan(varphi1)), varphi1)
    # F'S'F'' is the angle varphi1 - varphi2 = 60 deg
    (ph,) = sp.solve(sp.Eq(varphi1 - phi2_eq, sp.pi / 3), varphi1)
    return GeneralForm(S1, z2, sp.simplify(mu_eq), nu_eq, phi2_eq, ph,
                       sp.simplify(mu_eq.subs(varphi1, ph)))
