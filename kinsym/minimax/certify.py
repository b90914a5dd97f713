"""The certified global minimax of the steering four-bar (Sec. 2): an
enclosure [L, U] of

    min over the design box of  max over phi1 in [lo, hi] of |e(phi1)|,

e the structural error (as in :mod:`kinsym.refine.minimax`), the design
(beta, a2) with a1 = 1, inner wheel as input, by branch and bound:

* U: a returned design's maximum over the continuous range, bounded by
  :func:`kinsym.minimax.upper.range_bound` (assembly and the transmission
  bound proven along the way). First incumbents: the least-squares critical
  points (:func:`kinsym.fourbar.synthesize`), their local minimax
  (:func:`kinsym.refine.minimax`), a coarse grid; each polished by a
  box-constrained local minimax.
* L: every box of a bisection of the design box gets a lower bound from its
  witness angles (the peaks of |e| at its centre and its parent's), one at
  a time and then together (the combined bound: the dual of the linearised
  Chebyshev problem over the peaks, whose weights enter the log), or is
  excluded where no design of it assembles or keeps the transmission bound
  (:mod:`kinsym.minimax.verify`); a box is final once its bound is within
  ``tol_deg`` of U. L is the least bound of the final boxes.

The proof log (:meth:`MinimaxCertificate.log`) holds the final boxes with
their bounds and witness angles, and the design with its cells;
:func:`kinsym.minimax.verify.verify_log` re-proves both from it alone.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from flint import arb

from kinsym.errors import (
    InputError,
    check_int,
    check_interval,
    check_positive,
    collect,
)
from kinsym.fourbar.paper import DUDITA
from kinsym.minimax import search
from kinsym.minimax.upper import RangeBound, range_bound
from kinsym.minimax.verify import (
    FORMAT,
    VERSION,
    arb_kernels,
    box_lower_bound,
    check_precision,
    combined_lower_bound,
    excluded_at,
    lower_float,
    to_rad,
)

__all__ = ["MinimaxCertificate", "certify_minimax", "DEFAULT_BOX", "TOL_DEG"]

TOL_DEG = 1e-4  # U - L target (deg)
#: the stated design box: beta in degrees, a2 with a1 = 1: the uncrossed
#: linkages (a3 > 0) with arms up to half the kingpin distance, where the
#: minimax optimum of Duditia's specification sits on the arm-length bound
DEFAULT_BOX = {"beta_deg": (-60.0, -5.0), "a2": (0.05, 0.5)}
_GRID = 101  # phi1 points of a box centre's float error curve
_TOP = 3  # peaks of the centre's curve added as witnesses
_KEEP = 6  # witnesses carried to a child
_MIN_REL = 1e-13
_PEAKS = 6  # peaks of the centre's curve in the combined bound
_SINGLE = 3  # witnesses tried one at a time
_COMB_MAX = 5  # angles of the combined bound (the largest |e| at the centre)
_KEEP_COMB = 8  # a box narrower than this (relative) is not split


@dataclass
class MinimaxCertificate:
    """[lower_deg, upper_deg] encloses the global minimum of the maximum
    steering error over ``box`` (beta_deg, a2 with a1 = 1); ``design`` attains
    upper_deg (bounded over the continuous range). ``closed``: upper - lower
    <= tol_deg."""

    rho: float
    phi1_deg: tuple[float, float]
    mu_min_deg: float | None
    box: dict[str, tuple[float, float]]
    lower_deg: float
    upper_deg: float
    beta_deg: float
    a2: float
    tol_deg: float
    n_boxes: int
    n_excluded: int
    n_processed: int
    seconds: float
    boxes: list[dict] = field(repr=False, default_factory=list)
    cuts: list[float] = field(repr=False, default_factory=list)
    incumbents: list[dict] = field(repr=False, default_factory=list)

    @property
    def closed(self) -> bool:
        return self.upper_deg - self.lower_deg <= self.tol_deg

    def summary(self) -> str:
        """Three lines: the box, the enclosure [L, U] with its gap, the
        design and the count of final boxes."""
        (b0, b1), (a0, a1) = self.box["beta_deg"], self.box["a2"]
        mu = "" if self.mu_min_deg is None else f", mu >= {self.mu_min_deg:g} deg"
        return (f"box beta in [{b0:g}, {b1:g}] deg, a2 in [{a0:.5f}, {a1:.5f}]"
                f"{mu}\n"
                f"  max error in [{self.lower_deg:.6f}, {self.upper_deg:.6f}] deg, "
                f"U - L = {self.upper_deg - self.lower_deg:.1e} deg\n"
                f"  design beta = {self.beta_deg:.5f} deg, a2 = {self.a2:.5f}; "
                f"{self.n_boxes} final boxes ({self.n_excluded} excluded)")

    def resimulated_max_deg(self, n: int = 200_001) -> float:
        """The design's maximum error (deg) re-simulated independently of the
        search: the Sec. 2 structural error on an ``n``-point grid."""
        from kinsym.fourbar import structural_error

        b = math.radians(self.beta_deg)
        return structural_error(self.a2 * math.sin(b), self.a2 * math.cos(b),
                                self.rho, *self.phi1_deg, n).max_deg

    def log(self) -> dict[str, Any]:
        """The proof log (JSON-ready): problem, claim, final boxes, design."""
        return {
            "format": FORMAT, "version": VERSION,
            "about": "min over the box of max over phi1 in [lo, hi] of the "
                     "steering error |phi2_linkage - phi2_steering| (deg); a1 = "
                     "1, inner wheel phi1 as input; every number an exact "
                     "binary64 value; re-check with kinsym verify-minimax",
            "problem": {"rho": self.rho, "phi1_deg": list(self.phi1_deg),
                        "mu_min_deg": self.mu_min_deg,
                        "box": {k: list(v) for k, v in self.box.items()}},
            "claim": {"lower_deg": self.lower_deg, "upper_deg": self.upper_deg},
            "design": {"beta_deg": self.beta_deg, "a2": self.a2,
                       "cells_phi1_deg": list(self.cuts)},
            "boxes": [{k: list(v) if isinstance(v, list) else v
                       for k, v in b.items()} for b in self.boxes],
        }

    def write_log(self, path: str | os.PathLike) -> Path:
        """Write the proof log as JSON, all or nothing (a temporary file
        beside the target, renamed in when complete)."""
        from kinsym.export import atomic_write_text

        text = json.dumps(self.log(), indent=1, allow_nan=False) + "\n"
        return atomic_write_text(path, text, what="the proof log")

    def to_dict(self, proof_log: Any = None) -> dict[str, Any]:
        """The ``minimax_certificate`` block: bounds, box, design, proof_log
        (a path, or the inline log when None)."""
        return {
            "lower_deg": self.lower_deg, "upper_deg": self.upper_deg,
            "box": {k: list(v) for k, v in self.box.items()},
            "design": {"beta_deg": self.beta_deg, "a2": self.a2},
            "closed": self.closed, "tol_deg": self.tol_deg,
            "mu_min_deg": self.mu_min_deg, "n_boxes": self.n_boxes,
            "proof_log": self.log() if proof_log is None else proof_log,
        }


def _check(rho, phi1_deg, beta_deg, a2, mu_min_deg, tol_deg, max_boxes):
    from kinsym.fourbar.data import make_problem

    def pair(name, v, lo, hi, positive=False):
        try:
            a, b = v
        except (TypeError, ValueError):
            raise InputError(f"{name}={v!r} is not a pair; allowed: (lo, hi) with "
                             f"lo <= hi") from None
        if positive:
            a, b = check_positive(f"{name}[0]", a), check_positive(f"{name}[1]", b)
        else:
            a = check_interval(f"{name}[0]", a, lo, hi)
            b = check_interval(f"{name}[1]", b, lo, hi)
        if a > b:
            raise InputError(f"{name}=({a!r}, {b!r}) has lo > hi; allowed: lo <= hi")
        if positive and b > 1e3:
            raise InputError(f"{name}[1]={b!r} is out of range; allowed: "
                             f"{name} <= 1000 (a1 = 1)")
        return float(a), float(b)

    checks = [(make_problem, rho, phi1_deg, 3),
              (pair, "beta_deg", beta_deg, -90.0, 90.0),
              (pair, "a2", a2, 0.0, 0.0, True),
              (check_positive, "tol_deg", tol_deg),
              (check_int, "max_boxes", max_boxes, 1, 10_000_000)]
    if mu_min_deg is not None:
        checks.append((check_interval, "mu_min_deg", mu_min_deg, 0.0, 90.0))
    out = collect(checks)
    if out[3] < 1e-8:
        raise InputError(f"tol_deg={tol_deg!r} is out of range; allowed: "
                         "tol_deg >= 1e-8 (the upper bound's own tolerance)")
    return out


def _starts(rho: float, phi1_deg, bb, aa) -> list[tuple[float, float, str]]:
    """Incumbent candidates (beta_deg, a2, source): the least-squares critical
    points, their local minimax, a coarse grid of the box."""
    from kinsym.fourbar import synthesize
    from kinsym.refine import minimax

    out = []
    try:
        syn = synthesize(rho, phi1_deg, 40, digits=None)
        crit = syn.critical_points
    except (InputError, ArithmeticError, RuntimeError):
        crit = []
    for c in crit:
        out.append((float(c.beta_deg), float(c.a2), f"least squares ({c.kind})"))
    mins = [c for c in crit if c.kind == "minimum"]
    if mins:  # the local minimax from the least-squares optimum
        c = min(mins, key=lambda c: c.z)
        try:
            r = minimax(c.x, c.y, rho, phi1_deg, n_eval=101)
        except (InputError, ArithmeticError, RuntimeError):
            r = None
        if r is not None and r.status != "not_assemblable":
            out.append((r.beta_deg, r.a2, "local minimax"))
    nb = 1 if bb[0] == bb[1] else 48
    na = 1 if aa[0] == aa[1] else 24
    B, A = np.meshgrid(np.linspace(*bb, nb), np.linspace(*aa, na))
    out += [(float(b), float(a), "grid") for b, a in zip(B.ravel(), A.ravel(),
                                                           strict=True)]
    return out


def _margin(phi: np.ndarray, beta_deg: float, a2: float) -> np.ndarray:
    """1 - (R / |P, Q|)^2 of the design on the grid: 0 at a dead centre."""
    P, Q, R = (np.broadcast_to(np.asarray(v, float), phi.shape) for v in
               search.float_kernels().pqr(phi, math.radians(beta_deg), a2))
    with np.errstate(invalid="ignore", divide="ignore"):
        m = 1.0 - (R / np.hypot(P, Q)) ** 2
    return np.nan_to_num(m, nan=0.0)


def _clip(v, lo, hi):
    return min(max(v, lo), hi)


def _incumbent(rho, phi1_deg, bb, aa, cos_mu_max, cmax_arb):
    """The best polished candidate and its rigorous range bound."""
    cands = _starts(rho, phi1_deg, bb, aa)
    phi = np.radians(np.linspace(*phi1_deg, _GRID))
    inside = [(_clip(b, *bb), _clip(a, *aa), s) for b, a, s in cands]
    F = search.max_errors(np.radians([c[0] for c in inside]),
                          np.array([c[1] for c in inside]), rho, phi, cos_mu_max)
    order = [i for i in np.argsort(F) if np.isfinite(F[i])]
    tried: list[tuple[float, float, str, float]] = []
    starts: list[tuple[float, float]] = []
    for i in order:  # the two best distinct starts
        if len(tried) >= 2:
            break
        b, a, src = inside[i]
        if any(abs(b - sb) <= 1e-3 * max(1.0, bb[1] - bb[0])
               and abs(a - sa) <= 1e-3 * max(aa[1] - aa[0], 1e-12)
               for sb, sa in starts):
            continue
        starts.append((b, a))
        got = search.local_minimax(math.radians(b), a, rho, phi1_deg,
                                   beta_box=tuple(math.radians(v) for v in bb),
                                   a2_box=aa, cos_mu_max=cos_mu_max)
        if got is not None:
            b, a = math.degrees(got[0]), got[1]
            b, a = _clip(b, *bb), _clip(a, *aa)
        tried.append((b, a, src, float(search.max_errors(
            np.radians([b]), np.array([a]), rho,
            np.radians(np.linspace(*phi1_deg, 2001)), cos_mu_max)[0])))
    tried.sort(key=lambda t: t[3])
    best: tuple[float, float, RangeBound] | None = None
    for b, a, _s, f in tried:
        if not math.isfinite(f):
            continue
        rb = range_bound(b, a, rho, phi1_deg, cos_mu_max=cmax_arb)
        if rb.proven and (best is None or rb.upper_deg < best[2].upper_deg):
            best = (b, a, rb)
        if best is not None:
            break
    return best, [{"beta_deg": b, "a2": a, "source": s, "grid_max_deg":
                   math.degrees(f) if math.isfinite(f) else None}
                  for b, a, s, f in tried]


def _combined(k, ws: list[float], b, a, cb: float, ca: float, rho: float):
    """(lower_deg, weights) of the combined bound of the box over the angles
    ``ws`` (deg): the weights from the float linearisation at the centre
    (:func:`kinsym.minimax.search.chebyshev_weights`), the bound in Arb
    (:func:`kinsym.minimax.verify.combined_lower_bound`); None when it does
    not apply (a witness where the box does not assemble smoothly)."""
    model = search.linear_model(math.radians(cb), ca, rho, np.radians(ws))
    if model is None:
        return None
    e, J = model
    top = np.argsort(-np.abs(e), kind="stable")[:_COMB_MAX]
    top = top[np.abs(e[top]) >= 0.25 * np.abs(e[top[0]])]
    ws, e, J = [ws[i] for i in top], e[top], J[top]
    h = np.array([math.radians(0.5 * (b[1] - b[0])), 0.5 * (a[1] - a[0])])
    w, val = search.chebyshev_weights(e, J, h)
    if not val > 0:
        return None
    keep = np.abs(w) > 1e-12 * np.max(np.abs(w))
    w = np.where(keep, w, 0.0)
    lb = combined_lower_bound(k, ws, [float(v) for v in w], b, a, rho)
    if lb is None:
        return None
    return (max(0.0, lower_float(lb * 180 / arb.pi() * (1 - arb(2) ** -40))),
            ws, w)


def certify_minimax(rho: float, phi1_deg: tuple[float, float] = DUDITA["phi1_deg"],
                    *, beta_deg: tuple[float, float] = DEFAULT_BOX["beta_deg"],
                    a2: tuple[float, float] = DEFAULT_BOX["a2"],
                    mu_min_deg: float | None = None, tol_deg: float = TOL_DEG,
                    max_boxes: int = 200_000) -> MinimaxCertificate:
    """Certified global minimax of the steering four-bar over a design box.

    Parameters
    ----------
    rho : b/a (eq. 3b), as :func:`kinsym.fourbar.synthesize`.
    phi1_deg : (lo, hi) range of the inner wheel angle in degrees.
    beta_deg, a2 : the design box (beta of eq. 6 in degrees, -90..90; a2 with
        a1 = 1, > 0); lo = hi fixes a parameter.
    mu_min_deg : transmission-angle bound: designs must keep mu at C within
        [mu_min, 180 - mu_min] over the whole range (None: no bound).
    tol_deg : target of U - L (deg).
    max_boxes : boxes processed before the search stops with the bound it
        has (``closed`` False then).

    Returns
    -------
    MinimaxCertificate. Raises InputError for bad inputs, NumericalError
    when no design of the box can be certified (none assembles, or none
    keeps the transmission bound) or the ambient Arb precision is below 53
    bits.
    """
    from kinsym.errors import NumericalError

    prob, bb, aa, tol, max_boxes, *mu = _check(rho, phi1_deg, beta_deg, a2,
                                               mu_min_deg, tol_deg, max_boxes)
    check_precision()
    t0 = time.perf_counter()
    rho = float(rho)
    rng = (float(phi1_deg[0]), float(phi1_deg[1]))
    mu_f = float(mu[0]) if mu else None
    cmax_arb = to_rad(arb(mu_f)).cos() if mu_f is not None else None
    cmax = math.cos(math.radians(mu_f)) if mu_f is not None else None
    k = arb_kernels()
    best, tried = _incumbent(rho, rng, bb, aa, cmax, cmax_arb)
    if best is None:
        raise NumericalError(
            f"no design of the box beta_deg={list(bb)}, a2={list(aa)} could be "
            "certified to assemble over phi1 in "
            f"[{rng[0]:g}, {rng[1]:g}] deg"
            + ("" if mu_f is None else f" with mu >= {mu_f:g} deg")
            + "; allowed: a box that holds such a design")
    inc_b, inc_a, inc_rb = best
    U = inc_rb.upper_deg
    phi = np.radians(np.linspace(*rng, _GRID))
    lo_r, hi_r = rng

    final: list[dict] = []
    n_ex = 0
    stack: list[tuple[tuple[float, float], tuple[float, float], list[float],
                      list[float]]] = [(bb, aa, [], [])]
    processed = 0
    scale_b = max(bb[1] - bb[0], 1e-300)
    scale_a = max(aa[1] - aa[0], 1e-300)

    def deg_lower(lb: arb) -> float:
        return max(0.0, lower_float(lb * 180 / arb.pi() * (1 - arb(2) ** -40)))

    while stack:
        b, a, inherited, comb_inh = stack.pop()
        processed += 1
        cb, ca = 0.5 * (b[0] + b[1]), 0.5 * (a[0] + a[1])
        e, ok, p2 = search.errors(np.radians([cb]), np.array([ca]), rho, phi)
        row = np.nan_to_num(e[0], nan=0.0)
        cand = [math.degrees(t) for t in search.peaks(row, phi, _TOP)]
        # and the largest |e| away from a dead centre, where |e| moves with
        # the design without bound (the enclosures there are wide)
        margin = _margin(phi, cb, ca)
        far = np.abs(row) * np.minimum(1.0, margin / 0.1)
        if np.any(far > 0):
            cand.append(math.degrees(float(phi[int(np.argmax(far))])))
        ws = list(dict.fromkeys([_clip(w, lo_r, hi_r) for w in cand + inherited]))
        # exclusion: where the centre fails to assemble or to keep mu
        why_w = None
        if not ok[0]:
            k_f = search.float_kernels()
            P, Q, R = (np.broadcast_to(np.asarray(v, float), phi.shape) for v in
                       k_f.pqr(phi, math.radians(cb), ca))
            with np.errstate(invalid="ignore", divide="ignore"):
                worst = float(phi[int(np.nanargmax(np.abs(R / np.hypot(P, Q))))])
            w = _clip(math.degrees(worst), lo_r, hi_r)
            for cand_w in (w, lo_r, hi_r):
                if excluded_at(k, cand_w, b, a, rho, cmax_arb, "assembly"):
                    why_w = ("assembly", cand_w)
                    break
        if why_w is None and cmax is not None:
            cm = np.abs(np.broadcast_to(np.asarray(search.float_kernels().cos_mu(
                phi, math.radians(cb), ca), float), phi.shape))
            if float(np.max(cm)) > cmax:
                w = _clip(math.degrees(float(phi[int(np.argmax(cm))])), lo_r, hi_r)
                if excluded_at(k, w, b, a, rho, cmax_arb, "transmission"):
                    why_w = ("transmission", w)
        if why_w is not None:
            final.append({"beta_deg": list(b), "a2": list(a),
                          "excluded": why_w[0], "witness_phi1_deg": [why_w[1]]})
            n_ex += 1
            continue
        # the witnesses where the centre's error is largest first; stop at
        # the first that closes the box
        at_c = np.interp(np.radians(ws), phi, np.abs(row))
        ws = [ws[i] for i in np.argsort(-at_c, kind="stable")]
        if inherited and inherited[0] in ws:  # the parent's best leads
            ws.remove(inherited[0])
            ws.insert(0, inherited[0])
        best_lb, best_w = None, None
        goal = arb(U - tol) * arb.pi() / 180
        for w in ws[:_SINGLE]:
            lb = box_lower_bound(k, w, b, a, rho)
            if lb is None:
                best_lb, best_w = None, w
                break
            if best_lb is None or lb > best_lb:
                best_lb, best_w = lb, w
            if best_lb >= goal * (1 + arb(2) ** -30):
                break
        if best_lb is None:  # no design assembles at best_w
            final.append({"beta_deg": list(b), "a2": list(a),
                          "excluded": "assembly", "witness_phi1_deg": [best_w]})
            n_ex += 1
            continue
        L_box = deg_lower(best_lb)
        if L_box >= U - tol:
            final.append({"beta_deg": list(b), "a2": list(a), "lower_deg": L_box,
                          "witness_phi1_deg": [best_w]})
            continue
        # the peaks together: the linearised Chebyshev bound
        peaks_w = list(dict.fromkeys(
            [_clip(math.degrees(t), lo_r, hi_r) for t in
             search.peaks(row, phi, _PEAKS)] + comb_inh))[:_KEEP_COMB]
        comb = _combined(k, peaks_w, b, a, cb, ca, rho)
        if comb is not None and comb[0] > L_box:
            L_box, comb_ws, comb_w = comb
            comb_inh = [w for w, wt in zip(comb_ws, comb_w, strict=True) if wt]
            if L_box >= U - tol:
                final.append({"beta_deg": list(b), "a2": list(a),
                              "lower_deg": L_box,
                              "witness_phi1_deg": list(comb_ws),
                              "weights": [float(v) for v in comb_w]})
                continue
        # a promising centre: polish it into a new incumbent
        f_c = float(np.max(np.abs(row))) if ok[0] else math.inf
        if math.degrees(f_c) < U - tol / 2:
            got = search.local_minimax(math.radians(cb), ca, rho, rng,
                                       beta_box=(math.radians(b[0]),
                                                 math.radians(b[1])),
                                       a2_box=a, cos_mu_max=cmax)
            if got is not None:
                nb_, na_ = _clip(math.degrees(got[0]), *b), _clip(got[1], *a)
                rb = range_bound(nb_, na_, rho, rng, cos_mu_max=cmax_arb)
                if rb.proven and rb.upper_deg < U:
                    inc_b, inc_a, inc_rb, U = nb_, na_, rb, rb.upper_deg
                    tried.append({"beta_deg": nb_, "a2": na_,
                                  "source": "box centre", "grid_max_deg": None})
        wb, wa = b[1] - b[0], a[1] - a[0]
        can_b = wb > _MIN_REL * scale_b and wb > 0
        can_a = wa > _MIN_REL * scale_a and wa > 0
        if processed >= max_boxes or not (can_b or can_a):
            final.append({"beta_deg": list(b), "a2": list(a), "lower_deg": L_box,
                          "witness_phi1_deg": [best_w]})
            continue
        # split where the error moves most across the box (float slopes at the
        # centre's worst angle), else the relatively wider side
        i = int(np.argmin(np.abs(phi - math.radians(best_w))))
        f2, fbeta, fa2 = (float(np.broadcast_to(np.asarray(v, float),
                                                phi.shape)[i]) for v in
                          search.float_kernels().design(phi[i], p2[0, i],
                                                        math.radians(cb), ca))
        sb = abs(fbeta / f2) * math.radians(wb) if f2 else math.inf
        sa = abs(fa2 / f2) * wa if f2 else math.inf
        rel_b, rel_a = wb / scale_b, wa / scale_a
        if not (math.isfinite(sb) and math.isfinite(sa)) or sb == sa \
                or rel_b > 1e3 * rel_a or rel_a > 1e3 * rel_b:
            sb, sa = rel_b, rel_a  # never let one side shrink alone
        keep = ([best_w] + [w for w in ws if w != best_w])[:_KEEP]
        if can_b and (sb >= sa or not can_a):
            m = 0.5 * (b[0] + b[1])
            kids = [((b[0], m), a), ((m, b[1]), a)]
        else:
            m = 0.5 * (a[0] + a[1])
            kids = [(b, (a[0], m)), (b, (m, a[1]))]
        for kb, ka in kids:
            stack.append((kb, ka, keep, comb_inh))

    lows = [bx["lower_deg"] for bx in final if "lower_deg" in bx]
    L = min(lows) if lows else U
    L = min(L, U)
    return MinimaxCertificate(
        rho=rho, phi1_deg=rng, mu_min_deg=mu_f,
        box={"beta_deg": bb, "a2": aa}, lower_deg=L, upper_deg=U,
        beta_deg=inc_b, a2=inc_a, tol_deg=tol, n_boxes=len(final),
        n_excluded=n_ex, n_processed=processed,
        seconds=time.perf_counter() - t0, boxes=final, cuts=inc_rb.cuts,
        incumbents=tried)
