"""Stage 7, the kind of each critical point from the Hessian of z: minimum,
saddle, maximum or degenerate, and whether float64 can tell."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from kinsym.fourbar.engine.data import cols
from kinsym.fourbar.kernels import kernels

__all__ = ["Kinds", "float_kinds", "classify", "relative_residual", "KINDS",
           "KIND_DOUBT", "DEGENERATE", "forward_error", "POINT_TOL"]

KINDS = ("minimum", "saddle", "maximum", "degenerate")
KIND_DOUBT = 1e-9  # |l_min| below this times max|M| (1 + |x| + |y|)^2: in doubt
DEGENERATE = 1e-10  # ... below this: "degenerate"
POINT_TOL = 1.4e-9  # a float64 point's forward error estimate above this, relative
# to its size: escalate. The true error stayed below 0.65 of the estimate
# (forward_error), so an unescalated point is within about 1e-9
_EPS = 2.0**-52


class Kinds(NamedTuple):
    """Per point: the kind and the Hessian's eigenvalues."""

    kind: np.ndarray  # index into KINDS
    ev_lo: np.ndarray
    ev_hi: np.ndarray
    doubt: np.ndarray  # bool: the smaller eigenvalue is within rounding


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


def float_kinds(x: np.ndarray, y: np.ndarray, Mk: np.ndarray) -> Kinds:
    """The kinds of the points (x, y) (P,), Mk (10, P) the moments of each
    point's case. The kind is in doubt where the smaller eigenvalue is within
    reach of the Hessian's rounding: KIND_DOUBT of the size of its terms, as
    in the residual."""
    hxx, hxy, hyy = cols(kernels("numpy").hess(x, y, list(Mk)), x.shape)
    mid, rad = 0.5 * (hxx + hyy), np.hypot(0.5 * (hxx - hyy), hxy)
    kind, _ratio = classify(mid - rad, mid + rad)
    size = np.max(np.abs(Mk), axis=0) * (1 + np.abs(x) + np.abs(y)) ** 2
    doubt = np.minimum(np.abs(mid - rad), np.abs(mid + rad)) < KIND_DOUBT * size
    return Kinds(kind, mid - rad, mid + rad, doubt)



def forward_error(x, y, Mk, ev_lo, ev_hi) -> np.ndarray:
    """An estimate of |(x, y) - the exact data's critical point| relative to
    max(|x|, |y|), per point: the gradient's noise from the moments' own
    rounding, eps sum_m |dg/dM_m| |M_m| (the gradient is linear in M), over
    the Hessian's smaller |eigenvalue| (first order, dp = H^-1 dg). Measured
    on 6,000 points of 2,000 random problems against 50 digits, the true
    error stayed below 0.65 of it. Mk (10, P) per point."""
    k = kernels("numpy")
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    sx, sy = np.zeros(x.shape), np.zeros(x.shape)
    unit = [0.0] * 10
    for m in range(10):
        unit[m] = 1.0
        gx, gy = cols(k.grad(x, y, unit), x.shape)
        unit[m] = 0.0
        sx = sx + np.abs(gx) * np.abs(Mk[m])
        sy = sy + np.abs(gy) * np.abs(Mk[m])
    lam = np.minimum(np.abs(ev_lo), np.abs(ev_hi))
    size = np.maximum(np.abs(x), np.abs(y))
    with np.errstate(invalid="ignore", divide="ignore"):
        return _EPS * np.maximum(sx, sy) / (lam * size)
