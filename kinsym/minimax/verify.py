"""Re-prove a minimax certificate from its proof log alone, in Arb.

The claim: over the design box (beta in degrees, a2 with a1 = 1) every design
that assembles over the whole range phi1 in [lo, hi] (and keeps its
transmission angle in [mu_min, 180 - mu_min], if stated) has a maximum
steering error ``max |e(phi1)|`` of at least ``lower_deg``, and the logged
design assembles and has a maximum of at most ``upper_deg``. e is the
structural error phi2_linkage - phi2_steering of
:mod:`kinsym.refine.minimax` (inner wheel phi1 as input; steering condition
(3a); the assembly branch through phi2 = 0 straight ahead). Every formula is
the derived one of :mod:`kinsym.minimax.derive`, evaluated here in ball
arithmetic (python-flint ``arb``) at the ambient precision, which is only
read (at least 53 bits, else refused). Nothing of the search that wrote the
log is imported: the search calls this module's bounds, never the reverse.

Why each step holds:

* Lower bound of a box: for any phi1 in the range, max |e| >= |e(phi1)|, so
  the largest, over the box's logged witness angles, of a lower bound of
  |e(phi1_w; beta, a2)| over the box bounds the box. The enclosure of e over
  the box is the natural one intersected with the mean-value form (design
  derivatives -f_beta / f_phi2, -f_a2 / f_phi2, the implicit function
  theorem); where a derivative has one sign over the box the extreme values
  sit on the box's faces (monotonicity), and on its corners where both do.
* A box is excluded when, at a witness angle, no design of it assembles
  (|R / (P, Q)| > 1 everywhere: the arccos argument of the output angle is
  empty) or every design of it breaks the transmission-angle bound.
* The boxes must cover the design box (checked by a sweep over beta).
* Upper bound of the design: its logged cells cover [lo, hi]; on each, the
  linkage provably assembles (the arccos argument strictly inside (-1, 1)),
  the transmission bound holds, and |e| is bounded by the second-order
  Taylor form |e(m)| + |e'(m)| r + |e''(cell)| r^2 / 2, or where e is
  concave (convex) on the cell by the vertex of that quadratic
  (:func:`taylor_abs_upper`; phi2', phi2'' by implicit differentiation of f).
* Lower bound of a box from several angles at once (format version 2,
  ``weights``): :func:`combined_lower_bound`, the dual of the linearised
  Chebyshev problem.
* The assembly branch s: phi2 = atan2(Q, P) + s acos(-R / |P, Q|) with
  phi2 = 0 at phi1 = 0 gives s = -sign(Q(0)), and Q(0) = a2 cos(beta) a3
  (a3 = 1 - 2 a2 sin(beta), eq. 6), so s = -sign(a3) for |beta| < 90 deg;
  where a3's sign is not decided over a box, both branches are enclosed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import sympy as sp
from flint import arb

from kinsym.derived import kernel
from kinsym.errors import NumericalError
from kinsym.minimax.balls import (
    FORMAT,
    MAX_BOXES,
    MAX_BYTES,
    MAX_CELLS,
    VERSION,
    VERSIONS,
    ProofFailure,
    ProofLogError,
    Verified,
    _ArbMath,
    _ArbPrinter,
    _fail,
    _get,
    _num,
    _pair,
    check_precision,
    interval,
    lower_float,
    taylor_abs_upper,
    to_rad,
    upper_float,
)
from kinsym.minimax.derive import minimax_derivation
from kinsym.symbols import a2 as s_a2
from kinsym.symbols import beta as s_beta
from kinsym.symbols import phi1 as s_phi1
from kinsym.symbols import phi2 as s_phi2
from kinsym.symbols import rho as s_rho

__all__ = ["FORMAT", "ProofLogError", "ProofFailure", "Verified", "verify_log",
           "verify_file", "ArbKernels", "arb_kernels", "check_precision",
           "interval", "to_rad", "box_lower_bound", "combined_lower_bound",
           "excluded_at", "cell_bound", "taylor_abs_upper", "lower_float",
           "upper_float", "MAX_BOXES", "MAX_CELLS", "MAX_BYTES", "VERSION",
           "VERSIONS"]

@dataclass(frozen=True)
class ArbKernels:
    """Ball kernels (arguments arb; angles in radians, a1 = 1)."""

    pqr: Callable  # (phi1, beta, a2) -> [P, Q, R]
    pqr_d: Callable  # (phi1, beta, a2) -> [P_beta, P_a2, Q_beta, Q_a2, R_beta, R_a2]
    steer: Callable  # (phi1, rho) -> [u, v, ideal_1, ideal_2]
    design: Callable  # (phi1, phi2, beta, a2) -> [f_phi2, f_beta, f_a2]
    phi: Callable  # (phi1, phi2, beta, a2) -> [f_phi1, f_phi2, f_11, f_12, f_22]
    cos_mu: Callable  # (phi1, beta, a2) -> cos(mu)
    a3: Callable  # (beta, a2) -> a3
    pqr_n: Callable  # (phi1, beta, a2) -> [P, Q, R] / a2
    pqr_n_d: Callable  # (phi1, beta, a2) -> [Pn_beta, Pn_a2, ..., Rn_a2]


@cache
def arb_kernels() -> ArbKernels:
    """Lambdify the derivation for arb balls (once per process)."""
    d = minimax_derivation()
    ns = [{"math": _ArbMath, "arb": arb}]

    def lam(args, ex):
        return kernel(args, ex, ns, cse=True, printer=_ArbPrinter(
            {"fully_qualified_modules": True, "inline": True}))

    g = (s_phi1, s_phi2, s_beta, s_a2)
    return ArbKernels(
        pqr=lam((s_phi1, s_beta, s_a2), [d.P, d.Q, d.R]),
        pqr_d=lam((s_phi1, s_beta, s_a2), [d.P_beta, d.P_a2, d.Q_beta, d.Q_a2,
                                           d.R_beta, d.R_a2]),
        steer=lam((s_phi1, s_rho), [d.u, d.v, d.ideal_1, d.ideal_2]),
        design=lam(g, [d.f_phi2, d.f_beta, d.f_a2]),
        phi=lam(g, [d.f_phi1, d.f_phi2, d.f_11, d.f_12, d.f_22]),
        cos_mu=lam((s_phi1, s_beta, s_a2), sp.sympify(d.cos_mu)),
        a3=lam((s_beta, s_a2), d.a3),
        pqr_n=lam((s_phi1, s_beta, s_a2), [d.Pn, d.Qn, d.Rn]),
        pqr_n_d=lam((s_phi1, s_beta, s_a2), [d.Pn_beta, d.Pn_a2, d.Qn_beta,
                                             d.Qn_a2, d.Rn_beta, d.Rn_a2]),
    )


# ---------------------------------------------------------------- balls

def _clip_unit(r: arb) -> arb | None:
    """The ball r intersected with [-1, 1]; None when they are disjoint."""
    if r > 1 or r < -1:
        return None
    lo, hi = max(lower_float(r), -1.0), min(upper_float(r), 1.0)
    return interval(lo, hi)


_PI = arb.pi()
_WHOLE = interval(-math.pi, math.pi).union(_PI).union(-_PI)


@dataclass
class _Natural:
    """Natural enclosure of e over a ball of (phi1, beta, a2)."""

    e: arb  # rad
    smooth: bool  # arccos argument strictly in (-1, 1), one branch, no wrap
    ideal: arb  # steering phi2 (3a)
    inside: bool = False  # arccos argument strictly in (-1, 1), one branch


def _pqr(k: ArbKernels, phi: arb, beta: arb, a2: arb) -> list[arb]:
    """(P, Q, R) / a2 (a2 > 0: the same direction (P, Q) and ratio R / |P, Q|
    as P, Q, R of eq. 9a) over a box of designs: the natural enclosure
    intersected with the mean-value form about the box centre (partials of
    the derivation)."""
    nat = k.pqr_n(phi, beta, a2)
    if beta.rad() == 0 and a2.rad() == 0:
        return nat
    cb, ca = beta.mid(), a2.mid()
    c = k.pqr_n(phi, cb, ca)
    d = k.pqr_n_d(phi, beta, a2)
    db, da = beta - cb, a2 - ca
    return [_meet(n, c0 + d[2 * i] * db + d[2 * i + 1] * da)
            for i, (n, c0) in enumerate(zip(nat, c, strict=True))]


def _natural(k: ArbKernels, phi: arb, beta: arb, a2: arb, rho: arb,
             signs: tuple[int, ...]) -> _Natural | None:
    """e = atan2(Y, X): the direction (P, Q) turned back by the steering
    direction (u, v) of (3a) and on by s acos(-R / |P, Q|), in one angle (as in
    :func:`kinsym.fourbar.structural.structural_many`). None: no design of the
    ball assembles at this phi1 (the arccos argument is empty)."""
    P, Q, R = _pqr(k, phi, beta, a2)
    u, v, _d1, _d2 = k.steer(phi, rho)
    n2 = P * P + Q * Q
    ideal = (v / u).atan() if u > 0 else arb.atan2(v, u)
    if not n2 > 0:
        return _Natural(_WHOLE, False, ideal)
    ratio = -R / n2.sqrt()
    rc = _clip_unit(ratio)
    if rc is None:
        return None
    sinb = (1 - rc * rc).nonnegative_part().sqrt()
    a = P * u + Q * v
    b = Q * u - P * v
    out = None
    for s in signs:
        X = a * rc - b * (s * sinb)
        Y = b * rc + a * (s * sinb)
        e = (Y / X).atan() if X > 0 else _WHOLE
        out = e if out is None else out.union(e)
    inside = bool(ratio < 1 and ratio > -1 and len(signs) == 1)
    smooth = inside and not out.overlaps(_WHOLE.upper()) and bool(out.rad() < 1)
    return _Natural(out, smooth, ideal, inside)


def _signs(k: ArbKernels, beta: arb, a2: arb) -> tuple[int, ...]:
    a3 = k.a3(beta, a2)
    if a3 > 0:
        return (-1,)
    if a3 < 0:
        return (1,)
    return (1, -1)


# ---------------------------------------------------------------- lower bounds

def excluded_at(k: ArbKernels, phi_deg: float, beta_deg: tuple[float, float],
                a2: tuple[float, float], rho: float, cos_mu_max: float | None,
                why: str) -> bool:
    """True when no design of the box assembles at phi1 (``why`` "assembly"),
    or every one breaks |cos mu| <= cos_mu_max there ("transmission")."""
    phi = to_rad(arb(phi_deg))
    B, A = to_rad(interval(*beta_deg)), interval(*a2)
    if why == "assembly":
        return _natural(k, phi, B, A, arb(rho), _signs(k, B, A)) is None
    if why == "transmission" and cos_mu_max is not None:
        c = k.cos_mu(phi, B, A)
        return bool(c > cos_mu_max or c < -cos_mu_max)
    return False


def _design_slopes(k: ArbKernels, phi: arb, B: arb, A: arb, s: int):
    """Enclosures of de/dbeta, de/da2 over the box, from e = atan2(Q, P) +
    s acos(w) - phi2_steering, w = -R / |P, Q| (the steering side does not
    depend on the design): d atan2(Q, P) = (P dQ - Q dP) / N^2 and d acos(w)
    = -dw / sqrt(1 - w^2) with dw = -(dR N^2 - R (P dP + Q dQ)) / N^3. In P,
    Q, R and their partials only: no enclosure of phi2 enters. None where
    1 - w^2 or N may vanish on the box."""
    P, Q, R = _pqr(k, phi, B, A)
    Pb, Pa, Qb, Qa, Rb, Ra = k.pqr_n_d(phi, B, A)
    n2 = P * P + Q * Q
    if not n2 > 0:
        return None
    n = n2.sqrt()
    w = -R / n
    c2 = 1 - w * w
    if not c2 > 0:
        return None
    root = c2.sqrt()
    out = []
    for dP, dQ, dR in ((Pb, Qb, Rb), (Pa, Qa, Ra)):
        dw = -(dR * n2 - R * (P * dP + Q * dQ)) / (n2 * n)
        out.append((P * dQ - Q * dP) / n2 - s * dw / root)
    return out


def _box_slopes(k, phi, B, A, signs, nat, e_c):
    """((de/dbeta, de/da2), e) enclosed over the box (rad per rad, per unit
    a2), or None: the slopes two ways, intersected: from P, Q, R (no phi2
    needed), then -f_(beta, a2) / f_phi2 (eq. 9a, implicit) on the
    enclosure of e they give (the mean-value form about the centre value
    ``e_c``), which has no cancellation between the two angles of the output
    angle. Needs ``nat.inside`` (one smooth branch over the box)."""
    cb, ca = B.mid(), A.mid()
    g = _design_slopes(k, phi, B, A, signs[0])
    e_box = nat.e
    for _ in range(3):
        f2, fb, fa = k.design(phi, e_box + nat.ideal, B, A)
        if f2 > 0 or f2 < 0:
            gi = (-fb / f2, -fa / f2)
            g = gi if g is None else (_meet(g[0], gi[0]), _meet(g[1], gi[1]))
        if g is None:
            return None
        lift = e_c + g[0] * (B - cb) + g[1] * (A - ca)
        if not (lift > -_PI and lift < _PI):
            return None
        e_box = _meet(lift, e_box)
    return g, e_box


def _mv(k, phi, B, A, rho, signs, nat) -> arb:
    """e over the box: natural, intersected with the mean-value form and,
    where a design derivative is sign-definite, the face or corner values.

    The mean-value form is that of the continuous lift of e (the output angle
    is smooth where the arccos argument stays inside (-1, 1) on one branch);
    it is used only when it lies inside (-pi, pi), where the lift is e."""
    if not nat.inside:
        return nat.e
    bl, bh = B.lower(), B.upper()
    al, ah = A.lower(), A.upper()
    cb, ca = B.mid(), A.mid()

    def at(b, a):
        n = _natural(k, phi, b, a, rho, signs)
        return None if n is None else n.e

    e_c = at(cb, ca)
    if e_c is None:
        return nat.e
    got = _box_slopes(k, phi, B, A, signs, nat, e_c)
    if got is None:
        return nat.e
    (gb, ga), e_box = got
    nat = _Natural(e_box, True, nat.ideal, True)

    def face_b(b):  # beta = b, a2 over A: mean value in a2
        e0 = at(b, ca)
        return None if e0 is None else e0 + ga * (A - ca)

    def face_a(a):
        e0 = at(cb, a)
        return None if e0 is None else e0 + gb * (B - cb)

    mono_b, mono_a = gb > 0 or gb < 0, ga > 0 or ga < 0
    if mono_b and mono_a:
        b_lo, b_hi = (bl, bh) if gb > 0 else (bh, bl)
        a_lo, a_hi = (al, ah) if ga > 0 else (ah, al)
        lo, hi = at(b_lo, a_lo), at(b_hi, a_hi)
    elif mono_b:
        lo, hi = face_b(bl if gb > 0 else bh), face_b(bh if gb > 0 else bl)
    elif mono_a:
        lo, hi = face_a(al if ga > 0 else ah), face_a(ah if ga > 0 else al)
    else:
        return nat.e
    if lo is None or hi is None:
        return nat.e
    return _meet(interval(lower_float(lo), upper_float(hi)), nat.e)


def _meet(a: arb, b: arb) -> arb:
    """Two enclosures of one range, intersected (disjoint ones would be a
    defect of the arithmetic, never a result)."""
    try:
        return a.intersection(b)
    except ValueError:
        raise NumericalError("inconsistent enclosures of the steering "
                             "error") from None


def box_lower_bound(k: ArbKernels, phi_deg: float, beta_deg: tuple[float, float],
                    a2: tuple[float, float], rho: float) -> arb | None:
    """A ball whose lower end bounds |e(phi1)| (rad) from below over every
    design of the box that assembles at phi1; None: none assembles there."""
    phi = to_rad(arb(phi_deg))
    B, A = to_rad(interval(*beta_deg)), interval(*a2)
    r = arb(rho)
    signs = _signs(k, B, A)
    nat = _natural(k, phi, B, A, r, signs)
    if nat is None:
        return None
    e = _mv(k, phi, B, A, r, signs, nat)
    if e > 0:
        return e.lower()
    if e < 0:
        return (-e).lower()
    return arb(0)


def combined_lower_bound(k: ArbKernels, ws_deg: list[float], weights: list[float],
                         beta_deg: tuple[float, float], a2: tuple[float, float],
                         rho: float) -> arb | None:
    """A ball whose lower end bounds max_j |e(phi1_j)| (rad) from below over
    every design of the box: the dual of the linearised Chebyshev problem
    min_d max_j |e_j(c) + g_j (d - c)|. For signed weights w_j,

        max_j |e_j(d)| >= sum_j w_j e_j(d) / sum_j |w_j|

    and by the mean-value theorem e_j(d) lies in e_j(c) + G_j (d - c), G_j
    the slopes' enclosure over the box (:func:`_box_slopes`), c the box
    centre; so the bound is the lower end of (sum_j w_j e_j(c) + sum_k
    (sum_j w_j G_jk) (X_k - c_k)) / sum_j |w_j| over the box X. Any weights
    give a valid bound (the search picks the LP's dual ones, which make it
    the linearised minimax value). None where, at some witness angle, not
    every design of the box assembles on one smooth branch."""
    B, A = to_rad(interval(*beta_deg)), interval(*a2)
    r = arb(rho)
    signs = _signs(k, B, A)
    if len(signs) != 1:
        return None
    cb, ca = B.mid(), A.mid()
    total, sb, sa, norm = arb(0), arb(0), arb(0), arb(0)
    for w_deg, wt in zip(ws_deg, weights, strict=True):
        if wt == 0:
            continue
        phi = to_rad(arb(w_deg))
        nat = _natural(k, phi, B, A, r, signs)
        if nat is None or not nat.smooth:
            return None
        c = _natural(k, phi, cb, ca, r, signs)
        if c is None:
            return None
        got = _box_slopes(k, phi, B, A, signs, nat, c.e)
        if got is None:
            return None
        (gb, ga), _e = got
        w = arb(wt)
        total += w * c.e
        sb += w * gb
        sa += w * ga
        norm += abs(w)
    if not norm > 0:
        return None
    lb = (total + sb * (B - cb) + sa * (A - ca)) / norm
    return lb.lower() if lb > 0 else arb(0)


# ---------------------------------------------------------------- upper bound

def cell_bound(k: ArbKernels, lo_deg: float, hi_deg: float, beta_deg: float,
               a2: float, rho: float, cos_mu_max: float | None):
    """(upper, lower) in rad over the cell phi1 in [lo_deg, hi_deg] of the
    design: upper >= max |e| on the cell, lower <= |e| at its midpoint; or a
    string naming what is not proven there ("assembly", "transmission",
    "transmission violated", "smoothness")."""
    B, A, r = to_rad(arb(beta_deg)), arb(a2), arb(rho)
    signs = _signs(k, B, A)
    if len(signs) != 1:
        return "assembly"
    cell = to_rad(interval(lo_deg, hi_deg))
    nat = _natural(k, cell, B, A, r, signs)
    if nat is None or not nat.smooth:
        return "assembly"
    if cos_mu_max is not None:
        c = k.cos_mu(cell, B, A)
        if c > cos_mu_max or c < -cos_mu_max:
            return "transmission violated"
        if not (c <= cos_mu_max and c >= -cos_mu_max):
            return "transmission"
    mid = 0.5 * (lo_deg + hi_deg)
    m = to_rad(arb(mid))
    half = to_rad(arb(hi_deg) - arb(mid)).union(to_rad(arb(mid) - arb(lo_deg)))
    half = half.abs_upper()
    nm = _natural(k, m, B, A, r, signs)
    if nm is None or not nm.smooth:
        return "assembly"
    u_m, v_m, d1_m, _ = k.steer(m, r)
    f1, f2, *_ = k.phi(m, nm.e + nm.ideal, B, A)
    if not (f2 > 0 or f2 < 0):
        return "smoothness"
    de_m = -f1 / f2 - d1_m
    _u, _v, _d1, d2 = k.steer(cell, r)
    f1, f2, f11, f12, f22 = k.phi(cell, nat.e + nat.ideal, B, A)
    if not (f2 > 0 or f2 < 0):
        return "smoothness"
    p1 = -f1 / f2
    p2 = -(f11 + 2 * f12 * p1 + f22 * p1 * p1) / f2
    dde = p2 - d2
    upper = taylor_abs_upper(nm.e, de_m, dde / 2, half)
    natural = nat.e.abs_upper()
    if natural < upper:
        upper = natural
    return upper, nm.e.abs_lower()


def _covers(boxes: list[tuple[tuple[float, float], tuple[float, float]]],
            bb: tuple[float, float], aa: tuple[float, float]) -> bool:
    """Do the boxes (beta, a2 pairs) cover bb x aa? A sweep over the beta
    breakpoints; in each slab the a2 intervals of the boxes spanning it must
    cover aa."""
    pts = sorted({bb[0], bb[1]} | {v for b, _a in boxes for v in b
                                   if bb[0] < v < bb[1]})
    slabs = [(pts[i], pts[i + 1]) for i in range(len(pts) - 1)] or [(bb[0], bb[1])]
    order = sorted(range(len(boxes)), key=lambda i: boxes[i][0][0])
    active: list[int] = []
    j = 0
    for s_lo, s_hi in slabs:
        while j < len(order) and boxes[order[j]][0][0] <= s_lo:
            active.append(order[j])
            j += 1
        active = [i for i in active if boxes[i][0][1] >= s_hi]
        spans = sorted(boxes[i][1] for i in active)
        reach, ok = aa[0], False
        for lo, hi in spans:
            if lo > reach:
                break
            if hi >= reach:
                reach = hi
            if reach >= aa[1]:
                ok = True
                break
        if not ok and not (spans and aa[0] == aa[1]
                           and any(lo <= aa[0] <= hi for lo, hi in spans)):
            return False
    return True


def verify_log(doc: Any) -> Verified:
    """Re-prove the log (a parsed JSON object). Raises ProofLogError for a log
    that is malformed and ProofFailure for a claim that does not re-prove."""
    check_precision()
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        _fail(f"not a {FORMAT} document; allowed: a log written by kinsym "
              "minimax")
    version = doc.get("version")
    if version not in VERSIONS or isinstance(version, bool):
        _fail(f"version={version!r:.20}; allowed: one of {list(VERSIONS)}")
    prob = _get(doc, "problem", "the log")
    if isinstance(prob, dict) and prob.get("mechanism") == "rack-and-pinion":
        from kinsym.minimax.verify_rack import verify_rack_log

        return verify_rack_log(doc, int(version))
    rho = _num(_get(prob, "rho", "problem"), "rho")
    if not 0 < rho <= 10:
        _fail(f"rho={rho!r}; allowed: 0 < rho <= 10")
    lo, hi = _pair(_get(prob, "phi1_deg", "problem"), "phi1_deg")
    if not -90 < lo < 0 < hi < math.degrees(math.atan2(1, rho)):
        _fail(f"phi1_deg=[{lo!r}, {hi!r}]; allowed: -90 < lo < 0 < hi < "
              "acot(rho) deg")
    mu = _get(prob, "mu_min_deg", "problem")
    cmax = None
    if mu is not None:
        mu = _num(mu, "mu_min_deg")
        if not 0 < mu < 90:
            _fail(f"mu_min_deg={mu!r}; allowed: 0 < mu_min_deg < 90")
        cmax = to_rad(arb(mu)).cos()
    box = _get(prob, "box", "problem")
    bb = _pair(_get(box, "beta_deg", "box"), "box.beta_deg")
    aa = _pair(_get(box, "a2", "box"), "box.a2")
    if not (-90 < bb[0] and bb[1] < 90 and aa[0] > 0):
        _fail(f"box beta_deg={list(bb)}, a2={list(aa)}; allowed: -90 < beta < 90 "
              "deg, a2 > 0")
    claim = _get(doc, "claim", "the log")
    L = _num(_get(claim, "lower_deg", "claim"), "claim.lower_deg")
    U = _num(_get(claim, "upper_deg", "claim"), "claim.upper_deg")
    if not 0 <= L <= U:
        _fail(f"claim [{L!r}, {U!r}]; allowed: 0 <= lower_deg <= upper_deg")
    k = arb_kernels()

    # the boxes: coverage, then each bound
    raw = _get(doc, "boxes", "the log")
    if not isinstance(raw, list) or not raw or len(raw) > MAX_BOXES:
        _fail(f"boxes: a list of 1..{MAX_BOXES} boxes expected")
    parsed, n_ex, lowest = [], 0, math.inf
    for i, bx in enumerate(raw):
        b = _pair(_get(bx, "beta_deg", f"box {i}"), f"box {i} beta_deg")
        a = _pair(_get(bx, "a2", f"box {i}"), f"box {i} a2")
        if not (-90 < b[0] and b[1] < 90 and a[0] > 0):
            _fail(f"box {i} lies outside -90 < beta < 90 deg, a2 > 0")
        ws = _get(bx, "witness_phi1_deg", f"box {i}")
        if not isinstance(ws, list) or not ws or len(ws) > 64:
            _fail(f"box {i} witness_phi1_deg: a list of 1..64 angles expected")
        ws = [_num(w, f"box {i} witness") for w in ws]
        if not all(lo <= w <= hi for w in ws):
            _fail(f"box {i} has a witness angle outside [{lo!r}, {hi!r}] deg")
        parsed.append((b, a, bx, ws))
    if not _covers([(b, a) for b, a, _x, _w in parsed], bb, aa):
        raise ProofFailure("proof log: the boxes do not cover the design box "
                           f"beta_deg={list(bb)}, a2={list(aa)}")
    for i, (b, a, bx, ws) in enumerate(parsed):
        why = bx.get("excluded") if isinstance(bx, dict) else None
        if why is not None:
            if why not in ("assembly", "transmission"):
                _fail(f"box {i} excluded={why!r:.30}; allowed: 'assembly', "
                      "'transmission'")
            if why == "transmission" and cmax is None:
                _fail(f"box {i} is excluded by a transmission bound the "
                      "problem does not state")
            if not excluded_at(k, ws[0], b, a, rho, cmax, why):
                raise ProofFailure(f"proof log: box {i} is not excluded by "
                                   f"{why} at phi1={ws[0]!r} deg")
            n_ex += 1
            continue
        claimed = _num(_get(bx, "lower_deg", f"box {i}"), f"box {i} lower_deg")
        wts = bx.get("weights")
        if wts is not None:  # the combined (linearised Chebyshev) bound
            if version < 2 or not isinstance(wts, list) or len(wts) != len(ws):
                _fail(f"box {i} weights: one real per witness angle expected "
                      "(format version 2)")
            wts = [_num(v, f"box {i} weight") for v in wts]
            lb = combined_lower_bound(k, ws, wts, b, a, rho)
            if lb is None or not to_rad(arb(claimed)) <= lb:
                raise ProofFailure(f"proof log: box {i} does not re-prove its "
                                   f"lower bound {claimed!r} deg")
            lowest = min(lowest, claimed)
            continue
        best = None
        for w in ws:
            lb = box_lower_bound(k, w, b, a, rho)
            if lb is None:  # no design assembles: excluded by itself
                best = None
                break
            best = lb if best is None or lb > best else best
        if best is not None and not to_rad(arb(claimed)) <= best:
            raise ProofFailure(f"proof log: box {i} does not re-prove its lower "
                               f"bound {claimed!r} deg")
        lowest = min(lowest, claimed)
    if not lowest >= L:
        raise ProofFailure(f"proof log: a box bound is below the claimed "
                           f"lower_deg={L!r}")

    # the design: inside the box, then its cells
    inc = _get(doc, "design", "the log")
    db = _num(_get(inc, "beta_deg", "design"), "design.beta_deg")
    da = _num(_get(inc, "a2", "design"), "design.a2")
    if not (bb[0] <= db <= bb[1] and aa[0] <= da <= aa[1]):
        raise ProofFailure(f"proof log: the design (beta_deg={db!r}, a2={da!r}) "
                           "is outside the design box")
    cuts = _get(inc, "cells_phi1_deg", "design")
    if not isinstance(cuts, list) or not 2 <= len(cuts) <= MAX_CELLS + 1:
        _fail(f"design.cells_phi1_deg: 2..{MAX_CELLS + 1} breakpoints expected")
    cuts = [_num(c, "design.cells_phi1_deg") for c in cuts]
    if cuts[0] != lo or cuts[-1] != hi or any(
            q <= p for p, q in zip(cuts, cuts[1:], strict=False)):
        raise ProofFailure("proof log: the design's cells do not cover the "
                           f"range [{lo!r}, {hi!r}] deg in increasing order")
    u_rad = to_rad(arb(U))
    for p, q in zip(cuts, cuts[1:], strict=False):
        got = cell_bound(k, p, q, db, da, rho, cmax)
        if isinstance(got, str):
            raise ProofFailure(f"proof log: on phi1 in [{p!r}, {q!r}] deg the "
                               f"design's {got} is not proven")
        if not got[0] <= u_rad:
            raise ProofFailure(f"proof log: on phi1 in [{p!r}, {q!r}] deg the "
                               f"error is not proven below upper_deg={U!r}")
    return Verified(lower_deg=L, upper_deg=U, n_boxes=len(parsed), n_excluded=n_ex,
                    n_cells=len(cuts) - 1, design={"beta_deg": db, "a2": da},
                    box={"beta_deg": list(bb), "a2": list(aa)})


def verify_file(path: str | Path) -> Verified:
    """:func:`verify_log` of a JSON file (refused beyond MAX_BYTES)."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_BYTES:
            _fail(f"{p} is {size} bytes; allowed: at most {MAX_BYTES}")
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        _fail(f"cannot read {p}: {exc.strerror or exc}")
    except UnicodeDecodeError:
        _fail(f"{p} is not UTF-8 text; allowed: a JSON proof log")
    try:
        doc = json.loads(text, parse_constant=lambda c: _fail(
            f"{c} in {p}; allowed: finite numbers"))
    except json.JSONDecodeError as exc:
        _fail(f"{p} is not JSON ({exc.msg} at line {exc.lineno}); allowed: a "
              "JSON proof log")
    except RecursionError:
        _fail(f"{p} nests too deeply; allowed: a JSON proof log")
    return verify_log(doc)
