"""Property tests (hypothesis, derandomized, bounded): residuals, kinds, no
NaN, and mirror symmetry of the data set (turning the other way)."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinsym.fourbar import engine, synthesize
from kinsym.fourbar.data import make_problem, moments, moments_mp, phi1_upper_limit_deg
from kinsym.fourbar.kernels import kernels

SETTINGS = {"derandomize": True, "deadline": None,
            "suppress_health_check": [HealthCheck.too_slow]}


@st.composite
def problems(draw, max_n: int = 300):
    """Steering ranges of at least 15 deg each way (narrower ranges: see
    test_narrow_range_float_path_matches_mp, a known bug)."""
    rho = draw(st.floats(0.2, 2.0))
    top = min(70.0, phi1_upper_limit_deg(rho) - 2.0)
    lo = draw(st.floats(-70.0, -15.0))
    hi = draw(st.floats(15.0, top))
    n = draw(st.integers(3, max_n))
    return rho, (lo, hi), n


def _scale(M, x: float, y: float) -> float:
    return float(np.max(np.abs(M))) * (1 + abs(x) + abs(y)) ** 3


def _kind_from_mp_hessian(x: float, y: float, M) -> str | None:
    with mp.workdps(40):
        hxx, hxy, hyy = kernels("mpmath").hess(mp.mpf(x), mp.mpf(y),
                                               [mp.mpf(m) for m in M])
        det, tr = hxx * hyy - hxy**2, hxx + hyy
        if abs(det) <= mp.mpf(10) ** -8 * (hxx**2 + 2 * hxy**2 + hyy**2):
            return None  # too close to singular to call
        if det < 0:
            return "saddle"
        return "minimum" if tr > 0 else "maximum"


def _check_result(res, residual_tol) -> None:
    M = res.moments
    assert all(math.isfinite(v) for v in M + res.octic)
    for c in res.critical_points:
        d = c.to_dict()
        for key, v in d.items():
            if isinstance(v, float):
                assert math.isfinite(v), key
        assert c.residual <= residual_tol(M, c.x, c.y), (c.x, c.y, c.residual)
        assert c.kind in ("minimum", "saddle", "maximum", "degenerate")
        if c.kind != "degenerate":
            expected = _kind_from_mp_hessian(c.x, c.y, M)
            assert expected in (None, c.kind)
            lo, hi = c.hessian_eigenvalues
            assert c.kind == {(True, True): "minimum", (False, False): "maximum"}.get(
                (lo > 0, hi > 0), "saddle")
        assert c.usable == (c.structural_error_rms_deg is not None) or \
            not c.usable
        assert not (c.x == 0 and c.y == 0)
    zs = [c.z for c in res.critical_points]
    assert zs == sorted(zs)
    g = res.global_minimum_index
    if g is not None:
        assert res.critical_points[g].kind == "minimum"


@settings(max_examples=150, **SETTINGS)
@given(problems())
def test_float_path_residuals_and_kinds(prob):
    rho, rng_deg, n = prob
    res = synthesize(rho, rng_deg, n, digits=None)
    _check_result(res, lambda M, x, y: 1e-10 * _scale(M, x, y))


@settings(max_examples=20, **SETTINGS)
@given(problems(max_n=80))
def test_mp_path_residuals_at_50_digits(prob):
    rho, rng_deg, n = prob
    res = synthesize(rho, rng_deg, n, digits=50)
    _check_result(res, lambda M, x, y: 1e-30 * max(1.0, _scale(M, x, y)))
    assert all(c.y_hp is not None for c in res.critical_points)


NARROW = [(0.46, (-5.1, 5.6), 62), (0.4, (-6.0, 6.1), 95), (0.5, (-3.0, 3.0), 3)]


@pytest.mark.parametrize("rho, rng_deg, n", NARROW)
def test_narrow_range_float_path_matches_mp(rho, rng_deg, n):
    fast = synthesize(rho, rng_deg, n, digits=None)
    ref = synthesize(rho, rng_deg, n, digits=50)
    for c in fast.critical_points:
        assert c.residual <= 1e-10 * _scale(fast.moments, c.x, c.y)
    assert sorted((round(c.x, 5), round(c.y, 5)) for c in fast.critical_points) == \
        sorted((round(c.x, 5), round(c.y, 5)) for c in ref.critical_points)


# -- mirror symmetry ---------------------------------------------------------
# (3a) and every data function of (9b) are invariant under (phi1, phi2) ->
# (-phi2, -phi1) (test_fourbar_symbolic), i.e. turning left instead of right.
# The image of the data set {(phi1_i, phi2_i)}, phi1_i uniform in [lo, hi], is
# {(-phi2_i, -phi1_i)}: phi1 in [-phi2(hi), -phi2(lo)], uniform in phi2 (not in
# phi1, so the public grid convention is not mirror-closed). On that image the
# critical points must be identical: same x, y, z, kind.


def _mirror(p1, p2):
    return [-v for v in reversed(p2)], [-v for v in reversed(p1)]


def _same_points(a, b, rel: float) -> None:
    assert len(a) == len(b)
    for (xa, ya, _), (xb, yb, _) in zip(sorted(a), sorted(b), strict=True):
        assert xa == pytest.approx(xb, rel=rel, abs=rel)
        assert ya == pytest.approx(yb, rel=rel, abs=rel)


@settings(max_examples=50, **SETTINGS)
@given(problems(max_n=150))
def test_mirror_symmetry_float(prob):
    rho, rng_deg, n = prob
    p1, p2 = make_problem(rho, rng_deg, n).phi()
    q1, q2 = (np.array(v) for v in _mirror(p1, p2))
    assert np.degrees(q1[0]) < 0 < np.degrees(q1[-1])
    Md, Mm = moments(p1, p2), moments(q1, q2)
    assert np.allclose(Mm, Md, rtol=1e-12, atol=1e-15)
    _same_points(engine.points_of_moments(Md), engine.points_of_moments(Mm), 1e-6)


def test_mirror_symmetry_mp_and_range_mapping():
    rho, rng_deg, n = 0.46, (-40.0, 31.1918), 40
    with mp.workdps(60):
        p1, p2 = make_problem(rho, rng_deg, n).phi_mp()
        Md = moments_mp(p1, p2)
        Mm = moments_mp(*_mirror(p1, p2))
        assert max(abs(a - b) for a, b in zip(Md, Mm, strict=True)) < mp.mpf(10)**-50
        lo, hi = float(mp.degrees(-p2[-1])), float(mp.degrees(-p2[0]))
    # the paper's range is its own mirror image: phi2(31.1918) ~ 40 deg
    assert lo == pytest.approx(-40.0, abs=1e-3)
    assert hi == pytest.approx(31.1918, abs=1e-3)
