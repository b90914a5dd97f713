"""Stage 6, the polish: Newton on the normality conditions (11a)-(11b) from
every candidate, the origin dropped, and points that meet merged."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from kinsym.fourbar.engine.data import cols
from kinsym.fourbar.engine.xcubic import Candidates
from kinsym.fourbar.kernels import kernels

__all__ = ["Polished", "polish", "newton", "is_origin", "same_tol", "same_tols",
           "same_point", "new_y", "dedupe", "distinct_y", "SAME_POINT", "ORIGIN",
           "NEWTON_ITERS"]

SAME_POINT = 1e-7  # two polished points closer than this (relative) are one
ORIGIN = 1e-12  # |x|, |y| below this: the origin a2 = 0, never a linkage
NEWTON_ITERS = 30


class Polished(NamedTuple):
    """The distinct polished points of c cases, ``case`` ascending."""

    case: np.ndarray
    x: np.ndarray
    y: np.ndarray
    residual: np.ndarray  # max |dz/dx|, |dz/dy| at the point
    tol: np.ndarray  # (c,) the relative distance below which points are one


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
        gx, gy, hxx, hxy, hyy = cols(k.newton(xi, yi, Mi), xi.shape)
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
    g = cols(k.grad(x, y, Mk), x.shape)
    return x, y, np.max(np.abs(g), axis=0)


def is_origin(x, y):
    """The origin a2 = 0 solves (11) for every data set; it is no linkage."""
    return (abs(x) < ORIGIN) & (abs(y) < ORIGIN)


def same_point(xa, ya, xb, yb, tol):
    """The merge rule, for float arrays and mpf scalars alike: (xa, ya) is
    the earlier point (xb, yb) when both coordinates are within tol
    relative to (1 + |earlier|)."""
    return ((abs(xa - xb) <= tol * (1 + abs(xb)))
            & (abs(ya - yb) <= tol * (1 + abs(yb))))


def new_y(v, prev, tol):
    """The distinct-y rule, for float arrays and mpf scalars alike: v, the
    next y in ascending order, is a new one when it is more than tol
    relative to (1 + |v|) from the previous y."""
    return abs(v - prev) > tol * (1 + abs(v))


def same_tols(ys: np.ndarray) -> np.ndarray:
    """:func:`same_tol` of every case: ys (c, k) proven real roots, +inf
    padded (ascending per row)."""
    ys = np.sort(ys, axis=1)
    with np.errstate(invalid="ignore"):
        gap = np.abs(np.diff(ys, axis=1)) / (1 + np.maximum(np.abs(ys[:, 1:]),
                                                            np.abs(ys[:, :-1])))
    gap = np.where(np.isfinite(gap), gap / 4, SAME_POINT)
    return np.minimum(SAME_POINT, gap.min(axis=1, initial=SAME_POINT))


def same_tol(y_roots) -> float:
    """Relative distance below which two polished points are one: SAME_POINT,
    or a quarter of the smallest gap between the proven real roots y
    (relative to 1 + |y|), whichever is smaller; points polished from
    different proven roots are never merged. One case, at its precision."""
    ys = sorted(y_roots)
    gaps = [abs(b - a) / (1 + max(abs(a), abs(b)))
            for a, b in zip(ys, ys[1:], strict=False)]
    return min([SAME_POINT] + [g / 4 for g in gaps])


def dedupe(case: np.ndarray, x: np.ndarray, y: np.ndarray, c: int,
           tol: np.ndarray | None = None) -> np.ndarray:
    """Mask of the points kept: within a case (``case`` ascending), a point
    :func:`same_point` as an earlier kept one (tol[case]; default
    SAME_POINT) is dropped."""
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
            near = same_point(X[:, j:j + 1], Y[:, j:j + 1], X[:, :j], Y[:, :j], t)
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
        new[1:] = (cs[1:] != cs[:-1]) | new_y(ys[1:], ys[:-1], tol[cs[1:]])
    return np.bincount(cs[new], minlength=c)


def polish(cand: Candidates, M: np.ndarray, ys: np.ndarray) -> Polished:
    """Newton from every candidate (M (10, c)), the origin dropped, then
    :func:`dedupe` at the tolerance of each case's proven roots ys (c, 8)."""
    pc = cand.case
    px, py, res = newton(cand.x, cand.y, [m[pc] for m in M])
    keep = ~is_origin(px, py)
    pc, px, py, res = pc[keep], px[keep], py[keep], res[keep]
    tol = same_tols(ys)
    keep = dedupe(pc, px, py, M.shape[1], tol)
    return Polished(pc[keep], px[keep], py[keep], res[keep], tol)
