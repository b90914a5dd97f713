"""Tolerances of the spherical drive (Sec. 4): derived partials, first order
against Monte Carlo, and the Monte Carlo against a re-simulation from eq.
(34)'s definition (the rigid coupler u.v = cos(alpha3)) solved by brentq."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from kinsym.errors import InputError
from kinsym.tolerance import DRIVE_NAMES, drive_mechanism, drive_partials, drive_study
from kinsym.tolerance.drive import derive_drive, drive_errors, drive_tolerances


@pytest.fixture(scope="module")
def drive():
    return drive_mechanism()


def _params(d):
    L = d.linkage
    return np.array([*L.alphas, L.theta0, L.gamma0])


def test_partials_match_central_differences(drive):
    J = drive_partials(drive)
    p0 = _params(drive)
    h = 1e-6
    for j, name in enumerate(DRIVE_NAMES):
        P = np.array([p0, p0])
        P[0, j] += h
        P[1, j] -= h
        e, ok = drive_errors(drive, P)
        assert ok.all()
        fd = (e[0] - e[1]) / (2 * h)
        scale = np.max(np.abs(J[:, j]))
        assert scale > 0.1, name  # every parameter moves the error
        np.testing.assert_allclose(J[:, j], fd, rtol=1e-6, atol=1e-6 * scale,
                                   err_msg=name)


def test_derivation_holds_at_a_fresh_point():
    derive_drive().spot_check(seed=12345)


def test_first_order_sd_matches_monte_carlo_for_small_tolerances(drive):
    s = drive_study(drive, 0.01, samples=20000, seed=3)
    assert s.failed == 0
    assert abs(s.first_order_sd_deg / s.monte_carlo_sd_deg - 1) < 0.05
    # the ranking is by contribution, and all six parameters are in it
    c = [r[3] for r in s.ranking]
    assert c == sorted(c, reverse=True) and {r[0] for r in s.ranking} == set(
        DRIVE_NAMES)
    pc = s.percentiles()
    assert pc["p50"] <= pc["p95"] <= pc["p99"] <= pc["max"]


def _unit(a, b):  # R_z(a) R_y(b) z
    return np.array([math.cos(a) * math.sin(b), math.sin(a) * math.sin(b),
                     math.cos(b)])


def _resimulate(drive, p) -> float:
    """max |gamma_des - gamma_gen| from the coupler's definition: input-link
    axis u = R_z(Th) R_y(a2) z, output-link axis v = R_y(a1) R_z(Ga) R_y(a4) z,
    u.v = cos(a3); each Ga by brentq near the previous (continuation)."""
    a1, a2, a3, a4, t0, g0 = p
    c1, s1 = math.cos(a1), math.sin(a1)

    def f(Ga, Th):
        u = _unit(Th, a2)
        w = _unit(Ga, a4)
        v = np.array([c1 * w[0] + s1 * w[2], w[1], -s1 * w[0] + c1 * w[2]])
        return float(u @ v) - math.cos(a3)

    pr = drive.pairs
    Ga = pr.total_output(drive.linkage.gamma0)[0] - drive.error[0]
    worst = 0.0
    for th, gd in zip(pr.theta, pr.gamma, strict=True):
        Th = t0 + pr.sense * th
        lo, hi = Ga - 0.05, Ga + 0.05
        while f(lo, Th) * f(hi, Th) > 0:  # widen until the root is bracketed
            lo, hi = lo - 0.05, hi + 0.05
            assert hi - lo < 1.0
        Ga = brentq(f, lo, hi, args=(Th,), xtol=1e-13)
        e = math.remainder(gd - (Ga - g0), 2 * math.pi)
        worst = max(worst, abs(e))
    return math.degrees(worst)


def test_monte_carlo_against_brentq_resimulation(drive):
    n = 60  # each re-simulated sample costs 40 brentq solves in Python
    s = drive_study(drive, "ISO2768-m", samples=n, seed=7)
    assert s.failed == 0
    rng = np.random.default_rng(7)  # the same seeded uniform draws, re-made
    P = _params(drive) + rng.uniform(-1.0, 1.0, (n, 6)) * drive_tolerances(
        "ISO2768-m")
    ref = np.array([_resimulate(drive, p) for p in P])
    np.testing.assert_allclose(s.max_error, ref, rtol=0, atol=1e-6)
    pc = s.percentiles()
    assert pc["p99"] == pytest.approx(float(np.percentile(ref, 99)), abs=1e-6)
    assert pc["max"] == pytest.approx(float(ref.max()), abs=1e-6)
    assert pc["p99"] > s.nominal_max_deg  # ISO 2768-m does move the drive


@pytest.mark.parametrize("kw, name", [
    ({"tolerance": -0.1}, "tolerance"), ({"tolerance": math.nan}, "tolerance"),
    ({"tolerance": 45.0}, "tolerance"), ({"tolerance": "ISO2768-x"}, "tolerance"),
    ({"tolerance": True}, "tolerance"), ({"samples": 1}, "samples"),
    ({"samples": 10**9}, "samples"), ({"seed": -1}, "seed"),
    ({"tolerance": "ISO2768-m", "leg_mm": -5.0}, "leg_mm"),
])
def test_bad_input_names_the_parameter(drive, kw, name):
    with pytest.raises(InputError, match=name):
        drive_study(drive, **kw)


def test_not_a_drive_is_refused():
    with pytest.raises(InputError, match="drive"):
        drive_study("Table 2", 0.1)


def test_loose_tolerance_counts_the_unassembled_and_prints_no_nan(drive):
    s = drive_study(drive, 5.0, samples=500, seed=0)
    assert 0 < s.failed < 500 and s.max_error.size == 500 - s.failed
    d = s.to_dict()
    vals = [*d["max_error_deg"].values(), d["first_order_sd_deg"],
            d["monte_carlo_sd_deg"], d["linearised_p99_deg"]]
    assert all(math.isfinite(v) for v in vals)
