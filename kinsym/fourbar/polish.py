"""Back-substitution for x and Newton polishing of the normality conditions.

For a root y of the octic, x is the common real root of the cubics (12) and
(13). The pair (x, y) is then polished as a root of (11a)-(11b) by Newton's
method, whose Jacobian is the Hessian of z: in float64 for the fast path, in
mpmath at the chosen precision for the high-precision path.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np

from kinsym.fourbar.kernels import kernels

__all__ = ["x_candidates", "newton_float", "newton_mp", "x_candidates_mp"]


def _pick(xs, qvals, qscale) -> list:
    rel = [abs(qv) / s if s > 0 else abs(qv)
           for qv, s in zip(qvals, qscale, strict=True)]
    best = min(rel)
    # keep every root as good as the best: two solutions may share a y
    return [xv for xv, rv in zip(xs, rel, strict=True) if rv <= max(10 * best, 1e-8)]


def x_candidates(y: float, M) -> list[float]:
    """Real x where (12) vanishes and (13) nearly does, at this y (float64)."""
    c = kernels("numpy").cubics(y, *[M])
    p, q = np.array(c[:4], dtype=float), np.array(c[4:], dtype=float)
    roots = np.roots(p) if p[0] != 0 else np.roots(p[1:])
    xs = [float(z.real) for z in roots]
    qv = [np.polyval(q, xv) for xv in xs]
    qs = [np.polyval(np.abs(q), abs(xv)) for xv in xs]
    return _pick(xs, qv, qs)


def x_candidates_mp(y, M) -> list:
    """As :func:`x_candidates`, at the current mpmath precision."""
    c = kernels("mpmath").cubics(y, M)
    p, q = c[:4], c[4:]
    roots = mp.polyroots(p, maxsteps=200, extraprec=2 * mp.mp.prec)
    xs = [mp.mpc(z).real for z in roots]
    qv = [mp.polyval(q, xv) for xv in xs]
    qs = [mp.polyval([abs(t) for t in q], abs(xv)) for xv in xs]
    return _pick(xs, qv, qs)


def newton_float(x: float, y: float, M) -> tuple[float, float, float]:
    """Polish one (x, y) on (11a)-(11b) in float64; returns (x, y, residual).

    The same iteration as :func:`kinsym.fourbar.vectorized.newton`.
    """
    from kinsym.fourbar.vectorized import newton

    xs, ys, res = newton(np.array([float(x)]), np.array([float(y)]),
                         [np.array([float(m)]) for m in M])
    return float(xs[0]), float(ys[0]), float(res[0])


def newton_mp(x, y, M, digits: int, iters: int = 60):
    """Polish at the current mpmath precision; returns (x, y, residual, ok).

    ``ok`` is False when the step did not fall below 10^-digits (a singular
    Hessian: a double or ill-conditioned root); the caller raises precision.
    """
    k = kernels("mpmath")
    x, y = mp.mpf(x), mp.mpf(y)
    tol = mp.mpf(10) ** (-digits)
    ok = False
    for _ in range(iters):
        gx, gy = k.grad(x, y, M)
        hxx, hxy, hyy = k.hess(x, y, M)
        det = hxx * hyy - hxy * hxy
        if det == 0:
            break
        dx = (-gx * hyy + gy * hxy) / det
        dy = (gx * hxy - gy * hxx) / det
        x, y = x + dx, y + dy
        if abs(dx) <= tol * (1 + abs(x)) and abs(dy) <= tol * (1 + abs(y)):
            ok = True
            break
    gx, gy = k.grad(x, y, M)
    return x, y, max(abs(gx), abs(gy)), ok
