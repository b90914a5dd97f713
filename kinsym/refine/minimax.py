"""Chebyshev (minimax) refinement of the steering four-bar's structural error.

Minimize max_i |e_i(x, y)| over a dense uniform phi1 grid, e_i the structural
error (as in :mod:`kinsym.refine.structural_opt`), in epigraph form

    min t  subject to  t - e_i >= 0,  t + e_i >= 0   (variables x, y, t),

solved by SLSQP with the derived Jacobian of e (implicit slopes,
:mod:`kinsym.refine.derive`). Errors are scaled by the start's max error so
that t starts at 1. With two free parameters, Chebyshev's alternation theorem
predicts (for a Haar-like family) that the best approximation touches +-max
at 3 alternating points; ``n_alternation`` counts them.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.optimize import minimize

from kinsym.fourbar import N_EVAL, fourbar_kernels, structural_error
from kinsym.fourbar.paper import DUDITA
from kinsym.refine.structural_opt import (
    _check,
    _links,
    assembly_sign,
    grid,
    residual_and_jacobian,
)

__all__ = ["MinimaxResult", "minimax", "alternation_points", "ALT_TOL"]

ALT_TOL = 1e-3  # |e| within this fraction of max|e| counts as touching the max


def alternation_points(phi1: np.ndarray, e: np.ndarray, tol: float = ALT_TOL):
    """Local extrema of |e| (ends included) with |e| >= (1 - tol) max |e|,
    merged when neighbours share a sign; returns (phi1_deg, signs) of the
    alternating sequence."""
    a = np.abs(e)
    top = float(a.max())
    n = a.size
    idx = [i for i in range(n)
           if a[i] >= (1 - tol) * top
           and (i == 0 or a[i] >= a[i - 1]) and (i == n - 1 or a[i] >= a[i + 1])]
    pts: list[tuple[float, int, float]] = []
    for i in idx:
        s = int(np.sign(e[i]))
        if pts and pts[-1][1] == s:  # same sign: keep the larger one
            if a[i] > pts[-1][2]:
                pts[-1] = (math.degrees(phi1[i]), s, a[i])
            continue
        pts.append((math.degrees(phi1[i]), s, a[i]))
    return [p[0] for p in pts], [p[1] for p in pts]


@dataclass
class MinimaxResult:
    """Minimax linkage (angles deg, lengths m) and its error against the start."""

    x0: float
    y0: float
    x: float
    y: float
    beta_deg: float
    a2: float
    a3: float
    max_before_deg: float
    max_after_deg: float
    rms_before_deg: float
    rms_after_deg: float
    n_alternation: int
    alternation_phi1_deg: list[float] = field(default_factory=list)
    alternation_signs: list[int] = field(default_factory=list)
    n_eval: int = N_EVAL
    nit: int = 0
    status: str = ""  # "converged", "not_converged", "not_assemblable"
    message: str = ""

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    def to_dict(self) -> dict:
        d = asdict(self)
        d["converged"] = self.converged
        return d


def minimax(x0: float, y0: float, rho: float,
            phi1_deg: tuple[float, float] = DUDITA["phi1_deg"], *,
            n_eval: int = N_EVAL, a1: float = 1.0) -> MinimaxResult:
    """Minimize max |structural error| over the range from (x0, y0).

    Start from the rms optimum (:func:`kinsym.refine.structural_optimum`).
    Raises InputError for bad inputs or a start that does not assemble.
    """
    _check(rho, phi1_deg, n_eval, a1, x0, y0)
    x0, y0, rho, a1 = (float(v) for v in (x0, y0, rho, a1))
    lo, hi = (float(v) for v in phi1_deg)
    phi1 = grid(lo, hi, int(n_eval))
    se0 = structural_error(x0, y0, rho, lo, hi, int(n_eval))
    if not se0.assemblable:
        from kinsym.errors import InputError

        raise InputError(f"(x0, y0)=({x0:g}, {y0:g}) does not assemble over "
                         f"phi1 in [{lo:g}, {hi:g}] deg; allowed: an assemblable "
                         "start (e.g. the rms structural optimum)")
    sign = assembly_sign(x0, y0)
    ideal = np.asarray(fourbar_kernels("numpy").phi2(phi1, rho), dtype=float)
    scale = float(np.max(np.abs(se0.error)))
    memo: dict = {}

    def ej(v):
        key = (float(v[0]), float(v[1]))
        if key not in memo:
            memo.clear()
            e, J, _m = residual_and_jacobian(v[:2], rho, phi1, sign, ideal)
            memo[key] = (e / scale, J / scale)
        return memo[key]

    ones = np.ones((phi1.size, 1))
    cons = [
        {"type": "ineq", "fun": lambda v: v[2] - ej(v)[0],
         "jac": lambda v: np.hstack([-ej(v)[1], ones])},
        {"type": "ineq", "fun": lambda v: v[2] + ej(v)[0],
         "jac": lambda v: np.hstack([ej(v)[1], ones])},
    ]
    sol = minimize(lambda v: v[2], [x0, y0, 1.0], jac=lambda v: np.array([0, 0, 1.0]),
                   constraints=cons, method="SLSQP",
                   options={"ftol": 1e-14, "maxiter": 500})
    x, y = float(sol.x[0]), float(sol.x[1])
    se = structural_error(x, y, rho, lo, hi, int(n_eval))
    beta, a2, a3 = _links(x, y, a1)
    if not se.assemblable:
        status = "not_assemblable"
        mx, rms, alt = se0.max_deg, se0.rms_deg, ([], [])
        x, y = x0, y0
    else:
        mx, rms = se.max_deg, se.rms_deg
        alt = alternation_points(phi1, se.error)
        # SLSQP may stop on a line-search failure at the optimum itself; the
        # alternation of 3 = (parameters + 1) extrema certifies it (Chebyshev)
        status = "converged" if sol.success or len(alt[0]) >= 3 else "not_converged"
    return MinimaxResult(
        x0=x0, y0=y0, x=x, y=y, beta_deg=beta, a2=a2, a3=a3,
        max_before_deg=se0.max_deg, max_after_deg=mx, rms_before_deg=se0.rms_deg,
        rms_after_deg=rms, n_alternation=len(alt[0]), alternation_phi1_deg=alt[0],
        alternation_signs=alt[1], n_eval=int(n_eval), nit=int(sol.nit),
        status=status, message=f"SLSQP: {sol.message}")
