"""The certified global minimax of the rack-and-pinion: an enclosure [L, U] of

    min over the qualifying designs of  max over both turns, d in [0, max], of |e|,

e the steering error of :func:`kinsym.rack.simulate` against 100 % Ackermann,
over the three unknowns left by the cognate gauge (arm angle alpha, arm length
lam and rack offset h in units of p; :mod:`kinsym.minimax.rack_bounds`), with
the transmission bound mu >= mu_min and the packaging box as rigorous
constraints. As for the trapezoid (:mod:`kinsym.minimax.certify`):

* U: a design polished by sequential linear programming from the given
  start, or from the least-squares critical points and the local optima of
  :func:`kinsym.rack.rack_and_pinion` (the transmission bound raised by a
  small margin, so that it is proven with room), bounded over the
  continuous range of both turns by adaptive cells.
* L: a best-first bisection of the search box (the open box of least bound
  is split next); each box is excluded (packaging, assembly, transmission)
  or bounded by one witness angle or by the combined (linearised
  Chebyshev) bound over the peaks of its centre, when it is made.

The search stops at ``time_limit_s`` or ``max_boxes``; what it has not closed
by then enters the log with the bound it has, and ``closed`` says whether
U - L <= tol_deg.
"""

from __future__ import annotations

import heapq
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
    NumericalError,
    check_int,
    check_interval,
    check_positive,
    collect,
)
from kinsym.minimax import rack_bounds as RB
from kinsym.minimax import search
from kinsym.minimax.verify import (
    FORMAT,
    VERSION,
    check_precision,
    lower_float,
    upper_float,
)
from kinsym.rack import DEFAULT_BOX, Box, rack_and_pinion, simulate

__all__ = ["RackMinimaxCertificate", "certify_rack_minimax", "search_box"]

TOL_DEG = 1e-4
MU_MARGIN_DEG = 1e-3  # the incumbent keeps mu this far above mu_min
_GRID = 121  # inner angles per turn of a box centre's float curves
_CELL_TOL_RAD = 1e-9
_MAX_CELLS = 20_000


def search_box(box: Box) -> dict[str, tuple[float, float]]:
    """The gauge unknowns' box that holds every design of the packaging box
    (alpha over the whole circle; lam = |a| / p, h / p; p in box.p)."""
    p0, p1 = box.p
    return {"alpha_deg": (-180.0, 180.0),
            "lam": (box.arm[0] / p1, box.arm[1] / p0),
            "h": (box.offset[0] / p0, box.offset[1] / p0)}


@dataclass
class RackMinimaxCertificate:
    """[lower_deg, upper_deg] encloses the global minimum of the maximum
    steering error (both turns, inner 0..max_inner_deg) over the designs of
    the packaging ``box`` that keep mu >= mu_min_deg; ``design`` (gauge p = 1:
    alpha_deg, lam, h) attains upper_deg, ``natural`` is its member of the
    cognate family inside the box (units of t). ``closed``: upper - lower
    <= tol_deg; when False the enclosure is what the search proved before it
    stopped (``stopped``)."""

    ratio: float
    max_inner_deg: float
    mu_min_deg: float
    box: Box
    search_box: dict[str, tuple[float, float]]
    lower_deg: float
    upper_deg: float
    design: dict[str, float]
    natural: tuple[float, float, float, float]
    tol_deg: float
    n_boxes: int
    n_excluded: int
    n_processed: int
    seconds: float
    stopped: str | None = None
    boxes: list[dict] = field(repr=False, default_factory=list)
    cells: dict[str, list[float]] = field(repr=False, default_factory=dict)

    @property
    def closed(self) -> bool:
        return self.upper_deg - self.lower_deg <= self.tol_deg

    def summary(self) -> str:
        d = self.design
        state = "closed" if self.closed else f"NOT closed ({self.stopped})"
        return (f"rack-and-pinion, t / wheelbase = {self.ratio:g}, inner 0..."
                f"{self.max_inner_deg:g} deg, mu >= {self.mu_min_deg:g} deg\n"
                f"  max error in [{self.lower_deg:.6f}, {self.upper_deg:.6f}] "
                f"deg, U - L = {self.upper_deg - self.lower_deg:.1e} deg, "
                f"{state}\n"
                f"  design alpha = {d['alpha_deg']:.5f} deg, lam = {d['lam']:.5f},"
                f" h = {d['h']:.5f} (p = 1); {self.n_boxes} final boxes "
                f"({self.n_excluded} excluded)")

    def resimulated_max_deg(self, n: int = 200_001) -> float:
        """The design's maximum error (deg) on an ``n``-point grid per turn
        by :func:`kinsym.rack.simulate`, independently of the search."""
        di = np.linspace(0.0, math.radians(self.max_inner_deg), n)
        m = simulate(self.natural, di, _ackermann(self.ratio, di))
        return math.degrees(m.max_error)

    def log(self) -> dict[str, Any]:
        b = self.box
        return {
            "format": FORMAT, "version": VERSION,
            "about": "min over the qualifying rack-and-pinion designs of the "
                     "max over both turns and inner angles 0..max of the "
                     "steering error against 100 % Ackermann (deg); gauge p = "
                     "1; re-check with kinsym verify-minimax",
            "problem": {"mechanism": "rack-and-pinion", "ratio": self.ratio,
                        "max_inner_deg": self.max_inner_deg,
                        "mu_min_deg": self.mu_min_deg,
                        "packaging": {"arm": list(b.arm), "offset": list(b.offset),
                                      "joint": list(b.joint)},
                        "box": {k: list(v) for k, v in self.search_box.items()}},
            "claim": {"lower_deg": self.lower_deg, "upper_deg": self.upper_deg,
                      "closed": self.closed},
            "design": {**self.design,
                       **{f"cells_{t}_deg": list(v) for t, v in self.cells.items()}},
            "boxes": [dict(bx) for bx in self.boxes],
        }

    def write_log(self, path: str | os.PathLike) -> Path:
        """Write the proof log as JSON, all or nothing."""
        from kinsym.export import atomic_write_text

        text = json.dumps(self.log(), indent=1, allow_nan=False) + "\n"
        return atomic_write_text(path, text, what="the proof log")

    def to_dict(self, proof_log: Any = None) -> dict[str, Any]:
        """The ``minimax_certificate`` block (proof_log: a path, or the
        inline log when None)."""
        return {"mechanism": "rack-and-pinion",
                "lower_deg": self.lower_deg, "upper_deg": self.upper_deg,
                "closed": self.closed, "tol_deg": self.tol_deg,
                "stopped": self.stopped,
                "box": {k: list(v) for k, v in self.search_box.items()},
                "packaging": {"arm": list(self.box.arm),
                              "offset": list(self.box.offset),
                              "joint": list(self.box.joint)},
                "design": dict(self.design), "design_t": list(self.natural),
                "mu_min_deg": self.mu_min_deg, "n_boxes": self.n_boxes,
                "seconds": self.seconds,
                "proof_log": self.log() if proof_log is None else proof_log}


def _ackermann(ratio: float, di: np.ndarray) -> np.ndarray:
    from kinsym.rack import ackermann

    return ackermann(ratio)(di)


def _g(alpha_deg: float, lam: float, hh: float) -> tuple[float, float, float, float]:
    a = math.radians(alpha_deg)
    return (lam * math.cos(a), lam * math.sin(a), 1.0, hh)


def _gauge(x) -> tuple[float, float, float]:
    g = np.asarray(x, float) / float(x[2])
    return (math.degrees(math.atan2(g[1], g[0])), math.hypot(g[0], g[1]),
            float(g[3]))


# ---------------------------------------------------------------- incumbent

def _curves(v, ratio, di):
    """Float errors of both turns (one array) and the folded transmission
    angles of the design v = (alpha_deg, lam, h); None if it does not
    assemble on the grid."""
    with np.errstate(all="ignore"):
        m = simulate(_g(*v), di, _ackermann(ratio, di))
    if not m.assembles:
        return None
    return np.concatenate([m.error_left, m.error_right]), m.mu


def _grid_max(v, ratio, di, mu_rad, pk) -> float:
    """max |e| on the grid of a design that assembles, keeps mu and fits the
    packaging box (inf otherwise)."""
    got = _curves(v, ratio, di)
    if got is None or float(np.min(got[1])) < mu_rad:
        return math.inf
    from kinsym.rack.optimum import family_scales

    if family_scales(np.array(_g(*v)), Box(*pk)) is None:
        return math.inf
    return float(np.max(np.abs(got[0])))


def local_minimax_rack(v0, ratio, max_inner_deg, mu_min_deg, box: Box,
                       sbox, iterations: int = 40):
    """Sequential linear programming on min t, |e_j + J_j d| <= t, mu_j +
    M_j d >= mu_min (the epigraph form, slopes by central differences), in
    the gauge unknowns inside the search box and a trust region; a step is
    kept when the grid maximum falls and the design keeps mu and the
    packaging. Returns the design (alpha_deg, lam, h), or None."""
    from scipy.optimize import linprog

    di = np.radians(np.linspace(0.0, max_inner_deg, 161))
    mu_rad = math.radians(mu_min_deg)
    pk = (box.arm, box.offset, box.joint)
    v = np.array(v0, float)
    F = _grid_max(v, ratio, di, mu_rad, pk)
    if not math.isfinite(F):
        return None
    lo = np.array([sbox["alpha_deg"][0], sbox["lam"][0], sbox["h"][0]])
    hi = np.array([sbox["alpha_deg"][1], sbox["lam"][1], sbox["h"][1]])
    radius = np.array([2.0, 0.05, 0.05]) * np.maximum(1.0, np.abs(v))
    steps = np.array([1e-5, 1e-7, 1e-7]) * np.maximum(1.0, np.abs(v))
    for _ in range(iterations):
        e0, mu0 = _curves(v, ratio, di)
        J, M = np.zeros((e0.size, 3)), np.zeros((mu0.size, 3))
        ok = True
        for i in range(3):
            up, dn = v.copy(), v.copy()
            up[i] += steps[i]
            dn[i] -= steps[i]
            a, b = _curves(up, ratio, di), _curves(dn, ratio, di)
            if a is None or b is None:
                ok = False
                break
            J[:, i] = (a[0] - b[0]) / (2 * steps[i])
            M[:, i] = (a[1] - b[1]) / (2 * steps[i])
        if not ok:
            break
        A = np.vstack([np.column_stack([J, -np.ones(e0.size)]),
                       np.column_stack([-J, -np.ones(e0.size)]),
                       np.column_stack([-M, np.zeros(mu0.size)])])
        rhs = np.concatenate([-e0, e0, mu0 - mu_rad])
        # the packaging box, linear in (lam, h) (rack_bounds.packaging_excluded)
        a0, o0, o1 = box.arm[0], box.offset[0], box.offset[1]
        pk_A = np.array([[0, -o1, a0, 0], [0, o0, -a0, 0]], float)
        pk_b = np.array([o1 * v[1] - a0 * v[2], a0 * v[2] - o0 * v[1]])
        A = np.vstack([A, pk_A])
        rhs = np.concatenate([rhs, pk_b])
        bounds = [(max(lo[i] - v[i], -radius[i]), min(hi[i] - v[i], radius[i]))
                  for i in range(3)] + [(None, None)]
        r = linprog(np.array([0, 0, 0, 1.0]), A_ub=A, b_ub=rhs, bounds=bounds,
                    method="highs")
        if r.status != 0:
            radius /= 4
            continue
        w = v + r.x[:3]
        Fw = _grid_max(w, ratio, di, mu_rad, pk)
        if Fw < F:
            v, F = w, Fw
            radius = np.minimum(radius * 2, hi - lo)
        else:
            radius /= 4
        if np.all(radius < 1e-12 * np.maximum(1.0, np.abs(v))):
            break
    return float(v[0]), float(v[1]), float(v[2])


def _seeds(ratio, mx, box, sbox):
    """Least-squares critical points (:func:`kinsym.rack.critical_points`) as
    gauge designs inside the search box, best first."""
    from kinsym.rack import lsq

    try:
        crit = lsq.critical_points(lsq.problem(lsq.ackermann(ratio), mx))
    except (InputError, NumericalError, ArithmeticError):
        return []
    out = []
    for c in sorted(crit.points, key=lambda c: c.phi):
        if c.trivial:
            continue
        lam, alpha = (c.lam, c.alpha) if c.lam > 0 else (-c.lam, c.alpha + math.pi)
        a = math.degrees(math.atan2(math.sin(alpha), math.cos(alpha)))
        out.append((a, lam, c.h))
    return out


# ---------------------------------------------------------------- upper bound

def range_bound_rack(design, ratio, max_inner_deg, mu_min_deg, *,
                     tol_rad=_CELL_TOL_RAD, start=16, max_cells=_MAX_CELLS):
    """(upper_deg, cells per turn) of the design (alpha_deg, lam, h) over
    the continuous range, or (None, status)."""
    k = RB.rack_arb_kernels()
    heap, best_lower, n = [], 0.0, 0

    def push(turn, p, q):
        nonlocal best_lower, n
        n += 1
        got = RB.cell_bound(k, turn, p, q, design, ratio, mu_min_deg)
        if isinstance(got, str):
            if got == "transmission violated" or q - p < 1e-9:
                return got
            heapq.heappush(heap, (-math.inf, turn, p, q, got))
            return None
        up, low = got
        best_lower = max(best_lower, float(low.lower()))
        heapq.heappush(heap, (-upper_float(up), turn, p, q, None))
        return None

    for turn in RB.TURNS:
        cuts = [float(v) for v in np.linspace(0.0, max_inner_deg, start + 1)]
        cuts[-1] = float(max_inner_deg)
        for p, q in zip(cuts, cuts[1:], strict=False):
            bad = push(turn, p, q)
            if bad:
                return None, bad
    while True:
        neg, turn, p, q, why = heap[0]
        if why is None and -neg - best_lower <= tol_rad:
            break
        if n >= max_cells or q - p < 1e-9:
            return None, why or "not converged"
        heapq.heappop(heap)
        m = 0.5 * (p + q)
        for a, b in ((p, m), (m, q)):
            bad = push(turn, a, b)
            if bad:
                return None, bad
    upper = -heap[0][0]
    cells = {t: sorted({c for _n, tt, p, q, _w in heap if tt == t for c in (p, q)})
             for t in RB.TURNS}
    up_deg = upper_float(arb(upper) * 180 / arb.pi() * (1 + arb(2) ** -40))
    return up_deg, cells


# ---------------------------------------------------------------- the search

def _check(ratio, max_inner_deg, mu_min_deg, box, tol_deg, max_boxes,
           time_limit_s):
    out = collect([(check_positive, "ratio", ratio),
                   (check_interval, "max_inner_deg", max_inner_deg, 1.0, 80.0),
                   (check_interval, "mu_min_deg", mu_min_deg, 0.0, 89.0),
                   (check_positive, "tol_deg", tol_deg),
                   (check_int, "max_boxes", max_boxes, 1, 10_000_000),
                   (check_positive, "time_limit_s", time_limit_s)])
    if out[0] > 10:
        raise InputError(f"ratio={ratio!r} is out of range; allowed: 0 < ratio "
                         "<= 10 (t / wheelbase)")
    if not isinstance(box, Box):
        raise InputError(f"box={box!r:.60} is not a kinsym.rack.Box; allowed: "
                         "a kinsym.rack.Box")
    if not box.offset[0] <= 0 <= box.offset[1]:
        raise InputError(f"box offset={box.offset!r}; allowed: an interval "
                         "holding 0 (the rack axis may pass the kingpins)")
    if out[3] < 1e-8:
        raise InputError(f"tol_deg={tol_deg!r} is out of range; allowed: "
                         "tol_deg >= 1e-8")
    return out


def _centre(alpha_deg, lam, hh, ratio, di, tgt, cos_ok):
    """Float curves of the box centre: (errors per turn, mu, assembles)."""
    with np.errstate(all="ignore"):
        m = simulate(_g(alpha_deg, lam, hh), di, tgt)
    return m


def _model(c, wit, ratio, box_h):
    """Float error at the witnesses and its Jacobian in (alpha rad, lam, h)
    at the centre c (central differences; it only steers the weights)."""
    def errs(v):
        out = []
        for turn, d in wit:
            di = np.array([math.radians(d)])
            with np.errstate(all="ignore"):
                m = simulate(_g(*v), di, _ackermann(ratio, di))
            out.append(float((m.error_left if turn == "left"
                              else m.error_right)[0]))
        return np.array(out)

    e0 = errs(c)
    J = np.zeros((len(wit), 3))
    for i in range(3):
        step = max(1e-7, 1e-4 * max(box_h[i], 1e-12))
        up, dn = list(c), list(c)
        up[i] += step * (180 / math.pi if i == 0 else 1)
        dn[i] -= step * (180 / math.pi if i == 0 else 1)
        J[:, i] = (errs(up) - errs(dn)) / (2 * step)
    return e0, J


def certify_rack_minimax(track_m: float, wheelbase_m: float, *,
                         max_inner_deg: float = 40.0, mu_min_deg: float = 35.0,
                         box: Box = DEFAULT_BOX, tol_deg: float = TOL_DEG,
                         max_boxes: int = 200_000, time_limit_s: float = 60.0,
                         start=None) -> RackMinimaxCertificate:
    """Certified global minimax of the rack-and-pinion (the problem of
    :func:`kinsym.rack.rack_and_pinion`: 100 % Ackermann for kingpin track
    ``track_m`` and ``wheelbase_m`` (only t / wheelbase matters), inner
    angles 0..``max_inner_deg`` on both turns, mu >= ``mu_min_deg``, the
    packaging ``box`` in units of t). ``start``: a natural design (a_x, a_y,
    p, h) to polish into the incumbent, such as ``rack_and_pinion(...).design``
    (without one, the least-squares critical points and
    :func:`kinsym.rack.rack_and_pinion` run here, inside the time limit).

    Returns a :class:`RackMinimaxCertificate`; when the search stops at
    ``time_limit_s`` or ``max_boxes`` before U - L <= ``tol_deg``, the
    certificate has ``closed`` False and the enclosure it proved. Raises
    InputError for bad inputs, NumericalError when no design can be
    certified (none meets mu_min in the box) or the ambient Arb precision is
    below 53 bits."""
    ratio, mx, mu, tol, max_boxes, tlim = _check(
        *_ratio_args(track_m, wheelbase_m), max_inner_deg, mu_min_deg, box,
        tol_deg, max_boxes, time_limit_s)
    if start is not None:
        try:
            start = tuple(float(v) for v in start)
        except (TypeError, ValueError):
            start = ()
        if len(start) != 4 or not all(map(math.isfinite, start)) or start[2] <= 0:
            raise InputError(f"start={start!r:.80}; allowed: a natural design "
                             "(a_x, a_y, p, h) of four finite reals with p > 0")
    check_precision()
    t0 = time.perf_counter()
    k = RB.rack_arb_kernels()
    sbox = search_box(box)

    # the incumbent: the given design polished; without one (or where it
    # cannot be proven), the least-squares critical points and the local
    # optima of kinsym.rack's constrained optimum, polished
    pk = (box.arm, box.offset, box.joint)
    best = None
    di_c = np.radians(np.linspace(0.0, mx, 401))

    def rack_optima(mu_i):
        try:
            res = rack_and_pinion(1.0, 1.0 / ratio, max_inner_deg=mx,
                                  mu_min_deg=mu_i, box=box)
        except (InputError, NumericalError):
            return []
        return [_gauge(o.x) for o in res.local_optima[:3]]

    for margin in (MU_MARGIN_DEG, 10 * MU_MARGIN_DEG):
        mu_i = min(mu + margin, 89.0)
        levels = ([lambda: [_gauge(start)]] if start is not None else []) + [
            lambda mu_i=mu_i: _seeds(ratio, mx, box, sbox)[:3] + (
                rack_optima(mu_i) if start is None else []),
            lambda mu_i=mu_i: rack_optima(mu_i) if start is not None else []]
        for level in levels:
            cands = []
            for sd in level():
                got = local_minimax_rack(sd, ratio, mx, mu_i, box, sbox)
                cands += [sd] if got is None else [got, sd]
            cands.sort(key=lambda v, mu_i=mu_i: _grid_max(
                v, ratio, di_c, math.radians(mu_i), pk))
            for des in cands[:4]:
                if not RB.packaging_included((des[1], des[1]), (des[2], des[2]),
                                             *pk):
                    continue
                up, cells = range_bound_rack(des, ratio, mx, mu)
                if up is not None:
                    best = (des, up, cells, None)
                    break
            if best is not None:
                break
        if best is not None:
            break
    if best is None:
        raise NumericalError(f"no design of the box meets mu_min_deg={mu:g} with "
                             "a proven bound; allowed: a looser limit or box")
    des, U, cells, x_nat = best

    di = np.radians(np.linspace(0.0, mx, _GRID))
    tgt = _ackermann(ratio, di)
    roots = (sbox["alpha_deg"], sbox["lam"], sbox["h"])
    scale = [r[1] - r[0] for r in roots]
    final: list[dict] = []
    counts = {"excluded": 0, "processed": 0}

    def deg_lower(lb: arb) -> float:
        return max(0.0, lower_float(lb * 180 / arb.pi() * (1 - arb(2) ** -40)))

    def record(bx, path, **kw):
        return {"alpha_deg": list(bx[0]), "lam": list(bx[1]), "h": list(bx[2]),
                "path": path, **kw}

    def evaluate(bx, path, inh):
        """The box's log entry: excluded, or bounded (lower_deg, witnesses,
        weights); ``inh`` the parent's witnesses."""
        counts["processed"] += 1
        if RB.packaging_excluded(bx[1], bx[2], *pk):
            return record(bx, path, excluded="packaging", witnesses=[["left", 0.0]])
        c = tuple(0.5 * (lo + hi) for lo, hi in bx)
        m = _centre(*c, ratio, di, tgt, None)
        if not m.assembles or float(np.min(m.mu)) < math.radians(mu):
            cand = []
            for turn, e in (("left", m.error_left), ("right", m.error_right)):
                bad = ~np.isfinite(e)
                if np.any(bad):
                    cand.append(("assembly", turn,
                                 float(np.degrees(di[np.argmax(bad)]))))
                cand.append(("assembly", turn, float(mx)))
            n = di.size
            for j, turn in ((0, "left"), (1, "right")):
                mus = m.mu[j * n:(j + 1) * n]
                if np.any(np.isfinite(mus)):
                    cand.append(("transmission", turn,
                                 float(np.degrees(di[int(np.nanargmin(mus))]))))
            for w_why, turn, d in cand:
                if RB.excluded_at(k, w_why, turn, d, bx, ratio, mu):
                    return record(bx, path, excluded=w_why, witnesses=[[turn, d]])
        wit: list[tuple[str, float]] = []
        if m.assembles:
            for turn, e in (("left", m.error_left), ("right", m.error_right)):
                wit += [(turn, math.degrees(t)) for t in
                        search.peaks(np.nan_to_num(e), di, 3)]
            wit.sort(key=lambda w: -abs(float(np.interp(
                math.radians(w[1]), di, np.abs(m.error_left if w[0] == "left"
                                               else m.error_right)))))
        for w in inh:
            if tuple(w) not in wit:
                wit.append(tuple(w))
        L_box, rec = 0.0, ([["left", 0.0]], [1.0])
        goal = U - tol
        for w in wit[:2]:  # one at a time
            e0 = m.error_left if w[0] == "left" else m.error_right
            sgn = 1.0 if float(np.interp(math.radians(w[1]), di, e0)) >= 0 else -1.0
            lb = RB.box_lower_bound(k, [w], [sgn], bx, ratio)
            if lb is not None and deg_lower(lb) > L_box:
                L_box, rec = deg_lower(lb), ([list(w)], [sgn])
            if L_box >= goal:
                break
        if L_box < goal and m.assembles and wit:
            ws = wit[:6]
            h = np.array([math.radians(0.5 * (hi - lo)) if i == 0 else 0.5 * (hi - lo)
                          for i, (lo, hi) in enumerate(bx)])
            e0, J = _model(c, ws, ratio, h)
            if np.all(np.isfinite(e0)) and np.all(np.isfinite(J)):
                w, val = search.chebyshev_weights(e0, J, h)
                if val > 0:
                    w = np.where(np.abs(w) > 1e-12 * np.max(np.abs(w)), w, 0.0)
                    lb = RB.box_lower_bound(k, ws, [float(v) for v in w], bx, ratio)
                    if lb is not None and deg_lower(lb) > L_box:
                        L_box = deg_lower(lb)
                        rec = ([list(v) for v in ws], [float(v) for v in w])
        return record(bx, path, lower_deg=L_box, witnesses=rec[0], weights=rec[1])

    # best first: the open box of least bound is split next, so that when
    # the search stops every open box already carries its proven bound
    heap: list[tuple[float, int, tuple, dict]] = []
    tick = 0

    def place(bx, entry):
        nonlocal tick
        if "excluded" in entry:
            counts["excluded"] += 1
            final.append(entry)
        elif entry["lower_deg"] >= U - tol:
            final.append(entry)
        else:
            tick += 1
            heapq.heappush(heap, (entry["lower_deg"], tick, bx, entry))

    place(roots, evaluate(roots, "", []))
    stopped = None
    while heap:
        if counts["processed"] >= max_boxes:
            stopped = "max_boxes"
            break
        if time.perf_counter() - t0 > tlim:
            stopped = "time limit"
            break
        _lb, _t, bx, entry = heapq.heappop(heap)
        rel = [(hi - lo) / s_ for (lo, hi), s_ in zip(bx, scale, strict=True)]
        ax = int(np.argmax(rel))
        lo, hi = bx[ax]
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            final.append(entry)
            continue
        inh = [tuple(w) for w in entry["witnesses"]]
        for half, tag in (((lo, mid), "012"[ax]), ((mid, hi), "abc"[ax])):
            nb = list(bx)
            nb[ax] = half
            nb = tuple(nb)
            place(nb, evaluate(nb, entry["path"] + tag, inh))
    final.extend(e for _l, _t, _b, e in heap)
    n_ex, processed = counts["excluded"], counts["processed"]

    lows = [b["lower_deg"] for b in final if "lower_deg" in b]
    L = min(min(lows) if lows else U, U)
    ks = _scales(des, box)
    natural = tuple(float(v) * ks for v in _g(*des))
    return RackMinimaxCertificate(
        ratio=ratio, max_inner_deg=mx, mu_min_deg=mu, box=box, search_box=sbox,
        lower_deg=L, upper_deg=U,
        design={"alpha_deg": des[0], "lam": des[1], "h": des[2]},
        natural=natural, tol_deg=tol, n_boxes=len(final), n_excluded=n_ex,
        n_processed=processed, seconds=time.perf_counter() - t0,
        stopped=stopped, boxes=final, cells=cells)


def _scales(des, box: Box) -> float:
    from kinsym.rack.optimum import family_scales

    ks = family_scales(np.array(_g(*des)), box)
    return float(np.mean(ks)) if ks else float(np.mean(box.p))


def _ratio_args(track_m, wheelbase_m):
    t, wb = collect([(check_positive, "track_m", track_m),
                     (check_positive, "wheelbase_m", wheelbase_m)])
    return (t / wb,)
