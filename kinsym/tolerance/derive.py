"""The steering error of the built linkages and its partials (sympy).

Hardpoint frame: ground plane in metres, x lateral (positive right), y forward,
left kingpin K_L, right kingpin K_R on the axle line y = 0; a wheel angle is
positive counter-clockwise seen from above (a left turn, where the left wheel
is inner). A wheel's arm end is given at the wheel's zero (straight ahead) and
turns rigidly with the wheel about its kingpin.

Trapezoid (the four-bar of Sec. 2 as built)::

        A_L o------- tie rod L -------o A_R
             \\                       /
              \\ arm                 / arm
               o K_L               o K_R          (y = 0)

    loop  g = |A_L(dL) - A_R(dR)|^2 - L^2 = 0

Focal six-bar (Sec. 3, Fig. 7) with pivots A (= K_L), S, D (= K_R)::

    loops g1 = |F(tF) - P(dL)|^2 - p^2 = 0,   F = S + r e(tF)
          g2 = |Q(dR) - F(tF)|^2 - q^2 = 0

The wanted right-wheel angle is the one whose axis meets the left wheel's on
the rear axle y = -l (the steering condition, eq. 3a, at the hardpoints as
made; l the wheelbase). The steering error e = dR - dR_ideal; its partials come
from implicit differentiation of the loop equations (implicit function
theorem: d(unknowns)/dp = -g_u^-1 g_p), never from differences.
"""

from __future__ import annotations

import functools
import random
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from kinsym.derived import Derivation, PointCheck, kernel, load

__all__ = ["TRAPEZOID_HARDPOINTS", "TRAPEZOID_LINKS", "SIXBAR_HARDPOINTS",
           "SIXBAR_LINKS", "Trapezoid", "SixBar", "trapezoid", "sixbar",
           "dL", "dR", "tF", "wheelbase"]

dL, dR, tF = sp.symbols("delta_L delta_R theta_F", real=True)
wheelbase = sp.Symbol("l", positive=True)

#: dimension names and their symbols, hardpoint and link-length bases
TRAPEZOID_HARDPOINTS = ("K_L.x", "K_L.y", "K_R.x", "K_R.y", "A_L.x", "A_L.y",
                        "A_R.x", "A_R.y", "tie_rod")
TRAPEZOID_LINKS = ("track", "arm_L", "arm_R", "beta_L", "beta_R", "tie_rod")
SIXBAR_HARDPOINTS = ("A.x", "A.y", "S.x", "S.y", "D.x", "D.y", "P.x", "P.y",
                     "Q.x", "Q.y", "SF (r)", "PF (p)", "QF (q)")
SIXBAR_LINKS = ("AD (d)", "AS (s)", "AP (m)", "DQ (n)", "SF (r)", "PF (p)",
                "QF (q)", "beta_L", "beta_R")


def _syms(names) -> tuple[sp.Symbol, ...]:
    return tuple(sp.Symbol(n.replace(".", "_").replace(" ", "").replace("(", "_")
                           .replace(")", ""), real=True) for n in names)


_TH, _TL = _syms(TRAPEZOID_HARDPOINTS), _syms(TRAPEZOID_LINKS)
_SH, _SL = _syms(SIXBAR_HARDPOINTS), _syms(SIXBAR_LINKS)


_DIGITS = 50
_TOL = sp.Float(10, _DIGITS) ** -30  # a true identity leaves ~1e-45 here


def _vanishes(expr: sp.Expr, rng: random.Random) -> bool:
    """``expr`` = 0 at two random points (rationals of both signs, a few units
    in size, evaluated at 50 digits): the proof of an identity among
    trigonometric and algebraic functions, which sympy's exact zero test
    takes minutes to decide."""
    free = sorted(expr.free_symbols, key=str)
    signs = [rng.choice((-1, 1)) for _ in free]
    for k in range(2):
        at = {}
        for s, g in zip(free, signs, strict=True):
            v = sp.Rational(rng.randint(1, 3999), rng.randint(997, 1999))
            at[s] = sp.Float(v if s.is_positive else (-1) ** k * g * v, _DIGITS)
        val = sp.N(expr.xreplace(at), _DIGITS)
        if not val.is_number or val.has(sp.nan, sp.zoo) or abs(val) > _TOL:
            return False
    return True


def _checks(named: dict[str, sp.Expr]) -> dict[str, PointCheck]:
    return {k: functools.partial(_vanishes, v) for k, v in named.items()}


@cache
def _mp_context():
    """The private mpmath context of the spot checks (50 digits; mpmath.mp
    is left alone)."""
    import mpmath

    ctx = mpmath.MPContext()
    ctx.dps = _DIGITS
    return ctx


@functools.lru_cache(maxsize=256)
def _mp_kernel(symbols: tuple, exprs: tuple) -> Callable:
    """One lambdified function of ``exprs`` (one field's, or its partials) in
    :func:`_mp_context`, kept: a check of a changed field rebuilds only
    that field's function."""
    from sympy.printing.pycode import MpmathPrinter

    return kernel(symbols, list(exprs), modules=[{"mpmath": _mp_context()}],
                  printer=MpmathPrinter)


_CHECKED: set[str] = set()  # derivations checked once in this process


class _AtPoints:
    """Named expressions evaluated at random points, at 50 digits in a
    private mpmath context (one lambdified function, built on first use):
    the spot check a loaded file gets in every process. Building each
    residual symbolically and substituting a point into it costs seconds;
    here a residual is arithmetic on values (fields and their partials) at
    the point, and every residual of one check shares its two points."""

    def __init__(self, exprs: dict[str, sp.Expr], symbols, owner: str = ""):
        self.symbols = tuple(sorted(set(symbols), key=str))
        groups: dict[str, list] = {}
        for name, e in exprs.items():  # "e3" -> "e": one field, one function
            groups.setdefault(re.match(r"[^0-9]*", name).group(), []).append(
                (name, sp.sympify(e)))
        self.groups = tuple((tuple(n for n, _ in g), tuple(e for _, e in g))
                            for g in groups.values())
        if owner not in _CHECKED:
            # a process's first check of a derivation (the one a load gets):
            # one function of everything is built faster than one per field
            _CHECKED.add(owner)
            self.groups = ((tuple(n for ns, _ in self.groups for n in ns),
                            tuple(e for _, es in self.groups for e in es)),)
        self._ctx = _mp_context()
        self._points: dict[int, tuple] = {}
        self._memo: dict[tuple, dict] = {}

    def points(self, rng: random.Random) -> tuple[dict, ...]:
        """Two points for ``rng`` (drawn once per random source): rationals
        a few units in size, both signs of every real symbol across the two,
        positive symbols positive; values {symbol: mpf}."""
        if id(rng) not in self._points:
            signs = [rng.choice((-1, 1)) for _ in self.symbols]
            pts = []
            for k in range(2):
                pts.append({s: self._ctx.mpf(rng.randint(1, 3999))
                            / rng.randint(997, 1999)
                            * (1 if s.is_positive else (-1) ** k * g)
                            for s, g in zip(self.symbols, signs, strict=True)})
            self._points = {id(rng): (rng, tuple(pts))}  # rng kept: id stays unique
        return self._points[id(rng)][1]

    def values(self, at: dict) -> dict:
        """{name: value} at the point ``at`` ({symbol: mpf})."""
        key = tuple(at[s] for s in self.symbols)
        if key not in self._memo:
            if len(self._memo) > 64:
                self._memo.clear()
            vals = {}
            for names, exprs in self.groups:
                vals.update(zip(names, _mp_kernel(self.symbols, exprs)(*key),
                                strict=True))
            self._memo[key] = vals
        return self._memo[key]

    def check(self, residual) -> PointCheck:
        """A :data:`PointCheck` of ``residual(values, at)`` = 0 at both points
        (|value| <= 1e-30 at 50 digits; a true identity leaves ~1e-45)."""
        def holds(rng: random.Random) -> bool:
            for at in self.points(rng):
                v = residual(lambda point=at: self.values(point), at)
                if not self._ctx.isfinite(v) or abs(v) > self._ctx.mpf(10) ** -30:
                    return False
            return True
        return holds


def _jacobian(hp: tuple, links: tuple) -> tuple[sp.Expr, ...]:
    """d hardpoint_i / d link_j, row-major (the link basis's chain rule)."""
    return tuple(sp.diff(h, q) for h in hp for q in links)


def _rot(v: sp.Matrix, a: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _ideal(KL: sp.Matrix, KR: sp.Matrix) -> sp.Expr:
    """dR whose wheel axis meets the left one's on y = -l (eq. 3a as made):
    tan dR = (l + K_R.y) sin dL / ((l + K_L.y) cos dL - (K_L.x - K_R.x) sin dL)."""
    return sp.atan2((wheelbase + KR[1]) * sp.sin(dL),
                    (wheelbase + KL[1]) * sp.cos(dL) - (KL[0] - KR[0]) * sp.sin(dL))


def _on_rear_axle(ideal: sp.Expr, KL: sp.Matrix, KR: sp.Matrix) -> sp.Expr:
    """Zero iff the axes through K_L at dL and through K_R at ``ideal`` meet
    on y = -l: the centre O = K_L + lam (cos dL, sin dL), lam sin dL = -l - K_L.y,
    is on the right axis (cross product, times sin dL)."""
    c, s = sp.cos(ideal), sp.sin(ideal)
    lam_s = -wheelbase - KL[1]  # lam * sin dL
    ox = KL[0] * sp.sin(dL) + lam_s * sp.cos(dL) - KR[0] * sp.sin(dL)
    oy = KL[1] * sp.sin(dL) + lam_s * sp.sin(dL) - KR[1] * sp.sin(dL)
    return c * oy - s * ox


def _trapezoid_loop() -> sp.Expr:
    """|A_L(dL) - A_R(dR)|^2 - L^2 from the vectors (unexpanded: its
    partials are cheap, for the check of a loaded ``g``)."""
    KLx, KLy, KRx, KRy, ALx, ALy, ARx, ARy, L = _TH
    KL, KR = sp.Matrix([KLx, KLy]), sp.Matrix([KRx, KRy])
    AL, AR = sp.Matrix([ALx, ALy]), sp.Matrix([ARx, ARy])
    u = KL + _rot(AL - KL, dL) - KR - _rot(AR - KR, dR)
    return u.dot(u) - L**2


def _sixbar_loops() -> tuple[sp.Expr, sp.Expr]:
    """|F(tF) - P(dL)|^2 - p^2 and |Q(dR) - F(tF)|^2 - q^2 from the vectors
    (unexpanded, as :func:`_trapezoid_loop`)."""
    Ax, Ay, Sx, Sy, Dx, Dy, Px, Py, Qx, Qy, r, p, q = _SH
    A, S, D = sp.Matrix([Ax, Ay]), sp.Matrix([Sx, Sy]), sp.Matrix([Dx, Dy])
    P0, Q0 = sp.Matrix([Px, Py]), sp.Matrix([Qx, Qy])
    F = S + r * sp.Matrix([sp.cos(tF), sp.sin(tF)])
    u1 = F - (A + _rot(P0 - A, dL))
    u2 = D + _rot(Q0 - D, dR) - F
    return u1.dot(u1) - p**2, u2.dot(u2) - q**2


@dataclass(frozen=True)
class Trapezoid(Derivation):
    """The trapezoid's loop and the steering error's partials.

    ``g`` the loop (hardpoints and tie rod L), ``g_dR`` its slope in dR,
    ``ideal`` the wanted dR (eq. 3a as made), ``e_hp`` de/dp for p in
    :data:`TRAPEZOID_HARDPOINTS` (tie rod as made), ``toe_hp`` the same with
    the tie rod re-chosen at straight ahead (L = |A_L - A_R|), ``hp_of_links``
    the hardpoints of the link basis :data:`TRAPEZOID_LINKS` and
    ``hp_jacobian`` their partials (row-major), through which the link
    basis's partials follow by the chain rule.
    """

    SYMBOLS = (dL, dR, wheelbase, *_TH, *_TL)

    g: sp.Expr
    g_dR: sp.Expr
    ideal: sp.Expr
    e_hp: tuple[sp.Expr, ...]
    toe_length: sp.Expr
    toe_hp: tuple[sp.Expr, ...]
    hp_of_links: tuple[sp.Expr, ...]
    hp_jacobian: tuple[sp.Expr, ...]

    def residuals(self):
        KLx, KLy, KRx, KRy, ALx, ALy, ARx, ARy, L = _TH
        KL, KR = sp.Matrix([KLx, KLy]), sp.Matrix([KRx, KRy])
        n, q = len(_TH), len(_TL)
        loop = _trapezoid_loop()
        aux = {"g": self.g, "loop": loop, "g_dR": self.g_dR,
               "dg/dR": sp.diff(loop, dR),
               "Lt": self.toe_length,
               "axes": _on_rear_axle(self.ideal, KL, KR)}
        for i, p in enumerate(_TH):
            aux |= {f"e{i}": self.e_hp[i], f"toe{i}": self.toe_hp[i],
                    f"g{i}": sp.diff(loop, p), f"i{i}": sp.diff(self.ideal, p),
                    f"Lt{i}": sp.diff(self.toe_length, p),
                    f"hp{i}": self.hp_of_links[i]}
            for j, v in enumerate(_TL):
                aux[f"J{i},{j}"] = self.hp_jacobian[i * q + j]
                aux[f"dJ{i},{j}"] = sp.diff(self.hp_of_links[i], v)
        P = _AtPoints(aux, self.SYMBOLS, type(self).__name__)

        def toe(at, extra=None):  # the point with the toe-set tie rod
            return P.values({**at, L: P.values(at)["Lt"], **(extra or {})})

        out = {"g is the loop from the vectors": lambda v, at: (
                   (w := v())["g"] - w["loop"]),
               "g_dR is dg/ddR": lambda v, at: v()["g_dR"] - v()["dg/dR"]}
        for i in range(n):
            out[f"implicit slope in {TRAPEZOID_HARDPOINTS[i]}"] = (
                lambda v, at, i=i: (w := v())[f"e{i}"] * w["g_dR"] + w[f"g{i}"]
                + w[f"i{i}"] * w["g_dR"])
        out["loop closes at straight ahead with the toe-set tie rod"] = (
            lambda v, at: toe(at, {dL: 0, dR: 0})["g"])
        for i in range(n - 1):
            out[f"toe-set slope in {TRAPEZOID_HARDPOINTS[i]}"] = (
                lambda v, at, i=i: (w := v())[f"toe{i}"] - (t := toe(at))[f"e{i}"]
                - t[f"e{n - 1}"] * w[f"Lt{i}"])
        out["toe-set slope in the tie rod (re-chosen)"] = (
            lambda v, at: v()[f"toe{n - 1}"])
        out["ideal axes meet on the rear axle"] = lambda v, at: v()["axes"]

        def hp(w):  # the hardpoints of the link basis at the point
            return [w[f"hp{i}"] for i in range(n)]

        t, aL, aR = _TL[:3]
        out["link basis: arm lengths"] = lambda v, at: (lambda h: (
            (h[4] - h[0]) ** 2 + (h[5] - h[1]) ** 2 - at[aL] ** 2
            + (h[6] - h[2]) ** 2 + (h[7] - h[3]) ** 2 - at[aR] ** 2))(hp(v()))
        out["link basis: kingpin track"] = lambda v, at: (
            (h := hp(v()))[2] - h[0] - at[t])
        out["link basis: Jacobian"] = lambda v, at: sum(
            ((w := v())[f"J{i},{j}"] - w[f"dJ{i},{j}"]) ** 2
            for i in range(n) for j in range(q))
        return {k: P.check(f) for k, f in out.items()}


def derive_trapezoid() -> Trapezoid:
    """Steps: 1. arm ends turned with their wheels; 2. the loop g; 3. the
    wanted dR; 4. de/dp = -g_p / g_dR - d ideal/dp; 5. toe set: L = |A_L - A_R|
    at straight ahead, de/dp + de/dL dL/dp; 6. the link basis by the chain
    rule (the Jacobian of the link basis)."""
    KLx, KLy, KRx, KRy, ALx, ALy, ARx, ARy, L = _TH
    KL, KR = sp.Matrix([KLx, KLy]), sp.Matrix([KRx, KRy])
    g = sp.expand(_trapezoid_loop())
    g_dR = sp.diff(g, dR)
    ideal = _ideal(KL, KR)
    e_hp = tuple(-sp.diff(g, p) / g_dR - sp.diff(ideal, p) for p in _TH)
    Lt = sp.sqrt((ALx - ARx) ** 2 + (ALy - ARy) ** 2)
    toe_hp = tuple((e_hp[i] + e_hp[-1] * sp.diff(Lt, p)).subs(L, Lt)
                   for i, p in enumerate(_TH[:-1])) + (sp.Integer(0),)
    t, aL, aR, bL, bR, _ = _TL
    hp = (-t / 2, sp.Integer(0), t / 2, sp.Integer(0),
          -t / 2 + aL * sp.sin(bL), aL * sp.cos(bL),
          t / 2 - aR * sp.sin(bR), aR * sp.cos(bR))
    hp = (*hp, _TL[-1])  # the tie rod is in both bases
    return Trapezoid(g, g_dR, ideal, e_hp, Lt, toe_hp, hp, _jacobian(hp, _TL))


@dataclass(frozen=True)
class SixBar(Derivation):
    """The focal six-bar's loops and the steering error's partials.

    ``g1``, ``g2`` the loops (unknowns tF, dR), their slopes ``g1_tF``,
    ``g2_tF``, ``g2_dR``; ``dtF_hp`` dtF/dp; ``e_hp`` de/dp for p in
    :data:`SIXBAR_HARDPOINTS` (tie rods as made); ``toe_q_hp`` d q_toe/dp of
    the right tie rod re-chosen at straight ahead (q = |Q - F| at dL = 0, tF
    there); ``hp_of_links`` the hardpoints of :data:`SIXBAR_LINKS` and
    ``hp_jacobian`` their partials (row-major).
    """

    SYMBOLS = (dL, dR, tF, wheelbase, *_SH, *_SL)

    g1: sp.Expr
    g2: sp.Expr
    g1_tF: sp.Expr
    g2_tF: sp.Expr
    g2_dR: sp.Expr
    ideal: sp.Expr
    dtF_hp: tuple[sp.Expr, ...]
    e_hp: tuple[sp.Expr, ...]
    toe_q_hp: tuple[sp.Expr, ...]
    hp_of_links: tuple[sp.Expr, ...]
    hp_jacobian: tuple[sp.Expr, ...]

    def residuals(self):
        Ax, Ay, Sx, Sy, Dx, Dy, Px, Py, Qx, Qy, r, p, q = _SH
        n, nl = len(_SH), len(_SL)
        w_ = sp.Matrix([Qx, Qy]) - sp.Matrix([Sx, Sy]) - r * sp.Matrix(
            [sp.cos(tF), sp.sin(tF)])
        h = sp.sqrt(w_.dot(w_))  # the toe-set q, with tF at straight ahead
        l1, l2 = _sixbar_loops()
        aux = {"g1_tF": self.g1_tF, "g2_tF": self.g2_tF, "g2_dR": self.g2_dR,
               "g1": self.g1, "g2": self.g2, "l1": l1, "l2": l2,
               "dg1/dtF": sp.diff(l1, tF), "dg2/dtF": sp.diff(l2, tF),
               "dg2/dR": sp.diff(l2, dR), "dh/dtF": sp.diff(h, tF),
               "axes": _on_rear_axle(self.ideal, sp.Matrix([Ax, Ay]),
                                     sp.Matrix([Dx, Dy]))}
        for i, v in enumerate(_SH):
            aux |= {f"tF{i}": self.dtF_hp[i], f"e{i}": self.e_hp[i],
                    f"toe{i}": self.toe_q_hp[i], f"g1{i}": sp.diff(l1, v),
                    f"g2{i}": sp.diff(l2, v), f"i{i}": sp.diff(self.ideal, v),
                    f"h{i}": sp.diff(h, v), f"hp{i}": self.hp_of_links[i]}
            for j, u in enumerate(_SL):
                aux[f"J{i},{j}"] = self.hp_jacobian[i * nl + j]
                aux[f"dJ{i},{j}"] = sp.diff(self.hp_of_links[i], u)
        P = _AtPoints(aux, self.SYMBOLS, type(self).__name__)
        out = {"g1, g2 are the loops from the vectors": lambda v, at: (
                   (w := v())["g1"] - w["l1"]) ** 2 + (w["g2"] - w["l2"]) ** 2,
               "g1_tF": lambda v, at: (w := v())["g1_tF"] - w["dg1/dtF"],
               "g2_tF": lambda v, at: (w := v())["g2_tF"] - w["dg2/dtF"],
               "g2_dR": lambda v, at: (w := v())["g2_dR"] - w["dg2/dR"]}
        for i in range(n):
            nm = SIXBAR_HARDPOINTS[i]
            out[f"implicit slope of tF in {nm}"] = (
                lambda v, at, i=i: (w := v())[f"tF{i}"] * w["g1_tF"] + w[f"g1{i}"])
            # g2 stays zero: g2_p + g2_tF tF_p + g2_dR dR_p = 0, dR_p = e_p + ideal_p
            out[f"implicit slope of dR in {nm}"] = (
                lambda v, at, i=i: (w := v())[f"g2{i}"] + w["g2_tF"] * w[f"tF{i}"]
                + w["g2_dR"] * (w[f"e{i}"] + w[f"i{i}"]))
        out["ideal axes meet on the rear axle"] = lambda v, at: v()["axes"]
        for i in range(n):
            out[f"toe-set slope of q in {SIXBAR_HARDPOINTS[i]}"] = (
                lambda v, at, i=i: (w := v())[f"toe{i}"] - w[f"h{i}"]
                - w["dh/dtF"] * P.values({**at, dL: 0})[f"tF{i}"])
        d, s, m, n_ = (_SL[k] for k in range(4))

        def hp(w):  # the hardpoints of the link basis at the point
            return [w[f"hp{i}"] for i in range(n)]

        out["link basis: lengths AS, AP, DQ, AD"] = lambda v, at: (lambda x: (
            x[2] - x[0] - at[s] + x[4] - x[0] - at[d]
            + (x[6] - x[0]) ** 2 + (x[7] - x[1]) ** 2 - at[m] ** 2
            + (x[8] - x[4]) ** 2 + (x[9] - x[5]) ** 2 - at[n_] ** 2))(hp(v()))
        out["link basis: A, S and D on the kingpin line"] = lambda v, at: (
            (x := hp(v()))[1] ** 2 + x[3] ** 2 + x[5] ** 2)
        out["link basis: Jacobian"] = lambda v, at: sum(
            ((w := v())[f"J{i},{j}"] - w[f"dJ{i},{j}"]) ** 2
            for i in range(n) for j in range(nl))
        return {k: P.check(f) for k, f in out.items()}


def derive_sixbar() -> SixBar:
    """Steps: 1. P turned with the left wheel, F on its circle about S, Q
    turned with the right wheel; 2. the loops g1 (left tie rod p), g2 (right
    tie rod q); 3. implicit differentiation of the triangular system (g1 has
    no dR); 4. toe set: q = |Q - F| at straight ahead, differentiated with tF
    there; 5. the link basis."""
    Ax, Ay, Sx, Sy, Dx, Dy, Px, Py, Qx, Qy, r, p, q = _SH
    A, S, D = sp.Matrix([Ax, Ay]), sp.Matrix([Sx, Sy]), sp.Matrix([Dx, Dy])
    Q0 = sp.Matrix([Qx, Qy])
    F = S + r * sp.Matrix([sp.cos(tF), sp.sin(tF)])
    g1, g2 = (sp.expand(e) for e in _sixbar_loops())
    g1_tF, g2_tF, g2_dR = sp.diff(g1, tF), sp.diff(g2, tF), sp.diff(g2, dR)
    ideal = _ideal(A, D)
    dtF = tuple(-sp.diff(g1, v) / g1_tF for v in _SH)
    e_hp = tuple(-(sp.diff(g2, v) + g2_tF * dtF[i]) / g2_dR - sp.diff(ideal, v)
                 for i, v in enumerate(_SH))
    w = Q0 - F
    h = sp.sqrt(w.dot(w))  # the toe-set q, with tF at straight ahead
    toe_q = tuple(sp.diff(h, v) + sp.diff(h, tF) * dtF[i].subs(dL, 0)
                  for i, v in enumerate(_SH))
    d, s, m, n_, *_rest, bL, bR = _SL
    hp = (-d / 2, sp.Integer(0), -d / 2 + s, sp.Integer(0), d / 2, sp.Integer(0),
          -d / 2 + m * sp.sin(bL), m * sp.cos(bL),
          d / 2 - n_ * sp.sin(bR), n_ * sp.cos(bR))
    hp = (*hp, *_SL[4:7])  # r, p, q are in both bases
    return SixBar(g1, g2, g1_tF, g2_tF, g2_dR, ideal, dtF, e_hp, toe_q, hp,
                  _jacobian(hp, _SL))


@cache
def trapezoid() -> Trapezoid:
    """The validated trapezoid derivation: shipped (``tolerance-trapezoid``)
    or from the disk cache when warm and spot-checked, else derived and
    proven (:func:`kinsym.derived.load`)."""
    return load(Trapezoid, "tolerance-trapezoid", derive_trapezoid,
                (sys.modules[__name__],))


@cache
def sixbar() -> SixBar:
    """The validated six-bar derivation (``tolerance-sixbar``, as
    :func:`trapezoid`)."""
    return load(SixBar, "tolerance-sixbar", derive_sixbar, (sys.modules[__name__],))


def symbols_of(basis: tuple[str, ...]) -> tuple[sp.Symbol, ...]:
    """The sympy symbols of a dimension basis (same order)."""
    return {TRAPEZOID_HARDPOINTS: _TH, TRAPEZOID_LINKS: _TL,
            SIXBAR_HARDPOINTS: _SH, SIXBAR_LINKS: _SL}[basis]
