"""Golden numbers, cross-checks and properties of the Sec. 4 numerics."""

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinsym.errors import InputError
from kinsym.spherical import (
    SphericalLinkage,
    Vehicle,
    curvature,
    full_rotation,
    io_pairs,
    mobility,
    output_angles,
    phi1_from_curvature,
    synthesize,
    transmission_quality,
    turning_radius,
)
from kinsym.spherical.derivation_numeric import check_closure
from kinsym.spherical.position import io_residual


def test_curvature_golden_and_inverse():
    v = Vehicle()
    assert v.a == pytest.approx(1 / 0.46)
    ph = np.radians([-40.0, 31.1918])
    k = curvature(ph, v)
    assert k[0] == pytest.approx(-k[1], abs=1e-4)  # symmetric ends (3a)
    assert np.allclose(phi1_from_curvature(k, v), ph)
    assert np.allclose(turning_radius(ph, v) * k, 1.0)
    with pytest.raises(InputError):
        turning_radius(0.0)


def test_pairs_ratio_and_bad_input():
    p = io_pairs()
    ratio = (p.theta[-1] - p.theta[0]) / (p.gamma[-1] - p.gamma[0])
    assert ratio == pytest.approx(2.0, abs=0.02)
    assert np.allclose(p.kappa, 0.4313 * p.theta)
    with pytest.raises(InputError):
        io_pairs(spacing="gamma")
    with pytest.raises(InputError):
        io_pairs(k=-1)


def test_table2_golden():
    r = synthesize(50, -80)
    d = r.to_dict()
    # paper's Table 2 (references): agreement to ~1e-3 (inputs printed rounded)
    for key, ref, tol in (("k1", 0.1334, 5e-4), ("k2", 2.0196, 5e-4),
                          ("k4", 4.4809, 1e-3), ("alpha2", 8.9675, 2e-3),
                          ("alpha3", 49.2807, 2e-3), ("alpha4", 19.2961, 2e-3)):
        assert d[key] == pytest.approx(ref, abs=tol), key
    assert d["input_is_crank"] and not d["output_is_crank"]
    assert r.input_full_turn == d["input_is_crank"]
    assert r.output_full_turn == d["output_is_crank"]


def test_simulated_output_matches_error_curve():
    r = synthesize(50, -80)
    L, p = r.linkage, r.pairs
    Th = p.total_input(L.theta0)
    Ga_gen = p.total_output(L.gamma0) - r.error
    assert np.max(np.abs(io_residual(Th, Ga_gen, L.k))) < 1e-12
    assert max(check_closure(L, t) for t in Th[::7]) < 1e-12


def test_quality_closed_form_vs_mpmath_quadrature():
    L = synthesize(50, -80).linkage
    a, b = 0.2, 1.6
    q = transmission_quality(L, a, b)
    c = [mp.mpf(x) for x in L.alphas]

    def s2(t):
        cm = (mp.cos(c[0]) * mp.cos(c[1]) + mp.sin(c[0]) * mp.sin(c[1]) * mp.cos(t)
              - mp.cos(c[2]) * mp.cos(c[3])) / (mp.sin(c[2]) * mp.sin(c[3]))
        return 1 - cm**2

    assert q == pytest.approx(float(mp.quad(s2, [a, b]) / (b - a)), rel=1e-12)


@settings(derandomize=True, max_examples=40, deadline=None)
@given(st.floats(0.2, 2.9), st.floats(0.2, 2.9), st.floats(0.2, 2.9),
       st.floats(0.2, 2.9))
def test_mobility_conditions_agree_with_full_rotation(a1, a2, a3, a4):
    k = SphericalLinkage(a1, a2, a3, a4, 0.0, 0.0).k
    m = mobility(k)
    margin_in = min(abs(m.in_plus), abs(m.in_minus))
    if margin_in > 1e-6:
        assert m.input_is_crank == full_rotation(k, "input")
    margin_out = min(abs(m.out_plus), abs(m.out_minus))
    if margin_out > 1e-6:
        assert m.output_is_crank == full_rotation(k, "output")


@settings(derandomize=True, max_examples=30, deadline=None)
@given(st.floats(0.3, 2.8), st.floats(0.3, 2.8), st.floats(0.3, 2.8),
       st.floats(0.3, 2.8), st.floats(-math.pi, math.pi))
def test_both_branches_satisfy_io_equation(a1, a2, a3, a4, th):
    k = SphericalLinkage(a1, a2, a3, a4, 0.0, 0.0).k
    br = output_angles(np.array([th]), k)
    if br.ok[0]:
        for g in (br.plus, br.minus):
            assert abs(io_residual(np.array([th]), g, k)[0]) < 1e-9
