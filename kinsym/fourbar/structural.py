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
_GRID_BUDGET = 1024 * 1001  # elements per sub-chunk of structural_many


def _wrap(a: np.ndarray) -> np.ndarray:
    """a - 2 pi round(a / 2 pi): into [-pi, pi] (rint is 3x faster than %)."""
    return a - _TWO_PI * np.rint(a / _TWO_PI)


def assembly_sign(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The assembly branch s (+1 or -1) of each linkage: the one that gives
    phi2 = 0 straight ahead (phi1 = 0)."""
    k = kernels("numpy")
    with np.errstate(invalid="ignore", divide="ignore"):
        P0, Q0, R0 = (np.broadcast_to(np.asarray(v, dtype=float), np.shape(x))
                      for v in k.pqr(0.0, x, y))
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


def structural_many(x, y, rho, lo, hi, n_eval: int = N_EVAL):
    """:func:`structural_error` for many linkages at once: (assemblable, rms
    deg, max deg) arrays; x, y, rho, lo, hi (deg) are per-linkage arrays.

    Same grid, sign rule and margin test as structural.output_angle; the error
    is wrapped once (wrap(wrap(a) - b) = wrap(a - b)).
    """
    k = kernels("numpy")
    out_ok = np.zeros(x.size, dtype=bool)
    out_rms, out_max = np.zeros(x.size), np.zeros(x.size)
    step = max(1, _GRID_BUDGET // n_eval)
    for s in range(0, x.size, step):
        sl = slice(s, s + step)
        xs, ys = x[sl, None], y[sl, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            sign = assembly_sign(xs, ys)
            phi1 = np.radians(np.linspace(lo[sl], hi[sl], n_eval, axis=1))
            P, Q, R = (np.broadcast_to(v, phi1.shape) for v in k.pqr(phi1, xs, ys))
            ratio = np.sqrt(P * P + Q * Q)
            np.divide(R, ratio, out=ratio)
            np.negative(ratio, out=ratio)
            ok = np.all(1.0 - ratio * ratio >= -1e-12, axis=1)  # False for NaN
            np.clip(ratio, -1, 1, out=ratio)
            err = np.arccos(ratio, out=ratio)
            err *= sign
            err += np.arctan2(Q, P)
            err -= np.asarray(k.phi2(phi1, rho[sl, None]), dtype=float)
            err = _wrap(err)
        err[~ok] = 0.0
        out_ok[sl] = ok
        out_rms[sl] = np.degrees(np.sqrt(np.mean(err * err, axis=1)))
        out_max[sl] = np.degrees(np.max(np.abs(err), axis=1))
    return out_ok, out_rms, out_max
