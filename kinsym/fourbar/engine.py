"""The staged core of the octic route (Sec. 2.3) for a batch of cases.

``solve`` takes plain arrays (rho, lo, hi per case; n points each) and runs, in
the paper's order: data (3a) -> moments (10 through 9b) -> octic (16) with a
rigorous error bound -> proven real roots y -> x from the cubics (12)-(13) ->
Newton polish on (11a)-(11b) -> kind from the Hessian -> design error z from
the data (10a). Link lengths (17)-(18) and the structural error are stages
the callers run on the points they report. A case the float64 stages cannot
decide (discs that overlap, a residual, a count or a kind in doubt) reruns the
whole pipeline from the data at higher precision, and says why.

``synthesize`` calls it with one case, ``synthesize_batch`` with many. The
high-precision path (``digits``) computes the data and moments as Arb balls
and proves the count for every octic within them, raising the data's
precision until it holds (or refusing at a cap); mpmath works in a local
context. FLINT's arb precision is process-wide in python-flint: kinsym sets it
only inside ``certify.flint_prec`` blocks and restores it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from kinsym.errors import NumericalError
from kinsym.fourbar import certify
from kinsym.fourbar.kernels import data_error_constants, kernels, mp_context

__all__ = ["Points", "Solution", "solve", "phi_float", "data_float", "data_extended",
           "moments_float", "pairwise_sum", "points_of_moments", "newton", "links",
           "classify", "KINDS", "ESCALATION", "ESCALATION_DIGITS",
           "relative_residual"]

KINDS = ("minimum", "saddle", "maximum", "degenerate")
ESCALATION_DIGITS = 30
FLOAT_REL_TOL = 1e-8  # float64 points above this relative residual: escalate
KIND_DOUBT = 1e-9  # |l_min| below this times max|M| (1 + |x| + |y|)^2: in doubt
DEGENERATE = 1e-10  # ... below this: "degenerate"
SAME_POINT = 1e-7  # two polished points closer than this (relative) are one
ORIGIN = 1e-12  # |x|, |y| below this: the origin a2 = 0, never a linkage
X_KEEP = (10.0, 1e-8)  # x kept when its (13)-residual <= max(10 best, 1e-8)
NEWTON_ITERS = 30
PROOF_DIGITS_MAX = 3000  # the data's digits for a proof rise at most to this ...
PROOF_BUDGET = 8_000_000  # ... while n * digits stays within this
# the float route's data term: "estimate" (extended precision where numpy has
# a long double, else the a-priori bound) or "a-priori" everywhere
DATA_BOUND = "estimate"
_EPS = float(np.finfo(float).eps)
_EXT_EPS = float(np.finfo(np.longdouble).eps)

# why a case left float64 (bit flags)
DISCS, RESIDUAL, COUNT, KIND = 1, 2, 4, 8
ESCALATION = {
    DISCS: "the octic's inclusion discs overlap within the data's rounding (a "
    "near-double root, a near-singular data set or a tiny rho)",
    RESIDUAL: f"a float64 point kept a relative residual above {FLOAT_REL_TOL:g}",
    COUNT: "float64 polished fewer distinct points than the proven real roots",
    KIND: f"a Hessian eigenvalue below {KIND_DOUBT:g} of the size of its terms "
    "left the kind in doubt",
}


# --------------------------------------------------------------------------
# containers


@dataclass
class Points:
    """Every real critical point of every case, one row each, sorted by
    (case, z). Floats; ``x_hp``/``y_hp`` hold decimal strings on the
    high-precision path."""

    case: np.ndarray
    x: np.ndarray
    y: np.ndarray
    residual: np.ndarray  # max |dz/dx|, |dz/dy| at the polished point
    z: np.ndarray  # eq. (10a) from the data, >= 0
    kind: np.ndarray  # index into KINDS
    ev_lo: np.ndarray  # Hessian eigenvalues
    ev_hi: np.ndarray
    ill: np.ndarray  # bool: Newton did not reach the requested precision
    x_hp: list = field(default_factory=list)
    y_hp: list = field(default_factory=list)

    @staticmethod
    def cat(parts: list[Points]) -> Points:
        names = ("case", "x", "y", "residual", "z", "kind", "ev_lo", "ev_hi", "ill")
        empty = {"case": np.zeros(0, int), "kind": np.zeros(0, int),
                 "ill": np.zeros(0, bool)}
        cols = {k: np.concatenate([empty.get(k, np.zeros(0))]
                                  + [getattr(p, k) for p in parts]) for k in names}
        xh = [v for p in parts for v in (p.x_hp or [None] * p.x.size)]
        yh = [v for p in parts for v in (p.y_hp or [None] * p.x.size)]
        order = np.lexsort((cols["z"], cols["case"]))
        return Points(**{k: v[order] for k, v in cols.items()},
                      x_hp=[xh[i] for i in order], y_hp=[yh[i] for i in order])


@dataclass
class Solution:
    """Output of :func:`solve`: the points and, per case, how they were found."""

    points: Points
    n_real: np.ndarray  # proven distinct real roots of the octic
    route: np.ndarray  # 0: inclusion discs (float64), 1: exact isolation
    digits: np.ndarray  # working digits of the case (0: float64)
    escalated: np.ndarray  # bit flags of ESCALATION (0: none)
    octic: np.ndarray  # (c, 9) r8..r0 as floats
    moments: np.ndarray  # (c, 10)
    failed: np.ndarray  # bool: the octic vanishes identically (no count)
    disc_y: np.ndarray  # (c, 8) real roots of the float route, +inf padded
    disc_radius: np.ndarray  # (c, 8) radii of their inclusion discs
    n_complex: np.ndarray  # proven non-real roots
    n_distinct: np.ndarray  # distinct y among the polished points, compared at
    # the case's own precision (equals n_real when every root gave its point)
    undecided: np.ndarray  # bool: failed for a reason other than an octic
    # that vanishes identically (e.g. no precision up to the cap proved the
    # count); notes say which
    certificates: dict = field(default_factory=dict)  # case -> Certificate
    notes: dict = field(default_factory=dict)  # case -> list[str]


# --------------------------------------------------------------------------
# float64 stages


def _cols(vals, shape) -> np.ndarray:
    """Kernel outputs (arrays of ``shape`` or constants) stacked: (k, *shape)."""
    try:
        a = np.array(vals, dtype=float)
        if a.shape == (len(vals), *shape):
            return a
    except ValueError:  # a constant among the arrays
        pass
    return np.array([np.broadcast_to(np.asarray(v, dtype=float), shape)
                     for v in vals])


def phi_float(rho, lo, hi, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(phi1, phi2), each (c, n) in rad: n points uniform in phi1 over
    [lo, hi] deg, ends included; phi2 from the steering condition (3a)."""
    p1 = np.radians(np.linspace(lo, hi, n, axis=1))
    p2 = np.asarray(kernels("numpy").phi2(p1, np.asarray(rho)[:, None]), dtype=float)
    return p1, np.broadcast_to(p2, p1.shape)


def pairwise_sum(a: np.ndarray) -> np.ndarray:
    """Sum over the last axis in a fixed pairwise order: each row's result
    depends on that row alone (not on the batch around it)."""
    while a.shape[-1] > 1:
        if a.shape[-1] % 2:
            a = np.concatenate([a, np.zeros((*a.shape[:-1], 1))], axis=-1)
        a = a[..., 0::2] + a[..., 1::2]
    return a[..., 0]


def data_float(p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """A..D (4, c, n) of eq. (9b) at every data point."""
    return _cols(kernels("numpy").data(p1, p2), p1.shape)


def data_extended(rho, lo, hi, n: int) -> np.ndarray | None:
    """A..D (4, c, n) of the same data in extended precision (long double),
    or None where long double is plain double."""
    if _EXT_EPS >= _EPS:
        return None
    lx, hx = (np.asarray(v, dtype=np.longdouble) for v in (lo, hi))
    p1 = np.radians(np.linspace(lx, hx, n, axis=1))
    p2 = kernels("numpy").phi2(p1, np.asarray(rho, dtype=np.longdouble)[:, None])
    return np.array([np.broadcast_to(v, p1.shape)
                     for v in kernels("numpy").data(p1, p2)])


def data_rounding_bound(rho, lo, hi, p1, p2, W) -> np.ndarray:
    """A rigorous a-priori bound (10, c) on |M - M_exact|: the float64
    moments against those of the exact data (the decimal range, phi2 from
    (3a) exactly), with libm's sin, cos and atan2 within 1 ulp.

    phi1: linspace and radians round a few times (and a decimal lo, hi is
    within half an ulp of its double): e1. phi2 = atan2(v, u) adds its own
    rounding e2 (v, u within a few ulps, atan2's ulp). Each J of (9b) moves
    by |dJ/dphi1 + phi2' dJ/dphi2| e1 + |dJ/dphi2| e2 (the slopes at the
    point, with their own rounding), plus gamma_N hat J for its N roundings
    and u |t| hat(dJ/dt) for each sin/cos argument t, plus S2 (e1 + e2)^2
    (:func:`kernels.data_error_constants`); the moments add |J| dK + |K| dJ
    + dJ dK and their pairwise sums' rounding. Twice that is returned."""
    k = kernels("numpy")
    cst = data_error_constants()
    u = _EPS / 2
    rho = np.asarray(rho, dtype=float)[:, None]
    span = (np.abs(np.asarray(lo, float)) + np.abs(np.asarray(hi, float)))[:, None]
    e1 = math.radians(1) * 6 * u * span + 3 * u * np.abs(p1)
    v, w = (np.asarray(t, dtype=float) for t in k.phi2_dir(np.cos(p1), np.sin(p1),
                                                             rho))
    slope = np.abs(np.asarray(k.dphi2(p1, rho), dtype=float)) * (1 + 1e-6)
    e2 = u * (3 + 2 * rho) / np.hypot(v, w) * (1 + 1e-6) + 2 * u * np.abs(p2)
    parts = [np.broadcast_to(np.asarray(t, dtype=float), p1.shape)
             for t in cst["kernel"](p1, p2, slope)]
    second = cst["S2"] * (e1 + e2) ** 2
    dW = np.empty_like(W)
    for j in range(4):
        tot, d2, hat, argterm, hat_tot, hat_d2 = parts[6 * j:6 * j + 6]
        gam = cst["N"][j] * u / (1 - cst["N"][j] * u)
        dW[j] = ((tot + 8 * u * hat_tot) * e1 + (d2 + 8 * u * hat_d2) * e2
                 + gam * hat + 2 * u * argterm + second) * (1 + 1e-6)
    Wa = np.abs(W)
    depth = max(1, math.ceil(math.log2(W.shape[-1]))) + 1
    gam = depth * u / (1 - depth * u)
    out = []
    for i in range(4):
        for j in range(i, 4):
            terms = Wa[i] * dW[j] + Wa[j] * dW[i] + dW[i] * dW[j] \
                + gam * Wa[i] * Wa[j]
            out.append(pairwise_sum(terms))
    return 2 * np.array(out) * (1 + 1e-6)


def _moment_sums(W: np.ndarray) -> np.ndarray:
    pairs = [(i, j) for i in range(4) for j in range(i, 4)]
    return pairwise_sum(np.stack([W[i] * W[j] for i, j in pairs]))


def moments_float(W: np.ndarray, W_ext: np.ndarray | None = None):
    """The ten moments sum_i J_i K_i (10, c) (eq. 10 through 9b) of the data
    W (4, c, n), summed pairwise in a fixed order, and their signed distance
    from the data's moments in extended precision (zero without W_ext): the
    estimate of the float64 data's rounding that the root proof includes."""
    M = _moment_sums(W)
    if W_ext is None:
        return M, np.zeros_like(M)
    return M, np.asarray(_moment_sums(W_ext) - M, dtype=float)


def _x_roots(p: np.ndarray) -> np.ndarray:
    """Real parts of the roots of the cubics p (4, P): (P, 3), NaN padded."""
    P = p.shape[1]
    xr = np.full((P, 3), np.nan)
    lead = p[0] != 0
    if lead.any():
        comp = np.zeros((int(lead.sum()), 3, 3))
        comp[:, 0, :] = -(p[1:, lead] / p[0, lead]).T
        comp[:, 1, 0] = comp[:, 2, 1] = 1.0
        xr[lead] = np.linalg.eigvals(comp).real
    for j in np.flatnonzero(~lead):  # a cubic of lower degree: rare
        rts = np.roots(p[:, j]).real if np.any(p[:, j]) else []
        xr[j, :len(rts)] = rts
    return xr


def x_candidates(case: np.ndarray, y: np.ndarray, M: np.ndarray):
    """x for every (case, y): the real roots of (12) at which (13) nearly
    vanishes. Returns flat (case, x, y) candidates."""
    c = _cols(kernels("numpy").cubics(y, list(M[:, case])), y.shape)
    p, q = c[:4], c[4:]
    xr = _x_roots(p)
    with np.errstate(invalid="ignore", divide="ignore"):
        qv = np.abs(sum(q[k][:, None] * xr ** (3 - k) for k in range(4)))
        qs = sum(np.abs(q[k])[:, None] * np.abs(xr) ** (3 - k) for k in range(4))
        rel = np.where(qs > 0, qv / qs, qv)
        best = np.nanmin(np.where(np.isfinite(rel), rel, np.inf), axis=1,
                         keepdims=True)
        keep = np.isfinite(xr) & (rel <= np.maximum(X_KEEP[0] * best, X_KEEP[1]))
    rows = np.nonzero(keep)[0]
    return case[rows], xr[keep], y[rows]


def newton(x: np.ndarray, y: np.ndarray, Mk: list) -> tuple:
    """Newton on (11a)-(11b), the Jacobian being the Hessian kernel, for every
    point. A point stops once its step no longer halves: the normality
    conditions are cancellation-limited, and further steps only move it in
    that noise. Returns (x, y, residual)."""
    k = kernels("numpy")
    x, y = x.copy(), y.copy()
    act = np.ones(x.size, dtype=bool)
    last = np.full(x.size, np.inf)
    for _ in range(NEWTON_ITERS):
        idx = np.flatnonzero(act)
        if idx.size == 0:
            break
        full = idx.size == x.size  # every point still moving: no gathers
        Mi = Mk if full else [m[idx] for m in Mk]
        xi, yi = (x, y) if full else (x[idx], y[idx])
        gx, gy, hxx, hxy, hyy = _cols(k.newton(xi, yi, Mi), xi.shape)
        det = hxx * hyy - hxy * hxy
        sing = ~(det != 0) | ~np.isfinite(det)
        with np.errstate(invalid="ignore", divide="ignore"):
            dx = np.where(sing, 0.0, (-gx * hyy + gy * hxy) / det)
            dy = np.where(sing, 0.0, (gx * hxy - gy * hxx) / det)
        xi, yi = xi + dx, yi + dy
        x[idx], y[idx] = xi, yi
        size = np.maximum(np.abs(dx) / (1 + np.abs(xi)), np.abs(dy) / (1 + np.abs(yi)))
        done = sing | (size <= 4e-16) | ((size < 1e-9) & (size > 0.5 * last[idx]))
        last[idx] = size
        act[idx[done]] = False
    g = _cols(k.grad(x, y, Mk), x.shape)
    return x, y, np.max(np.abs(g), axis=0)


def is_origin(x, y):
    """The origin a2 = 0 solves (11) for every data set; it is no linkage."""
    return (abs(x) < ORIGIN) & (abs(y) < ORIGIN)


def same_tols(ys: np.ndarray) -> np.ndarray:
    """:func:`same_tol` of every case: ys (c, k) proven real roots, +inf
    padded (ascending per row)."""
    ys = np.sort(ys, axis=1)
    with np.errstate(invalid="ignore"):
        gap = np.abs(np.diff(ys, axis=1)) / (1 + np.maximum(np.abs(ys[:, 1:]),
                                                            np.abs(ys[:, :-1])))
    gap = np.where(np.isfinite(gap), gap / 4, SAME_POINT)
    return np.minimum(SAME_POINT, gap.min(axis=1, initial=SAME_POINT))


def dedupe(case: np.ndarray, x: np.ndarray, y: np.ndarray, c: int,
           tol: np.ndarray | None = None) -> np.ndarray:
    """Mask of the points kept: within a case (``case`` ascending), a point
    closer than tol[case] (relative; default SAME_POINT) to an earlier kept
    one is dropped."""
    if case.size == 0:
        return np.zeros(0, dtype=bool)
    tol = np.full(c, SAME_POINT) if tol is None else np.asarray(tol, dtype=float)
    start = np.searchsorted(case, np.arange(c))
    rank = np.arange(case.size) - start[case]
    S = int(rank.max()) + 1
    X = np.full((c, S), np.nan)
    Y = np.full((c, S), np.nan)
    X[case, rank], Y[case, rank] = x, y
    kept = np.zeros((c, S), dtype=bool)
    filled = np.zeros((c, S), dtype=bool)
    filled[case, rank] = True
    t = tol[:, None]
    for j in range(S):
        with np.errstate(invalid="ignore"):
            Xp, Yp = X[:, :j], Y[:, :j]
            near = ((np.abs(X[:, j:j + 1] - Xp) <= t * (1 + np.abs(Xp)))
                    & (np.abs(Y[:, j:j + 1] - Yp) <= t * (1 + np.abs(Yp))))
        kept[:, j] = filled[:, j] & ~np.any(near & kept[:, :j], axis=1)
    return kept[case, rank]


def distinct_y(case: np.ndarray, y: np.ndarray, c: int,
               tol: np.ndarray | None = None) -> np.ndarray:
    """Distinct y per case (relative tol[case]; default SAME_POINT)."""
    tol = np.full(c, SAME_POINT) if tol is None else np.asarray(tol, dtype=float)
    o = np.lexsort((y, case))
    cs, ys = case[o], y[o]
    new = np.ones(cs.size, dtype=bool)
    with np.errstate(invalid="ignore"):
        new[1:] = (cs[1:] != cs[:-1]) | (np.abs(ys[1:] - ys[:-1])
                                         > tol[cs[1:]] * (1 + np.abs(ys[1:])))
    return np.bincount(cs[new], minlength=c)


def classify(lo, hi) -> tuple[np.ndarray, np.ndarray]:
    """Kind index into KINDS from the Hessian's eigenvalues lo <= hi, and
    |l_min| / |l_max| (degenerate when that ratio is <= DEGENERATE)."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    big = np.maximum(np.abs(lo), np.abs(hi))
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(big > 0, np.minimum(np.abs(lo), np.abs(hi)) / big, 0.0)
    kind = np.where(lo > 0, 0, np.where(hi < 0, 2, 1))
    return np.where(ratio <= DEGENERATE, 3, kind), ratio


def relative_residual(x, y, residual, M) -> np.ndarray:
    """|grad z| relative to the size of its terms, max|M| (1 + |x| + |y|)^3;
    M (10, P) per point."""
    scale = np.max(np.abs(M), axis=0) * (1 + np.abs(x) + np.abs(y)) ** 3
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(scale > 0, residual / scale, residual)


def design_error(W: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """z = 1/2 sum_i f_i^2 (eq. 10a) from the data themselves, per point:
    f_i = sum_J c_J(x, y) J_i (eq. 9) with W (4, P, n) the data of each
    point's case. Never negative, unlike the moment form near z = 0."""
    c = _cols(kernels("numpy").fc(x, y), x.shape)
    f = c[0][:, None] * W[0] + c[1][:, None] * W[1] + c[2][:, None] * W[2] \
        + c[3][:, None] * W[3]
    return 0.5 * pairwise_sum(f * f)


def links(x, y) -> tuple[np.ndarray, ...]:
    """(k2, beta rad, a2/a1, a3/a1) of every point, eqs. (17)-(18) derived."""
    x = np.asarray(x, dtype=float)
    return tuple(_cols(kernels("numpy").links(x, np.asarray(y, dtype=float)),
                       x.shape))


def points_of_moments(M) -> list[tuple[float, float, float]]:
    """(x, y, residual) of every real critical point for given moments (10,)
    by the float64 stages; the y are proven by discs or, failing them, by
    exact isolation of these moments."""
    M = np.asarray(M, dtype=float).reshape(10, 1)
    r, err, _ = certify.octic_with_bound(M, np.zeros_like(M))
    ys, _rad, n_real, _nc, proven = certify.disc_roots(r, err)
    y = ys[0, :n_real[0]]
    if not proven[0]:
        cert = certify.certify_octic(M[:, 0].tolist())
        y = np.array([0.5 * (a + b) for a, b, _ in cert.intervals])
    pc, px, py = x_candidates(np.zeros(y.size, dtype=int), y, M)
    px, py, res = newton(px, py, [m[pc] for m in M])
    keep = ~is_origin(px, py)
    pc, px, py, res = pc[keep], px[keep], py[keep], res[keep]
    keep = dedupe(pc, px, py, 1, same_tols(y[None, :]))
    return [(float(a), float(b), float(c)) for a, b, c in
            zip(px[keep], py[keep], res[keep], strict=True)]


def _solve_float(rho, lo, hi, n: int):
    """The float64 pipeline; returns (Points, n_real, escalated, r, M, (disc
    y, radii, n_complex), distinct polished y)."""
    c = rho.size
    p1, p2 = phi_float(rho, lo, hi, n)
    W = data_float(p1, p2)
    ext = None if DATA_BOUND == "a-priori" else data_extended(rho, lo, hi, n)
    M, dM = moments_float(W, ext)
    box = data_rounding_bound(rho, lo, hi, p1, p2, W) if ext is None else None
    r, err, shift = certify.octic_with_bound(M, dM, box)
    ys, disc_rad, n_real, n_cx, proven = certify.disc_roots(r, err)
    for i in np.flatnonzero(~proven):  # exact centres, where rounding hid them
        try:
            got = certify.exact_discs(M[:, i].tolist(), shift[:, i])
        except NumericalError:
            continue
        if got is not None and got[4][0]:
            ys[i], disc_rad[i], n_real[i], n_cx[i], proven[i] = (v[0] for v in got)
    case, slot = np.nonzero(np.isfinite(ys))
    pc, px, py = x_candidates(case, ys[case, slot], M)
    px, py, res = newton(px, py, [m[pc] for m in M])
    keep = ~is_origin(px, py)
    pc, px, py, res = pc[keep], px[keep], py[keep], res[keep]
    tol = same_tols(ys)
    keep = dedupe(pc, px, py, c, tol)
    pc, px, py, res = pc[keep], px[keep], py[keep], res[keep]
    Mk = M[:, pc]
    hxx, hxy, hyy = _cols(kernels("numpy").hess(px, py, list(Mk)), px.shape)
    mid, rad = 0.5 * (hxx + hyy), np.hypot(0.5 * (hxx - hyy), hxy)
    kind, ratio = classify(mid - rad, mid + rad)
    z = design_error(W[:, pc], px, py)
    esc = np.where(proven, 0, DISCS)
    bad = ~(relative_residual(px, py, res, Mk) <= FLOAT_REL_TOL)
    esc |= np.where(np.bincount(pc, weights=bad, minlength=c) > 0, RESIDUAL, 0)
    n_dist = distinct_y(pc, py, c, tol)
    esc |= np.where(proven & (n_dist != n_real), COUNT, 0)
    # the kind is in doubt where the smaller eigenvalue is within reach of the
    # Hessian's rounding: KIND_DOUBT of the size of its terms, as in the residual
    size = np.max(np.abs(Mk), axis=0) * (1 + np.abs(px) + np.abs(py)) ** 2
    doubt = np.minimum(np.abs(mid - rad), np.abs(mid + rad)) < KIND_DOUBT * size
    esc |= np.where(np.bincount(pc, weights=doubt, minlength=c) > 0, KIND, 0)
    pts = Points(case=pc, x=px, y=py, residual=res, z=z, kind=kind,
                 ev_lo=mid - rad, ev_hi=mid + rad, ill=np.zeros(pc.size, bool))
    return pts, n_real, esc, r, M, (ys, disc_rad, n_cx), n_dist


# --------------------------------------------------------------------------
# high-precision stages (one case, a local mpmath context)


def guard_digits(rho: float) -> int:
    """Extra digits for phi1 - phi2, which shrinks like rho (tiny rho)."""
    return 10 + max(0, math.ceil(-math.log10(rho)))


def _phi_mp(ctx, rho, lo, hi, n):
    k = kernels("mpctx")
    lo_, hi_, r = ctx.mpf(repr(lo)), ctx.mpf(repr(hi)), ctx.mpf(repr(rho))
    step = (hi_ - lo_) / (n - 1)
    p1 = [ctx.radians(lo_ + i * step) for i in range(n)]
    return p1, [k.phi2(v, r) for v in p1]


def _to_mpf_any(v):
    """A float seed's real value as float or mpf (numpy scalars to float)."""
    return float(v) if isinstance(v, np.floating | int) else v


def _to_mpf(ctx, a):
    m, e = a.mid().man_exp()
    return ctx.mpf((int(m), int(e)))


def _data_moments_hp(ctx, rho, lo, hi, n) -> tuple[list, list, list]:
    """A..D (4 lists of n) and the ten moments at the context's precision,
    from the decimals, in Arb ball arithmetic (FLINT precision set by
    certify.flint_prec). Per point one cos/sin of phi1/2; phi2 of (3a) is
    atan2(v, u), with u > 0 on the validated range (|phi2| < 90 deg), so its
    half-angle cos and sin are algebraic in (u, v); the data kernel is eq.
    (9b) in half angles. The moments are summed in a fixed order; the working
    precision rises until every moment's ball radius is within 2^-prec of the
    sum of its |terms|, so the midpoints are as accurate as the context's own
    arithmetic would make them. Returns (A..D as Arb balls, mpf moments, the
    moments' Arb balls)."""
    import flint

    k = kernels("mpctx")
    A = flint.arb
    extra = 32
    for _ in range(6):
        with certify.flint_prec(ctx.prec + extra):
            bits = ctx.prec + extra
            lo_, hi_, r = A(repr(lo)), A(repr(hi)), A(repr(rho))
            step = (hi_ - lo_) / (n - 1)
            to_half = A.pi() / 360
            rows = []
            for i in range(n):
                s1, c1 = ((lo_ + i * step) * to_half).sin_cos()
                v, u = k.phi2_dir(c1 * c1 - s1 * s1, 2 * s1 * c1, r)
                if u > 0:
                    h = (u * u + v * v).sqrt()
                    c2 = ((1 + u / h) / 2).sqrt()
                    s2 = v / (2 * h * c2)
                else:  # outside the validated range: the angle itself
                    s2, c2 = (A.atan2(v, u) / 2).sin_cos()
                rows.append(k.data_half(c1, s1, c2, s2))
            W = list(zip(*rows, strict=True))
            M, size = [], []
            for a in range(4):
                for b in range(a, 4):
                    acc, mag = A(0), A(0)
                    for p, q in zip(W[a], W[b], strict=True):
                        t = p * q
                        acc += t
                        mag += abs(t)
                    M.append(acc)
                    size.append(mag.mid())
            tol = A(2) ** (-ctx.prec)
            if all(m.rad() <= tol * z for m, z in zip(M, size, strict=True)):
                break
        extra *= 2
    else:
        raise NumericalError(
            f"the moments of rho={rho!r}, phi1 in [{lo!r}, {hi!r}] deg, "
            f"n={n} do not reach {ctx.dps} digits at {bits} bits")
    return W, [_to_mpf(ctx, m) for m in M], M


def _z_hp(ctx, W, c) -> object:
    """z = 1/2 sum_i f_i^2 (eq. 10a) from the data W (Arb balls of A..D) with
    f_i = sum_J c_J J_i (eq. 9), c the mpf coefficients at the point: Arb,
    a fixed order, 32 guard bits (FLINT precision under the lock)."""
    import flint

    with certify.flint_prec(ctx.prec + 32):
        cA, cB, cC, cD = (flint.arb(certify.to_fmpq(v)) for v in c)
        acc = flint.arb(0)
        for a, b, cc, d in zip(*W, strict=True):
            f = cA * a + cB * b + cC * cc + cD * d
            acc += f * f
    return _to_mpf(ctx, acc) / 2


def _data_mp(p1, p2) -> list:
    k = kernels("mpctx")
    return list(zip(*[k.data(a, b) for a, b in zip(p1, p2, strict=True)],
                    strict=True))


def _moments_mp(ctx, p1, p2, W=None) -> list:
    W = _data_mp(p1, p2) if W is None else W
    return [ctx.fdot(W[i], W[j]) for i in range(4) for j in range(i, 4)]


def _newton_real(prec: int, p: list, seeds: list[float]) -> list:
    """Newton on the polynomial p (mpf, highest first) from each float seed, in
    Arb midpoint arithmetic at ``prec`` bits (FLINT precision under the lock):
    the converged roots (step <= 2^(8 - prec) (1 + |x|)) as exact balls."""
    import flint

    A = flint.arb
    out = []
    with certify.flint_prec(prec):
        P = [A(certify.to_fmpq(t)) for t in p]
        tol = A(2) ** (8 - prec)
        for seed in seeds:
            xv = A(certify.to_fmpq(seed if isinstance(seed, float) else
                                   _to_mpf_any(seed)))
            for _ in range(200):
                v, dv = P[0], A(0)
                for t in P[1:]:
                    dv = dv * xv + v
                    v = v * xv + t
                dv = dv.mid()
                if dv == 0:
                    break
                step = (v.mid() / dv).mid()
                xv = (xv - step).mid()
                if abs(step) <= tol * (1 + abs(xv)):
                    out.append(xv)
                    break
    return out


def _polygon_seeds(ctx, p) -> list:
    """Seeds +-r for the real roots of p (mpf, highest first, p[0] != 0) whose
    coefficients span more than float64's range: the magnitudes r of its
    roots from the slopes of the Newton polygon of log|p_k| (each within a
    small factor of a root's magnitude for well-separated scales)."""
    d = len(p) - 1
    pts = [(d - i, ctx.log(abs(c))) for i, c in enumerate(p) if c != 0][::-1]
    hull: list = []
    for pt in pts:  # upper convex hull, by increasing power
        while len(hull) >= 2 and ((hull[-1][0] - hull[-2][0]) * (pt[1] - hull[-2][1])
                                  - (hull[-1][1] - hull[-2][1])
                                  * (pt[0] - hull[-2][0])) >= 0:
            hull.pop()
        hull.append(pt)
    seeds = [ctx.mpf(0)] if p[-1] == 0 else []
    for (i, li), (j, lj) in zip(hull, hull[1:], strict=False):
        r = ctx.exp((li - lj) / (j - i))
        seeds += [r, -r]
    return seeds


def _x_mp(ctx, y, M) -> list:
    """Real roots x of the cubic (12) at y where (13) nearly vanishes: float
    seeds refined by Newton on (12) at the context's precision (in Arb)."""
    c = kernels("mpctx").cubics(y, M)
    p, q = c[:4], c[4:]
    while p and p[0] == 0:
        p = p[1:]
    if len(p) < 2:
        return []
    big = max(abs(t) for t in p)
    fp = [float(t / big) for t in p]
    if abs(fp[0]) >= 1e-200 and all(t == 0 or abs(t) >= 1e-300 for t in fp):
        roots = np.roots(fp)
        roots = [z0.real for z0 in roots
                 if abs(z0.imag) <= 1e-3 * (1 + abs(z0))]  # else a complex pair
    else:  # coefficients far beyond float64's range (a tiny phi1 range)
        roots = _polygon_seeds(ctx, p)
    seeds = list(roots)
    xs = [_to_mpf(ctx, v) for v in _newton_real(ctx.prec, p, seeds)]
    rel = []
    for xv in xs:
        qv = abs(ctx.polyval(q, xv))
        qs = ctx.polyval([abs(t) for t in q], abs(xv))
        rel.append(qv / qs if qs > 0 else qv)
    if not rel:
        return []
    best = min(rel)
    return [xv for xv, rv in zip(xs, rel, strict=True)
            if rv <= max(X_KEEP[0] * best, X_KEEP[1])]


def _newton_mp(ctx, x, y, M, digits: int, iters: int = 60):
    """Newton on (11a)-(11b) from (x, y) to ``digits`` digits, in Arb
    midpoint arithmetic at the context's precision (FLINT precision under the
    lock). Returns mpf (x, y, residual max |grad z|) and whether it converged."""
    import flint

    k = kernels("mpctx")
    A = flint.arb
    ok = False
    with certify.flint_prec(ctx.prec):
        X, Y = A(certify.to_fmpq(x)), A(certify.to_fmpq(y))
        Ma = [A(certify.to_fmpq(m)) for m in M]
        tol = (A(10) ** (-digits)).mid()
        for _ in range(iters):
            gx, gy = (v.mid() for v in k.grad(X, Y, Ma))
            hxx, hxy, hyy = (v.mid() for v in k.hess(X, Y, Ma))
            det = (hxx * hyy - hxy * hxy).mid()
            if det == 0:
                break
            dx = ((-gx * hyy + gy * hxy) / det).mid()
            dy = ((gx * hxy - gy * hxx) / det).mid()
            X, Y = (X + dx).mid(), (Y + dy).mid()
            if abs(dx) <= tol * (1 + abs(X)) and abs(dy) <= tol * (1 + abs(Y)):
                ok = True
                break
        gx, gy = (v.mid() for v in k.grad(X, Y, Ma))
        res = max(abs(gx), abs(gy))
    return _to_mpf(ctx, X), _to_mpf(ctx, Y), _to_mpf(ctx, res), ok


def proof_digits_cap(work: int, n: int) -> int:
    """Digits up to which the data's precision rises until the count is
    proven: four times the working digits, or more while n * digits stays
    within the high-precision budget (about a minute on 2 cores)."""
    return max(4 * work, min(PROOF_DIGITS_MAX, PROOF_BUDGET // n))


def _proven_data(ctx, rho, lo, hi, n):
    """Data, moments and the proof of the octic's real-root count for every
    moment vector within the moments' balls: the data's precision (the local
    context's, raised in place) doubles until the proof holds, up to
    :func:`proof_digits_cap`, then refuses. Returns (W, M, (roots, radii,
    r0 == 0, octic floats), notes)."""
    dps, notes = ctx.dps, []
    cap = proof_digits_cap(dps, n)
    while True:
        ctx.dps = dps
        W, M, balls = _data_moments_hp(ctx, rho, lo, hi, n)
        got = certify.isolate_balls(balls, int(3.4 * dps) + 64)
        if got is not None:
            return W, M, got, notes
        if dps >= cap:
            raise NumericalError(
                f"the octic's real-root count is not decided by the data of "
                f"rho={rho!r}, phi1 in [{lo!r}, {hi!r}] deg, n={n} even at "
                f"{dps} digits: within the moments' rounding its roots meet or "
                "its degree drops (a double root at a fold, or a range too "
                "narrow to resolve); allowed: data away from the fold, or a "
                "wider phi1 range")
        nxt = min(2 * dps, cap)
        notes.append(f"the moments' balls at {dps} digits left the octic's "
                     f"real-root count undecided; the data reran at {nxt} digits")
        dps = nxt


def same_tol(y_roots) -> float:
    """Relative distance below which two polished points are one: SAME_POINT,
    or a quarter of the smallest gap between the proven real roots y
    (relative to 1 + |y|), whichever is smaller; points polished from
    different proven roots are never merged."""
    ys = sorted(y_roots)
    gaps = [abs(b - a) / (1 + max(abs(a), abs(b)))
            for a, b in zip(ys, ys[1:], strict=False)]
    return min([SAME_POINT] + [g / 4 for g in gaps])


def _solve_mp_once(rho, lo, hi, n, digits, work, start=0):
    k = kernels("mpctx")
    with mp_context(max(work + 10, start)) as ctx:
        W, M, (roots, radii, r0z, octic), notes = _proven_data(ctx, rho, lo, hi, n)
        proven_dps = ctx.dps
        cert = certify.certify_balls(roots, radii, r0z, M)
        real = sorted((_to_mpf(ctx, t.real) for t, _m in roots
                       if t.imag == 0))
        tol = same_tol(real)
        pts, all_ok = [], True
        for yv in real:
            for xv in _x_mp(ctx, yv, M):
                x, y, res, ok = _newton_mp(ctx, xv, yv, M, work)
                all_ok &= ok
                if not is_origin(x, y):
                    pts.append((x, y, res, ok))
        if not all(ctx.isfinite(p[0]) and ctx.isfinite(p[1])
                   and abs(p[0]) < 1e308 and abs(p[1]) < 1e308 for p in pts):
            raise NumericalError(
                f"a critical point lies beyond the float64 range (|x| or |y| > "
                f"1.8e308) for rho={rho:g}: the wheels turn alike and the linkage "
                "degenerates; allowed: a larger rho")
        kept = []
        for p in pts:  # in the order of the roots y
            if not any(abs(p[0] - q[0]) <= tol * (1 + abs(q[0]))
                       and abs(p[1] - q[1]) <= tol * (1 + abs(q[1])) for q in kept):
                kept.append(p)
        ys = sorted(p[1] for p in kept)
        distinct = sum(1 for i, v in enumerate(ys)
                       if i == 0 or abs(v - ys[i - 1]) > tol * (1 + abs(v)))
        out = []
        for x, y, res, ok in kept:
            hxx, hxy, hyy = k.hess(x, y, M)
            mid = (hxx + hyy) / 2
            rad = ctx.sqrt(((hxx - hyy) / 2) ** 2 + hxy ** 2)
            z = _z_hp(ctx, W, k.fc(x, y))
            out.append((x, y, float(res), float(z), float(mid - rad),
                        float(mid + rad), not ok, ctx.nstr(x, digits),
                        ctx.nstr(y, digits)))
        moms = [float(v) for v in M]
        return (out, cert, octic, moms, all_ok and distinct == cert.n_real,
                distinct, notes, proven_dps)


def solve_mp(rho: float, lo: float, hi: float, n: int, digits: int):
    """One case at ``digits`` from the decimal data; precision doubles (up to
    twice) where Newton does not converge. Returns (rows, Certificate, octic,
    moments, digits used, notes, distinct polished y)."""
    guard = guard_digits(rho)
    notes = []
    for attempt in range(3):
        # a retry recomputes the data from the new working digits, so that
        # the proof's own precision rises with them
        rows, cert, octic, moms, ok, distinct, nt, _dps = _solve_mp_once(
            rho, lo, hi, n, digits, digits + guard)
        notes += [t for t in nt if t not in notes]
        if ok:
            break
        if attempt < 2:
            notes.append(f"Newton did not converge at {digits} digits; precision "
                         f"raised to {2 * digits}")
            digits *= 2
    else:
        notes.append(f"some points remain ill-conditioned at {digits} digits "
                     "(flag 'ill_conditioned')")
    return rows, cert, octic, moms, digits, notes, distinct


def _mp_points(case: int, rows) -> Points:
    cols = list(zip(*rows, strict=True)) if rows else [()] * 9
    x, y, res, z, lo, hi, ill, xh, yh = cols
    kind, _ = classify(np.array(lo, float), np.array(hi, float))
    return Points(case=np.full(len(rows), case), x=np.array(x, float),
                  y=np.array(y, float), residual=np.array(res, float),
                  z=np.array(z, float), kind=kind.astype(int),
                  ev_lo=np.array(lo, float), ev_hi=np.array(hi, float),
                  ill=np.array(ill, bool), x_hp=list(xh), y_hp=list(yh))


# --------------------------------------------------------------------------


def solve(rho, lo, hi, n: int, digits: int | None = None) -> Solution:
    """Every real critical point of z for each case (arrays rho, lo, hi in
    degrees; validated by the caller). ``digits=None``: float64, with each
    undecided case rerun at ESCALATION_DIGITS; else every case at ``digits``."""
    rho, lo, hi = (np.asarray(v, dtype=float).reshape(-1) for v in (rho, lo, hi))
    c = rho.size
    route = np.zeros(c, dtype=np.int8)
    used = np.zeros(c, dtype=int)
    if digits is None:
        pts, n_real, esc, r, M, (dy, drad, n_cx), n_dist = _solve_float(rho, lo,
                                                                        hi, n)
        todo = np.flatnonzero(esc)
        target = ESCALATION_DIGITS
    else:
        pts, n_real, esc = None, np.zeros(c, dtype=int), np.zeros(c, dtype=int)
        r, M = np.zeros((9, c)), np.zeros((10, c))
        dy, drad = np.full((c, 8), np.inf), np.full((c, 8), np.inf)
        n_cx = np.zeros(c, dtype=int)
        n_dist = np.zeros(c, dtype=int)
        todo = np.arange(c)
        target = digits
    octic, moms = r.T.copy(), M.T.copy()
    parts = [] if pts is None else [pts]
    if todo.size and pts is not None:
        drop = np.isin(pts.case, todo)
        parts = [Points(**{k: (v[~drop] if isinstance(v, np.ndarray) else v)
                           for k, v in vars(pts).items()})]
    certs, notes = {}, {}
    failed = np.zeros(c, dtype=bool)
    undecided = np.zeros(c, dtype=bool)
    for i in todo:
        route[i] = 1
        try:
            rows, cert, oc, mo, work, nt, nd = solve_mp(
                float(rho[i]), float(lo[i]), float(hi[i]), n, target)
        except NumericalError as exc:
            failed[i], n_real[i], n_dist[i] = True, 0, 0
            undecided[i] = "vanishes identically" not in str(exc)
            notes[int(i)] = [str(exc)]
            continue
        n_dist[i] = nd
        parts.append(_mp_points(int(i), rows))
        n_real[i], n_cx[i], used[i] = cert.n_real, cert.n_complex, work
        octic[i], moms[i], certs[int(i)] = oc, mo, cert
        why = [t for b, t in ESCALATION.items() if esc[i] & b]
        if why:
            nt = [f"float64 could not decide this case ({'; '.join(why)}); the "
                  f"whole pipeline reran from the data at {work} digits, which "
                  "decides the result", *nt]
        if nt:
            notes[int(i)] = nt
    dy[todo], drad[todo] = np.inf, np.inf
    return Solution(points=Points.cat(parts), n_real=n_real, route=route,
                    digits=used, escalated=esc, octic=octic, moments=moms,
                    failed=failed, disc_y=dy, disc_radius=drad, n_complex=n_cx,
                    n_distinct=n_dist, undecided=undecided,
                    certificates=certs, notes=notes)
