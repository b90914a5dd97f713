"""Baselines for the four-bar fast path: scipy multistart, sympy direct solve."""

from __future__ import annotations

import numpy as np

N_STARTS = 64
BOX = (-5.0, 5.0)  # starts in |x|, |y| <= 5: a2/a1 up to 7, any sign of a3
SAME = 1e-5  # two BFGS end points closer than this (relative) are one minimum


def multistart_problem(M: np.ndarray):
    """z, its analytic gradient (kernels) and 64 Sobol starts (seed 0)."""
    from scipy.stats import qmc

    from kinsym.fourbar.kernels import kernels

    k = kernels("numpy")
    Ml = M.tolist()

    def fun(v):
        return float(k.z(v[0], v[1], Ml))

    def jac(v):
        return np.array(k.grad(v[0], v[1], Ml), dtype=float)

    starts = qmc.scale(qmc.Sobol(2, scramble=True, seed=0).random(N_STARTS),
                       [BOX[0]] * 2, [BOX[1]] * 2)
    return fun, jac, starts


def multistart(fun, jac, starts) -> list[tuple[float, float, float]]:
    """BFGS from every start; the end points (x, y, z)."""
    from scipy.optimize import minimize

    out = []
    for s in starts:
        r = minimize(fun, s, jac=jac, method="BFGS", options={"gtol": 1e-12,
                                                               "maxiter": 2000})
        out.append((float(r.x[0]), float(r.x[1]), float(r.fun)))
    return out


def distinct(points, tol: float = SAME) -> list[tuple[float, float, float]]:
    kept: list[tuple[float, float, float]] = []
    for p in points:
        if not any(abs(p[0] - q[0]) <= tol * (1 + abs(q[0]))
                   and abs(p[1] - q[1]) <= tol * (1 + abs(q[1])) for q in kept):
            kept.append(p)
    return kept


def sympy_direct(M: list[float], mode: str) -> dict:
    """Solve (11a)-(11b) directly with sympy, with float or exact data.

    mode: "float-solve_poly_system", "float-resultant", "exact-resultant"
    (exact rationals of the float moments, resultant in x, then exact real
    roots of the polynomial in y), "exact-solve_poly_system" (strict=True).
    """
    import time

    import sympy as sp

    from kinsym.fourbar import derivation
    from kinsym.symbols import moment_symbols, x, y

    b = derivation.bundle()
    num = sp.Float if mode.startswith("float") else sp.Rational
    sub = {s: num(float(v)) for s, v in zip(moment_symbols(), M, strict=True)}
    gx, gy = sp.expand(b["gx"].subs(sub)), sp.expand(b["gy"].subs(sub))
    t0 = time.perf_counter()
    out: dict = {"mode": mode}
    try:
        if mode.endswith("resultant"):
            res = sp.Poly(sp.resultant(gx, gy, x), y)
            out["resultant_degree"] = res.degree()
            ys = [float(v) for v in res.real_roots()]
            out["real_y"] = ys
            out["solutions"] = len(ys)
            out["nontrivial_real"] = sum(1 for v in ys if v != 0)
            out["note"] = "y only (x not back-substituted): a lower bound"
        else:
            sol = sp.solve_poly_system([gx, gy], x, y, strict=mode.startswith("exact"))
            out["solutions"] = len(sol)
            out["solution_list"] = [[str(v) for v in s] for s in sol]
            out["nontrivial_real"] = sum(1 for s in sol if any(v != 0 for v in s))
            if out["nontrivial_real"] == 0:
                out["note"] = "returned only x = y = 0: every real critical point lost"
        out["status"] = "ok"
    except Exception as exc:  # noqa: BLE001 - the failure itself is the result
        out["status"] = f"failed: {type(exc).__name__}"
        out["error"] = str(exc).strip().splitlines()[0][:160]
    out["seconds"] = time.perf_counter() - t0
    return out
