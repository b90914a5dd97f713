"""The rms structural-error optimum near each design-error critical point.

The paper minimizes the design error z (eq. 10a) because it is polynomial and
all its minima follow from the octic (16); the quantity a designer cares about
is the structural error e(phi1) = phi2_linkage(phi1; x, y) - phi2_steering(phi1)
(Sec. 1: finding its least squares "calls for an iterative procedure"). Here
that iteration is ``scipy.optimize.least_squares`` on the residual vector e_i
over a dense uniform grid in phi1, started from a critical point of z.

* phi2_linkage: exact loop closure (:func:`kinsym.fourbar.structural.output_angle`)
  with the assembly sign fixed at the start point (a branch change would need a
  dead centre, which the final check rejects).
* Jacobian: d phi2/dx, d phi2/dy from implicit differentiation of f (eq. 9a),
  derived in :mod:`kinsym.refine.derive` (the steering side is independent of
  x, y).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import least_squares

from kinsym.angles import wrap
from kinsym.errors import InputError, check_finite, check_int, check_positive, collect
from kinsym.fourbar import N_EVAL, fourbar_kernels, make_problem, structural_error
from kinsym.fourbar.paper import DUDITA
from kinsym.refine.kernels import kernels

__all__ = ["StructuralOptimum", "residual_and_jacobian", "structural_optimum",
           "refine_synthesis", "grid", "fit", "assembly_sign", "N_EVAL"]

_TOL = 1e-15  # ftol = xtol = gtol for Levenberg-Marquardt


def grid(lo_deg: float, hi_deg: float, n_eval: int) -> np.ndarray:
    """Uniform phi1 grid (rad), ends included: the grid of structural_error."""
    return np.radians(np.linspace(lo_deg, hi_deg, n_eval))


def assembly_sign(x: float, y: float) -> int:
    """The sign s of phi2 = atan2(Q, P) + s acos(-R/|P, Q|) giving phi2 = 0
    straight ahead (as in :func:`kinsym.fourbar.structural.output_angle`)."""
    P, Q, R = (float(v) for v in fourbar_kernels("numpy").pqr(0.0, x, y))
    c0, h0 = math.atan2(Q, P), math.acos(max(-1.0, min(1.0, -R / math.hypot(P, Q))))
    return 1 if abs(wrap(c0 + h0)) <= abs(wrap(c0 - h0)) else -1


def _phi2(phi1: np.ndarray, x: float, y: float, sign: int):
    """phi2 of the linkage on a fixed branch, continued by clipping where it
    does not assemble (so the solver sees a finite residual); margin < 0
    there, and the final check reports it."""
    P, Q, R = (np.broadcast_to(np.asarray(v, dtype=float), phi1.shape)
               for v in fourbar_kernels("numpy").pqr(phi1, x, y))
    ratio = -R / np.hypot(P, Q)
    return wrap(np.arctan2(Q, P) + sign * np.arccos(np.clip(ratio, -1, 1))), \
        1.0 - ratio**2


def residual_and_jacobian(xy, rho: float, phi1: np.ndarray, sign: int,
                          ideal: np.ndarray | None = None):
    """(e, J, margin): e_i = phi2_linkage - phi2_steering (rad), J = de/d(x, y)
    (n x 2, from the derived implicit slopes), margin as in output_angle."""
    x, y = float(xy[0]), float(xy[1])
    if ideal is None:
        ideal = np.asarray(fourbar_kernels("numpy").phi2(phi1, rho), dtype=float)
    p2, margin = _phi2(phi1, x, y, sign)
    e = wrap(p2 - ideal)
    J = np.column_stack([np.broadcast_to(np.asarray(v, dtype=float), phi1.shape)
                         for v in kernels().slopes(phi1, p2, x, y)])
    return e, J, margin


@dataclass
class StructuralOptimum:
    """A local minimum of the rms structural error and where it started.

    Angles in degrees, lengths in metres (a1 given), x, y dimensionless (eq. 8).
    ``distance_xy`` = |(x, y) - (x0, y0)|; ``gradient_norm`` = |J^T e| / n_eval
    (rad^2), the gradient of half the mean-square error, ~0 at a minimum.
    """

    start_index: int | None
    start_kind: str
    x0: float
    y0: float
    x: float
    y: float
    beta0_deg: float
    beta_deg: float
    a1: float
    a2_0: float
    a2: float
    a3_0: float
    a3: float
    rms_before_deg: float | None
    max_before_deg: float | None
    rms_after_deg: float | None
    max_after_deg: float | None
    distance_xy: float
    dbeta_deg: float
    da2: float
    gradient_norm: float
    nfev: int
    sign: int
    n_eval: int
    status: str  # "converged", "start_not_assemblable", "optimum_not_assemblable",
    # "not_converged"
    message: str

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    def to_dict(self) -> dict:
        d = asdict(self)
        d["converged"] = self.converged
        return d


def fit(x0: float, y0: float, rho: float, phi1: np.ndarray, sign: int, *,
        sqrt_w: np.ndarray | None = None, ideal: np.ndarray | None = None,
        design_weight: bool = False):
    """Levenberg-Marquardt on r_i = sqrt_w_i * e_i (x, y); returns scipy's result.

    ``sqrt_w``: square roots of quadrature weights (None = 1, a uniform grid).
    ``design_weight``: multiply e_i by f_phi2 (the first-order weight of the
    design error, see :mod:`kinsym.refine.derive`); Jacobian then by finite
    differences, otherwise the derived implicit slopes.
    """
    if ideal is None:
        ideal = np.asarray(fourbar_kernels("numpy").phi2(phi1, rho), dtype=float)
    sw = np.ones_like(phi1) if sqrt_w is None else np.asarray(sqrt_w, dtype=float)
    memo: dict = {}

    def both(v):
        key = (float(v[0]), float(v[1]))
        if key not in memo:
            memo.clear()
            memo[key] = residual_and_jacobian(v, rho, phi1, sign, ideal)
        return memo[key]

    if design_weight:
        def res(v):
            p2 = _phi2(phi1, float(v[0]), float(v[1]), sign)[0]
            w = kernels().weight(phi1, p2, float(v[0]), float(v[1]))
            return sw * w * both(v)[0]

        return least_squares(res, [x0, y0], jac="3-point", method="lm",
                             ftol=_TOL, xtol=_TOL, gtol=_TOL, x_scale="jac",
                             max_nfev=4000)
    return least_squares(lambda v: sw * both(v)[0], [x0, y0],
                         jac=lambda v: sw[:, None] * both(v)[1], method="lm",
                         ftol=_TOL, xtol=_TOL, gtol=_TOL, x_scale="jac",
                         max_nfev=2000)


def _links(x: float, y: float, a1: float) -> tuple[float, float, float]:
    _k2, beta, a2n, a3n = (float(v) for v in fourbar_kernels("numpy").links(x, y))
    return math.degrees(beta), a1 * a2n, a1 * a3n


def _check(rho, phi1_deg, n_eval, a1, x0, y0):
    collect([(make_problem, rho, phi1_deg, 3),
             (check_int, "n_eval", n_eval, 3, 1_000_000),
             (check_positive, "a1", a1), (check_finite, "x0", x0),
             (check_finite, "y0", y0)])
    if abs(x0) < 1e-12 and abs(y0) < 1e-12:
        raise InputError("(x0, y0)=(0, 0) is no linkage; allowed: (x0, y0) != (0, 0)")


def structural_optimum(x0: float, y0: float, rho: float,
                       phi1_deg: tuple[float, float] = DUDITA["phi1_deg"], *,
                       n_eval: int = N_EVAL, a1: float = 1.0,
                       start_index: int | None = None,
                       start_kind: str = "given") -> StructuralOptimum:
    """Minimize sum_i e_i^2 over (x, y), e_i the structural error at phi1_i.

    Parameters
    ----------
    x0, y0 : start (eq. 8), e.g. a critical point of z (eq. 10a).
    rho : b/a (eq. 3b), 0 < rho <= 10.
    phi1_deg : (lo, hi) range in degrees, -90 < lo < 0 < hi < acot(rho).
    n_eval : points of the uniform phi1 grid, ends included (>= 3).
    a1 : kingpin distance AD (m); link lengths scale with it.

    Returns
    -------
    StructuralOptimum; ``status`` says whether it converged and assembles.
    """
    _check(rho, phi1_deg, n_eval, a1, x0, y0)
    x0, y0, rho, a1 = (float(v) for v in (x0, y0, rho, a1))
    lo, hi = (float(v) for v in phi1_deg)
    n_eval = int(n_eval)
    phi1 = grid(lo, hi, n_eval)
    ideal = np.asarray(fourbar_kernels("numpy").phi2(phi1, rho), dtype=float)
    b0, a20, a30 = _links(x0, y0, a1)
    se0 = structural_error(x0, y0, rho, lo, hi, n_eval)
    base = dict(start_index=start_index, start_kind=start_kind, x0=x0, y0=y0,
                beta0_deg=b0, a1=a1, a2_0=a20, a3_0=a30, n_eval=n_eval,
                rms_before_deg=se0.rms_deg, max_before_deg=se0.max_deg)
    if not se0.assemblable:
        return StructuralOptimum(**base, x=x0, y=y0, beta_deg=b0, a2=a20, a3=a30,
                                 rms_after_deg=None, max_after_deg=None,
                                 distance_xy=0.0, dbeta_deg=0.0, da2=0.0,
                                 gradient_norm=float("inf"), nfev=0, sign=0,
                                 status="start_not_assemblable",
                                 message="the start does not assemble over the "
                                 "range; not refined")
    sign = assembly_sign(x0, y0)
    sol = fit(x0, y0, rho, phi1, sign, ideal=ideal)
    x, y = (float(v) for v in sol.x)
    e, J, margin = residual_and_jacobian(sol.x, rho, phi1, sign, ideal)
    grad = float(np.linalg.norm(J.T @ e) / n_eval)
    se = structural_error(x, y, rho, lo, hi, n_eval)
    same_branch = se.assemblable and bool(np.all(margin > 0)) \
        and np.allclose(se.error, e, atol=1e-9)
    if not same_branch:
        status = "optimum_not_assemblable"
    elif sol.status <= 0:
        status = "not_converged"
    else:
        status = "converged"
    beta, a2, a3 = _links(x, y, a1)
    return StructuralOptimum(
        **base, x=x, y=y, beta_deg=beta, a2=a2, a3=a3,
        rms_after_deg=se.rms_deg if same_branch else None,
        max_after_deg=se.max_deg if same_branch else None,
        distance_xy=math.hypot(x - x0, y - y0), dbeta_deg=beta - b0, da2=a2 - a20,
        gradient_norm=grad, nfev=int(sol.nfev), sign=sign, status=status,
        message=str(sol.message))


def refine_synthesis(result, *, n_eval: int = N_EVAL) -> list[StructuralOptimum]:
    """:func:`structural_optimum` from every critical point of a
    :class:`kinsym.fourbar.FourBarSynthesis` (same rho, range and a1)."""
    n_eval = collect([(check_int, "n_eval", n_eval, 3, 1_000_000)])[0]
    p = result.problem
    return [structural_optimum(c.x, c.y, p.rho, (p.lo_deg, p.hi_deg), n_eval=n_eval,
                               a1=c.a1, start_index=i, start_kind=c.kind)
            for i, c in enumerate(result.critical_points)]
