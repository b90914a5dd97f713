"""Ball (Arb) bounds of the rack-and-pinion's steering error, for the
certified minimax and its checker.

The mechanism and its derivation are those of :mod:`kinsym.rack` (lengths in
units of the kingpin track t, the natural design x = (a_x, a_y, p, h)); the
cognate gauge p = 1 leaves the three unknowns of :mod:`kinsym.rack.lsq`, the
arm angle alpha, the arm length lam and the rack offset h (units of p):
x = (lam cos alpha, lam sin alpha, 1, h). Every design k x (k > 0) steers as
x does, so the packaging box (arm length, offset, joint position) admits x
when some scale k puts k x inside it.

The steering error over inner angles d in [0, max], both turns, is that of
:func:`kinsym.rack.simulate`: a left turn drives the left wheel to +d, the
rack travel s is the root of the left loop (s^2 + b s + c) through s = 0
straight ahead, s = -2 c / (b + sgn(b) sqrt(b^2 - 4 c)), and the right wheel
solves P cos + Q sin + R = 0 on the branch through 0, 2 atan(-(R + P) / (Q +
sgn(Q) sqrt(P^2 + Q^2 - R^2))); the right turn swaps the sides. The error is
the outer angle less the target's, 100 % Ackermann cot(outer) - cot(inner) =
t / wheelbase, read from the steering condition (3a) of
:mod:`kinsym.minimax.derive`. A design *qualifies* when, over both turns and
the whole range, both square roots stay real and the signs of b and Q stay
those of straight ahead (one branch, no dead point, as simulate requires),
and the folded transmission angle at the arm stays at least mu_min:
cross^2 >= tan(mu_min)^2 dot^2.

Derivatives come from Arb's Taylor-series arithmetic (``arb_series``) run
through the same lambdified kernels: a series in one unknown, the others
balls, encloses that partial over the whole box; a series in d encloses the
first and second derivatives over a cell.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp
from flint import arb, arb_series

from kinsym.derived import kernel
from kinsym.minimax.derive import minimax_derivation
from kinsym.rack.derivation import derivation as rack_derivation
from kinsym.rack.derive import a_x, a_y, c1, c2, h, p, s, s1, s2
from kinsym.symbols import phi1 as s_phi1
from kinsym.symbols import rho as s_rho

__all__ = ["RackArbKernels", "rack_arb_kernels", "TURNS", "design_x",
           "error_at", "straight_signs", "box_lower_bound", "excluded_at",
           "packaging_excluded", "packaging_included", "cell_bound", "UNKNOWNS"]

TURNS = ("left", "right")
UNKNOWNS = ("alpha_deg", "lam", "h")  # the gauge p = 1


@dataclass(frozen=True)
class RackArbKernels:
    """Ball kernels of the rack derivation (arb or arb_series arguments)."""

    left_in_s: Callable  # (c1, s1, *x) -> [b, c] of s^2 + b s + c
    right_in_s: Callable  # (c2, s2, *x) -> [b, c]
    left_trig: Callable  # (s, *x) -> [P, Q, R] in (c1, s1)
    right_trig: Callable  # (s, *x) -> [P, Q, R] in (c2, s2)
    arm: Callable  # (c1, s1, s, *x) -> [dot, cross] at the left arm
    steer: Callable  # (phi1, rho) -> [u, v] of (3a)


def _trig(expr, c, sn):
    P = sp.Poly(expr, c, sn)
    return [P.coeff_monomial(c), P.coeff_monomial(sn), P.coeff_monomial(1)]


@cache
def rack_arb_kernels() -> RackArbKernels:
    """Lambdify the rack derivation for balls and series (once per process)."""
    from kinsym.minimax.balls import _ArbMath, _ArbPrinter

    D = rack_derivation()
    md = minimax_derivation()
    ns = [{"math": _ArbMath, "arb": arb}]

    def lam(args, ex):
        return kernel(args, ex, ns, cse=True, printer=_ArbPrinter(
            {"fully_qualified_modules": True, "inline": True}))

    X = (a_x, a_y, p, h)
    L, R = sp.Poly(D.loop_left, s), sp.Poly(D.loop_right, s)
    if L.degree() != 2 or L.LC() != 1 or R.degree() != 2 or R.LC() != 1:
        raise ArithmeticError("the rack loops are expected monic quadratics in s")
    return RackArbKernels(
        left_in_s=lam((c1, s1, *X), L.all_coeffs()[1:]),
        right_in_s=lam((c2, s2, *X), R.all_coeffs()[1:]),
        left_trig=lam((s, *X), _trig(D.loop_left, c1, s1)),
        right_trig=lam((s, *X), _trig(D.loop_right, c2, s2)),
        arm=lam((c1, s1, s, *X), [D.arm_dot, D.arm_cross]),
        steer=lam((s_phi1, s_rho), [md.u, md.v]),
    )


def _c0(v) -> arb:
    """The constant term of a series, or the ball itself."""
    return v[0] if isinstance(v, arb_series) else v


def _sign(v) -> int:
    c = _c0(v)
    return 1 if c > 0 else -1 if c < 0 else 0


def design_x(alpha, lam, hh) -> tuple:
    """The natural design (a_x, a_y, 1, h) of the gauge p = 1 (alpha rad)."""
    return (lam * alpha.cos(), lam * alpha.sin(), arb(1), hh)


def _atan(v):
    return v.atan()


def _target(k: RackArbKernels, d, rho: arb):
    """The 100 % Ackermann outer angle at inner d: by (3a) with phi1 = -d,
    atan2(v, u) = -outer (u > 0 for inner angles below 90 deg)."""
    u, v = k.steer(-d, rho)
    if not _c0(u) > 0:
        return None
    return -_atan(v / u)


class _Fail(Exception):
    """A branch or sign not decided on the ball (the caller splits)."""


def _turn(k: RackArbKernels, turn: str, d, x, sg: tuple[int, int]):
    """(outer angle, rack travel) of one turn at inner angle d, on the
    straight-ahead signs ``sg`` = (sgn b, sgn Q); raises _Fail where a root
    is not real or a sign not the straight-ahead one everywhere on the
    ball; returns None where no design of the ball qualifies there."""
    cd, sd = d.cos(), d.sin()
    if turn == "left":
        b, c = k.left_in_s(cd, sd, *x)
    else:
        b, c = k.right_in_s(cd, -sd, *x)
    disc = b * b - 4 * c
    sb = _sign(b)
    if _c0(disc) < 0 or (sb != 0 and sb != sg[0]):
        return None
    if not _c0(disc) > 0 or sb == 0:
        raise _Fail
    sv = -2 * c / (b + sg[0] * disc.sqrt())
    P, Q, R = (k.right_trig if turn == "left" else k.left_trig)(sv, *x)
    dq = Q * Q + P * P - R * R
    sq = _sign(Q)
    if _c0(dq) < 0 or (sq != 0 and sq != sg[1]):
        return None
    if not _c0(dq) > 0 or sq == 0:
        raise _Fail
    t = -(R + P) / (Q + sg[1] * dq.sqrt())
    return 2 * _atan(t), sv


def straight_signs(k: RackArbKernels, x) -> dict[str, tuple[int, int]] | None:
    """(sgn b, sgn Q) straight ahead for each turn over the ball x; None
    where one is not decided."""
    out = {}
    zero = arb(0)
    for turn in TURNS:
        if turn == "left":
            b, _c = k.left_in_s(arb(1), zero, *x)
        else:
            b, _c = k.right_in_s(arb(1), zero, *x)
        P, Q, R = (k.right_trig if turn == "left" else k.left_trig)(zero, *x)
        sb, sq = _sign(b), _sign(Q)
        if sb == 0 or sq == 0:
            return None
        out[turn] = (sb, sq)
    return out


def error_at(k: RackArbKernels, turn: str, d, x, sg, rho: arb,
             tan2: arb | None = None):
    """The error of one turn at inner d (rad; ball or series) over the designs
    x: (error, transmission margin cross^2 - tan2 dot^2 or None). None: no
    design qualifies there; raises _Fail where undecided."""
    try:
        got = _turn(k, turn, d, x, sg)
        if got is None:
            return None
        ang, sv = got
        tgt = _target(k, d, rho)
        if tgt is None:
            raise _Fail
        err = ang - tgt if turn == "left" else ang + tgt
        marg = None
        if tan2 is not None:
            wheel = d if turn == "left" else ang
            dot, cross = k.arm(wheel.cos(), wheel.sin(), sv, *x)
            marg = cross * cross - tan2 * dot * dot
    except (ValueError, ZeroDivisionError):
        # a series divided by one whose constant ball holds 0: not decided
        raise _Fail from None
    return err, marg


# ---------------------------------------------------------------- boxes

def _box(alpha_deg, lam, hh):
    from kinsym.minimax.balls import interval, to_rad

    return (to_rad(interval(*alpha_deg)), interval(*lam), interval(*hh))


def _pairwise(lam, hh, arm, offset, joint):
    from kinsym.minimax.balls import interval

    L, H = interval(*lam), interval(*hh)
    a0, a1 = arb(arm[0]), arb(arm[1])
    o0, o1 = arb(offset[0]), arb(offset[1])
    p0, p1 = arb(0.5) - arb(joint[1]), arb(0.5) - arb(joint[0])
    # each pair (lower end, upper end) of the admissible scales k, as a
    # difference that must be >= 0
    return [L * p1 - a0, a1 - L * p0, o1 - H * p0, H * p0 - o0,
            o1 * L - H * a0, H * a0 - o0 * L]


def packaging_included(lam, hh, arm, offset, joint) -> bool:
    """Some scale k > 0 puts every design of the box inside the packaging box
    (the conditions of :func:`packaging_excluded`, each proven)."""
    return all(v >= 0 for v in _pairwise(lam, hh, arm, offset, joint))


def packaging_excluded(lam, hh, arm, offset, joint) -> bool:
    """No scale k > 0 puts any design of the box inside the packaging box
    (arm length in ``arm``, offset in ``offset``, joint |R_x| = 1/2 - p in
    ``joint``; lam, h in units of p): with p = k in [1/2 - joint_hi, 1/2 -
    joint_lo], the arm k lam in ``arm`` and k h in ``offset`` (offset_lo <= 0
    <= offset_hi) need lam >= arm_lo / p_hi, lam <= arm_hi / p_lo, h within
    offset / p_lo and arm_lo h <= offset_hi lam, arm_lo h >= offset_lo lam."""
    return any(v < 0 for v in _pairwise(lam, hh, arm, offset, joint))


def _signs_box(k, X):
    x = design_x(*X)
    return straight_signs(k, x), x


def excluded_at(k: RackArbKernels, why: str, turn: str, d_deg: float,
                box: tuple, rho: float, mu_min_deg: float | None) -> bool:
    """True when at inner d (deg) of ``turn`` no design of the box qualifies:
    ``why`` "assembly" (a root not real, or a sign off its straight-ahead
    one, for every design; or the straight-ahead signs themselves undecided
    never count) or "transmission" (every design below mu_min there)."""
    from kinsym.minimax.balls import to_rad

    X = _box(*box)
    sg, x = _signs_box(k, X)
    if sg is None:
        return False
    d = to_rad(arb(d_deg))
    tan2 = None
    if mu_min_deg is not None:
        t = to_rad(arb(mu_min_deg)).tan()
        tan2 = t * t
    try:
        got = error_at(k, turn, d, x, sg[turn], arb(rho), tan2)
    except _Fail:
        return False
    if why == "assembly":
        return got is None
    if why == "transmission" and got is not None and got[1] is not None:
        return bool(got[1] < 0)
    return False


def _gradient(k, turn, d, X, sg, r):
    """(e over the box, [de/dalpha, de/dlam, de/dh] over the box)."""
    e_box, grads = None, []
    for i in range(3):
        args = [arb_series([X[j], 1], prec=2) if j == i else X[j]
                for j in range(3)]
        got = error_at(k, turn, d, design_x(*args), sg, r)
        if got is None:
            return None
        ser = got[0]
        e_box = ser[0] if e_box is None else e_box.intersection(ser[0])
        grads.append(ser[1])
    return e_box, grads


def box_lower_bound(k: RackArbKernels, witnesses: list[tuple[str, float]],
                    weights: list[float], box: tuple, rho: float) -> arb | None:
    """A ball whose lower end bounds max_j |e_j| (rad) from below over every
    qualifying design of the box (alpha_deg, lam, h pairs): as
    :func:`kinsym.minimax.verify.combined_lower_bound`, with the mean-value
    form about the box centre, the slopes enclosed over the box by series
    arithmetic; one witness of weight +-1 is the plain mean-value bound
    (intersected with the natural one). None where a witness' branch or
    sign is not decided over the box (or no design qualifies there)."""
    from kinsym.minimax.balls import to_rad

    X = _box(*box)
    sg, _x = _signs_box(k, X)
    if sg is None:
        return None
    C = tuple(v.mid() for v in X)
    r = arb(rho)
    total, sums, norm = arb(0), [arb(0)] * 3, arb(0)
    single = None
    try:
        for (turn, d_deg), wt in zip(witnesses, weights, strict=True):
            if wt == 0:
                continue
            d = to_rad(arb(d_deg))
            got = _gradient(k, turn, d, X, sg[turn], r)
            cen = error_at(k, turn, d, design_x(*C), sg[turn], r)
            if got is None or cen is None:
                return None
            e_box, g = got
            w = arb(wt)
            total += w * cen[0]
            sums = [sv + w * gk for sv, gk in zip(sums, g, strict=True)]
            norm += abs(w)
            single = e_box
    except _Fail:
        return None
    if not norm > 0:
        return None
    lb = (total + sum((sv * (Xk - ck) for sv, Xk, ck in zip(sums, X, C,
                                                             strict=True)),
                      arb(0))) / norm
    out = lb.lower() if lb > 0 else arb(0)
    if single is not None and len([w for w in weights if w]) == 1:
        nat = single.abs_lower()
        if nat > out:
            out = nat
    return out


# ---------------------------------------------------------------- cells

def cell_bound(k: RackArbKernels, turn: str, lo_deg: float, hi_deg: float,
               design: tuple[float, float, float], rho: float,
               mu_min_deg: float | None):
    """(upper, lower) in rad over the cell d in [lo_deg, hi_deg] of ``turn``
    for the design (alpha_deg, lam, h): upper >= max |e| on the cell, lower
    <= |e| at its midpoint; or a string naming what is not proven there
    ("assembly", "transmission", "transmission violated")."""
    from kinsym.minimax.balls import interval, taylor_abs_upper, to_rad

    alpha, lam, hh = design
    x = design_x(to_rad(arb(alpha)), arb(lam), arb(hh))
    sg = straight_signs(k, x)
    if sg is None:
        return "assembly"
    r = arb(rho)
    tan2 = None
    if mu_min_deg is not None:
        t = to_rad(arb(mu_min_deg)).tan()
        tan2 = t * t
    mid = 0.5 * (lo_deg + hi_deg)
    m = to_rad(arb(mid))
    cell = to_rad(interval(lo_deg, hi_deg))
    half = (to_rad(arb(hi_deg) - arb(mid)).union(to_rad(arb(mid) - arb(lo_deg)))
            ).abs_upper()
    try:
        at_m = error_at(k, turn, arb_series([m, 1], prec=2), x, sg[turn], r, tan2)
        at_c = error_at(k, turn, arb_series([cell, 1], prec=3), x, sg[turn], r,
                        tan2)
    except _Fail:
        return "assembly"
    if at_m is None or at_c is None:
        return "assembly"
    if tan2 is not None:
        gm, gc = at_m[1], at_c[1]
        if gm[0] < 0:
            return "transmission violated"
        # Taylor form of the margin about the midpoint
        low = gm[0] - gm[1].abs_upper() * half - gc[2].abs_upper() * half * half
        if not (low > 0 or gc[0] > 0):
            return "transmission"
    em, ec = at_m[0], at_c[0]
    upper = taylor_abs_upper(em[0], em[1], ec[2], half)
    nat = ec[0].abs_upper()
    if nat < upper:
        upper = nat
    return upper, em[0].abs_lower()

