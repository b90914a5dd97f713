"""Structural-error optima, convergence with n, minimax (kinsym.refine)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from kinsym.errors import InputError
from kinsym.fourbar import synthesize
from kinsym.refine import (
    alternation_points,
    convergence,
    minimax,
    refine_synthesis,
    residual_and_jacobian,
    structural_optimum,
)
from kinsym.refine.derive import check_implicit, derive_sensitivities, sensitivities
from kinsym.refine.structural_opt import assembly_sign, grid
from kinsym.symbols import x, y

RHO, RANGE = 0.46, (-40.0, 31.1918)
N_EVAL = 201


@pytest.fixture(scope="module")
def golden():
    return synthesize(RHO, RANGE, 40, digits=None)


@pytest.fixture(scope="module")
def refined(golden):
    return refine_synthesis(golden, n_eval=N_EVAL)


def test_implicit_slopes_are_derived_identities():
    assert check_implicit(x) == 0
    assert check_implicit(y) == 0


def test_cached_sensitivities_equal_fresh():
    fresh, cached = derive_sensitivities().exprs(), sensitivities().exprs()
    assert set(fresh) == set(cached)
    for k in fresh:
        assert sp.simplify(fresh[k] - cached[k]) == 0


def test_jacobian_matches_finite_differences(golden):
    cp = golden.critical_points[golden.global_minimum_index]
    phi1 = grid(*RANGE, 31)
    s = assembly_sign(cp.x, cp.y)
    e, J, _ = residual_and_jacobian([cp.x, cp.y], RHO, phi1, s)
    h = 1e-6
    for j in range(2):
        dv = np.zeros(2)
        dv[j] = h
        ep = residual_and_jacobian(np.array([cp.x, cp.y]) + dv, RHO, phi1, s)[0]
        em = residual_and_jacobian(np.array([cp.x, cp.y]) - dv, RHO, phi1, s)[0]
        assert np.allclose((ep - em) / (2 * h), J[:, j], rtol=1e-5, atol=1e-9)


def test_structural_optimum_reduces_rms_and_is_stationary(golden, refined):
    g = golden.global_minimum_index
    opt = refined[g]
    assert opt.converged
    assert opt.rms_after_deg < opt.rms_before_deg
    # stationary: finite-difference gradient of the mean square error ~ 0,
    # compared with its size at the start
    phi1 = grid(*RANGE, N_EVAL)

    def ms(v):
        return float(np.mean(residual_and_jacobian(v, RHO, phi1, opt.sign)[0] ** 2))

    def fd_grad(v, h=1e-6):
        v = np.asarray(v, float)
        return np.array([(ms(v + h * u) - ms(v - h * u)) / (2 * h)
                         for u in np.eye(2)])

    g0 = np.linalg.norm(fd_grad([opt.x0, opt.y0]))
    g1 = np.linalg.norm(fd_grad([opt.x, opt.y]))
    assert g1 < 1e-4 * g0
    assert opt.gradient_norm < 1e-12


def test_every_assemblable_start_reaches_one_structural_optimum(golden, refined):
    g = refined[golden.global_minimum_index]
    for opt, cp in zip(refined, golden.critical_points, strict=True):
        if not cp.usable:
            assert opt.status == "start_not_assemblable"
            assert opt.rms_after_deg is None
            continue
        assert opt.converged
        assert math.isclose(opt.x, g.x, abs_tol=1e-6)
        assert math.isclose(opt.y, g.y, abs_tol=1e-6)


def test_bad_inputs_raise():
    with pytest.raises(InputError, match="rho"):
        structural_optimum(3.6, 1.25, -1.0)
    with pytest.raises(InputError, match="n_eval"):
        structural_optimum(3.6, 1.25, RHO, RANGE, n_eval=2)
    with pytest.raises(InputError, match="x0"):
        structural_optimum(float("nan"), 1.25, RHO)
    with pytest.raises(InputError, match="ns"):
        convergence(RHO, RANGE, ns=[2])


def test_convergence_few_n():
    conv = convergence(RHO, RANGE, ns=(40, 320, 1000), n_eval=N_EVAL, n_quad=80)
    d = [r.distance_xy for r in conv.rows]
    assert d[0] > d[1] > d[2] > conv.limit_distance_xy > 0
    # the limit is the f_phi2-weighted structural optimum (first-order theory)
    assert conv.weighted_vs_design_limit < 1e-2 * conv.limit_distance_xy
    assert conv.decreasing_from == 40


def test_minimax_lowers_max_error(golden, refined):
    opt = refined[golden.global_minimum_index]
    mm = minimax(opt.x, opt.y, RHO, RANGE, n_eval=N_EVAL)
    assert mm.converged
    assert mm.max_after_deg <= opt.max_after_deg
    assert mm.max_after_deg < 0.6 * mm.max_before_deg
    assert mm.n_alternation >= 3
    assert all(a != b for a, b in zip(mm.alternation_signs, mm.alternation_signs[1:],
                                      strict=False))


def test_alternation_points_on_a_chebyshev_polynomial():
    t = np.linspace(-1, 1, 2001)
    e = np.cos(3 * np.arccos(t))  # T3 equioscillates at 4 points
    ph, sg = alternation_points(np.radians(t), e)
    assert len(ph) == 4 and sg == [-1, 1, -1, 1]
