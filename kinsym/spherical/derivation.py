"""Sec. 4 derived from the geometry (sympy only; numeric code lambdifies these).

Step 1 (Fig. 2, eq. 31): rear axle on y = 0, front axle on y = a, kingpins at
x = -b/2 (wheel 1) and x = +b/2 (wheel 2). The wheel axis through kingpin 1,
steered by phi1, meets the rear-axle line at the turning centre x = R.
Step 2 (eq. 32): kappa = 1/R; inverse phi1(kappa). Wheel 2 through the same
centre gives the steering condition (3a).
Step 3 (eq. 34): unit vectors on the sphere. Input axis e_T = z; output axis
e_W = R_y(alpha1) z; input-link axis u = R_z(Th) R_y(alpha2) z; output-link
axis v = R_y(alpha1) R_z(Ga) R_y(alpha4) z; the coupler is rigid:
u . v = cos(alpha3). Th = theta0 + theta and Ga = gamma0 + gamma are total
angles, both right-handed about their axes (oriented by the common normal y).
Dividing by sin(alpha2) sin(alpha4) gives eq. (34) and k1..k4.
Step 4: the planar limit alpha_i = eps * a_i, eps -> 0, gives Freudenstein (4).
Step 5: eq. (34) as A cos(Ga) + B sin(Ga) + C = 0 (position analysis) and the
same in Th; the real-root discriminants give the mobility (crank) conditions.
Step 6: transmission angle mu at the coupler-output joint V (Sutherland-Roth
index = |sin mu|) and its closed-form mean of sin^2 over an input interval.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from kinsym.symbols import a, b, phi1, rho

__all__ = [
    "alpha1", "alpha2", "alpha3", "alpha4", "k1", "k2", "k3", "k4",
    "Th", "Ga", "kappa", "R_sym", "eps",
    "vehicle", "unit_vectors", "io_equation", "k_definitions", "printed_k",
    "planar_limit", "position_coefficients", "mobility", "transmission",
    "inverse_k", "regressors",
]

alpha1, alpha2, alpha3, alpha4 = sp.symbols("alpha1:5", positive=True)
k1, k2, k3, k4 = sp.symbols("k1:5", real=True)
Th, Ga = sp.symbols("Theta Gamma", real=True)  # theta0 + theta, gamma0 + gamma
kappa = sp.Symbol("kappa", real=True)
R_sym = sp.Symbol("R", real=True)
eps = sp.Symbol("epsilon", positive=True)
x_ = sp.Symbol("x", real=True)  # cos of the input (or output) total angle


def _ry(t):
    return sp.Matrix([[sp.cos(t), 0, sp.sin(t)], [0, 1, 0], [-sp.sin(t), 0, sp.cos(t)]])


def _rz(t):
    return sp.Matrix([[sp.cos(t), -sp.sin(t), 0], [sp.sin(t), sp.cos(t), 0], [0, 0, 1]])


@cache
def vehicle() -> dict[str, sp.Expr]:
    """Steps 1-2: R (eq. 31, derived), kappa (eq. 32, derived), printed (32)."""
    X = sp.Symbol("X", real=True)
    # wheel-1 axis from (-b/2, a) to (X, 0): tan(phi1) = a / (X + b/2)
    R = sp.solve(sp.Eq(sp.tan(phi1) * (X + b / 2), a), X)[0]
    curv = sp.together(1 / R)
    # wheel 2 at +b/2 through the same centre: cot(phi2) = (R - b/2)/a
    cot_phi2 = sp.expand((R - b / 2) / a)
    phi1_of_kappa = sp.atan(sp.solve(sp.Eq(kappa, curv.subs(sp.tan(phi1), x_)), x_)[0])
    return {
        "R": R,
        "kappa": curv,
        "cot_phi2": cot_phi2,
        "phi1_of_kappa": phi1_of_kappa,
        "printed_32": (2 * a - b * sp.tan(phi1)) / (2 * sp.tan(phi1)),
        "printed_31": a / sp.tan(phi1) - b / 2,
        "rho": rho,
    }


@cache
def unit_vectors() -> dict[str, sp.Matrix]:
    """Step 3: unit vectors of the four joint axes (sphere centre at origin)."""
    z = sp.Matrix([0, 0, 1])
    return {
        "eT": z,
        "eW": _ry(alpha1) * z,
        "u": _rz(Th) * _ry(alpha2) * z,
        "v": _ry(alpha1) * _rz(Ga) * _ry(alpha4) * z,
    }


@cache
def io_equation() -> dict[str, sp.Expr]:
    """Step 3: F(Th, Ga) of eq. (34) and k1..k4 read off its coefficients."""
    uv = unit_vectors()
    closure = sp.expand((uv["u"].T * uv["v"])[0] - sp.cos(alpha3))
    F = sp.expand(closure / (sp.sin(alpha2) * sp.sin(alpha4)))
    cT, sT, cG, sG = sp.symbols("cT sT cG sG")
    poly = sp.Poly(
        F.subs({sp.cos(Th): cT, sp.sin(Th): sT, sp.cos(Ga): cG, sp.sin(Ga): sG}),
        cT, sT, cG, sG,
    )
    coeff = {m: sp.simplify(c)
             for m, c in zip(poly.monoms(), poly.coeffs(), strict=True)}
    ks = {
        "k1": coeff.get((0, 0, 0, 0), 0),
        "k2": coeff.get((1, 0, 0, 0), 0),
        "k3": coeff.get((1, 0, 1, 0), 0),
        "k4": -coeff.get((0, 0, 1, 0), 0),
        "sin_sin": coeff.get((0, 1, 0, 1), 0),
    }
    known = {(0, 0, 0, 0), (1, 0, 0, 0), (1, 0, 1, 0), (0, 0, 1, 0), (0, 1, 0, 1)}
    ks["other_terms"] = sp.Integer(len(set(coeff) - known))
    ks["F_alpha"] = F
    ks["F_k"] = (k1 + k2 * sp.cos(Th) + k3 * sp.cos(Th) * sp.cos(Ga)
                 - k4 * sp.cos(Ga) + sp.sin(Ga) * sp.sin(Th))
    ks["closure"] = closure
    return ks


def k_definitions() -> dict[str, sp.Expr]:
    """k1..k4 as derived (Step 3)."""
    e = io_equation()
    return {n: e[n] for n in ("k1", "k2", "k3", "k4")}


def printed_k() -> dict[str, sp.Expr]:
    """The k-definitions as printed under eq. (34) (reference only)."""
    s, c = sp.sin, sp.cos
    return {
        "k1": (c(alpha1) * c(alpha2) * c(alpha4) - c(alpha3)) / (s(alpha2) * s(alpha4)),
        "k2": s(alpha1) * c(alpha4) / s(alpha4),
        "k3": c(alpha1),
        "k4": s(alpha1) * c(alpha2) / s(alpha2),
    }


@cache
def planar_limit() -> dict[str, sp.Expr]:
    """Step 4: alpha_i = eps a_i, leading order in eps of the k's and of F."""
    from kinsym.symbols import a1, a2, a3, a4

    sub = {alpha1: eps * a1, alpha2: eps * a2, alpha3: eps * a3, alpha4: eps * a4}
    lim = {n: sp.limit(e.subs(sub), eps, 0) for n, e in k_definitions().items()}
    F0 = (lim["k1"] + lim["k2"] * sp.cos(Th) + lim["k3"] * sp.cos(Th) * sp.cos(Ga)
          - lim["k4"] * sp.cos(Ga) + sp.sin(Ga) * sp.sin(Th))
    # eq. (4)-(5) with sigma1 = Th (input link a2), sigma2 = Ga (output link a4)
    fr = ((a1**2 + a2**2 - a3**2 + a4**2) / (2 * a2 * a4) + a1 / a2 * sp.cos(Ga)
          - a1 / a4 * sp.cos(Th) - sp.cos(Th - Ga))
    return {**lim, "F0": F0, "freudenstein": fr}


@cache
def position_coefficients() -> dict[str, sp.Expr]:
    """Step 5: F = A cos(Ga) + B sin(Ga) + C (output given input) and
    F = A' cos(Th) + B' sin(Th) + C' (input given output)."""
    F = io_equation()["F_k"]
    cG, sG, cT, sT = sp.cos(Ga), sp.sin(Ga), sp.cos(Th), sp.sin(Th)
    Fe = sp.expand(F)
    out = {
        "A": Fe.coeff(cG), "B": Fe.coeff(sG),
        "C": sp.expand(Fe - Fe.coeff(cG) * cG - Fe.coeff(sG) * sG),
        "Ai": Fe.coeff(cT), "Bi": Fe.coeff(sT),
        "Ci": sp.expand(Fe - Fe.coeff(cT) * cT - Fe.coeff(sT) * sT),
    }
    out["disc_in"] = sp.expand(out["A"] ** 2 + out["B"] ** 2 - out["C"] ** 2)
    out["disc_out"] = sp.expand(out["Ai"] ** 2 + out["Bi"] ** 2 - out["Ci"] ** 2)
    return out


@cache
def mobility() -> dict[str, sp.Expr]:
    """Step 5: g(x) = -disc as a quadratic in x = cos(angle) (convex, so its
    maximum on [-1, 1] is at an end): input crank iff g_in(+-1) <= 0."""
    pc = position_coefficients()
    g_in = sp.expand(-pc["disc_in"].subs(sp.sin(Th) ** 2, 1 - sp.cos(Th) ** 2)
                     .subs(sp.cos(Th), x_))
    g_out = sp.expand(-pc["disc_out"].subs(sp.sin(Ga) ** 2, 1 - sp.cos(Ga) ** 2)
                      .subs(sp.cos(Ga), x_))
    return {
        "g_in": g_in, "g_out": g_out,
        "lead_in": sp.Poly(g_in, x_).LC(), "lead_out": sp.Poly(g_out, x_).LC(),
        "in_plus": sp.factor(g_in.subs(x_, 1)),
        "in_minus": sp.factor(g_in.subs(x_, -1)),
        "out_plus": sp.factor(g_out.subs(x_, 1)),
        "out_minus": sp.factor(g_out.subs(x_, -1)),
        "printed_in_1": (k2 + k1) ** 2 - (k3 - k4) ** 2,
        "printed_in_2": (k2 - k1) ** 2 - (k3 + k4) ** 2,
    }


@cache
def transmission() -> dict[str, sp.Expr]:
    """Step 6 (see :func:`_derive_transmission`), cached on disk: the symbolic
    integral takes seconds."""
    import sys

    from kinsym.cache import cached_expressions

    return cached_expressions("spherical-transmission", _derive_transmission,
                              (sys.modules[__name__],))


def _derive_transmission() -> dict[str, sp.Expr]:
    """Step 6: cos(mu) at V from (v x u).(v x w) = u.w - (v.w)(u.v) (Lagrange),
    with u.v = cos(alpha3) (closure) and v.w = cos(alpha4); and the closed-form
    mean of sin^2(mu) over Th in [t_a, t_b]."""
    uv = unit_vectors()
    u_w = sp.simplify((uv["u"].T * uv["eW"])[0])
    v_w = sp.simplify((uv["v"].T * uv["eW"])[0])
    cos_mu = (u_w - sp.cos(alpha3) * sp.cos(alpha4)) / (sp.sin(alpha3) * sp.sin(alpha4))
    ta, tb = sp.symbols("t_a t_b", real=True)
    mean_sin2 = sp.simplify(sp.integrate(1 - cos_mu**2, (Th, ta, tb)) / (tb - ta))
    return {"u_w": u_w, "v_w": v_w, "cos_mu": cos_mu, "quality": mean_sin2,
            "t_a": ta, "t_b": tb}


@cache
def inverse_k() -> dict[str, sp.Expr]:
    """alpha2, alpha4 in (0, pi) and cos(alpha3) from (k1, k2, k4) and alpha1:
    k4 = sin(alpha1) cot(alpha2) and k2 = sin(alpha1) cot(alpha4) (Step 3) are
    monotone in (0, pi); then the k1 definition is linear in cos(alpha3)."""
    ks = k_definitions()
    c3 = sp.Symbol("c3", real=True)
    cos_a3 = sp.solve(sp.Eq(k1, ks["k1"].subs(sp.cos(alpha3), c3)), c3)[0]
    cot2 = sp.solve(sp.Eq(k4, ks["k4"]), sp.cot(alpha2)) or [k4 / sp.sin(alpha1)]
    al2, al4 = sp.atan2(sp.sin(alpha1), k4), sp.atan2(sp.sin(alpha1), k2)
    return {
        "cos_alpha3_k": cos_a3.subs({alpha2: al2, alpha4: al4}),
        # atan2(sin a1, k4) = acot(k4 / sin a1) on (0, pi); checked in the tests
        "alpha2": sp.atan2(sp.sin(alpha1), k4),
        "alpha4": sp.atan2(sp.sin(alpha1), k2),
        "cos_alpha3": cos_a3,
        "cot_alpha2": cot2[0],
    }


@cache
def regressors() -> dict[str, sp.Expr]:
    """eq. (34) is linear in (k1, k2, k4) once k3 = cos(alpha1) is fixed:
    F = phi . (k1, k2, k4) - b0, the least-squares rows of eqs. (35)-(36)."""
    F = io_equation()["F_k"]
    phi = [sp.diff(F, kk) for kk in (k1, k2, k4)]
    b0 = sp.expand(-F.subs({k1: 0, k2: 0, k4: 0}))
    rest = sp.expand(F - sum(p * kk for p, kk in zip(phi, (k1, k2, k4), strict=True))
                     + b0)
    return {"phi": phi, "b0": b0, "rest": rest}
