"""Tolerances of the rack and pinion: its derived loops against
:mod:`kinsym.rack`'s (symbolically) and its positions against
:func:`kinsym.rack.simulate`; the derived sensitivities against finite
differences; the Monte Carlo in both assembly modes against an independent
simulation written here from the hardpoints alone (scipy's Newton on the
right tie rod's loop), and the first-order estimates against the Monte
Carlo."""

from __future__ import annotations

import math
from functools import cache
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import newton

from kinsym.errors import InputError
from kinsym.rack import derive as rack_derive
from kinsym.rack import hardpoints, simulate
from kinsym.tolerance import (
    Mechanism,
    adjustment,
    monte_carlo,
    rack_mechanism,
    rack_tolerance,
    robust_choice,
    sensitivity_markdown,
    sensitivity_table,
    spec_for,
)
from kinsym.tolerance import derive_rack as DR

# Dudita's specification (kingpin track / wheelbase = 0.46, inner 40 deg) at
# a 1.2 m kingpin track; the design x = (a_x, a_y, p, h) in units of the
# track is an input near kinsym.rack's constrained optimum there
TRACK, WHEELBASE, INNER = 1.2, 1.2 / 0.46, 40.0
X = (-0.0508, 0.0919, 0.0874, 0.0798)

# ISO 2768-1 Table 1, class m (reference: the standard): upper end of the
# range of nominal size (mm) -> +- mm
ISO_M = ((3, 0.1), (6, 0.1), (30, 0.2), (120, 0.3), (400, 0.5), (1000, 0.8),
         (2000, 1.2), (4000, 2.0))


def _result(x=X):
    """What rack_mechanism reads of a kinsym.rack.RackAndPinion."""
    return SimpleNamespace(track_m=TRACK, wheelbase_m=WHEELBASE,
                           max_inner_deg=INNER, hardpoints_m=hardpoints(x, TRACK))


@cache
def rack() -> Mechanism:
    return rack_mechanism(_result(), label="rack")


def test_derived_loops_are_kinsym_racks_at_the_symmetric_design():
    """The general (asymmetric) loops at kinsym.rack's symmetric hardpoints,
    track 1, tie rods |A - R|: exactly its loop equations (the ones its
    derivation eliminates the rack travel from)."""
    ax, ay, p, h = rack_derive.NATURAL
    half = sp.Rational(1, 2)
    hp = {"K_L": (-half, 0), "K_R": (half, 0), "A_L": (-half + ax, ay),
          "A_R": (half - ax, ay), "R_L": (-half + p, h), "R_R": (half - p, h)}
    sub = {}
    for k, sym in zip(DR.RACK_HARDPOINTS[:12], DR.symbols()[:12], strict=True):
        sub[sym] = hp[k[:3]][0 if k.endswith("x") else 1]
    LL, LR = DR.symbols()[12:]
    sub[LL] = sp.sqrt((ax - p) ** 2 + (ay - h) ** 2)
    sub[LR] = sub[LL]
    d = DR.rack()
    c1, s1, c2, s2 = rack_derive.c1, rack_derive.s1, rack_derive.c2, rack_derive.s2
    trig = {sp.cos(DR.dL): c1, sp.sin(DR.dL): s1, sp.cos(DR.dR): c2,
            sp.sin(DR.dR): s2, DR.s_rack: rack_derive.s}
    for mine, side in ((d.g1, "left"), (d.g2, "right")):
        theirs = rack_derive.loop(side)
        got = rack_derive.circle(sp.expand(mine.xreplace(sub).xreplace(trig)))
        assert sp.expand(got - theirs) == 0


def test_positions_are_kinsym_racks():
    """Both turns of kinsym.rack.simulate (the inner wheel driven) are the
    left wheel's input and the right wheel's output here."""
    m = rack()
    inner = np.radians(np.linspace(0, INNER, 9))
    mo = simulate(X, inner, np.zeros_like(inner))
    left_turn = m.solve(np.array(m.nominal)[None], inner)[0][0]
    assert np.allclose(left_turn, mo.outer_left, atol=1e-12)
    right_turn = m.solve(np.array(m.nominal)[None], mo.outer_right)[0][0]
    assert np.allclose(right_turn, -inner, atol=1e-12)
    # the study's range: the right turn's Ackermann outer angle to full lock
    lo, hi = m.range_deg
    assert hi == INNER
    cot = 1 / math.tan(math.radians(INNER)) + TRACK / WHEELBASE
    assert lo == pytest.approx(-math.degrees(math.atan(1 / cot)), rel=1e-12)


def _fd(mech, toe, g, h):
    nom = np.array(mech.nominal)
    cols = []
    for i in range(nom.size):
        step = np.zeros(nom.size)
        step[i] = h
        cols.append((mech.error((nom + step)[None], g, toe)[0][0]
                     - mech.error((nom - step)[None], g, toe)[0][0]) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.mark.parametrize("toe", [False, True])
def test_sensitivities_match_finite_differences(toe):
    m = rack()
    g = m.grid(9)
    J = m.sensitivities(g, toe)
    assert J.shape == (9, 14)
    fd = _fd(m, toe, g, 1e-5)
    scale = np.maximum(np.abs(J), 1e-3 * np.abs(J).max())
    assert np.all(np.abs(J - fd) <= 1e-6 * scale), np.max(np.abs(J - fd) / scale)
    live = np.abs(J).max(axis=0) > 0
    assert live.sum() == (12 if toe else 14)
    assert np.array_equal(m.sensitivities(g, toe, "links"), J)


def test_toe_set_zeroes_both_wheels_with_the_rack_centred():
    m = rack()
    rng = np.random.default_rng(5)
    rows = np.array(m.nominal) + rng.uniform(-1e-3, 1e-3, (40, 14))
    dr, ok, solved = m.solve(rows, np.zeros(1), toe_set=True)
    assert ok.all() and np.max(np.abs(dr)) < 1e-12
    _, _, _, travel = m._solve_rack(rows, np.zeros(1), True)
    assert np.max(np.abs(travel)) < 1e-12
    assert not np.allclose(solved[:, 12:], rows[:, 12:])
    # as made the same rows are not straight ahead
    assert np.max(np.abs(m.solve(rows, np.zeros(1))[0])) > 1e-5


def _iso_m(size_mm: float) -> float:
    s = abs(size_mm)
    return next(t for hi, t in ISO_M if s <= hi)


def _independent(toe: bool, n: int, seed: int) -> np.ndarray:
    """Max error (deg) of n racks drawn here: every hardpoint coordinate and
    both tie rods uniform within ISO 2768-m of their own size; the rack
    travel from the left tie rod (its root nearest the centre), the right
    wheel from |A_R(b) - R_R - (s, 0)| = L_R by scipy's Newton; the wanted
    angle where the wheel axes meet on the rear axle."""
    hp = hardpoints(X, TRACK)
    nom = np.array([c for k in ("K_L", "K_R", "A_L", "A_R", "R_L", "R_R")
                    for c in hp[k]])
    L0 = math.dist(hp["A_L"], hp["R_L"])
    tol = np.array([_iso_m(v * 1000) / 1000 for v in nom])
    rng = np.random.default_rng(seed)
    P = nom + rng.uniform(-1, 1, (n, 12)) * tol
    L = L0 + rng.uniform(-1, 1, (n, 2)) * _iso_m(L0 * 1000) / 1000
    KL, KR, AL, AR, RL, RR = (P[:, 2 * i:2 * i + 2] for i in range(6))
    if toe:
        L = np.stack([np.hypot(*(AL - RL).T), np.hypot(*(AR - RR).T)], axis=1)
    lo, hi = rack().range_deg
    out = np.zeros(n)
    vL, vR = AL - KL, AR - KR
    for a in np.radians(np.linspace(lo, hi, 101)):
        c, s = math.cos(a), math.sin(a)
        XL = KL + np.stack([c * vL[:, 0] - s * vL[:, 1],
                            s * vL[:, 0] + c * vL[:, 1]], axis=1)
        dy = XL[:, 1] - RL[:, 1]
        roots = XL[:, 0] - RL[:, 0] + np.array([[1], [-1]]) * np.sqrt(
            L[:, 0] ** 2 - dy**2)
        travel = roots[np.argmin(np.abs(roots), axis=0), np.arange(n)]
        if abs(a) < 1e-15:
            Ox = np.full(n, np.inf)
        else:
            Ox = KL[:, 0] + (-WHEELBASE - KL[:, 1]) / math.tan(a)
        want = np.arctan((-WHEELBASE - KR[:, 1]) / (Ox - KR[:, 0]))

        def f(b, travel=travel):
            cb, sb = np.cos(b), np.sin(b)
            XR = KR + np.stack([cb * vR[:, 0] - sb * vR[:, 1],
                                sb * vR[:, 0] + cb * vR[:, 1]], axis=1)
            return (XR[:, 0] - RR[:, 0] - travel) ** 2 + (XR[:, 1] - RR[:, 1]) ** 2 \
                - L[:, 1] ** 2

        b = newton(f, want, tol=1e-13, maxiter=100)
        assert np.all(np.abs(f(b)) < 1e-10)
        out = np.maximum(out, np.abs(b - want))
    return np.degrees(out)


@pytest.mark.parametrize("toe", [False, True])
def test_iso2768_m_against_independent_simulation(toe):
    m = rack()
    st = monte_carlo(m, spec_for(m, "ISO2768-m"), toe_set=toe, samples=5000,
                     seed=0)
    ref = np.percentile(_independent(toe, 5000, seed=4321), 99)
    p99 = st.percentiles()["p99"]
    assert abs(p99 - ref) <= 0.10 * ref, (p99, ref)
    d = st.to_dict()
    assert abs(d["first_order_sd_deg"] - d["monte_carlo_sd_deg"]) \
        <= 0.05 * d["monte_carlo_sd_deg"]
    assert st.failed == 0
    est = st.estimates()
    assert np.max(st.first_order_max) <= est["worst_case_max_deg"] + 1e-9
    assert est["rss_max_deg"] <= est["worst_case_max_deg"] + 1e-12
    for side in st.lock.values():  # the lock band holds the nominal lock
        assert side["p0.5_deg"] <= side["nominal_deg"] <= side["p99.5_deg"]


def test_toe_set_narrows_the_error():
    m = rack()
    spec = spec_for(m, "ISO2768-m")
    made = monte_carlo(m, spec, samples=3000, seed=2)
    toe = monte_carlo(m, spec, toe_set=True, samples=3000, seed=2)
    assert toe.percentiles()["p99"] < made.percentiles()["p99"]


def test_adjustment_is_the_right_wheels_toe_per_tie_rod_mm():
    m = rack()
    a = adjustment(m, pitch_mm=1.5)
    assert a["tie_rod"] == "tie_rod_R"
    assert a["deg_per_turn"] == pytest.approx(1.5 * a["deg_per_mm"])
    k = m.names.index("tie_rod_R")
    nom = np.array(m.nominal)
    up, dn = nom.copy(), nom.copy()
    up[k] += 1e-5
    dn[k] -= 1e-5
    d = m.solve(np.stack([up, dn]), np.zeros(1))[0][:, 0]
    assert a["deg_per_mm"] == pytest.approx(np.degrees(d[0] - d[1]) / 0.02, rel=1e-6)
    # the rack is held: the left tie rod's length does not enter the right toe
    # except through the rack travel, which the right tie rod does not move
    J = m.sensitivities(np.zeros(1))
    assert J[0, m.names.index("tie_rod_L")] != 0.0


def test_sensitivity_table_and_markdown():
    m = rack()
    st = monte_carlo(m, spec_for(m, "ISO2768-m"), samples=500, seed=0)
    rows = sensitivity_table(st)
    shares = [r["variance_share_percent"] for r in rows]
    assert shares == sorted(shares, reverse=True)
    assert sum(shares) == pytest.approx(100.0)
    assert {r["dimension"] for r in rows} == set(m.names)
    md = sensitivity_markdown(st, rows=5)
    assert len(md) == 2 + 5 and md[0].startswith("| dimension")
    assert rows[0]["dimension"] in md[2]
    assert all("nan" not in line.lower() for line in md)
    with pytest.raises(InputError, match="rows"):
        sensitivity_markdown(st, rows=0)
    with pytest.raises(InputError, match="study"):
        sensitivity_markdown([], rows=3)


def test_rack_tolerance_block_and_its_markdown():
    import json

    block = rack_tolerance(_result(), "ISO2768-m", toe_set=True, samples=300)
    t = block["tolerance"]
    assert t["mode"] == "toe set at assembly" and t["samples"] == 300
    assert set(t["max_error_deg"]) == {"p50", "p95", "p99", "max"}
    assert "NaN" not in json.dumps(t) and "Infinity" not in json.dumps(t)
    md = sensitivity_markdown(t, rows=3)
    assert len(md) == 5 and t["sensitivities"][0]["dimension"] in md[2]


def test_robust_choice_across_designs():
    near = rack_mechanism(_result((-0.0508, 0.0919, 0.0874, 0.0798)), label="a")
    far = rack_mechanism(_result((-0.045, 0.10, 0.10, 0.09)), label="b")
    out = robust_choice([near, far], "ISO2768-m", toe_set=True, samples=1000)
    p = [r["p99_deg"] for r in out["rows"]]
    assert out["robust"] == int(np.argmin(p))
    nominal = [r["nominal_max_deg"] for r in out["rows"]]
    assert out["nominal_optimum"] == int(np.argmin(nominal))


@pytest.mark.parametrize("field,value", [("track_m", float("nan")),
                                         ("wheelbase_m", -1.0),
                                         ("max_inner_deg", 95.0)])
def test_bad_rack_results_are_refused(field, value):
    r = _result()
    setattr(r, field, value)
    with pytest.raises(InputError, match=field):
        rack_mechanism(r)


def test_bad_mechanisms_are_refused():
    with pytest.raises(InputError, match="kind"):
        Mechanism("sledge", (0.0,), (0.0,), 1.0, (-1.0, 1.0))
    with pytest.raises(InputError, match="nominal"):
        Mechanism("rack", (0.0,) * 9, (0.0,) * 9, 1.0, (-1.0, 1.0))
    r = _result()
    r.hardpoints_m = {**r.hardpoints_m, "A_L": [float("nan"), 0.1]}
    with pytest.raises(InputError, match="hardpoints"):
        rack_mechanism(r)


@pytest.mark.parametrize("name,loader,deriver", [
    ("tolerance-trapezoid", "trapezoid", "derive_trapezoid"),
    ("tolerance-sixbar", "sixbar", "derive_sixbar"),
    ("tolerance-rack", "rack", "derive_rack")])
def test_warm_use_loads_the_shipped_derivation(name, loader, deriver, monkeypatch):
    """The shipped file is used as it is (spot-checked): no derivation runs,
    and what it holds is the fresh derivation's."""
    from kinsym import cache
    from kinsym.tolerance import derive as D

    mod = DR if name == "tolerance-rack" else D
    assert (cache.SHIPPED_DIR / f"{name}.json").is_file()
    fresh = getattr(mod, deriver)()

    def refuse():
        raise AssertionError("derived although shipped")

    monkeypatch.delenv("KINSYM_NO_CACHE", raising=False)
    monkeypatch.setattr(mod, deriver, refuse)
    load = getattr(mod, loader)
    load.cache_clear()
    try:
        assert load().exprs() == fresh.exprs()
    finally:
        load.cache_clear()


def test_huge_tolerances_drop_racks_that_do_not_assemble_never_nan():
    from kinsym.tolerance.models import ToleranceSpec

    m = rack()
    big = ToleranceSpec(m.names, (0.08,) * len(m.names))
    st = monte_carlo(m, big, samples=300, seed=1)
    assert st.failed > 0 and st.max_error.size == 300 - st.failed
    assert np.all(np.isfinite(st.max_error))
    # a left tie rod too short to reach the rack is reported, not NaN
    short = np.array(m.nominal)
    short[12] = 0.5 * abs(short[5] - short[9])
    dr, ok, _ = m.solve(short[None], m.grid(5))
    assert not ok[0] and np.all(np.isfinite(dr))
