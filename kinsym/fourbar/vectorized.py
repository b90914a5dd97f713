"""Vectorized pieces of the octic route, shared by ``synthesize`` (one case)
and ``synthesize_batch`` (many): the real-root decision with its certified
fallback, back-substitution of x, Newton on (11a)-(11b), deduplication and
classification. Arrays run over cases (roots) or over points (everything else).
"""

from __future__ import annotations

import threading

import numpy as np

from kinsym.errors import NumericalError
from kinsym.fourbar import polish
from kinsym.fourbar.certify import certify_octic
from kinsym.fourbar.kernels import kernels

__all__ = ["REAL_TOL", "DOUBT_TOL", "CLUSTER_TOL", "SAME_POINT", "KINDS", "bcast",
           "real_roots", "extended_octic", "certified_roots", "horner",
           "x_candidates", "newton", "dedupe", "eigen2", "classify"]

REAL_TOL = 1e-9  # |Im| below this (relative) is rounding of a real root
DOUBT_TOL = 1e-3  # |Im| below this is in doubt: decide exactly
CLUSTER_TOL = 1e-3  # real roots closer than this (relative) may be a rounded complex
# pair: the float octic coefficients carry the cancellation of their formulas,
# so a near-double root can split by ~1e-4 (seen next to a root merge)
SAME_POINT = 1e-7  # two polished points closer than this (relative) are one
NEWTON_ITERS = 30  # converged points stop early (see newton)
KINDS = ("minimum", "saddle", "maximum", "degenerate")
_FLINT_LOCK = threading.Lock()  # FLINT's precision is a process-wide setting


def bcast(vals, shape) -> np.ndarray:
    return np.array([np.broadcast_to(np.asarray(v, dtype=float), shape) for v in vals])



_EXT_EPS = float(np.finfo(np.longdouble).eps)
EXT_TOL = 1e-10  # relative error of the extended octic above which: exact isolation


def extended_octic(M: np.ndarray, r64: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The octic (columns = cases) from the moments in extended precision.

    The lambdified formulas for r8..r0 cancel, up to ~1e7 for small rho, so
    float64 can lose their last 7 digits and hide a real cluster as a complex
    pair. Long double (64-bit mantissa on x86) keeps ~3 more; the gap to the
    float64 value estimates the error, and a case whose extended value may
    still be off by more than EXT_TOL is flagged (doubt). Where long double
    is plain double, every case with a float64 error estimate is flagged.
    """
    k = kernels("numpy")
    r_ext = bcast(k.octic(list(np.asarray(M, dtype=np.longdouble))), (M.shape[1],))
    scale = np.max(np.abs(r_ext), axis=0)
    err64 = np.max(np.abs(np.asarray(r64, dtype=np.longdouble) - r_ext), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.asarray(err64 / scale, dtype=float)
    gain = max(_EXT_EPS / np.finfo(float).eps, 1e-30)  # 2^-11 on x86
    doubt = ~(rel * gain <= EXT_TOL) if gain < 1 else ~(rel <= EXT_TOL)
    return np.asarray(r_ext, dtype=float), doubt


def real_roots(r: np.ndarray):
    """Float real roots (c, 8) sorted, +inf padded; count; doubt mask.

    The decision is roots.real_roots_float's, case by case.
    """
    c = r.shape[1]
    scale = np.max(np.abs(r), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rn = r / scale
    doubt = ~np.isfinite(scale) | (scale == 0)
    doubt |= ~(np.abs(rn[0]) >= 1e-10)  # leading coefficient tiny (or NaN)
    doubt |= r[-1] == 0  # np.roots would split off an exact zero root
    ok = ~doubt
    ys = np.full((c, 8), np.inf)
    if ok.any():
        comp = np.zeros((int(ok.sum()), 8, 8))
        comp[:, 0, :] = -(rn[1:, ok] / rn[0, ok]).T
        comp[:, np.arange(1, 8), np.arange(7)] = 1.0
        roots = np.linalg.eigvals(comp)
        im = np.abs(roots.imag) / np.maximum(1.0, np.abs(roots))
        in_band = np.any((im > REAL_TOL) & (im < DOUBT_TOL), axis=1)
        real = np.sort(np.where(im <= REAL_TOL, roots.real, np.inf), axis=1)
        with np.errstate(invalid="ignore"):
            gap = np.diff(real, axis=1)
            tol = CLUSTER_TOL * np.maximum(1, np.abs(real[:, 1:]))
            close = np.isfinite(gap) & (gap < tol)
        sub_doubt = in_band | close.any(axis=1)
        doubt[np.flatnonzero(ok)[sub_doubt]] = True
        ys[ok] = real
    ys[doubt] = np.inf
    return ys, np.isfinite(ys).sum(axis=1), doubt



def certified_roots(M: np.ndarray, doubt: np.ndarray, ys: np.ndarray,
                     n_real: np.ndarray, failed: np.ndarray) -> np.ndarray:
    """Exact isolation for the cases in doubt (midpoints, as roots._certified)."""
    for i in np.flatnonzero(doubt):
        try:
            with _FLINT_LOCK:
                cert = certify_octic([float(m) for m in M[:, i]])
        except NumericalError:
            failed[i] = True
            n_real[i] = 0
            continue
        mids = [0.5 * (lo + hi) for lo, hi, _ in cert.intervals]
        n_real[i] = cert.n_real
        if len(mids) > ys.shape[1]:
            ys = np.concatenate([ys, np.full((ys.shape[0], len(mids) - ys.shape[1]),
                                             np.inf)], axis=1)
        ys[i, :len(mids)] = mids
    return ys



def horner(c: np.ndarray, t: np.ndarray) -> np.ndarray:
    out = np.zeros_like(t)
    for ck in c:
        out = out * t + ck[:, None]
    return out



def x_candidates(case: np.ndarray, y: np.ndarray, M: np.ndarray):
    """polish.x_candidates for every (case, y): flat (case, x, y) candidates."""
    k = kernels("numpy")
    Mk = list(M[:, case])
    c = bcast(k.cubics(y, Mk), y.shape)
    p, q = c[:4], c[4:]
    lead_ok = p[0] != 0
    xs = np.zeros((y.size, 3))
    keep = np.zeros((y.size, 3), dtype=bool)
    if lead_ok.any():
        sel = lead_ok
        comp = np.zeros((int(sel.sum()), 3, 3))
        comp[:, 0, :] = -(p[1:, sel] / p[0, sel]).T
        comp[:, 1, 0] = comp[:, 2, 1] = 1.0
        xr = np.linalg.eigvals(comp).real
        qv = np.abs(horner(q[:, sel], xr))
        qs = horner(np.abs(q[:, sel]), np.abs(xr))
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = np.where(qs > 0, qv / qs, qv)
        best = rel.min(axis=1, keepdims=True)
        xs[sel] = xr
        keep[sel] = rel <= np.maximum(10 * best, 1e-8)
    out_case = [np.repeat(case, 3).reshape(-1, 3)[keep]]
    out_x, out_y = [xs[keep]], [np.repeat(y, 3).reshape(-1, 3)[keep]]
    for j in np.flatnonzero(~lead_ok):  # degenerate cubic: the scalar route
        cand = polish.x_candidates(float(y[j]), list(M[:, case[j]]))
        out_case.append(np.full(len(cand), case[j]))
        out_x.append(np.asarray(cand, dtype=float))
        out_y.append(np.full(len(cand), y[j]))
    return np.concatenate(out_case), np.concatenate(out_x), np.concatenate(out_y)



def newton(x: np.ndarray, y: np.ndarray, Mk: list) -> tuple:
    """Newton on (11a)-(11b) (Jacobian = Hessian kernel) for every point.

    As polish.newton_float, but a point also stops once its step no longer
    halves: the normality conditions are cancellation-limited (the step
    stalls near 1e-12 relative after one or two steps), and further steps
    only move the point around in that noise.
    """
    k = kernels("numpy")
    x, y = x.copy(), y.copy()
    act = np.ones(x.size, dtype=bool)
    last = np.full(x.size, np.inf)
    for _ in range(NEWTON_ITERS):
        idx = np.flatnonzero(act)
        if idx.size == 0:
            break
        Mi = [m[idx] for m in Mk]
        xi, yi = x[idx], y[idx]
        gx, gy = bcast(k.grad(xi, yi, Mi), xi.shape)
        hxx, hxy, hyy = bcast(k.hess(xi, yi, Mi), xi.shape)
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
    g = bcast(k.grad(x, y, Mk), x.shape)
    return x, y, np.max(np.abs(g), axis=0)



def dedupe(case: np.ndarray, x: np.ndarray, y: np.ndarray, c: int) -> np.ndarray:
    """synthesis.dedupe per case, in order: mask of the points kept."""
    L = case.size
    if L == 0:
        return np.zeros(0, dtype=bool)
    start = np.searchsorted(case, np.arange(c))
    rank = np.arange(L) - start[case]
    S = int(rank.max()) + 1
    X = np.full((c, S), np.nan)
    Y = np.full((c, S), np.nan)
    X[case, rank], Y[case, rank] = x, y
    kept = np.zeros((c, S), dtype=bool)
    filled = np.zeros((c, S), dtype=bool)
    filled[case, rank] = True
    for j in range(S):
        with np.errstate(invalid="ignore"):
            Xp, Yp = X[:, :j], Y[:, :j]
            near = ((np.abs(X[:, j:j + 1] - Xp) <= SAME_POINT * (1 + np.abs(Xp)))
                    & (np.abs(Y[:, j:j + 1] - Yp) <= SAME_POINT * (1 + np.abs(Yp))))
        kept[:, j] = filled[:, j] & ~np.any(near & kept[:, :j], axis=1)
    return kept[case, rank]



def eigen2(hxx, hxy, hyy) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (lo <= hi) of the symmetric Hessian [[hxx, hxy], [hxy, hyy]]."""
    mid, rad = 0.5 * (hxx + hyy), np.hypot(0.5 * (hxx - hyy), hxy)
    return mid - rad, mid + rad


def classify(hxx, hxy, hyy) -> tuple[np.ndarray, np.ndarray]:
    """Kind index into KINDS from the Hessian's eigenvalues, and |l_min|/|l_max|
    (degenerate when that ratio is <= 1e-10)."""
    lo, hi = eigen2(hxx, hxy, hyy)
    big = np.maximum(np.abs(lo), np.abs(hi))
    kind = np.where(lo > 0, 0, np.where(hi < 0, 2, 1))
    degenerate = (big == 0) | (np.minimum(np.abs(lo), np.abs(hi)) <= 1e-10 * big)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.minimum(np.abs(lo), np.abs(hi)) / big
    return np.where(degenerate, 3, kind), ratio
