"""The constrained minimax optimum and the cognate family within the box.

Minimise the largest |steering error| over the inner angles 0..max of both
turns (a grid), subject to min(mu, 180 deg - mu) >= mu_min over the travel
and the packaging box (arm length, rack-axis offset h, rack-joint lateral
position |R_x|, all in units of t; p = 1/2 - |R_x| with R_L left of centre).
The epigraph form (min z, z >= +-e_j) is solved by SLSQP from every seed:
the least-squares critical points placed in the box along their cognate
family (:func:`family_scales`), and a few scrambled-Sobol designs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize
from scipy.stats import qmc

from kinsym.errors import InputError
from kinsym.rack.simulate import errors_many, simulate, simulate_many

__all__ = ["Box", "DEFAULT_BOX", "LocalOptimum", "de_baseline", "family_scales",
           "objective",
           "local_optima", "in_box"]


@dataclass(frozen=True)
class Box:
    """Packaging limits in units of the track t (closed intervals)."""

    arm: tuple[float, float] = (0.06, 0.15)
    offset: tuple[float, float] = (-0.25, 0.25)
    joint: tuple[float, float] = (0.15, 0.45)

    def __post_init__(self):
        for name in ("arm", "offset", "joint"):
            lo, hi = getattr(self, name)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise InputError(f"box {name}=({lo!r}, {hi!r}) is not an "
                                 "interval; allowed: finite lo <= hi")
        if self.arm[0] <= 0 or not (0 < self.joint[0] and self.joint[1] < 0.5):
            raise InputError(f"box arm={self.arm!r}, joint={self.joint!r}; "
                             "allowed: arm > 0, 0 < joint < 0.5 (inboard)")

    @property
    def p(self) -> tuple[float, float]:
        return (0.5 - self.joint[1], 0.5 - self.joint[0])


DEFAULT_BOX = Box()


def in_box(x, box: Box, tol: float = 1e-9) -> bool:
    a = math.hypot(x[0], x[1])
    p0, p1 = box.p
    return (box.arm[0] - tol <= a <= box.arm[1] + tol
            and box.offset[0] - tol <= x[3] <= box.offset[1] + tol
            and p0 - tol <= x[2] <= p1 + tol)


def family_scales(g, box: Box) -> tuple[float, float] | None:
    """The scales k > 0 for which k * g (a design with p = 1) lies in the
    box (the cognate family, :mod:`kinsym.rack.derive`), or None."""
    a = math.hypot(g[0], g[1])
    lo = [box.arm[0] / a, box.p[0]]
    hi = [box.arm[1] / a, box.p[1]]
    if g[3] > 0:
        hi.append(box.offset[1] / g[3])
        lo.append(box.offset[0] / g[3])
    elif g[3] < 0:
        hi.append(box.offset[0] / g[3])
        lo.append(box.offset[1] / g[3])
    k0, k1 = max(lo), min(hi)
    return (k0, k1) if k0 <= k1 else None


def objective(x, inner, outer, mu_min: float) -> tuple[float, float]:
    """(max |error|, min folded mu) in rad on the grid; (inf, 0) where the
    linkage does not assemble over the travel."""
    m = simulate(x, inner, outer)
    if not m.assembles:
        return float("inf"), 0.0
    return m.max_error, float(m.mu.min())


@dataclass(frozen=True)
class LocalOptimum:
    """A local minimax optimum: natural design (units of t), its max error
    and min transmission angle (rad, on the grid) and the seed it came from."""

    x: tuple[float, float, float, float]
    max_error: float
    mu_min: float
    seed: str


def de_baseline(inner, outer, mu_min: float, box: Box, seeds: int) -> list[float]:
    """The best penalised maximum error (rad) of each seed 0..seeds-1 of
    scipy's differential evolution (population 48, 150 generations) in
    ``box`` on the grid ``inner`` -> ``outer``, the transmission limit
    ``mu_min`` (rad) and the arm-length limits as penalties: the metaheuristic
    the literature uses, as a baseline for the constrained optimum."""
    from scipy.optimize import differential_evolution

    def f(V):
        X = np.atleast_2d(V.T)
        a = np.hypot(X[:, 0], X[:, 1])
        pen = np.maximum(0, box.arm[0] - a) + np.maximum(0, a - box.arm[1])
        err, mu, ok = simulate_many(X, inner, outer)
        return np.where(ok, err + 10 * (pen + np.maximum(0.0, mu_min - mu)), 10.0)

    bounds = [(-box.arm[1], box.arm[1])] * 2 + [box.p, box.offset]
    return [float(differential_evolution(
        f, bounds, seed=s, maxiter=150, popsize=12, tol=1e-10, polish=False,
        vectorized=True, updating="deferred").fun) for s in range(seeds)]


def _peaks(a: np.ndarray, n: int) -> np.ndarray:
    """Indices of the local maxima of a (N = 2n: two turns of n points)."""
    out = []
    for part in (a[:n], a[n:]):
        p = np.r_[-np.inf, part, -np.inf]
        out.append(np.flatnonzero((p[1:-1] >= p[:-2]) & (p[1:-1] >= p[2:])))
    return np.concatenate([out[0], out[1] + n])


#: the transmission limit is enforced this far inside (rad), so that the
#: limit holds between the points of the grid too
MU_MARGIN = 1e-9


def _solve(x0, inner, outer, mu_min, box, rounds: int = 8):
    """SLSQP on the epigraph form from x0 by exchange (Remez's idea for
    minimax; Hettich & Kortanek, SIAM Rev. 35 (1993), semi-infinite
    programming): the constraints hold on a subset of the grid (about 20
    points a turn and the extrema of the start), the whole grid is checked
    at the solution, its violated extrema join the subset, and SLSQP
    restarts there; at most ``rounds`` times.  During a solve only the
    subset's angles are simulated; values and forward-difference Jacobians
    come from one batched simulation of the design and its four steps
    (:func:`~kinsym.rack.simulate.errors_many`)."""
    steps = 1.49e-8
    n = len(inner)
    inner, outer = np.asarray(inner, float), np.asarray(outer, float)
    lim = mu_min + MU_MARGIN

    def parts(X, ang=None):
        if ang is None:
            e, mu, ok = errors_many(X, inner, outer)
        else:
            e, mu, ok = errors_many(X, inner[ang], outer[ang])
        e[~ok], mu[~ok] = 1.0, -1.0  # no assembly: every constraint violated
        return e, mu - lim

    def where(idx, ang):
        """Positions of the two-turn indices idx among the angles ang."""
        return np.where(idx < n, np.searchsorted(ang, idx % n),
                        len(ang) + np.searchsorted(ang, idx % n))

    memo: dict[bytes, tuple] = {}

    def both(v, ie, im, ang):
        key = v.tobytes()
        if key not in memo:
            memo.clear()
            x = v[:4]
            hs = steps * np.maximum(1.0, np.abs(x))
            e, mu = parts(np.vstack([x, x + np.diag(hs)]), ang)
            e, mu = e[:, where(ie, ang)], mu[:, where(im, ang)]
            de, dmu = (e[1:] - e[0]) / hs[:, None], (mu[1:] - mu[0]) / hs[:, None]
            a2 = x[0] ** 2 + x[1] ** 2
            val = np.concatenate([v[4] - e[0], v[4] + e[0], mu[0],
                                  [a2 - box.arm[0] ** 2, box.arm[1] ** 2 - a2]])
            k = len(ie)
            J = np.zeros((len(val), 5))
            J[:k, :4], J[:k, 4] = -de.T, 1.0
            J[k:2 * k, :4], J[k:2 * k, 4] = de.T, 1.0
            J[2 * k:2 * k + len(im), :4] = dmu.T
            ga = np.array([2 * x[0], 2 * x[1], 0.0, 0.0])
            J[-2, :4], J[-1, :4] = ga, -ga
            memo[key] = (val, J)
        return memo[key]

    e0, m0 = parts(np.asarray(x0, float)[None])
    every = np.arange(0, 2 * n, max(1, (n - 1) // 20))
    ie = np.union1d(every, _peaks(np.abs(e0[0]), n))
    im = np.union1d(every, _peaks(-m0[0], n))
    v = np.append(x0, np.abs(e0[0]).max())
    bounds = [(-box.arm[1], box.arm[1])] * 2 + [box.p, box.offset, (0, None)]
    success = False
    for _ in range(rounds):
        memo.clear()
        ang = np.union1d(ie % n, im % n)
        r = minimize(lambda v: v[4], v, method="SLSQP",
                     jac=lambda v: np.array([0, 0, 0, 0, 1.0]),
                     constraints=[{"type": "ineq",
                                   "fun": lambda v, a=ie, b=im, c=ang:
                                   both(v, a, b, c)[0],
                                   "jac": lambda v, a=ie, b=im, c=ang:
                                   both(v, a, b, c)[1]}],
                     bounds=bounds, options={"maxiter": 300, "ftol": 1e-14})
        v, success = r.x, bool(r.success)
        e, mu = parts(v[:4][None])
        ae = np.abs(e[0])
        # between the subset's points the error may exceed the bound a
        # little: a relative 1e-6 is far below any figure reported
        bad_e = np.setdiff1d(np.flatnonzero(ae > v[4] * (1 + 1e-6) + 1e-15), ie)
        bad_m = np.setdiff1d(np.flatnonzero(mu[0] < -1e-12), im)
        if not success or (not len(bad_e) and not len(bad_m)):
            break
        # the violated extrema join (every violated point if none is one)
        pe = np.intersect1d(_peaks(ae, n), bad_e)
        pm = np.intersect1d(_peaks(-mu[0], n), bad_m)
        ie = np.union1d(ie, pe if pe.size else bad_e)
        im = np.union1d(im, pm if pm.size else bad_m)
        v[4] = ae.max()
    return v[:4], success


def local_optima(seeds: list[tuple[str, tuple]], inner, outer, mu_min: float,
                 box: Box, sobol: int = 8) -> list[LocalOptimum]:
    """SLSQP from each seed (and ``sobol`` box designs); the converged,
    feasible results, distinct, best first."""
    starts = list(seeds)
    if sobol:
        u = qmc.Sobol(4, scramble=True, seed=1).random(sobol)
        for i, (rr, th, pp, hh) in enumerate(u):
            arm = box.arm[0] + rr * (box.arm[1] - box.arm[0])
            ang = -math.pi + 2 * math.pi * th
            starts.append((f"sobol {i}", (arm * math.cos(ang), arm * math.sin(ang),
                                          box.p[0] + pp * (box.p[1] - box.p[0]),
                                          box.offset[0] + hh * (box.offset[1]
                                                                - box.offset[0]))))
    out: list[LocalOptimum] = []
    for name, x0 in starts:
        if not simulate(x0, inner, outer).assembles:
            continue  # SLSQP needs a start where the linkage moves
        with np.errstate(all="ignore"):
            x, converged = _solve(np.asarray(x0, float), inner, outer, mu_min, box)
        err, mu = objective(x, inner, outer, mu_min)
        if not (converged and math.isfinite(err) and mu >= mu_min - 1e-9
                and in_box(x, box)):
            continue
        g = x / x[2]
        same = [o for o in out if abs(o.max_error - err) <= 1e-9 + 1e-6 * err
                and np.allclose(np.asarray(o.x) / o.x[2], g, atol=1e-4)]
        if not same:
            out.append(LocalOptimum(tuple(map(float, x)), err, mu, name))
    return sorted(out, key=lambda o: o.max_error)
