"""The shared four-bar type, the dyad kernel and the module graph around them."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinsym.errors import InputError
from kinsym.linkage import FourBar, branch_through, dyad, dyad_angle


def test_dyad_derivation_validates():
    d = dyad()
    d.validate()
    assert d.failures() == []


@settings(derandomize=True, max_examples=40, deadline=None)
@given(st.floats(-2, 2), st.floats(-2, 2), st.floats(0.1, 3), st.floats(0.1, 3),
       st.sampled_from([1, -1]))
def test_dyad_angle_closes_the_loop(xx, xy, l, k, eps):
    th, ok = dyad_angle(0.3, -0.2, xx, xy, l, k, eps)
    X, O = complex(xx, xy), complex(0.3, -0.2)
    J = O + l * complex(math.cos(th), math.sin(th))
    dist, tol = abs(X - O), 1e-9 * (l + k)
    if ok:
        assert abs(abs(X - J) - k) < 1e-7 * max(1.0, l + k)
    else:  # no triangle with sides dist, l, k
        assert np.isfinite(th)
        assert dist > l + k - tol or dist < abs(l - k) + tol


def test_branch_through_recovers_the_known_joint():
    P = complex(0.2, 0.5)
    X = complex(1.1, 0.9)
    for target in (P, P.conjugate()):
        eps = branch_through(0.0, X, abs(target), abs(X - target), target)
        th, _ = dyad_angle(0.0, 0.0, X.real, X.imag, abs(target), abs(X - target),
                           eps)
        assert abs(abs(target) * complex(math.cos(th), math.sin(th)) - target) < 1e-12


def test_one_four_bar_two_vocabularies():
    beta = math.radians(51.86)
    fb = FourBar.from_links(1.0, 2.4502, -2.8543, 2.4502, beta)
    assert (fb.a, fb.b, fb.c, fb.d, fb.crossed) == (2.4502, 2.4502, 2.8543, 1.0, True)
    assert (fb.a1, fb.a2, fb.a3, fb.a4) == (1.0, 2.4502, -2.8543, 2.4502)
    s2, ok = fb.sigma2(fb.sigma1(0.0))
    assert bool(ok)
    assert math.remainder(float(s2) - fb.sigma2_0, 2 * math.pi) == pytest.approx(
        0.0, abs=1e-12)
    with pytest.raises(InputError, match="cannot assemble"):
        FourBar(1.0, 1.0, 5.0, 1.0, beta)


# the module- and package-cycle tests: tests/test_layers.py


def test_critical_point_linkage_is_the_shared_four_bar():
    """A Sec. 2 critical point and Sec. 3's constructor give one FourBar."""
    from kinsym.focal import fourbar_from_lengths
    from kinsym.fourbar import synthesize

    for cp in synthesize(0.46).critical_points:
        L = cp.linkage()
        assert isinstance(L, FourBar)
        assert (L.a1, L.a2, L.a3, L.a4) == pytest.approx((cp.a1, cp.a2, cp.a3, cp.a4))
        assert L == fourbar_from_lengths(cp.a2, cp.a4, abs(cp.a3), cp.a1,
                                         beta_deg=cp.beta_deg, crossed=cp.a3 < 0)
