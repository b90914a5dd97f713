"""The minimax certificate's formulas, derived (sympy): the steering error in
the design parameters (beta, a2) with a1 = 1, its derivatives, and the
transmission angle.

Step 1. f(phi1, phi2; beta, a2) = P cos(phi2) + Q sin(phi2) + R with P, Q, R
   of :mod:`kinsym.fourbar.derivation` (eq. 9a) and x = a2 sin(beta),
   y = a2 cos(beta) (eq. 8, a1 = 1); checked against the derived f of eq. (9a).
2. Its partials in phi1, phi2, beta, a2 (and those of P, Q, R in beta, a2)
   and the second ones in (phi1, phi2): by the implicit function theorem
   phi2' = -f_phi1 / f_phi2 and
   phi2'' = -(f_11 + 2 f_12 phi2' + f_22 phi2'^2) / f_phi2 along the linkage,
   d phi2 / d beta = -f_beta / f_phi2 and d phi2 / d a2 = -f_a2 / f_phi2.
3. The steering condition (3a) as phi2 = atan2(v, u) and its first two
   derivatives in phi1.
4. The transmission angle mu at C, between the coupler CB and the output arm
   CD (Freudenstein's definition): cos(mu) = (a3^2 + a4^2 - |BD|^2) /
   (2 a3 a4) with a4 = a2 and a3 of eq. (6), the law of cosines in BCD;
   checked against (B - C).(D - C) / (a3 a4) on the loop closure.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym import symbols
from kinsym.derived import Derivation, check_form, load
from kinsym.fourbar import derivation as fourbar_derivation
from kinsym.fourbar import derive_freudenstein
from kinsym.symbols import a1, a2, a3, a4, beta, phi1, phi2, rho, sigma1, sigma2

__all__ = ["MinimaxDerivation", "derive_minimax", "minimax_derivation",
           "check_minimax"]

_FIELDS = ("P", "Q", "R", "P_beta", "P_a2", "Q_beta", "Q_a2", "R_beta", "R_a2",
           "a3", "u", "v", "f", "f_phi1", "f_phi2", "f_beta",
           "f_a2", "f_11", "f_12", "f_22", "ideal_1", "ideal_2", "cos_mu",
           "Pn", "Qn", "Rn", "Pn_beta", "Pn_a2", "Qn_beta", "Qn_a2", "Rn_beta",
           "Rn_a2")


@dataclass(frozen=True)
class MinimaxDerivation(Derivation):
    """Fields: ``P, Q, R`` (phi1, beta, a2) with P cos phi2 + Q sin phi2 + R
    = f (eq. 9a) and their partials ``P_beta, ..., R_a2``; ``a3`` (eq. 6,
    a1 = 1); ``u, v`` with the steering phi2 = atan2(v, u) (3a); ``f`` and
    its partials ``f_phi1, f_phi2, f_beta, f_a2, f_11, f_12, f_22`` (1 = phi1,
    2 = phi2); ``ideal_1, ideal_2`` the first two phi1-derivatives of
    atan2(v, u); ``cos_mu`` the transmission angle's cosine (phi1, beta,
    a2); ``Pn, Qn, Rn`` = (P, Q, R) / a2 (every term of P, Q, R carries a2:
    the same direction and ratio R / |P, Q| for a2 > 0, without the common
    factor that widens their enclosures over a box) and their partials
    ``Pn_beta, ..., Rn_a2``."""

    SYMBOLS = (phi1, phi2, beta, a2, rho)

    P: sp.Expr
    Q: sp.Expr
    R: sp.Expr
    P_beta: sp.Expr
    P_a2: sp.Expr
    Q_beta: sp.Expr
    Q_a2: sp.Expr
    R_beta: sp.Expr
    R_a2: sp.Expr
    a3: sp.Expr
    u: sp.Expr
    v: sp.Expr
    f: sp.Expr
    f_phi1: sp.Expr
    f_phi2: sp.Expr
    f_beta: sp.Expr
    f_a2: sp.Expr
    f_11: sp.Expr
    f_12: sp.Expr
    f_22: sp.Expr
    ideal_1: sp.Expr
    ideal_2: sp.Expr
    cos_mu: sp.Expr
    Pn: sp.Expr
    Qn: sp.Expr
    Rn: sp.Expr
    Pn_beta: sp.Expr
    Pn_a2: sp.Expr
    Qn_beta: sp.Expr
    Qn_a2: sp.Expr
    Rn_beta: sp.Expr
    Rn_a2: sp.Expr

    def residuals(self) -> dict[str, sp.Expr | bool]:
        """Forms (arithmetic, sin and cos only), then the identities: f against
        the derived eq. (9a) and against P, Q, R; each partial against f
        differentiated; ideal_1, ideal_2 against atan2(v, u) differentiated;
        a3 against eq. (6); cos_mu on the loop closure against the angle
        between CB and CD."""
        e = {n: getattr(self, n) for n in _FIELDS}
        out: dict[str, sp.Expr | bool] = {f"form of {n}": _form_holds(n, ex)
                                          for n, ex in e.items()}
        f = e["f"]
        on_xy = {symbols.x: a2 * sp.sin(beta), symbols.y: a2 * sp.cos(beta)}
        out["f (eq. 9a)"] = f - derive_freudenstein.f_xy().xreplace(on_xy)
        out["f = P cos phi2 + Q sin phi2 + R"] = f - (
            e["P"] * sp.cos(phi2) + e["Q"] * sp.sin(phi2) + e["R"])
        for n in ("P", "Q", "R"):
            for var, tag in ((beta, "beta"), (a2, "a2")):
                out[f"{n}_{tag}"] = e[f"{n}_{tag}"] - sp.diff(e[n], var)
        for n in ("P", "Q", "R"):
            out[f"{n}n a2 = {n}"] = sp.expand(e[f"{n}n"] * a2 - e[n])
            for var, tag in ((beta, "beta"), (a2, "a2")):
                out[f"{n}n_{tag}"] = e[f"{n}n_{tag}"] - sp.diff(e[f"{n}n"], var)
        for name, var in (("f_phi1", phi1), ("f_phi2", phi2), ("f_beta", beta),
                          ("f_a2", a2)):
            out[name] = e[name] - sp.diff(f, var)
        out["f_11"] = e["f_11"] - sp.diff(f, phi1, 2)
        out["f_12"] = e["f_12"] - sp.diff(f, phi1, phi2)
        out["f_22"] = e["f_22"] - sp.diff(f, phi2, 2)
        ideal = sp.atan2(e["v"], e["u"])
        v0, u0 = fourbar_derivation.fourbar_derivation().phi2.args
        out["steering (3a): v"] = e["v"] - v0
        out["steering (3a): u"] = e["u"] - u0
        out["ideal_1"] = e["ideal_1"] - sp.diff(ideal, phi1)
        out["ideal_2"] = e["ideal_2"] - sp.diff(ideal, phi1, 2)
        # eq. (6): the loop closes straight ahead, on the root a3 = a1 at beta = 0
        out["a3 (eq. 6)"] = derive_freudenstein.loop_closure().subs(
            {a4: a2, sigma1: sp.pi / 2 - beta, sigma2: sp.pi / 2 + beta,
             a3: e["a3"], a1: 1})
        out["a3 = a1 at beta = 0"] = e["a3"].subs(beta, 0) == 1
        out["cos_mu on the loop closure"] = _cos_mu_residual(e["cos_mu"])
        return out


def _form_holds(name: str, ex: sp.Expr) -> bool:
    try:
        check_form(name, ex, {phi1, phi2, beta, a2, rho}, (sp.sin, sp.cos))
    except ArithmeticError:
        return False
    return True


def _points() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """B, C, D of Fig. 3 (A at the origin, a1 = 1, a4 = a2), in the wheel
    angles through eq. (7)."""
    sig = derive_freudenstein.sigma_of_phi()
    B = a2 * sp.Matrix([sp.cos(sig[sigma1]), sp.sin(sig[sigma1])])
    D = sp.Matrix([1, 0])
    C = D + a2 * sp.Matrix([sp.cos(sig[sigma2]), sp.sin(sig[sigma2])])
    return B, C, D


def _cos_mu_residual(cos_mu: sp.Expr) -> sp.Expr:
    """2 a3 a4 (cos_mu - (B - C).(D - C) / (a3 a4)) + (|C - B|^2 - a3^2), a4 =
    a2: zero identically, so cos_mu is the angle at C wherever the loop
    closes (|C - B| = |a3|)."""
    B, C, D = _points()
    a3v = derive_freudenstein.a3_straight_ahead().subs(a1, 1)
    dot = (B - C).dot(D - C)
    closure = (C - B).dot(C - B) - a3v**2
    return sp.expand(sp.cancel(2 * a3v * a2 * cos_mu) - 2 * dot + closure)


def derive_minimax() -> MinimaxDerivation:
    """Steps 1-4 of the module docstring (no cache)."""
    d = fourbar_derivation.fourbar_derivation()
    on_xy = {symbols.x: a2 * sp.sin(beta), symbols.y: a2 * sp.cos(beta)}
    P, Q, R = (sp.expand(k.xreplace(on_xy)) for k in (d.P, d.Q, d.R))
    f = sp.expand(P * sp.cos(phi2) + Q * sp.sin(phi2) + R)
    if d.phi2.func != sp.atan2:
        raise TypeError("phi2 of eq. (3a) is expected as atan2(v, u)")
    v, u = d.phi2.args
    ideal = sp.atan2(v, u)
    a3v = sp.expand(derive_freudenstein.a3_straight_ahead().subs(a1, 1))
    B, _C, D = _points()
    bd2 = sp.expand((B - D).dot(B - D))
    cos_mu = (a3v**2 + a2**2 - bd2) / (2 * a3v * a2)
    return MinimaxDerivation(
        P=P, Q=Q, R=R, P_beta=sp.diff(P, beta), P_a2=sp.diff(P, a2),
        Q_beta=sp.diff(Q, beta), Q_a2=sp.diff(Q, a2), R_beta=sp.diff(R, beta),
        R_a2=sp.diff(R, a2), a3=a3v, u=u, v=v, f=f,
        f_phi1=sp.diff(f, phi1), f_phi2=sp.diff(f, phi2), f_beta=sp.diff(f, beta),
        f_a2=sp.diff(f, a2), f_11=sp.diff(f, phi1, 2),
        f_12=sp.diff(f, phi1, phi2), f_22=sp.diff(f, phi2, 2),
        ideal_1=sp.simplify(sp.diff(ideal, phi1)),
        ideal_2=sp.simplify(sp.diff(ideal, phi1, 2)),
        cos_mu=sp.simplify(cos_mu.xreplace({a3: a3v, a4: a2})),
        **_normalised(P, Q, R))


def _normalised(P: sp.Expr, Q: sp.Expr, R: sp.Expr) -> dict[str, sp.Expr]:
    """(P, Q, R) / a2 and their partials in beta and a2."""
    out = {}
    for n, ex in (("P", P), ("Q", Q), ("R", R)):
        q, r = sp.div(sp.Poly(ex, a2), sp.Poly(a2, a2))
        if not r.is_zero:
            raise ArithmeticError(f"{n} of eq. (9a) has a term without a2")
        en = sp.expand(q.as_expr())
        out[f"{n}n"] = en
        out[f"{n}n_beta"] = sp.diff(en, beta)
        out[f"{n}n_a2"] = sp.diff(en, a2)
    return out


check_minimax = MinimaxDerivation.check_loaded  # the loaded-data check


@cache
def minimax_derivation() -> MinimaxDerivation:
    """:func:`derive_minimax` through the derivation cache (a loaded file is
    checked at random points)."""
    from kinsym.minimax import derive as this

    return load(MinimaxDerivation, "minimax", derive_minimax,
                (symbols, fourbar_derivation, derive_freudenstein, this))
