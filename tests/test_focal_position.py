"""Position analysis by simulation: the six-bar reproduces the four-bar."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinsym.focal as f
from kinsym.errors import NumericalError
from kinsym.focal import derivation as der


def test_straight_ahead_joints():
    sb = f.paper_example()
    J = f.joints(sb, 0.0).as_xy()
    assert J["F"] == pytest.approx([0.5, -sb.r], abs=1e-12)
    assert J["P"][0] == pytest.approx(1 - J["Q"][0], abs=1e-12)  # symmetry
    assert f.reference(sb).closure_error < 1e-12


def test_focal_point_closed_form_agrees_with_simulation():
    import sympy as sp

    sb = f.paper_example()
    fb = sb.fourbar
    Fk = sp.lambdify((der.u, der.v, der.m, der.n, der.p, der.q, der.d),
                     der.derivation().equivalent.F)
    phis = np.radians(np.linspace(-40, 31.1918, 9))
    s1 = np.pi / 2 - (fb.beta + phis)
    s2, _ = f.fourbar_sigma2(fb, s1)
    Fc = Fk(np.exp(1j * s1), np.exp(1j * s2), sb.m, sb.n, sb.p, sb.q, sb.d)
    Fs = f.joints(sb, f.gamma_from_phi1(sb, phis)).F
    assert np.max(np.abs(Fc - Fs)) < 1e-12


def test_io_deviation_paper_example():
    chk = f.io_check(f.paper_example())
    assert chk.max_io_deviation_deg < 1e-10
    assert chk.phi1_covered_deg == pytest.approx((-40.0, 31.1918), abs=1e-9)


def test_branches():
    sb = f.paper_example()
    ref = f.reference(sb)
    devs = {br: f.io_check(sb, branch=br, n=101).max_io_deviation_deg
            for br in [(1, 1), (1, -1), (-1, 1), (-1, -1)]}
    assert devs[(ref.eps_l, ref.eps_r)] < 1e-10
    # the two "mixed" assemblies differ from it and from each other
    bad = [d for br, d in devs.items() if d > 1.0]
    assert len(bad) == 2


def test_cannot_assemble_is_detected():
    sb = f.paper_example()
    lo, hi = f.mobility_range(sb)["both"]
    assert np.degrees(hi) == pytest.approx(30.9331, abs=1e-3)
    with pytest.raises(NumericalError, match="cannot assemble"):
        f.joints(sb, hi + 0.01)
    st_ = f.joints(sb, np.array([0.0, hi + 0.01]), strict=False)
    assert st_.ok.tolist() == [True, False]
    assert np.all(np.isfinite(st_.P))


def test_gamma_zero_and_sign():
    sb = f.paper_example()
    assert f.gamma_from_phi1(sb, 0.0) == pytest.approx(0.0, abs=1e-14)
    g = f.gamma_from_phi1(sb, np.radians([-40.0, 31.1918]))
    assert g[0] < 0 < g[1]
    assert isinstance(f.gamma_from_phi1(sb, 0.1), float)


@settings(derandomize=True, max_examples=15, deadline=None)
@given(st.floats(0.2, 0.8))
def test_io_any_s(s):
    sb = f.synthesize(f.paper_example().fourbar, s)
    assert f.io_check(sb, n=101).max_io_deviation_deg < 1e-10


def test_bad_branch_names_both_signs():
    from kinsym.errors import InputError

    with pytest.raises(InputError, match="eps_l=2 .*; eps_r=0 "):
        f.joints(f.paper_example(), 0.0, branch=(2, 0))
