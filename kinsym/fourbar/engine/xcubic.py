"""Stage 5, x by back-substitution: the real roots of the cubic (12) at each
proven y, kept where the second cubic (13) nearly vanishes."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from kinsym.fourbar.engine.data import cols
from kinsym.fourbar.kernels import kernels

__all__ = ["Candidates", "x_candidates", "x_kept", "X_KEEP"]

X_KEEP = (10.0, 1e-8)  # x kept when its (13)-residual <= max(10 best, 1e-8)


class Candidates(NamedTuple):
    """Flat (case, x, y) candidates, one per kept root of (12)."""

    case: np.ndarray
    x: np.ndarray
    y: np.ndarray


def x_kept(rel, best):
    """The x-candidate rule, for float arrays and mpf scalars alike: keep a
    root of (12) whose relative (13)-residual ``rel`` is within X_KEEP of
    the best one's at the same y (rel <= max(10 best, 1e-8))."""
    return (rel <= X_KEEP[0] * best) | (rel <= X_KEEP[1])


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


def x_candidates(case: np.ndarray, y: np.ndarray, M: np.ndarray) -> Candidates:
    """x for every (case, y), y (P,) and M (10, c): the real roots of (12)
    at which (13) nearly vanishes (:func:`x_kept`)."""
    c = cols(kernels("numpy").cubics(y, list(M[:, case])), y.shape)
    p, q = c[:4], c[4:]
    xr = _x_roots(p)
    with np.errstate(invalid="ignore", divide="ignore"):
        qv = np.abs(sum(q[k][:, None] * xr ** (3 - k) for k in range(4)))
        qs = sum(np.abs(q[k])[:, None] * np.abs(xr) ** (3 - k) for k in range(4))
        rel = np.where(qs > 0, qv / qs, qv)
        best = np.nanmin(np.where(np.isfinite(rel), rel, np.inf), axis=1,
                         keepdims=True)
        keep = np.isfinite(xr) & x_kept(rel, best)
    rows = np.nonzero(keep)[0]
    return Candidates(case[rows], xr[keep], y[rows])
