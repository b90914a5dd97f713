"""kinsym.fmt: printed numbers that hold on any machine, and the comparison of
committed with fresh outputs (one unit in the last printed place)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinsym.fmt import agree, disagreements, fixed, on_boundary, sci


def test_fixed_never_prints_negative_zero():
    assert fixed(-0.0, 2) == "0.00"
    assert fixed(-1e-17, 2, width=7) == "   0.00" == fixed(1e-17, 2, width=7)
    assert fixed(-0.0004, 3) == "0.000"
    assert fixed(-0.0006, 3) == "-0.001"
    assert fixed(2.5, 1) == "2.5" and fixed(float("nan"), 2) == "nan"
    assert sci(-1e-300, 1) == "-1.0e-300"  # not zero: the sign stays
    assert sci(-0.0, 2) == "0.00e+00"


def test_on_boundary_flags_a_digit_that_can_flip():
    assert on_boundary(96.79495, 4)  # 96.7949 or 96.7950 depending on the CPU
    assert not on_boundary(96.7949, 4)
    assert not on_boundary(-0.0, 2) and not on_boundary(1e-18, 2)
    assert on_boundary(0.125, 2, rtol=0.0, atol=1e-12)


@pytest.mark.parametrize("a, b", [
    ("alpha3 96.7950 deg", "alpha3 96.7949 deg"),  # one unit in the last place
    ("phi2    0.00  P", "phi2   -0.00  P"),  # -0 against 0, same column
    ("y in [1.923088931392]", "y in [1.923088931391]"),
    ("z = 9.99e-03", "z = 1.00e-02"),
    ("same text", "same text"),
])
def test_agree_within_one_unit_of_the_last_printed_place(a, b):
    assert agree(a, b), disagreements(a, b)


@pytest.mark.parametrize("a, b", [
    ("alpha3 96.7950 deg", "alpha3 96.7948 deg"),  # two units
    ("4 real roots", "3 real roots"),  # integers are exact
    ("E-S1 eq. (32)", "E-S2 eq. (32)"),
    ("beta 70.92 deg", "beta 70.920 deg"),  # places are part of the format
    ("x =  1.50", "x = 11.50"),  # a wider number
    ("converged", "failed"),
    ("1.5e-3", "1.7e-3"),
    ("s = 0.500 m", "s = 0.500 mm"),
    ("a 1.0 b", "a 1.0 b 2.0"),
])
def test_everything_else_is_strict(a, b):
    assert not agree(a, b)
    assert disagreements(a, b)


def test_printed_text_holds_when_the_floats_move_by_a_few_ulps():
    """What the notebooks print, for values nudged by up to 4 ulps (more than
    numpy's AVX-512 and AVX2 sin/cos differ by): the text is identical unless
    the value sits on a rounding boundary, and then it still agrees."""
    rng = np.random.default_rng(7)
    values = np.concatenate([rng.normal(0, 100, 4000), rng.normal(0, 1e-3, 1000),
                             [96.79495, -0.0, 1e-17, -1e-17, 0.125, 2.5]])
    flagged = 0
    for v in values:
        for d in (1, 2, 4, 6, 10):
            base = fixed(v, d, width=12)
            for k in (-4, -1, 1, 4):
                w = v
                for _ in range(abs(k)):
                    w = math.nextafter(w, math.copysign(math.inf, k))
                text = fixed(w, d, width=12)
                assert agree(base, text), (v, w, d)
                if text != base:
                    assert on_boundary(v, d, rtol=1e-14, atol=1e-300), (v, w, d)
                    flagged += 1
    assert flagged >= 1  # 96.79495 and 0.125 do sit on a boundary


def test_certificate_and_design_prints_hold_when_the_data_move_by_one_ulp():
    """Notebook 06's root intervals and the design's joint table, with the data
    perturbed by one ulp (rho = 0.46 -> its next float): the printed text is
    the same to the tolerance the output check allows."""
    from kinsym.fourbar import synthesize
    from kinsym.fourbar.certify import certify_octic

    def intervals(rho):
        res = synthesize(rho, phi1_deg=(-40.0, 31.1918), n=40, digits=None)
        cert = certify_octic(res.moments)
        return "\n".join(f"y in [{lo:.10f}, {hi:.10f}] multiplicity {m}"
                         for lo, hi, m in cert.intervals)

    a, b = intervals(0.46), intervals(math.nextafter(0.46, 1.0))
    assert agree(a, b), disagreements(a, b)
