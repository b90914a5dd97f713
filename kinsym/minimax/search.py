"""Float side of the search: errors of many designs at once, their local
maxima (witness candidates), and a box-constrained local minimax.

The steering error is the structural error of :mod:`kinsym.refine.minimax`
(phi2_linkage - phi2_steering, inner wheel phi1 as input, the branch through
phi2 = 0 straight ahead), in the design parameters beta (rad here) and a2
with a1 = 1. Nothing here is a bound; it only steers the search.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from kinsym.minimax.kernels import float_kernels

__all__ = ["errors", "max_errors", "peaks", "local_minimax", "N_GRID",
           "linear_model", "chebyshev_weights"]

N_GRID = 401  # phi1 grid of the local minimax; its peaks are refined


def _full(v, shape) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    return a if a.shape == shape else np.broadcast_to(a, shape)


def errors(beta: np.ndarray, a2: np.ndarray, rho: float, phi: np.ndarray,
           cos_mu_max: float | None = None):
    """(e, ok, phi2): e (designs, points) in rad; ok per design: assembles on
    every grid point (and keeps |cos mu| <= cos_mu_max there); phi2 the
    linkage's output angle (rad). beta, a2: 1-d arrays; phi: 1-d grid."""
    k = float_kernels()
    B, A = np.asarray(beta, float)[:, None], np.asarray(a2, float)[:, None]
    ph = np.asarray(phi, float)[None, :]
    shape = (B.shape[0], ph.shape[1])
    with np.errstate(invalid="ignore", divide="ignore"):
        P, Q, R = (_full(v, shape) for v in k.pqr(ph, B, A))
        u, v = (_full(t, shape) for t in k.steer(ph, rho))
        ratio = -R / np.hypot(P, Q)
        ok = np.all(np.abs(ratio) <= 1.0, axis=1)
        rc = np.clip(ratio, -1.0, 1.0)
        s = np.where(_full(k.a3(B, A), B.shape) > 0, -1.0, 1.0)
        sinb = s * np.sqrt(1.0 - rc * rc)
        a = P * u + Q * v
        b = Q * u - P * v
        e = np.arctan2(b * rc + a * sinb, a * rc - b * sinb)
        phi2 = e + np.arctan2(v, u)
        if cos_mu_max is not None:
            cm = _full(k.cos_mu(ph, B, A), shape)
            ok &= np.all(np.abs(cm) <= cos_mu_max, axis=1)
    ok &= np.all(np.isfinite(e), axis=1)
    return e, ok, phi2


def max_errors(beta, a2, rho, phi, cos_mu_max=None) -> np.ndarray:
    """max |e| on the grid per design (rad); inf where it does not qualify."""
    e, ok, _ = errors(beta, a2, rho, phi, cos_mu_max)
    return np.where(ok, np.max(np.abs(np.nan_to_num(e, nan=np.inf)), axis=1),
                    np.inf)


def peaks(e_row: np.ndarray, phi: np.ndarray, top: int = 4) -> list[float]:
    """The phi1 (rad) of the ``top`` largest local maxima of |e| on the grid
    (ends included), each refined by the parabola through its neighbours."""
    a = np.abs(np.asarray(e_row, dtype=float))
    n = a.size
    up = np.ones(n, dtype=bool)
    up[1:] &= a[1:] >= a[:-1]
    up[:-1] &= a[:-1] >= a[1:]
    idx = np.flatnonzero(up)
    idx = idx[np.argsort(-a[idx], kind="stable")][:top]
    t = phi[idx].astype(float)
    inner = (idx > 0) & (idx < n - 1)
    i = idx[inner]
    den = a[i - 1] - 2 * a[i] + a[i + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        step = np.where(den < 0, 0.5 * (phi[i + 1] - phi[i])
                        * (a[i - 1] - a[i + 1]) / den, 0.0)
    t[inner] += step
    return [float(v) for v in np.clip(t, phi[0], phi[-1])]


def _ej(v, rho, phi, cos_mu_max):
    """e (rad) and its Jacobian in (beta, a2) on the grid, one design."""
    k = float_kernels()
    e, ok, phi2 = errors(np.array([v[0]]), np.array([v[1]]), rho, phi, cos_mu_max)
    with np.errstate(invalid="ignore", divide="ignore"):
        f2, fb, fa = (_full(t, phi.shape) for t in
                      k.design(phi, phi2[0], v[0], v[1]))
        J = np.column_stack([-fb / f2, -fa / f2])
    return e[0], J, bool(ok[0])


def _peak_data(v, rho, fine, cos_mu_max):
    """Max |e| of design v (beta rad, a2) at its refined peaks, the peaks'
    errors and Jacobian rows; None when it does not assemble on the grid."""
    e_f, ok, _ = errors(v[:1], v[1:], rho, fine, cos_mu_max)
    if not ok[0]:
        return None
    pts = np.array(sorted(set(peaks(e_f[0], fine, 8))))
    e, J, ok_p = _ej(v, rho, pts, None)
    if not ok_p or not np.all(np.isfinite(J)):
        return None
    return max(float(np.max(np.abs(e))), float(np.max(np.abs(e_f[0])))), e, J


def _pl_min(e: np.ndarray, J: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """argmin over d in [lo, hi] (2-d, lo <= 0 <= hi) of max_j |e_j + J_j d|:
    the convex piecewise-linear minimum sits where three of the affine pieces
    +-(e_j + J_j d) meet, two meet on an edge, or at a corner; every such
    point is enumerated (the pieces are few: the peaks of |e|)."""
    c = np.concatenate([e, -e])
    G = np.vstack([J, -J])
    cands = [np.array([x, y]) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])]
    n = c.size
    i, j = np.triu_indices(n, 1)
    dc, dG = c[i] - c[j], G[i] - G[j]
    for axis in (0, 1):  # two pieces equal on an edge
        other = 1 - axis
        for fixed in (lo[other], hi[other]):
            den = dG[:, axis]
            num = -(dc + dG[:, other] * fixed)
            with np.errstate(divide="ignore", invalid="ignore"):
                t = num / den
            t = t[np.isfinite(t) & (t >= lo[axis]) & (t <= hi[axis])]
            pts = np.empty((t.size, 2))
            pts[:, axis], pts[:, other] = t, fixed
            cands.extend(pts)
    if hi[0] > lo[0] and hi[1] > lo[1]:  # three pieces equal inside
        a, b, k = np.array(list(_triples(n))).T
        M = np.stack([G[a] - G[b], G[a] - G[k]], axis=1)
        r = -np.stack([c[a] - c[b], c[a] - c[k]], axis=1)
        det = M[:, 0, 0] * M[:, 1, 1] - M[:, 0, 1] * M[:, 1, 0]
        good = np.abs(det) > 1e-300
        M, r, det = M[good], r[good], det[good]
        x = (r[:, 0] * M[:, 1, 1] - r[:, 1] * M[:, 0, 1]) / det
        y = (M[:, 0, 0] * r[:, 1] - M[:, 1, 0] * r[:, 0]) / det
        inside = (x >= lo[0]) & (x <= hi[0]) & (y >= lo[1]) & (y <= hi[1])
        cands.extend(np.column_stack([x[inside], y[inside]]))
    P = np.array(cands)
    vals = np.max(np.abs(e[None, :] + P @ J.T), axis=1)
    return P[int(np.argmin(vals))], float(np.min(vals))


def _triples(n: int):
    for a in range(n):
        for b in range(a + 1, n):
            for k in range(b + 1, n):
                yield a, b, k


def local_minimax(beta0: float, a20: float, rho: float, phi1_deg, *,
                  beta_box: tuple[float, float], a2_box: tuple[float, float],
                  cos_mu_max: float | None = None, n_grid: int = N_GRID,
                  iterations: int = 40):
    """Box-constrained local minimax from (beta0, a20) (beta in rad):
    sequential linear programming on min t s.t. |e_j + J_j d| <= t over the
    peaks e_j of |e| (the epigraph form of :func:`kinsym.refine.minimax`,
    linearised with the derived slopes; a Remez-type exchange: the peaks are
    renewed at every step), inside the box and a trust region. With
    ``cos_mu_max`` a step that breaks |cos mu| <= cos_mu_max on the grid is
    refused. Returns (beta, a2), or None when the start does not qualify."""
    lo, hi = (math.radians(float(v)) for v in phi1_deg)
    fine = np.linspace(lo, hi, n_grid)
    v = np.array([beta0, a20], dtype=float)
    cur = _peak_data(v, rho, fine, cos_mu_max)
    if cur is None:
        return None
    width = np.array([beta_box[1] - beta_box[0], a2_box[1] - a2_box[0]])
    radius = 0.25 * width
    for _ in range(iterations):
        F, e, J = cur
        lo_d = np.maximum([beta_box[0] - v[0], a2_box[0] - v[1]], -radius)
        hi_d = np.minimum([beta_box[1] - v[0], a2_box[1] - v[1]], radius)
        lo_d, hi_d = np.minimum(lo_d, 0.0), np.maximum(hi_d, 0.0)
        d, _pred = _pl_min(e, J, lo_d, hi_d)
        w = np.array([min(max(v[0] + d[0], beta_box[0]), beta_box[1]),
                      min(max(v[1] + d[1], a2_box[0]), a2_box[1])])
        new = _peak_data(w, rho, fine, cos_mu_max)
        if new is not None and new[0] < F:
            v, cur = w, new
            radius = np.minimum(radius * 2, width)
            if np.all(np.abs(d) <= 1e-13 * np.maximum(1.0, np.abs(v))):
                break
        else:
            radius = radius / 4
            if np.all(radius <= 1e-13 * np.maximum(1.0, np.abs(v))):
                break
    return float(v[0]), float(v[1])


def linear_model(beta: float, a2: float, rho: float, phi: np.ndarray):
    """(e, J): the error (rad) of one design at the angles ``phi`` and its
    derived slopes in (beta rad, a2), -f_(beta, a2) / f_phi2 (eq. 9a); None
    when the design does not assemble at every angle."""
    e, J, ok = _ej(np.array([beta, a2], float), rho, np.asarray(phi, float), None)
    if not ok or not np.all(np.isfinite(J)):
        return None
    return e, J


def chebyshev_weights(e: np.ndarray, J: np.ndarray, h: np.ndarray):
    """Signed weights w (one per angle) maximising the dual of the
    linearised Chebyshev problem min over |d| <= h of max_j |e_j + J_j d|:

        D(w) = (sum_j w_j e_j - sum_k |sum_j w_j J_jk| h_k) / sum_j |w_j|,

    a lower bound of that minimum for every w (and equal to it at the
    optimum, by LP duality). D is concave and piecewise linear on the simplex
    of the n pieces s_j (e_j + J_j d), s_j the sign of e_j; its maximum sits
    on a vertex: m + 1
    pieces with m of the sums sum_j w_j J_jk = 0 (m = 0 .. the number of
    free parameters). Every vertex is enumerated (n is a handful of peaks;
    J has one column per parameter). Returns (w, D)."""
    e = np.asarray(e, float)
    J = np.asarray(J, float).reshape(e.size, -1)
    n, dim = J.shape
    # the pieces of the sign each error has at the centre: the other sign's
    # piece is below zero near the centre and carries no weight at the
    # optimum of a box about it (fewer vertices to enumerate)
    sg = np.where(e >= 0, 1.0, -1.0)
    c = sg * e
    G = sg[:, None] * J
    h = np.asarray(h, float)
    N = n
    free = [k for k in range(dim) if h[k] > 0]
    best_val, best_lam = -np.inf, np.eye(N)[0]
    for m in range(min(len(free), N - 1) + 1):
        for K in itertools.combinations(free, m):
            sup = np.array(list(itertools.combinations(range(N), m + 1)))
            if m == 0:
                lam = np.eye(N)
            else:
                M = np.concatenate([np.transpose(G[sup][:, :, list(K)], (0, 2, 1)),
                                    np.ones((sup.shape[0], 1, m + 1))], axis=1)
                det = np.linalg.det(M)
                good = np.abs(det) > 1e-300
                if not np.any(good):
                    continue
                rhs = np.zeros((int(good.sum()), m + 1, 1))
                rhs[:, -1, 0] = 1.0
                sol = np.linalg.solve(M[good], rhs)[..., 0]
                ok = np.all(sol >= 0, axis=1)
                rows = sup[good][ok]
                lam = np.zeros((rows.shape[0], N))
                np.put_along_axis(lam, rows, sol[ok], axis=1)
            if lam.shape[0] == 0:
                continue
            val = lam @ c - np.abs(lam @ G) @ h
            i = int(np.argmax(val))
            if val[i] > best_val:
                best_val, best_lam = float(val[i]), lam[i]
    return sg * best_lam, best_val
