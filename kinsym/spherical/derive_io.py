"""The spherical four-bar's input-output equation (34) and what rests on it (Sec. 4.3).

Step 1 (Fig. 13): unit vectors of the joint axes, sphere centre at the origin.
Input axis e_T = z; output axis e_W = R_y(alpha1) z; input-link axis
u = R_z(Th) R_y(alpha2) z; output-link axis v = R_y(alpha1) R_z(Ga) R_y(alpha4) z.
Th = theta0 + theta and Ga = gamma0 + gamma are total angles, right-handed
about their axes (oriented by the common normal y).
Step 2 (eq. 34): the rigid coupler, u . v = cos(alpha3), divided by
sin(alpha2) sin(alpha4), is a polynomial in cos, sin of Th and Ga; its
coefficients are named k1..k4 (the paper's names and signs) and the
polynomial with those names is F(Th, Ga) of eq. (34).
Step 3: the planar limit alpha_i = eps a_i, eps -> 0, is Freudenstein's
equation (4) of Sec. 2 (imported from :mod:`kinsym.fourbar.derive_freudenstein`,
with sigma1 = Th, sigma2 = Ga).
Step 4: F = A cos(Ga) + B sin(Ga) + C (output from input) and the same in Th;
the discriminants as quadratics in x = cos(angle) give the crank conditions.
Step 5: alpha2, alpha4, cos(alpha3) back from (k1, k2, k4) and alpha1.
Step 6 (eqs. 35-36): F is linear in (k1, k2, k4) at fixed k3 = cos(alpha1).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym import symbols
from kinsym.derived import Derivation
from kinsym.fourbar import derive_freudenstein

__all__ = [
    "alpha1", "alpha2", "alpha3", "alpha4", "k1", "k2", "k3", "k4", "Th", "Ga",
    "eps", "x_", "unit_vectors", "IOEquation", "PositionForm", "Mobility",
    "Inversion", "Regressors", "derive_io", "derive_position", "derive_mobility",
    "derive_inversion", "derive_regressors", "printed_k", "printed_34",
    "printed_mobility",
]

alpha1, alpha2, alpha3, alpha4 = sp.symbols("alpha1:5", positive=True)
ALPHAS = (alpha1, alpha2, alpha3, alpha4)
k1, k2, k3, k4 = sp.symbols("k1:5", real=True)
KS = (k1, k2, k3, k4)
Th, Ga = sp.symbols("Theta Gamma", real=True)  # theta0 + theta, gamma0 + gamma
eps = sp.Symbol("epsilon", positive=True)
x_ = sp.Symbol("x", real=True)  # cos of the input (or output) total angle
_cT, _sT, _cG, _sG = sp.symbols("cT sT cG sG")
_TRIG = {sp.cos(Th): _cT, sp.sin(Th): _sT, sp.cos(Ga): _cG, sp.sin(Ga): _sG}
#: Monomial (cT, sT, cG, sG) -> the name eq. (34) gives its coefficient.
K_OF_MONOMIAL = {(0, 0, 0, 0): k1, (1, 0, 0, 0): k2, (1, 0, 1, 0): k3,
                 (0, 0, 1, 0): -k4}


def _ry(t):
    return sp.Matrix([[sp.cos(t), 0, sp.sin(t)], [0, 1, 0], [-sp.sin(t), 0, sp.cos(t)]])


def _rz(t):
    return sp.Matrix([[sp.cos(t), -sp.sin(t), 0], [sp.sin(t), sp.cos(t), 0], [0, 0, 1]])


def unit_vectors() -> dict[str, sp.Matrix]:
    """Step 1: the four joint axes eT, eW, u, v (definitions)."""
    z = sp.Matrix([0, 0, 1])
    return {"eT": z, "eW": _ry(alpha1) * z, "u": _rz(Th) * _ry(alpha2) * z,
            "v": _ry(alpha1) * _rz(Ga) * _ry(alpha4) * z}


def _dot(p: sp.Matrix, q: sp.Matrix) -> sp.Expr:
    return sp.expand((p.T * q)[0])


@cache  # sympy expressions are immutable: one derivation per process
def planar_freudenstein() -> sp.Expr:
    """Eq. (4)-(5) of Sec. 2 in the link lengths, sigma1 = Th, sigma2 = Ga."""
    fr = derive_freudenstein.freudenstein().subs(derive_freudenstein.freudenstein_k())
    return fr.subs({symbols.sigma1: Th, symbols.sigma2: Ga})


def _planar() -> dict[sp.Symbol, sp.Expr]:
    return {al: eps * ai for al, ai in zip(
        ALPHAS, (symbols.a1, symbols.a2, symbols.a3, symbols.a4), strict=True)}


@dataclass(frozen=True)
class IOEquation(Derivation):
    """``closure`` = u.v - cos(alpha3); ``F_alpha`` = closure/(sin a2 sin a4);
    ``k``: k1..k4 in the alphas; ``F``: eq. (34) in (Th, Ga, k1..k4);
    ``planar_k``: k1..k4 as eps -> 0; ``F0``: F there."""

    SYMBOLS = (Th, Ga, *ALPHAS, *KS, symbols.a1, symbols.a2, symbols.a3, symbols.a4)

    closure: sp.Expr
    F_alpha: sp.Expr
    k: tuple[sp.Expr, ...]
    F: sp.Expr
    planar_k: tuple[sp.Expr, ...]
    F0: sp.Expr

    def residuals(self):
        uv = unit_vectors()
        poly = sp.Poly(self.F.subs(_TRIG), _cT, _sT, _cG, _sG)
        return {
            "closure is u.v - cos(alpha3)": self.closure
            - (_dot(uv["u"], uv["v"]) - sp.cos(alpha3)),
            "F_alpha": self.F_alpha * sp.sin(alpha2) * sp.sin(alpha4) - self.closure,
            "F(k(alpha)) = F_alpha": self.F.subs(dict(zip(KS, self.k, strict=True)))
            - self.F_alpha,
            "coefficients not named k are numbers": all(
                c.is_number for mon, c in poly.terms() if mon not in K_OF_MONOMIAL),
            "planar F0": self.F.subs(dict(zip(KS, self.planar_k, strict=True)))
            - self.F0,
            "planar limit = -Freudenstein (eq. 4)": self.F0 + planar_freudenstein(),
        }


def derive_io() -> IOEquation:
    """Steps 1-3."""
    uv = unit_vectors()
    closure = _dot(uv["u"], uv["v"]) - sp.cos(alpha3)
    F_alpha = sp.expand(closure / (sp.sin(alpha2) * sp.sin(alpha4)))
    poly = sp.Poly(F_alpha.subs(_TRIG), _cT, _sT, _cG, _sG)
    k_of = {}
    F = sp.Integer(0)
    for mon, cf in poly.terms():
        term = sp.Mul(*(g**e for g, e in zip((_cT, _sT, _cG, _sG), mon, strict=True)))
        name = K_OF_MONOMIAL.get(mon)
        if name is None:
            F += sp.simplify(cf) * term
        else:
            sign, ks = name.as_coeff_Mul()
            k_of[ks] = sp.simplify(cf / sign)
            F += name * term
    F = F.subs({v: k for k, v in _TRIG.items()})
    ks = tuple(k_of[k] for k in KS)
    lim = tuple(sp.limit(e.subs(_planar()), eps, 0) for e in ks)
    F0 = F.subs(dict(zip(KS, lim, strict=True)))
    return IOEquation(closure, F_alpha, ks, F, lim, F0)


@dataclass(frozen=True)
class PositionForm(Derivation):
    """F = A cos(Ga) + B sin(Ga) + C (``A``, ``B``, ``C`` in Th, k) and
    F = Ai cos(Th) + Bi sin(Th) + Ci (in Ga, k)."""

    SYMBOLS = (Th, Ga, *KS)

    F: sp.Expr
    A: sp.Expr
    B: sp.Expr
    C: sp.Expr
    Ai: sp.Expr
    Bi: sp.Expr
    Ci: sp.Expr

    def residuals(self):
        return {
            "output form": self.A * sp.cos(Ga) + self.B * sp.sin(Ga) + self.C - self.F,
            "input form": self.Ai * sp.cos(Th) + self.Bi * sp.sin(Th) + self.Ci
            - self.F,
            "A, B, C free of Ga": not any(e.has(Ga) for e in (self.A, self.B, self.C)),
            "Ai, Bi, Ci free of Th": not any(
                e.has(Th) for e in (self.Ai, self.Bi, self.Ci)),
        }


def _collect(F: sp.Expr, angle: sp.Symbol) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    c, s = sp.cos(angle), sp.sin(angle)
    A, B = F.coeff(c), F.coeff(s)
    return A, B, sp.expand(F - A * c - B * s)


def derive_position(io: IOEquation) -> PositionForm:
    """Step 4: eq. (34) collected in the output, then in the input."""
    F = sp.expand(io.F)
    return PositionForm(F, *_collect(F, Ga), *_collect(F, Th))


@dataclass(frozen=True)
class Mobility(Derivation):
    """g(x) = -(A^2 + B^2 - C^2) at cos = x, sin^2 = 1 - x^2, for the input
    (``g_in``) and the output (``g_out``); ``ends``: g_in(1), g_in(-1),
    g_out(1), g_out(-1); ``lead_in``, ``lead_out``: coefficients of x^2 (a
    positive one makes g convex, so the angle turns fully iff both ends <= 0).
    """

    SYMBOLS = (Th, Ga, *KS, x_)

    disc_in: sp.Expr
    disc_out: sp.Expr
    g_in: sp.Expr
    g_out: sp.Expr
    ends: tuple[sp.Expr, ...]
    lead_in: sp.Expr
    lead_out: sp.Expr

    def residuals(self):
        gi, go = sp.Poly(self.g_in, x_), sp.Poly(self.g_out, x_)
        return {
            "g_in(cos Th) = -disc_in": self.g_in.subs(x_, sp.cos(Th)) + self.disc_in,
            "g_out(cos Ga) = -disc_out": self.g_out.subs(x_, sp.cos(Ga))
            + self.disc_out,
            "quadratics": gi.degree() == 2 and go.degree() == 2,
            "leads": (self.lead_in - gi.LC(), self.lead_out - go.LC()) == (0, 0),
            "ends": tuple(self.ends) == tuple(
                sp.factor(g.subs(x_, e)) for g in (self.g_in, self.g_out)
                for e in (1, -1)),
        }


def derive_mobility(pos: PositionForm) -> Mobility:
    """Step 4: the real-root discriminants as quadratics in x = cos(angle)."""
    di = sp.expand(pos.A**2 + pos.B**2 - pos.C**2)
    do = sp.expand(pos.Ai**2 + pos.Bi**2 - pos.Ci**2)
    g_in, g_out = (sp.expand(-e.subs(sp.sin(t) ** 2, 1 - sp.cos(t) ** 2)
                             .subs(sp.cos(t), x_)) for e, t in ((di, Th), (do, Ga)))
    ends = tuple(sp.factor(g.subs(x_, e)) for g in (g_in, g_out) for e in (1, -1))
    return Mobility(di, do, g_in, g_out, ends, sp.Poly(g_in, x_).LC(),
                    sp.Poly(g_out, x_).LC())


@dataclass(frozen=True)
class Inversion(Derivation):
    """alpha2, alpha4 in (0, pi) and cos(alpha3) from (k1, k2, k4, alpha1)."""

    SYMBOLS = (*ALPHAS, *KS)

    k: tuple[sp.Expr, ...]
    alpha2: sp.Expr
    alpha4: sp.Expr
    cos_alpha3: sp.Expr

    def residuals(self):
        back = {alpha2: self.alpha2, alpha4: self.alpha4}
        k1_ = self.k[0].subs(sp.cos(alpha3), sp.Symbol("c3")).subs(back)
        return {"k4 at alpha2": self.k[3].subs(back) - k4,
                "k2 at alpha4": self.k[1].subs(back) - k2,
                "k1 at cos(alpha3)": k1_.subs(sp.Symbol("c3"), self.cos_alpha3) - k1}


def derive_inversion(io: IOEquation) -> Inversion:
    """Step 5: k4 = sin(alpha1) cot(alpha2) and k2 = sin(alpha1) cot(alpha4)
    are monotone on (0, pi), so with sin(alpha1) > 0, alpha = atan2(sin(alpha1),
    sin(alpha1) cot(alpha)); then the k1 definition is linear in cos(alpha3)."""
    X, c3 = sp.Symbol("X", real=True), sp.Symbol("c3", real=True)
    al = []
    for kk, al_i, kdef in ((k4, alpha2, io.k[3]), (k2, alpha4, io.k[1])):
        (cot,) = sp.solve(sp.Eq(kk, kdef.subs(sp.tan(al_i), 1 / X)), X)
        al.append(sp.atan2(sp.sin(alpha1), sp.sin(alpha1) * cot))
    (cos_a3,) = sp.solve(sp.Eq(k1, io.k[0].subs(sp.cos(alpha3), c3)), c3)
    return Inversion(io.k, al[0], al[1],
                     cos_a3.subs({alpha2: al[0], alpha4: al[1]}))


@dataclass(frozen=True)
class Regressors(Derivation):
    """F = phi . (k1, k2, k4) - b0: the least-squares rows of eqs. (35)-(36)."""

    SYMBOLS = (Th, Ga, *KS)

    F: sp.Expr
    phi: tuple[sp.Expr, ...]
    b0: sp.Expr

    def residuals(self):
        lin = sum(p * k for p, k in zip(self.phi, (k1, k2, k4), strict=True))
        return {"F linear in k1, k2, k4": self.F - (lin - self.b0),
                "rows free of k1, k2, k4": not any(
                    e.has(k1, k2, k4) for e in (*self.phi, self.b0))}


def derive_regressors(io: IOEquation) -> Regressors:
    """Step 6."""
    phi = tuple(sp.diff(io.F, kk) for kk in (k1, k2, k4))
    return Regressors(io.F, phi, sp.expand(-io.F.subs({k1: 0, k2: 0, k4: 0})))


def printed_34() -> sp.Expr:
    """Eq. (34) as printed, with Th, Ga the total angles (reference only)."""
    return (k1 + k2 * sp.cos(Th) + k3 * sp.cos(Th) * sp.cos(Ga) - k4 * sp.cos(Ga)
            + sp.sin(Ga) * sp.sin(Th))


def printed_k() -> dict[str, sp.Expr]:
    """The k-definitions as printed under eq. (34) (reference only)."""
    s, c = sp.sin, sp.cos
    return {
        "k1": (c(alpha1) * c(alpha2) * c(alpha4) - c(alpha3)) / (s(alpha2) * s(alpha4)),
        "k2": s(alpha1) * c(alpha4) / s(alpha4),
        "k3": c(alpha1),
        "k4": s(alpha1) * c(alpha2) / s(alpha2),
    }


def printed_mobility() -> tuple[sp.Expr, sp.Expr]:
    """Zheng and Angeles' input-crank conditions as printed in Sec. 4.3."""
    return (k2 + k1) ** 2 - (k3 - k4) ** 2, (k2 - k1) ** 2 - (k3 + k4) ** 2
