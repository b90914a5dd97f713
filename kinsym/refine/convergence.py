"""Design-error optimum vs structural-error optimum as the data set grows.

Hayes, Parsa & Angeles (1999), the paper's ref. [15], is cited in Sec. 1 as
showing that "a large cardinality of the set of prescribed input-output values
... leads to a minimum structural error when minimizing the design error".
This module measures that for the steering four-bar: for each n, the global
minimum of z (eq. 10a, :func:`kinsym.fourbar.synthesize`, float64) and its
distance to the structural optimum, i.e. the rms structural-error minimum in
the continuum limit (Gauss-Legendre quadrature over the phi1 range, started
from the design optimum; :mod:`kinsym.refine.structural_opt`).

Both optima converge as n grows, but to *different* limits: f(phi1, phi2*)
= f_phi2 * (phi2* - phi2_linkage) to first order (phi2* on the steering
condition), so z is a structural error weighted by f_phi2^2, which varies
along the range. ``weighted_structural`` minimizes exactly that weighted
structural error; it lands next to the continuum design optimum, which is
the evidence for this explanation.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from kinsym.errors import InputError, NumericalError, check_int
from kinsym.fourbar import (
    N_EVAL,
    fourbar_kernels,
    make_problem,
    newton,
    structural_error,
    synthesize,
)
from kinsym.fourbar.paper import DUDITA
from kinsym.refine.structural_opt import assembly_sign, fit, structural_optimum

__all__ = ["DEFAULT_NS", "N_QUAD", "ConvergenceRow", "Convergence", "convergence",
           "continuum_design_optimum", "continuum_structural_optimum"]

DEFAULT_NS = (5, 8, 10, 15, 20, 40, 80, 160, 320, 1000, 3000)
N_QUAD = 200  # Gauss-Legendre nodes: the integrands are analytic on the range


def _gauss(lo_deg: float, hi_deg: float, n_quad: int):
    t, w = np.polynomial.legendre.leggauss(n_quad)
    lo, hi = math.radians(lo_deg), math.radians(hi_deg)
    return 0.5 * (hi - lo) * t + 0.5 * (hi + lo), 0.5 * (hi - lo) * w


def continuum_design_optimum(x0: float, y0: float, rho: float,
                             phi1_deg: tuple[float, float],
                             n_quad: int = N_QUAD) -> tuple[float, float]:
    """Critical point of z with sums replaced by integrals over phi1 (n -> inf,
    eq. 10a up to the factor n / range): Newton on (11a)-(11b) from (x0, y0)."""
    p1, w = _gauss(*phi1_deg, n_quad)
    p2 = np.asarray(fourbar_kernels("numpy").phi2(p1, rho), dtype=float)
    M = list(_weighted_moments(p1, p2, w))
    x, y, _res = newton(np.array([float(x0)]), np.array([float(y0)]),
                               [np.array([float(m)]) for m in M])
    return float(x[0]), float(y[0])


def _weighted_moments(p1, p2, w) -> np.ndarray:
    A, B, C, D = (np.broadcast_to(np.asarray(v, dtype=float), p1.shape)
                  for v in fourbar_kernels("numpy").data(p1, p2))
    W = (A, B, C, D)
    return np.array([np.dot(w * W[i], W[j]) for i in range(4) for j in range(i, 4)])


def continuum_structural_optimum(x0: float, y0: float, rho: float,
                                 phi1_deg: tuple[float, float],
                                 n_quad: int = N_QUAD, *,
                                 design_weight: bool = False) -> tuple[float, float]:
    """Minimum of the integral of e(phi1)^2 (or of (f_phi2 e)^2 with
    ``design_weight``) over the range, from (x0, y0)."""
    p1, w = _gauss(*phi1_deg, n_quad)
    sol = fit(x0, y0, rho, p1, assembly_sign(x0, y0), sqrt_w=np.sqrt(w),
              design_weight=design_weight)
    return float(sol.x[0]), float(sol.x[1])


def _beta_a2(x: float, y: float) -> tuple[float, float]:
    _k2, beta, a2n, _a3n = (float(v) for v in fourbar_kernels("numpy").links(x, y))
    return math.degrees(beta), a2n


@dataclass
class ConvergenceRow:
    """One n: the design optimum, its distance to the continuum structural
    optimum, and the structural optimum on the same n points."""

    n: int
    x_design: float
    y_design: float
    beta_design_deg: float
    a2_design: float  # a1 = 1
    rms_design_deg: float | None  # structural error of the design optimum
    max_design_deg: float | None
    distance_xy: float  # |design(n) - structural(continuum)|
    dbeta_deg: float  # beta_design - beta_structural
    da2: float
    x_struct_n: float  # structural optimum on the same n data points
    y_struct_n: float
    distance_same_n: float  # |design(n) - structural(n)|
    status: str

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class Convergence:
    rho: float
    phi1_deg: tuple[float, float]
    rows: list[ConvergenceRow]
    structural: tuple[float, float]  # continuum structural optimum (x, y)
    design_limit: tuple[float, float]  # continuum design optimum (x, y)
    weighted_structural: tuple[float, float]  # continuum f_phi2-weighted optimum
    structural_rms_deg: float
    design_limit_rms_deg: float  # structural rms of the continuum design optimum
    notes: list[str] = field(default_factory=list)

    @property
    def limit_distance_xy(self) -> float:
        """|design(n = inf) - structural|: the distance the claim says vanishes."""
        return math.dist(self.design_limit, self.structural)

    @property
    def weighted_vs_design_limit(self) -> float:
        return math.dist(self.design_limit, self.weighted_structural)

    @property
    def limit_dbeta_deg(self) -> float:
        return _beta_a2(*self.design_limit)[0] - _beta_a2(*self.structural)[0]

    @property
    def decreasing_from(self) -> int | None:
        """Smallest n from which the distance never increases, or None."""
        d = [r.distance_xy for r in self.rows]
        for i in range(len(d)):
            if all(b <= a * (1 + 1e-9) for a, b in zip(d[i:], d[i + 1:],
                                                         strict=False)):
                return self.rows[i].n
        return None

    def to_dict(self) -> dict:
        return {"rho": self.rho, "phi1_deg": list(self.phi1_deg),
                "rows": [r.to_dict() for r in self.rows],
                "structural_optimum": list(self.structural),
                "structural_rms_deg": self.structural_rms_deg,
                "design_limit_rms_deg": self.design_limit_rms_deg,
                "design_limit": list(self.design_limit),
                "weighted_structural": list(self.weighted_structural),
                "limit_distance_xy": self.limit_distance_xy,
                "limit_dbeta_deg": self.limit_dbeta_deg,
                "weighted_vs_design_limit": self.weighted_vs_design_limit,
                "decreasing_from": self.decreasing_from, "notes": self.notes}


def convergence(rho: float = DUDITA["rho"],
                phi1_deg: tuple[float, float] = DUDITA["phi1_deg"],
                ns=DEFAULT_NS, *, n_eval: int = N_EVAL,
                n_quad: int = N_QUAD) -> Convergence:
    """Distance between the design-error and structural-error optima vs n.

    Parameters
    ----------
    rho, phi1_deg : as in :func:`kinsym.fourbar.synthesize` (eq. 3b; deg).
    ns : data-set sizes n (each an integer >= 3).
    n_eval : uniform grid for the reported rms / max structural errors.
    n_quad : Gauss-Legendre nodes for the continuum optima.
    """
    make_problem(rho, phi1_deg, 3)
    try:
        ns = [check_int("ns[i]", v, 3, 10_000_000) for v in ns]
    except TypeError:
        raise InputError(f"ns={ns!r} is not a list; allowed: integers >= 3") from None
    if not ns:
        raise InputError("ns=[] is empty; allowed: at least one integer >= 3")
    check_int("n_eval", n_eval, 3, 1_000_000)
    check_int("n_quad", n_quad, 8, 10_000)
    lo, hi = (float(v) for v in phi1_deg)
    rows, notes, ref = [], [], None
    for n in ns:
        res = synthesize(rho, (lo, hi), n, digits=None)
        g = res.global_minimum_index
        if g is None:
            notes.append(f"n={n}: no assemblable minimum; row skipped")
            continue
        c = res.critical_points[g]
        if ref is None:  # the continuum structural optimum, from the first start
            ref = continuum_structural_optimum(c.x, c.y, rho, (lo, hi), n_quad)
        bd, a2d = _beta_a2(c.x, c.y)
        bs, a2s = _beta_a2(*ref)
        same = structural_optimum(c.x, c.y, rho, (lo, hi), n_eval=n)
        rows.append(ConvergenceRow(
            n=n, x_design=c.x, y_design=c.y, beta_design_deg=bd, a2_design=a2d,
            rms_design_deg=c.structural_error_rms_deg,
            max_design_deg=c.structural_error_max_deg,
            distance_xy=math.dist((c.x, c.y), ref), dbeta_deg=bd - bs, da2=a2d - a2s,
            x_struct_n=same.x, y_struct_n=same.y,
            distance_same_n=math.hypot(c.x - same.x, c.y - same.y),
            status=same.status))
    if ref is None:
        raise InputError(f"no assemblable design optimum for rho={rho}, range "
                         f"{phi1_deg} at any n in {ns}; allowed: a range with one")
    last = rows[-1]
    lim = continuum_design_optimum(last.x_design, last.y_design, rho, (lo, hi), n_quad)
    wst = continuum_structural_optimum(*lim, rho, (lo, hi), n_quad, design_weight=True)
    rms = [structural_error(*v, rho, lo, hi, n_eval).rms_deg for v in (ref, lim)]
    if None in rms:
        raise NumericalError("a continuum optimum does not assemble over the range")
    return Convergence(rho=float(rho), phi1_deg=(lo, hi), rows=rows, structural=ref,
                       design_limit=lim, weighted_structural=wst,
                       structural_rms_deg=rms[0], design_limit_rms_deg=rms[1],
                       notes=notes)
