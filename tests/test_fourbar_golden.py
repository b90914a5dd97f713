"""Golden configuration, Sec. 2.4.1 (Dudita's linkage): rho = 0.46,
phi1 in [-40, 31.1918] deg, n = 40, a1 = 1 m.

Table 1's numbers are references only, with a stated tolerance: our data
convention (n points uniform in phi1, ends included) gives roots within
~1.3 % of the printed ones, so 2 % is asserted (see the report).
"""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from kinsym.fourbar import synthesize
from kinsym.fourbar.kernels import kernels

# Sec. 2.4.1 / Table 1, linkages 1..4 in the paper's order (references only)
PAPER_Y = (1.9117, 1.5131, 1.2568, 1.166)
PAPER_X = (1.2373, 1.9272, 3.5746, 0.4992)
PAPER_A2 = (2.2771, 2.4502, 3.7891, 1.2684)
PAPER_A3 = (-1.4745, -2.8543, -6.1491, 0.0016)
PAPER_BETA = (32.91, 51.86, 70.63, 23.767)
PAPER_ERMS = (0.17, 0.08, 0.01)
# printed eq. (16), four decimals, unknown normalisation
PAPER_OCTIC = (-0.0008, 0.0084, -0.0393, 0.1069, -0.1858, 0.2130, -0.159, 0.0716,
               -0.0149)
REL = 0.02


def _by_paper_order(res):
    """The critical points matched to Table 1's rows by nearest y."""
    return [min(res.critical_points, key=lambda c, yp=yp: abs(c.y - yp))
            for yp in PAPER_Y]


def test_four_real_critical_points(golden_mp, golden_float):
    for res in (golden_mp, golden_float):
        assert len(res.critical_points) == 4
        assert len({round(c.y, 9) for c in res.critical_points}) == 4
        assert all(np.isfinite([c.x, c.y, c.z]).all() for c in res.critical_points)


def test_residual_at_50_digits(golden_mp):
    for c in golden_mp.critical_points:
        assert c.residual <= 1e-30
        assert c.x_hp is not None and len(c.y_hp.replace(".", "")) >= 45
        assert "ill_conditioned" not in c.flags


def test_float_and_mpmath_paths_agree(golden_mp, golden_float):
    assert [c.kind for c in golden_float.critical_points] == \
        [c.kind for c in golden_mp.critical_points]
    for cf, cm in zip(golden_float.critical_points, golden_mp.critical_points,
                      strict=True):
        assert cf.x == pytest.approx(cm.x, rel=1e-9)
        assert cf.y == pytest.approx(cm.y, rel=1e-9)
        assert cf.z == pytest.approx(cm.z, rel=1e-8)
        assert cf.a3 == pytest.approx(cm.a3, rel=1e-9, abs=1e-9)
        assert cf.residual <= 1e-12
    assert np.allclose(golden_float.octic, golden_mp.octic, rtol=1e-9, atol=0)


def _fd_hessian(x: float, y: float, M, h: float = 1e-4) -> np.ndarray:
    z = kernels("numpy").z
    f = lambda u, v: float(z(u, v, M))  # noqa: E731
    hxx = (f(x + h, y) - 2 * f(x, y) + f(x - h, y)) / h**2
    hyy = (f(x, y + h) - 2 * f(x, y) + f(x, y - h)) / h**2
    hxy = (f(x + h, y + h) - f(x + h, y - h) - f(x - h, y + h)
           + f(x - h, y - h)) / (4 * h**2)
    return np.array([[hxx, hxy], [hxy, hyy]])


def test_kinds_agree_with_finite_difference_hessian(golden_mp):
    M = golden_mp.moments
    expected = {(True, True): "minimum", (False, False): "maximum"}
    for c in golden_mp.critical_points:
        ev = np.linalg.eigvalsh(_fd_hessian(c.x, c.y, M))
        kind = expected.get(tuple(ev > 0), "saddle")
        assert kind == c.kind
        assert np.allclose(sorted(c.hessian_eigenvalues), ev, rtol=1e-4, atol=1e-5)


def test_hp_strings_round_to_floats(golden_mp):
    for c in golden_mp.critical_points:
        assert float(mp.mpf(c.x_hp)) == pytest.approx(c.x, rel=1e-15)
        assert float(mp.mpf(c.y_hp)) == pytest.approx(c.y, rel=1e-15)


@pytest.mark.parametrize("digits", [None, 50])
def test_certificate_counts_four_real_roots(digits):
    res = synthesize(0.46, (-40.0, 31.1918), 40, digits=digits)
    cert = res.certificate
    assert cert is not None and cert.degree == 8
    assert cert.n_real == 4 and cert.n_complex == 4
    assert all(m == 1 for *_, m in cert.intervals)
    # each polished y lies in its own isolating interval (to rounding of the
    # float64 moments the certificate is computed from)
    for c, (lo, hi, _) in zip(sorted(res.critical_points, key=lambda c: c.y),
                              cert.intervals, strict=True):
        assert lo - 1e-10 * abs(lo) <= c.y <= hi + 1e-10 * abs(hi)
    d = res.to_dict()["certificate"]
    assert d["real_roots_proven"] == 4


def test_certificate_intervals_contain_hp_roots():
    """Regression: with digits set, the certificate was of
    the float64-rounded moments and its intervals excluded the hp roots."""
    res = synthesize(0.46, (-40.0, 31.1918), 40, digits=50)
    for c in res.critical_points:
        yv = mp.mpf(c.y_hp)
        assert sum(lo <= yv <= hi for lo, hi, _ in res.certificate.intervals) == 1
    assert res.certificate.n_real == len(res.critical_points) == 4


# -- Table 1 as reference (tolerance stated above) ---------------------------


def test_table1_roots_and_lengths_within_2_percent(golden_mp):
    rows = _by_paper_order(golden_mp)
    assert len({id(c) for c in rows}) == 4  # a one-to-one match
    for c, yp, xp, a2p, a3p, bp in zip(rows, PAPER_Y, PAPER_X, PAPER_A2, PAPER_A3,
                                       PAPER_BETA, strict=True):
        assert c.y == pytest.approx(yp, rel=REL)
        assert c.x == pytest.approx(xp, rel=REL)
        assert c.a2 == pytest.approx(a2p, rel=REL) and c.a4 == c.a2
        assert c.a3 == pytest.approx(a3p, rel=REL, abs=2e-3)
        assert c.beta_deg == pytest.approx(bp, abs=1.0)
        assert c.a1 == 1.0


def test_table1_erms_ordering_and_fourth_linkage(golden_mp):
    rows = _by_paper_order(golden_mp)
    erms = [c.structural_error_rms_deg for c in rows[:3]]
    # paper: 0.17 > 0.08 > 0.01 deg; ours are smaller (~0.06, 0.04, 0.004)
    assert erms[0] > erms[1] > erms[2] > 0
    assert all(e < 1.5 * p for e, p in zip(erms, PAPER_ERMS, strict=True))
    assert all(c.usable and "crossed" in c.flags for c in rows[:3])
    # linkage 4, "virtually a triangle": flagged, no e_rms (paper's asterisk)
    fourth = rows[3]
    assert "near_zero_coupler" in fourth.flags and not fourth.usable
    assert fourth.structural_error_rms_deg is None
    # the global minimum is linkage 3 (smallest error)
    assert golden_mp.critical_points[golden_mp.global_minimum_index] is rows[2]


def test_eq16_printed_octic_up_to_scale(golden_mp):
    ours = np.array(golden_mp.octic)
    scaled = ours * (PAPER_OCTIC[5] / ours[5])  # same y^3 coefficient
    assert np.allclose(scaled, PAPER_OCTIC, rtol=0.03, atol=2e-4)
