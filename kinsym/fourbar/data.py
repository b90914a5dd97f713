"""The prescribed data set and its moments (Sec. 2.1, eqs. 3a, 9b, 10).

Convention (issue 2, stated): n points uniformly spaced along phi1 over
[lo, hi] in degrees, ends included; phi2 from the steering condition (3a).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mpmath as mp
import numpy as np

from kinsym.errors import (
    InputError,
    check_int,
    check_interval,
    check_positive,
)
from kinsym.fourbar.kernels import kernels

__all__ = ["Problem", "make_problem", "phi1_upper_limit_deg", "moments",
           "moments_mp", "RHO_MAX", "N_MAX"]

RHO_MAX = 10.0  # b/a: a kingpin track ten times the wheelbase is no vehicle
N_MAX = 10_000_000


def phi1_upper_limit_deg(rho: float) -> float:
    """phi1 at which the inner wheel phi2 reaches 90 deg: cot(phi1) = rho."""
    return math.degrees(math.atan2(1.0, rho))


@dataclass(frozen=True)
class Problem:
    """A validated synthesis problem: vehicle ratio, range, point count."""

    rho: float
    lo_deg: float
    hi_deg: float
    n: int

    def phi(self) -> tuple[np.ndarray, np.ndarray]:
        """(phi1, phi2) in radians, float64."""
        k = kernels("numpy")
        p1 = np.radians(np.linspace(self.lo_deg, self.hi_deg, self.n))
        return p1, np.asarray(k.phi2(p1, self.rho), dtype=float)

    def phi_mp(self) -> tuple[list, list]:
        """(phi1, phi2) at the current mpmath precision, from the decimals."""
        k = kernels("mpmath")
        lo, hi, r = mp.mpf(repr(self.lo_deg)), mp.mpf(repr(self.hi_deg)), mp.mpf(
            repr(self.rho))
        step = (hi - lo) / (self.n - 1)
        p1 = [mp.radians(lo + i * step) for i in range(self.n)]
        return p1, [k.phi2(v, r) for v in p1]


def make_problem(rho: float, phi1_deg: tuple[float, float], n: int) -> Problem:
    """Validate the inputs, collecting every problem into one InputError."""
    problems = []
    try:
        rho = check_positive("rho", rho, upper=RHO_MAX, upper_closed=True)
    except InputError as exc:
        problems.append(str(exc))
        rho = None
    try:
        lo, hi = phi1_deg
    except (TypeError, ValueError):
        problems.append(f"phi1_deg={phi1_deg!r} is not a pair; allowed: (lo, hi) "
                        "in degrees with -90 < lo < 0 < hi")
        lo = hi = None
    else:
        try:
            lo = check_interval("phi1_deg[0] (lo)", lo, -90.0, 0.0)
        except InputError as exc:
            problems.append(str(exc))
            lo = None
        try:
            top = phi1_upper_limit_deg(rho) if rho else 90.0
            hi = check_interval("phi1_deg[1] (hi)", hi, 0.0, top)
        except InputError as exc:
            msg = str(exc)
            if rho:
                msg += " (acot(rho), where the inner wheel reaches 90 deg)"
            problems.append(msg)
            hi = None
    try:
        n = check_int("n", n, 3, N_MAX)
    except InputError as exc:
        problems.append(str(exc))
    if problems:
        raise InputError("; ".join(problems))
    return Problem(rho=rho, lo_deg=lo, hi_deg=hi, n=n)


def moments(p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """The ten moments sum_i J_i K_i (eq. 10 through 9b), float64."""
    A, B, C, D = (np.asarray(v, dtype=float) for v in kernels("numpy").data(p1, p2))
    W = (A, B, C, D)
    return np.array([np.dot(W[i], W[j]) for i in range(4) for j in range(i, 4)])


def moments_mp(p1: list, p2: list) -> list:
    """The ten moments at the current mpmath precision."""
    k = kernels("mpmath")
    cols = [k.data(a, b) for a, b in zip(p1, p2, strict=True)]
    W = list(zip(*cols, strict=True))
    return [mp.fsum(u * v for u, v in zip(W[i], W[j], strict=True))
            for i in range(4) for j in range(i, 4)]
