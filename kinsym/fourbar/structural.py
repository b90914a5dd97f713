"""Structural error: the true output angle from exact loop closure.

The derived f (9a) is ``P cos(phi2) + Q sin(phi2) + R = 0`` for fixed phi1
(see derive_linkage.output_angle_form), so the linkage's own phi2 is
``atan2(Q, P) + s acos(-R / sqrt(P^2 + Q^2))``. The assembly sign s is the
one that gives phi2 = 0 straight ahead; it cannot change along the range
without passing a dead centre (R^2 = P^2 + Q^2), where the linkage stops
assembling, which is what ``assemblable`` reports.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinsym.fourbar.kernels import kernels

__all__ = ["StructuralError", "assembly_sign", "output_angle", "structural_error",
           "structural_many", "N_EVAL"]

N_EVAL = 1001  # dense uniform grid in phi1 for max/rms of the structural error


_TWO_PI = 2 * np.pi
_GRID_BUDGET = 32 * 1001  # elements per sub-chunk of structural_many (in cache)


def _wrap(a: np.ndarray) -> np.ndarray:
    """a - 2 pi round(a / 2 pi): into [-pi, pi] (rint is 3x faster than %)."""
    return a - _TWO_PI * np.rint(a / _TWO_PI)


def assembly_sign(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The assembly branch s (+1 or -1) of each linkage: the one that gives
    phi2 = 0 straight ahead (phi1 = 0)."""
    k = kernels("numpy")
    with np.errstate(invalid="ignore", divide="ignore"):
        P0, Q0, R0 = (_full(v, np.shape(x)) for v in k.pqr(0.0, x, y))
        c0 = np.arctan2(Q0, P0)
        h0 = np.arccos(np.clip(-R0 / np.hypot(P0, Q0), -1, 1))
    return np.where(np.abs(_wrap(c0 + h0)) <= np.abs(_wrap(c0 - h0)), 1.0, -1.0)


def output_angle(phi1: np.ndarray, x: float, y: float,
                 sign: int | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """phi2 of the linkage (x, y) at phi1 (rad), the margin and the sign.

    Returns (phi2, margin, sign): margin = 1 - (R^2 / (P^2 + Q^2)) is >= 0
    where the linkage assembles; phi2 is NaN where it does not (callers turn
    that into a flag, never into a printed number).
    """
    k = kernels("numpy")
    phi1 = np.asarray(phi1, dtype=float)
    if sign is None:
        sign = int(assembly_sign(np.asarray(x, dtype=float), np.asarray(y, float)))
    P, Q, R = (np.broadcast_to(np.asarray(v, dtype=float), phi1.shape)
               for v in k.pqr(phi1, x, y))
    norm = np.hypot(P, Q)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = -R / norm
    margin = 1.0 - ratio**2
    ok = np.isfinite(margin) & (margin >= -1e-12)
    phi2 = np.full(phi1.shape, np.nan)
    phi2[ok] = _wrap(np.arctan2(Q[ok], P[ok])
                     + sign * np.arccos(np.clip(ratio[ok], -1, 1)))
    return phi2, margin, sign


@dataclass
class StructuralError:
    """Structural error phi2_linkage - phi2_steering over the range (deg)."""

    phi1: np.ndarray  # rad
    error: np.ndarray  # rad; NaN where the linkage cannot assemble
    assemblable: bool
    min_margin: float

    @property
    def rms_deg(self) -> float | None:
        if not self.assemblable:
            return None
        return float(np.degrees(np.sqrt(np.mean(self.error**2))))

    @property
    def max_deg(self) -> float | None:
        if not self.assemblable:
            return None
        return float(np.degrees(np.max(np.abs(self.error))))


def structural_error(x: float, y: float, rho: float, lo_deg: float, hi_deg: float,
                     n_eval: int = N_EVAL) -> StructuralError:
    """Structural error of linkage (x, y) against the steering condition (3a)."""
    k = kernels("numpy")
    phi1 = np.radians(np.linspace(lo_deg, hi_deg, n_eval))
    phi2, margin, _ = output_angle(phi1, x, y)
    ideal = np.asarray(k.phi2(phi1, rho), dtype=float)
    err = _wrap(phi2 - ideal)
    ok = bool(np.all(np.isfinite(err)))
    return StructuralError(phi1=phi1, error=err, assemblable=ok,
                           min_margin=float(np.nanmin(margin)))


def _full(v, shape) -> np.ndarray:
    """v as a float array of ``shape`` (kernel outputs may be constants)."""
    a = np.asarray(v, dtype=float)
    return a if a.shape == shape else np.full(shape, a)


def _rows(coef, like) -> list[np.ndarray]:
    return [_full(v, like.shape) for v in coef]


def _lin(t, c1, s1) -> np.ndarray:
    """t[0] c1 + t[1] s1 + t[2] with t (rows, 1) coefficients."""
    out = c1 * t[0]
    out += s1 * t[1]
    out += t[2]
    return out


def _row_sum(a: np.ndarray) -> np.ndarray:
    """Sum over the last axis in one fixed pairwise order (zero padded to a
    power of two, halves added): a row's sum never depends on how many rows
    come with it (numpy's own reductions change order with the shape)."""
    n = a.shape[-1]
    size = 1 << max(0, (n - 1).bit_length())
    if size != n:
        b = np.zeros((*a.shape[:-1], size))
        b[..., :n] = a
        a = b
    while a.shape[-1] > 1:
        h = a.shape[-1] // 2
        a = a[..., :h] + a[..., h:]
    return a[..., 0]


def _grid(lo, hi, n_eval: int) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of the uniform phi1 grid of every row (rows, n_eval)."""
    phi1 = np.radians(np.linspace(lo, hi, n_eval, axis=-1))
    return np.cos(phi1), np.sin(phi1)


def structural_many(x, y, rho, lo, hi, n_eval: int = N_EVAL):
    """:func:`structural_error` for many linkages at once: (assemblable, rms
    deg, max deg) arrays; x, y, rho, lo, hi (deg) are per-linkage arrays.

    Same grid, sign rule and margin test as structural.output_angle. The
    error phi2_linkage - phi2_steering is one angle: the direction (P, Q)
    turned back by the steering direction (u, v) of eq. (3a) and on by the
    branch angle s acos(-R / |P, Q|), composed as plane rotations, so that
    one atan2 gives it in [-pi, pi]. A sub-chunk whose linkages share one
    data range evaluates cos, sin of that grid once.
    """
    k = kernels("numpy")
    x, y, rho, lo, hi = (np.asarray(v, dtype=float).reshape(-1)
                         for v in (x, y, rho, lo, hi))
    out_ok = np.zeros(x.size, dtype=bool)
    out_rms, out_max = np.zeros(x.size), np.zeros(x.size)
    step = max(1, _GRID_BUDGET // n_eval)
    for s in range(0, x.size, step):
        sl = slice(s, s + step)
        xs, ys = x[sl, None], y[sl, None]
        rs, ls, hs = rho[sl], lo[sl], hi[sl]
        if np.all(rs == rs[0]) and np.all(ls == ls[0]) and np.all(hs == hs[0]):
            rs, ls, hs = rs[:1], ls[:1], hs[:1]
        with np.errstate(invalid="ignore", divide="ignore"):
            sign = assembly_sign(xs, ys)
            c1, s1 = _grid(ls[:, None], hs[:, None], n_eval)
            c1, s1 = c1[:, 0], s1[:, 0]
            v, u = k.phi2_dir(c1, s1, rs[:, None])
            co = _rows(k.pqr_lin(xs, ys), xs)
            P, Q, R = (_lin(co[i:i + 3], c1, s1) for i in (0, 3, 6))
            ratio = np.sqrt(P * P + Q * Q)
            np.divide(R, ratio, out=ratio)
            np.negative(ratio, out=ratio)
            cosb = 1.0 - ratio * ratio
            ok = np.all(cosb >= -1e-12, axis=1)  # False for NaN
            np.clip(ratio, -1, 1, out=ratio)
            sinb = np.sqrt(np.maximum(1.0 - ratio * ratio, 0.0))
            sinb *= sign
            a = P * u + Q * v  # (P, Q) turned back by the steering phi2
            b = Q * u - P * v
            err = np.arctan2(b * ratio + a * sinb, a * ratio - b * sinb)
        err[~ok] = 0.0
        out_ok[sl] = ok
        out_rms[sl] = np.degrees(np.sqrt(_row_sum(err * err) / n_eval))
        out_max[sl] = np.degrees(np.max(np.abs(err), axis=1))
    return out_ok, out_rms, out_max
