"""Vehicle rotation (Sec. 4.1): turning radius (31) and curvature (32).

Dimensions: the paper fixes only rho = b/a = 0.46 (eq. 3b) and a1 = AD = 1 m.
kinsym assumes the kingpin track b = a1 = 1 m, hence wheelbase a = b/rho
= 2.1739 m. kappa scales as 1/a at fixed rho, so theta = kappa/k (eq. 33)
does too: see :func:`theta_range`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinsym.errors import InputError, check_interval, check_positive, collect
from kinsym.fourbar.paper import DUDITA
from kinsym.spherical.kernels import kernels

__all__ = ["K_PAPER", "PHI1_RANGE_DEG", "Vehicle", "turning_radius", "curvature",
           "phi1_from_curvature", "phi2_from_phi1", "theta_range"]

#: Sec. 4.1: the extreme values phi1^a, phi1^b (deg), Sec. 2.4.1's data set
PHI1_RANGE_DEG: tuple[float, float] = tuple(DUDITA["phi1_deg"])
#: k of eq. (33) [1/(m rad)], Sec. 4.2
K_PAPER = 0.4313


@dataclass(frozen=True)
class Vehicle:
    """rho = b/a (eq. 3b) and kingpin track b [m]; wheelbase a = b/rho [m]."""

    rho: float = 0.46
    b: float = 1.0

    def __post_init__(self) -> None:
        collect([(check_positive, "rho", self.rho), (check_positive, "b", self.b)])

    @property
    def a(self) -> float:
        return self.b / self.rho


def _checked_phi(phi1) -> np.ndarray:
    arr = np.asarray(phi1, dtype=float)
    bad = ~np.isfinite(arr) | (np.abs(arr) >= math.pi / 2)
    if np.any(bad):
        check_interval("phi1", float(arr[bad].flat[0]), -math.pi / 2, math.pi / 2)
    return arr


def turning_radius(phi1, vehicle: Vehicle | None = None) -> np.ndarray:
    """R(phi1) [m], eq. (31) as derived: a cot(phi1) - b/2 (signed, + = right).

    Raises InputError at phi1 = 0 (straight course: R is unbounded)."""
    v = vehicle or Vehicle()
    arr = _checked_phi(phi1)
    if np.any(arr == 0):
        raise InputError("phi1=0 gives an unbounded R; allowed: phi1 != 0 "
                         "(use curvature)")
    return kernels().R(arr, v.a, v.b)


def curvature(phi1, vehicle: Vehicle | None = None) -> np.ndarray:
    """kappa(phi1) = 1/R = 2 tan(phi1)/(2a - b tan(phi1)) [1/m] (eq. 32, derived)."""
    v = vehicle or Vehicle()
    arr = _checked_phi(phi1)
    return kernels().kappa(arr, v.a, v.b)


def phi1_from_curvature(kappa, vehicle: Vehicle | None = None) -> np.ndarray:
    """Inverse of eq. (32): phi1 = atan(2 a kappa / (2 + b kappa)) [rad]."""
    v = vehicle or Vehicle()
    arr = np.asarray(kappa, dtype=float)
    if np.any(~np.isfinite(arr)) or np.any(arr <= -2 / v.b):
        check_interval("kappa", float(arr.flat[np.argmin(arr)]), -2 / v.b, math.inf)
    return kernels().phi1_of_kappa(arr, v.a, v.b)


def phi2_from_phi1(phi1, vehicle: Vehicle | None = None) -> np.ndarray:
    """Wheel-2 angle from the steering condition cot(phi2) = cot(phi1) - rho (3a)."""
    v = vehicle or Vehicle()
    arr = _checked_phi(phi1)
    out = np.zeros_like(arr)
    nz = arr != 0
    out[nz] = np.arctan(1.0 / kernels().cot_phi2(arr[nz], v.a, v.b))
    return out


def theta_range(k: float = K_PAPER,
                vehicle: Vehicle | None = None) -> tuple[float, float]:
    """Steering-wheel range [rad] from kappa = k theta (eq. 33) at the phi1 ends."""
    check_positive("k", k)
    lo, hi = np.radians(PHI1_RANGE_DEG)
    ka, kb = curvature(np.array([lo, hi]), vehicle)
    return float(ka / k), float(kb / k)
