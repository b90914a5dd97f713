"""General form (21)-(29) and transmission quality (30)."""

import numpy as np
import pytest

import kinsym.focal as f


@pytest.fixture(scope="module")
def sb():
    return f.paper_example()


def test_equilateral_example(sb):
    gf = f.equilateral_example(sb)
    L = gf.lengths()
    assert L["S'F'"] == pytest.approx(L["S'F''"], rel=1e-12)
    assert L["F'F''"] == pytest.approx(L["S'F'"], rel=1e-12)
    assert gf.S1.real == pytest.approx(sb.d / 2, abs=1e-14)  # perpendicular bisector
    assert np.degrees(gf.varphi2) == pytest.approx(-30.0, abs=1e-12)


def test_general_io_unchanged(sb):
    assert f.general_io_check(f.equilateral_example(sb)) < 1e-10
    assert f.general_io_check(f.generalize(sb, 0.8, np.radians(-20))) < 1e-10


def test_quality_paper(sb):
    Ql, Qr = f.quality(sb)
    assert round(Ql, 2) == 0.83
    assert Ql == pytest.approx(Qr, abs=1e-12)
    Qg = f.general_quality(f.equilateral_example(sb))[0]
    assert Qg == pytest.approx(Ql, abs=1e-12)


def test_quality_quadrature_converged(sb):
    assert f.quality(sb, n=32)[0] == pytest.approx(f.quality(sb, n=200)[0], abs=1e-10)


def test_transmission_angles_supplementary():
    sb = f.synthesize(f.paper_example().fourbar, 0.3)
    g = np.linspace(*f.gamma_range(sb), 11)
    ml, mr = f.transmission_angles(sb, g)
    assert np.max(np.abs(ml + mr - np.pi)) < 1e-12


def test_quality_curve_peak(sb):
    c = f.quality_curve(sb.fourbar, np.linspace(0.1, 0.9, 9))
    assert c.ok.all()
    assert c.s[c.argmax()] == pytest.approx(0.5)
    assert np.all(np.diff(c.Q_l[:5]) > 0)
