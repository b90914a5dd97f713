"""Stage 1, the data: phi1, phi2 of the steering condition (3a) and A..D of
eq. (9b) at every data point, in float64 with an estimate or a rigorous
a-priori bound of their rounding's effect on the moments."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from kinsym.fourbar.kernels import data_error_constants, kernels

__all__ = ["Data", "float_data", "phi_float", "data_float", "data_extended",
           "data_rounding_bound", "pairwise_sum", "cols", "DATA_BOUND"]

# the float route's data term: "estimate" (extended precision where numpy has
# a long double, else the a-priori bound) or "a-priori" everywhere
DATA_BOUND = "estimate"
EPS = float(np.finfo(float).eps)
_EXT_EPS = float(np.finfo(np.longdouble).eps)


class Data(NamedTuple):
    """The data of c cases with n points each (angles in rad)."""

    p1: np.ndarray  # (c, n) phi1
    p2: np.ndarray  # (c, n) phi2 of (3a)
    W: np.ndarray  # (4, c, n) A..D of (9b)
    W_ext: np.ndarray | None  # the same in long double (None: not used)


def cols(vals, shape) -> np.ndarray:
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
    return cols(kernels("numpy").data(p1, p2), p1.shape)


def data_extended(rho, lo, hi, n: int) -> np.ndarray | None:
    """A..D (4, c, n) of the same data in extended precision (long double),
    or None where long double is plain double."""
    if _EXT_EPS >= EPS:
        return None
    lx, hx = (np.asarray(v, dtype=np.longdouble) for v in (lo, hi))
    p1 = np.radians(np.linspace(lx, hx, n, axis=1))
    p2 = kernels("numpy").phi2(p1, np.asarray(rho, dtype=np.longdouble)[:, None])
    return np.array([np.broadcast_to(v, p1.shape)
                     for v in kernels("numpy").data(p1, p2)])


def float_data(rho: np.ndarray, lo: np.ndarray, hi: np.ndarray, n: int) -> Data:
    """The data of every case (rho, lo, hi (c,), degrees), eqs. (3a), (9b),
    with their long-double copy when DATA_BOUND is "estimate"."""
    p1, p2 = phi_float(rho, lo, hi, n)
    W = data_float(p1, p2)
    ext = None if DATA_BOUND == "a-priori" else data_extended(rho, lo, hi, n)
    return Data(p1, p2, W, ext)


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
    u = EPS / 2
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
