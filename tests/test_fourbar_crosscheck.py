"""Two-path cross-checks: numpy vs mpmath kernels, and the octic route vs an
independent multi-start local optimization (scipy BFGS)."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest
from scipy.optimize import minimize

from kinsym.fourbar import synthesize
from kinsym.fourbar.data import make_problem, moments, moments_mp, phi1_upper_limit_deg
from kinsym.fourbar.kernels import kernels


def _rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(1e-300, np.max(np.abs(b))))


def test_numpy_vs_mpmath_kernels_random_data():
    rng = np.random.default_rng(11)
    kn, km = kernels("numpy"), kernels("mpmath")
    for _ in range(8):
        n = int(rng.integers(3, 60))
        p1, p2 = rng.uniform(-1.1, 1.1, n), rng.uniform(-1.1, 1.1, n)
        M = [float(m) for m in moments(p1, p2)]
        with mp.workdps(40):
            Mm = moments_mp([mp.mpf(v) for v in p1], [mp.mpf(v) for v in p2])
            assert _rel([float(v) for v in Mm], M) < 1e-12
            Mx = [mp.mpf(m) for m in M]  # same moments, exactly
            assert _rel([float(v) for v in km.octic(Mx)], kn.octic(M)) < 1e-9
            for _ in range(3):
                xv, yv = rng.uniform(-5, 5, 2)
                for name in ("grad", "hess", "z"):
                    ref = getattr(km, name)(mp.mpf(xv), mp.mpf(yv), Mx)
                    got = getattr(kn, name)(xv, yv, M)
                    ref = ref if isinstance(ref, list) else [ref]
                    got = got if isinstance(got, list) else [got]
                    assert _rel([float(v) for v in got], [float(v) for v in ref]) \
                        < 1e-10, name
                c_m = km.cubics(mp.mpf(yv), Mx)
                assert _rel(kn.cubics(yv, M), [float(v) for v in c_m]) < 1e-10


def test_phi2_kernel_numpy_vs_mpmath_vs_closed_form():
    kn, km = kernels("numpy"), kernels("mpmath")
    for rho in (0.3, 0.46, 0.8, 2.0):
        top = np.radians(phi1_upper_limit_deg(rho))
        p1 = np.linspace(-1.4, top - 1e-3, 41)
        p1 = p1[np.abs(p1) > 1e-6]
        got = np.asarray(kn.phi2(p1, rho), float)
        ref = np.arctan(1 / (1 / np.tan(p1) - rho))  # acot(cot(phi1) - rho)
        assert np.allclose(got, ref, rtol=1e-12, atol=1e-14)
        with mp.workdps(30):
            mref = [float(km.phi2(mp.mpf(v), mp.mpf(rho))) for v in p1[::5]]
        assert np.allclose(got[::5], mref, rtol=1e-13)


def _random_problem(rng):
    rho = float(rng.uniform(0.3, 0.8))
    top = min(65.0, phi1_upper_limit_deg(rho) - 3.0)  # margin to acot(rho)
    lo = float(rng.uniform(-65.0, -5.0))
    hi = float(rng.uniform(5.0, top))
    return rho, (lo, hi), int(rng.integers(5, 201))


def _bfgs_minima(M: np.ndarray, rng, n_starts: int = 64) -> list[np.ndarray]:
    """Distinct non-trivial local minima of z from a box of starts."""
    k = kernels("numpy")
    Mn = list(M / np.max(np.abs(M)))  # z's critical points ignore the scale
    fun = lambda v: float(k.z(v[0], v[1], Mn))  # noqa: E731
    jac = lambda v: np.array(k.grad(v[0], v[1], Mn), dtype=float)  # noqa: E731
    found: list[np.ndarray] = []
    for start in rng.uniform(-6, 6, size=(n_starts, 2)):
        v = minimize(fun, start, jac=jac, method="BFGS",
                     options={"gtol": 1e-12, "maxiter": 2000}).x
        for _ in range(4):  # a few Newton steps on the gradient to sharpen it
            hxx, hxy, hyy = k.hess(v[0], v[1], Mn)
            H = np.array([[hxx, hxy], [hxy, hyy]], dtype=float)
            v = v - np.linalg.solve(H, jac(v))
        hxx, hxy, hyy = k.hess(v[0], v[1], Mn)
        ev = np.linalg.eigvalsh(np.array([[hxx, hxy], [hxy, hyy]], dtype=float))
        if np.hypot(*v) < 1e-6 or ev[0] <= 0:  # the trivial origin, or not a min
            continue
        if not any(np.allclose(v, f, rtol=1e-7, atol=1e-9) for f in found):
            found.append(v)
    return found


def test_octic_route_contains_every_bfgs_minimum():
    rng = np.random.default_rng(20240607)
    n_min = 0
    for _ in range(50):
        rho, rng_deg, n = _random_problem(rng)
        res = synthesize(rho, rng_deg, n, digits=None)
        M = moments(*make_problem(rho, rng_deg, n).phi())
        assert np.allclose(M, res.moments, rtol=1e-14)
        ours = [(c.x, c.y) for c in res.critical_points if c.kind == "minimum"]
        for v in _bfgs_minima(M, rng):
            n_min += 1
            assert any(abs(v[0] - cx) <= 1e-6 * (1 + abs(cx))
                       and abs(v[1] - cy) <= 1e-6 * (1 + abs(cy))
                       for cx, cy in ours), (rho, rng_deg, n, v, ours)
    assert n_min >= 50  # the check is not vacuous


@pytest.mark.parametrize("rho, rng_deg, n", [(0.46, (-40.0, 31.1918), 40),
                                             (0.6, (-61.0, 41.0), 40)])
def test_golden_minima_found_by_bfgs(rho, rng_deg, n):
    """Converse at the paper's two examples: BFGS finds each octic minimum."""
    res = synthesize(rho, rng_deg, n, digits=None)
    found = _bfgs_minima(np.array(res.moments), np.random.default_rng(5), 64)
    for c in res.critical_points:
        if c.kind == "minimum":
            assert any(np.allclose(v, [c.x, c.y], rtol=1e-6) for v in found)
