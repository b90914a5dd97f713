"""theta0 and gamma0 as design variables (Sec. 4.3, Table 3), searched globally.

Objective: the sum of squared structural errors (gamma_des - gamma_gen) at the
given inputs, with (k1, k2, k4) from the linear least squares (35) at each
(theta0, gamma0) and the input constrained to be a crank. Every local
optimum is found by local searches started on a grid over the torus, then
merged modulo the exact symmetries (theta0 + pi: alpha2, alpha3 -> pi - .;
gamma0 + pi: alpha3, alpha4 -> pi - .; same mechanism, a joint axis reversed);
offsets are reported in theta0 in [-90, 90), gamma0 in [-180, 0) deg.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

from kinsym.errors import NumericalError, check_interval
from kinsym.spherical.mobility import mobility
from kinsym.spherical.pairs import IOPairs, io_pairs
from kinsym.spherical.synthesis import (
    SphericalLinkage,
    SynthesisResult,
    alphas_from_k,
    evaluate,
    least_squares_k,
    structural_error,
)

__all__ = ["canonical_offsets", "linkage_at", "offset_objective", "optimize_offsets"]

_PENALTY = 10.0  # rad^2: larger than any assemblable linkage's error


def canonical_offsets(theta0: float, gamma0: float) -> tuple[float, float]:
    """The representative of (theta0 mod pi, gamma0 mod pi) in the report domain."""
    t = (theta0 + math.pi / 2) % math.pi - math.pi / 2
    g = gamma0 % math.pi - math.pi
    return t, g


def linkage_at(pairs: IOPairs, theta0: float, gamma0: float,
               alpha1: float) -> SphericalLinkage:
    (k1, k2, k4), _ = least_squares_k(pairs, theta0, gamma0, alpha1)
    a2, a3, a4 = alphas_from_k(k1, k2, k4, alpha1)
    return SphericalLinkage(alpha1, a2, a3, a4, theta0, gamma0)


def offset_objective(pairs: IOPairs, theta0: float, gamma0: float,
                     alpha1: float) -> float:
    """Sum of squared structural errors [rad^2]; a penalty when infeasible."""
    try:
        L = linkage_at(pairs, theta0, gamma0, alpha1)
        if not mobility(L.k).input_is_crank:
            return _PENALTY
        e = structural_error(L, pairs)
    except NumericalError:
        return _PENALTY
    return float(e @ e)


def _search(pairs: IOPairs, step_deg: float, alpha1: float):
    found = []
    for t0 in np.arange(-180.0, 180.0, step_deg):
        for g0 in np.arange(-180.0, 180.0, step_deg):
            r = minimize(lambda v: offset_objective(pairs, *np.radians(v), alpha1),
                         [t0, g0], method="Nelder-Mead",
                         options={"xatol": 1e-8, "fatol": 1e-16, "maxiter": 3000})
            if r.fun >= _PENALTY:
                continue
            t, g = canonical_offsets(*np.radians(r.x))
            found.append((float(r.fun), t, g))
    found.sort()
    uniq: list[tuple[float, float, float]] = []
    for f, t, g in found:
        if all(abs(t - u[1]) > 1e-4 or abs(g - u[2]) > 1e-4 for u in uniq):
            uniq.append((f, t, g))
    return tuple(uniq)


_SEARCHES: dict[tuple, tuple] = {}  # the last few searches, by their inputs


def optimize_offsets(pairs: IOPairs | None = None, *, step_deg: float = 30.0,
                     alpha1_deg: float = 45.0) -> list[SynthesisResult]:
    """All local optima of the structural error over (theta0, gamma0), best first."""
    check_interval("step_deg", step_deg, 1.0, 180.0, closed=True)
    check_interval("alpha1", alpha1_deg, 0.0, 180.0)
    pairs = pairs or io_pairs()
    a1 = math.radians(alpha1_deg)
    key = (pairs.n, pairs.spacing, pairs.sense, pairs.k, pairs.source,
           pairs.theta.tobytes(), pairs.gamma.tobytes(), float(step_deg), a1)
    if key not in _SEARCHES:
        if len(_SEARCHES) >= 8:
            _SEARCHES.pop(next(iter(_SEARCHES)))
        _SEARCHES[key] = _search(pairs, float(step_deg), a1)
    return [evaluate(linkage_at(pairs, t, g, a1), pairs)
            for _f, t, g in _SEARCHES[key]]
