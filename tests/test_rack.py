"""Rack-and-pinion: the derivation, the certified critical points against
PHCpack, the optimum against an independent re-simulation and against
differential evolution."""

from __future__ import annotations

import json
import math
import random
import shutil
import subprocess

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from kinsym.errors import InputError
from kinsym.rack import (
    DEFAULT_BOX,
    Box,
    ackermann,
    family,
    lsq,
    rack_and_pinion,
    simulate,
)
from kinsym.rack import derive as dv
from kinsym.rack.api import GRID
from kinsym.rack.derivation import derivation
from kinsym.rack.optimum import de_baseline, objective
from kinsym.rack.simulate import simulate_many

RATIO = 0.46  # Dudita's kingpin track / wheelbase
MAX_INNER = 40.0


@pytest.fixture(scope="module")
def result():
    return rack_and_pinion(1.6, 1.6 / RATIO, max_inner_deg=MAX_INNER,
                           mu_min_deg=35.0)


def test_fresh_derivation_proves_every_residual():
    d = dv.derive()
    assert d.failures() == []
    # a broken identity is caught by name
    bad = type(d)(**{**d.__dict__, "travel": d.travel + dv.h})
    assert any("travel" in f for f in bad.failures())


def test_loaded_derivation_spot_checks():
    derivation().spot_check(random.randrange(10**6))


def test_rack_travel_enters_the_difference_linearly():
    D = derivation()
    assert sp.Poly(D.loop_left - D.loop_right, dv.s).degree() == 1
    assert sp.Poly(D.loop_left, dv.s).degree() == 2


def test_steering_function_has_rank_three():
    # the Jacobian of the outer angles in the natural parameters is
    # singular along x itself (the cognate scaling) and of rank 3
    x = np.array([-0.05, 0.09, 0.09, 0.08])
    di = np.radians(np.linspace(1, 40, 30))
    do = ackermann(RATIO)(di)

    def outer(v):
        return simulate(v, di, do).outer_left

    J = np.stack([(outer(x + e) - outer(x - e)) / 2e-6
                  for e in np.eye(4) * 1e-6], axis=1)
    sv = np.linalg.svd(J, compute_uv=False)
    assert sv[2] > 1e3 * sv[3]
    assert np.abs(J @ x).max() < 1e-6 * np.abs(J).max()


def test_cognates_steer_identically():
    x = (-0.05, 0.09, 0.09, 0.08)
    di = np.radians(np.linspace(0, 40, 81))
    do = ackermann(RATIO)(di)
    a = simulate(x, di, do)
    for k in (0.5, 1.7, -1.0):  # -1: the point reflection through K_L
        b = simulate(tuple(k * v for v in x), di, do)
        assert np.allclose(a.outer_left, b.outer_left, atol=1e-12)
        assert np.allclose(a.mu, b.mu, atol=1e-12)


def _phc_real_points(P):
    """PHCpack's real critical points of the same problem, written in the
    Cartesian arm (a_x, a_y) with p = 1 (an independent polynomial form:
    Phi = sum F_j^2 / (a_x^2 + a_y^2), F from the derivation's resultant),
    folded to alpha in [-pi/2, pi/2)."""
    D = derivation()
    x, y = sp.symbols("x y")
    S = sp.Poly(0, x, y, dv.h)
    for di, do in zip(P.inner, P.outer, strict=True):
        Fj = D.error.subs({dv.c1: math.cos(di), dv.s1: math.sin(di),
                           dv.c2: math.cos(do), dv.s2: math.sin(do),
                           dv.a_x: x, dv.a_y: y, dv.p: 1})
        Fj = sp.Poly(Fj, x, y, dv.h)
        S = S + Fj * Fj
    N = sp.Poly(x**2 + y**2, x, y, dv.h)
    eqs = [N * S.diff(x) - S * N.diff(x), N * S.diff(y) - S * N.diff(y),
           S.diff(dv.h)]
    lines = [str(len(eqs))]
    for e in eqs:
        mx = max(abs(float(c)) for c in e.coeffs())
        terms = " ".join(f"{float(c) / mx:+.17e}*x^{m[0]}*y^{m[1]}*z^{m[2]}"
                         for m, c in e.terms())
        lines.append(f" {terms};")
    return "\n".join(lines) + "\n"


def _parse_phc(text):
    sols = []
    for block in text.split("solution ")[1:]:
        vals, tag = {}, ""
        for line in block.splitlines():
            ls = line.split()
            if len(ls) >= 4 and ls[0] in "xyz" and ls[1] == ":":
                vals[ls[0]] = complex(float(ls[2]), float(ls[3]))
            if line.startswith("=="):
                tag = line
        if len(vals) == 3:
            sols.append((vals["x"], vals["y"], vals["z"], tag))
    return sols


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("phc") is None,
                    reason="PHCpack's phc is not installed (Debian: phcpack)")
def test_critical_points_agree_with_phcpack(tmp_path):
    P = lsq.problem(ackermann(RATIO), MAX_INNER)
    ours = lsq.critical_points(P)
    assert ours.points and ours.proof
    (tmp_path / "in").write_text(_phc_real_points(P))
    subprocess.run(["phc", "-0", "-b", str(tmp_path / "in"), str(tmp_path / "out")],
                   check=True, capture_output=True, timeout=900, cwd=tmp_path)
    theirs = []
    for x, y, z, tag in _parse_phc((tmp_path / "out").read_text()):
        if max(abs(x.imag), abs(y.imag), abs(z.imag)) > 1e-6 \
                or "real" not in tag or math.hypot(x.real, y.real) < 1e-4:
            continue
        lam, al = math.hypot(x.real, y.real), math.atan2(y.real, x.real)
        if al >= math.pi / 2:
            lam, al = -lam, al - math.pi
        elif al < -math.pi / 2:
            lam, al = -lam, al + math.pi
        if abs(lam) <= 4 and abs(z.real) <= 6:
            theirs.append((al, lam, z.real))
    mine = [(c.alpha, c.lam, c.h) for c in ours.points if not c.trivial]

    def near(a, b):
        return all(abs(u - v) <= 1e-6 * (1 + abs(v)) for u, v in
                   zip(a, b, strict=True))

    for q in theirs:
        assert any(near(q, m) for m in mine), q
    for m in mine:
        assert any(near(m, q) for q in theirs), m


def test_every_point_is_certified_and_classified():
    P = lsq.problem(ackermann(RATIO), MAX_INNER)
    C = lsq.critical_points(P, starts=128)
    for c in C.points:
        assert c.kind in ("min", "saddle", "max")
        assert (c.kind == "min") == (min(c.eigenvalues) > 0)
        assert 0 < max(c.box_rad) < 1e-9
    assert C.complete is False and "not proven" in C.proof
    # every kind is proven (Weyl's bound on the enclosed Hessian)
    assert all(c.kind_proven and 0 < c.eigen_margin < min(map(abs, c.eigenvalues))
               for c in C.points)
    # a perturbed point is not a critical point: Krawczyk refuses a box
    # that holds none
    far = np.array(C.points[0].box_mid) + np.array([0.3, 0.3, 0.3])
    assert lsq.certify(P, far) is None or not np.allclose(
        lsq.certify(P, far)[0], C.points[0].box_mid)


def _resimulate(hp, track, ratio, max_inner_deg, n=2001):
    """Max error (deg) and min folded transmission angle (deg) from the six
    hardpoints alone: distances solved by bracketing, no derived formula."""
    K_L, K_R, A_L, A_R, R_L, R_R = (np.array(hp[k]) for k in
                                    ("K_L", "K_R", "A_L", "A_R", "R_L", "R_R"))
    L = np.linalg.norm(A_L - R_L)
    assert math.isclose(L, np.linalg.norm(A_R - R_R), rel_tol=1e-12)

    def rot(v, d):
        return np.array([v[0] * math.cos(d) - v[1] * math.sin(d),
                         v[0] * math.sin(d) + v[1] * math.cos(d)])

    def travel(K, A, R, d, s0):
        f = lambda s: np.linalg.norm(K + rot(A - K, d) - R - [s, 0]) - L  # noqa
        for w in (1e-3, 1e-2, 0.05, 0.2):
            if f(s0 - w) * f(s0 + w) < 0:
                return brentq(f, s0 - w, s0 + w, xtol=1e-15)
        raise AssertionError("no rack travel found")

    def wheel(K, A, R, s, d0):
        f = lambda d: np.linalg.norm(K + rot(A - K, d) - R - [s, 0]) - L  # noqa
        for w in (1e-3, 1e-2, 0.05, 0.2):
            if f(d0 - w) * f(d0 + w) < 0:
                return brentq(f, d0 - w, d0 + w, xtol=1e-15)
        raise AssertionError("no wheel angle found")

    def mu(K, A, R, d, s):
        a = K + rot(A - K, d)
        u, v = K - a, R + [s, 0] - a
        return math.degrees(math.atan2(abs(u[0] * v[1] - u[1] * v[0]),
                                       abs(u @ v)))

    errs, mus = [], []
    s, dR, dL = 0.0, 0.0, 0.0
    s2 = 0.0
    for di in np.radians(np.linspace(0, max_inner_deg, n)):
        do = math.atan2(math.sin(di), math.cos(di) + ratio * math.sin(di))
        s = travel(K_L, A_L, R_L, di, s)
        dR = wheel(K_R, A_R, R_R, s, dR)
        errs.append(abs(dR - do))
        mus += [mu(K_L, A_L, R_L, di, s), mu(K_R, A_R, R_R, dR, s)]
        s2 = travel(K_R, A_R, R_R, -di, s2)  # right turn
        dL = wheel(K_L, A_L, R_L, s2, dL)
        errs.append(abs(dL + do))
        mus += [mu(K_R, A_R, R_R, -di, s2), mu(K_L, A_L, R_L, dL, s2)]
    return math.degrees(max(errs)), min(mus)


def test_result_reproduced_by_independent_resimulation(result):
    err, mu = _resimulate(result.hardpoints_m, 1.6, RATIO, MAX_INNER)
    assert abs(err - result.max_error_deg) < 1e-4
    assert abs(mu - result.min_transmission_angle_deg) < 1e-4
    assert result.min_transmission_angle_deg >= 35.0 - 1e-6
    assert result.rack_stroke_m > 0 and result.tie_rod_m > 0
    d = result.as_dict()
    assert set(d["hardpoints_m"]) == {"K_L", "K_R", "A_L", "A_R", "R_L", "R_R"}
    assert all(len(v) == 2 for v in d["hardpoints_m"].values())
    assert d["local_optima"] and all(
        o["min_transmission_angle_deg"] >= 35.0 - 1e-6 for o in d["local_optima"])


def test_family_members_in_box_steer_alike(result):
    members = family(result.design, DEFAULT_BOX)
    assert len(members) >= 2
    di = np.radians(np.linspace(0, MAX_INNER, 81))
    do = ackermann(RATIO)(di)
    ref = simulate(result.design, di, do)
    for m in members:
        a = math.hypot(m[0], m[1])
        assert 0.06 - 1e-9 <= a <= 0.15 + 1e-9
        assert -0.25 - 1e-9 <= m[3] <= 0.25 + 1e-9
        assert 0.15 - 1e-9 <= 0.5 - m[2] <= 0.45 + 1e-9
        assert np.allclose(simulate(m, di, do).outer_left, ref.outer_left,
                           atol=1e-12)


def test_batched_simulation_is_the_one_design_simulation():
    # the batched path (differential evolution, SLSQP's Jacobian) gives the
    # one-design objective's values, assembling or not
    rng = np.random.default_rng(3)
    box = DEFAULT_BOX
    X = np.column_stack([rng.uniform(-0.15, 0.15, 64), rng.uniform(-0.15, 0.15, 64),
                         rng.uniform(*box.p, 64), rng.uniform(*box.offset, 64)])
    inner = np.radians(np.linspace(0, MAX_INNER, 41))
    outer = ackermann(RATIO)(inner)
    err, mu, ok = simulate_many(X, inner, outer)
    assert 0 < ok.sum() < len(X)
    for x, e, m in zip(X, err, mu, strict=True):
        ref = objective(x, inner, outer, 0.0)
        assert (math.isfinite(ref[0]) == math.isfinite(e))
        if math.isfinite(e):
            assert abs(e - ref[0]) <= 1e-14 and abs(m - ref[1]) <= 1e-14
    with pytest.raises(ValueError, match="shape"):
        simulate_many(np.zeros((3, 5)), inner, outer)


def test_optimum_at_least_as_good_as_differential_evolution(result):
    # 8 seeds of differential evolution in the same box, on the same grid,
    # with the same transmission limit (a penalty), each a full run
    # (population 48, 150 generations) on the batched objective
    mu_min = math.radians(35.0)
    inner = math.radians(MAX_INNER) * np.arange(GRID) / (GRID - 1)
    outer = ackermann(RATIO)(inner)
    ours = objective(result.design, inner, outer, mu_min)[0]
    runs = de_baseline(inner, outer, mu_min, DEFAULT_BOX, 8)
    assert ours <= min(runs) + 1e-12
    # every local optimum is listed with its transmission angle, feasible
    assert all(o.mu_min >= mu_min - 1e-9 for o in result.local_optima)
    assert result.local_optima[0].x == result.design


def test_json_hardpoints_reproduced_by_independent_resimulation(result):
    doc = json.loads(json.dumps(result.to_json(), allow_nan=False))
    assert doc["mechanism"] == "rack-and-pinion"
    assert doc["hardpoints_m"] == {k: list(v) for k, v in result.hardpoints_m.items()}
    # (the full-resolution re-simulation of these hardpoints is
    # test_result_reproduced_by_independent_resimulation)
    err, mu = _resimulate(doc["hardpoints_m"], 1.6, RATIO, MAX_INNER, n=401)
    # a family member packages differently and steers the same
    members = doc["family"]["members"]
    assert len(members) == 5
    m_err, m_mu = _resimulate(members[0]["hardpoints_m"], 1.6, RATIO, MAX_INNER,
                              n=401)
    assert abs(m_err - err) < 1e-6 and abs(m_mu - mu) < 1e-6
    assert members[0]["hardpoints_m"]["A_L"] != doc["hardpoints_m"]["A_L"]
    for m in members:
        assert 0.06 * 1.6 - 1e-9 <= m["steering_arm_m"] <= 0.15 * 1.6 + 1e-9
    # every listed local optimum re-simulates to its stated figures
    for o in doc["local_optima"]:
        e, u = _resimulate(o["hardpoints_m"], 1.6, RATIO, MAX_INNER, n=201)
        assert abs(e - o["max_error_deg"]) < 1e-3
        assert u >= 35.0 - 1e-3 and abs(u - o["min_transmission_angle_deg"]) < 1e-2
    cp = doc["critical_points"]
    assert cp["complete"] is False and cp["proof"]
    assert all(p["kind"] in ("min", "saddle", "max") for p in cp["points"])
    stroke = doc["rack_stroke_m"]
    assert stroke > 0 and abs(members[-1]["rack_stroke_m"] / members[0]["rack_stroke_m"]
                              - members[-1]["scale"] / members[0]["scale"]) < 1e-12


def test_bad_input_names_the_parameter():
    with pytest.raises(InputError, match="track_m"):
        rack_and_pinion(-1.0, 2.0)
    with pytest.raises(InputError, match="mu_min_deg"):
        rack_and_pinion(1.0, 2.0, mu_min_deg=float("nan"))
    with pytest.raises(InputError, match="arm"):
        Box(arm=(0.2, 0.1))
    with pytest.raises(InputError, match="joint"):
        Box(joint=(0.1, 0.6))
    with pytest.raises(InputError, match="target"):
        lsq.problem(lambda d: d * float("nan"), 40.0)
    with pytest.raises(InputError, match="max_inner_deg"):
        rack_and_pinion(1.0, 2.0, max_inner_deg=0.0)


def test_an_impossible_transmission_limit_says_so():
    from kinsym.errors import NumericalError

    with pytest.raises(NumericalError, match="mu_min_deg=89"):
        rack_and_pinion(1.6, 1.6 / RATIO, mu_min_deg=89.0)


def test_certify_refuses_points_it_cannot_evaluate():
    # overflow in the exact gradient's conversion, NaN, a misshapen point:
    # no proof and no warning (warnings are errors here)
    P = lsq.problem(ackermann(RATIO), MAX_INNER)
    for x in ([0.5, 1e200, -1e200], [1e300, 1.0, 1.0], [math.nan, 0.0, 0.0],
              [0.1, 0.2]):
        assert lsq.certify(P, np.array(x)) is None


def test_family_members_bad_count_names_the_parameter(result):
    with pytest.raises(InputError, match="n=0"):
        result.family_members(0)
    assert len(result.family_members(1)) == 1
