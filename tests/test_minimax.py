"""The certified minimax of the steering four-bar: the derivation, the Arb
enclosures against kinsym's own structural error, the certificate against an
independent dense search, and the proof log's checker against altered logs."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize, minimize_scalar

from kinsym.errors import InputError, NumericalError
from kinsym.fourbar import structural_error
from kinsym.fourbar.paper import DUDITA, FAHEY_HUSTON
from kinsym.fourbar.structural import assembly_sign
from kinsym.minimax import (
    ProofFailure,
    ProofLogError,
    certify_minimax,
    range_bound,
    verify_log,
)
from kinsym.minimax import verify as V
from kinsym.minimax.derive import MinimaxDerivation, minimax_derivation
from kinsym.minimax.search import float_kernels
from tests import _imports as _walk

DUD = (DUDITA["rho"], DUDITA["phi1_deg"])
FH = (FAHEY_HUSTON["rho"], FAHEY_HUSTON["phi1_deg"])
BOX_1D = {"beta_deg": (-60.0, -5.0), "a2": (0.3, 0.3)}


def _xy(beta_deg: float, a2: float) -> tuple[float, float]:
    b = math.radians(beta_deg)
    return a2 * math.sin(b), a2 * math.cos(b)


def true_max(rho, rng, beta_deg, a2, n=20001) -> float:
    """max |e| (deg) by kinsym's structural error on a dense grid, each of the
    largest grid peaks then maximised by scipy (bounded Brent)."""
    x, y = _xy(beta_deg, a2)
    se = structural_error(x, y, rho, rng[0], rng[1], n)
    assert se.assemblable
    a = np.abs(se.error)
    h = (rng[1] - rng[0]) / (n - 1)
    best = float(a.max())
    for i in np.argsort(-a)[:12]:
        lo = max(rng[0], rng[0] + (i - 1) * h)
        hi = min(rng[1], rng[0] + (i + 1) * h)

        def neg(p, x=x, y=y):
            s = structural_error(x, y, rho, p, p, 1)
            return -abs(float(s.error[0]))

        r = minimize_scalar(neg, bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-12})
        best = max(best, -float(r.fun))
    return math.degrees(best)


@pytest.fixture(scope="module")
def dud_1d():
    return certify_minimax(*DUD, **BOX_1D)


@pytest.fixture(scope="module")
def dud_2d():
    # a box about the optimum, which sits on the arm-length bound
    return certify_minimax(*DUD, beta_deg=(-31.0, -27.0), a2=(0.46, 0.5))


@pytest.fixture(scope="module")
def fh_1d():
    return certify_minimax(*FH, **BOX_1D)


# ------------------------------------------------------------- derivation

def test_loaded_derivation_holds_at_random_points():
    d = minimax_derivation()
    MinimaxDerivation.check_loaded(d.exprs(), seed=3)
    assert not d.failures(rng=__import__("random").Random(5))


def test_arb_error_encloses_kinsyms_structural_error():
    """The Arb enclosure at a point design contains the structural error of
    :func:`kinsym.fourbar.structural_error`, on both sides of a3 = 0 (the
    branch rule s = -sign(a3) against kinsym's assembly sign)."""
    k = V.arb_kernels()
    rng = np.random.default_rng(1)
    for beta_deg, a2 in [(-24.5, 0.3), (32.588, 2.2824), (70.9, 3.83),
                         *zip(rng.uniform(-50, -10, 4), rng.uniform(0.1, 0.5, 4),
                              strict=True)]:
        x, y = _xy(beta_deg, a2)
        se = structural_error(x, y, DUD[0], *DUD[1], 9)
        if not se.assemblable:
            continue
        a3 = 1 - 2 * x
        assert int(assembly_sign(np.array(x), np.array(y))) == (-1 if a3 > 0 else 1)
        for p, e in zip(np.degrees(se.phi1), se.error, strict=True):
            lb = V.box_lower_bound(k, float(p), (beta_deg, beta_deg), (a2, a2),
                                   DUD[0])
            assert abs(float(lb) - abs(e)) < 1e-12


def test_box_bound_is_below_sampled_errors():
    """A box's lower bound at a witness never exceeds |e| sampled in it."""
    k = V.arb_kernels()
    bb, aa = (-30.0, -26.0), (0.35, 0.45)
    for w in (-40.0, -12.3, 20.0, 31.1918):
        lb = float(V.box_lower_bound(k, w, bb, aa, DUD[0]))
        B, A = np.meshgrid(np.linspace(*bb, 15), np.linspace(*aa, 15))
        for b, a in zip(B.ravel(), A.ravel(), strict=True):
            x, y = _xy(b, a)
            s = structural_error(x, y, DUD[0], w, w, 1)
            assert lb <= abs(float(s.error[0])) + 1e-15


def test_arb_kernels_equal_the_derivation_at_a_point():
    """Every ball kernel against the derivation's expression evaluated by
    sympy (45 digits) at one point: a printed quotient must keep its
    parentheses (a / x**2 is not a / (x)*(x))."""
    import sympy as sp
    from flint import arb

    from kinsym.symbols import a2, beta, phi1, phi2, rho

    d = minimax_derivation()
    k = V.arb_kernels()
    at = {phi1: sp.Rational(3, 10), phi2: sp.Rational(1, 4),
          beta: sp.Rational(-2, 5), a2: sp.Rational(3, 10), rho: sp.Rational(23, 50)}

    def ball(s_):
        q = at[s_]
        return arb(q.p) / q.q

    cases = [(k.pqr, (phi1, beta, a2), (d.P, d.Q, d.R)),
             (k.pqr_n, (phi1, beta, a2), (d.Pn, d.Qn, d.Rn)),
             (k.steer, (phi1, rho), (d.u, d.v, d.ideal_1, d.ideal_2)),
             (k.phi, (phi1, phi2, beta, a2), (d.f_phi1, d.f_phi2, d.f_11,
                                               d.f_12, d.f_22)),
             (k.cos_mu, (phi1, beta, a2), (d.cos_mu,))]
    for fn, args, exprs in cases:
        got = fn(*(ball(a) for a in args))
        got = got if isinstance(got, list) else [got]
        for g, ex in zip(got, exprs, strict=True):
            want = float(sp.N(ex.xreplace(at), 45))
            assert abs(float(g.mid()) - want) <= 1e-12 * max(1.0, abs(want))


def test_combined_bound_is_below_the_sampled_maximum():
    """The combined bound of a box, with any weights, never exceeds the
    largest |e| over its witness angles at designs sampled in the box."""
    k = V.arb_kernels()
    bb, aa = (-30.0, -28.0), (0.48, 0.5)
    ws = [31.1918, 21.6, -24.5, -40.0]
    rng = np.random.default_rng(4)
    B, A = np.meshgrid(np.linspace(*bb, 9), np.linspace(*aa, 9))
    samples = []
    for b, a in zip(B.ravel(), A.ravel(), strict=True):
        x, y = _xy(b, a)
        samples.append(max(abs(float(structural_error(x, y, DUD[0], w, w, 1)
                                     .error[0])) for w in ws))
    for weights in ([0.26, -0.74, 0.0, 0.0], *rng.normal(size=(4, 4)).tolist()):
        lb = V.combined_lower_bound(k, ws, weights, bb, aa, DUD[0])
        assert lb is not None
        assert float(lb) <= min(samples) + 1e-15


def test_combined_bound_closes_a_box_about_the_optimum(dud_2d):
    """About the two-parameter optimum the combined bound is within the
    tolerance of U on a box where no single angle bounds it."""
    k = V.arb_kernels()
    b0, a0 = dud_2d.beta_deg, dud_2d.a2
    bb, aa = (b0 - 0.005, b0 + 0.005), (a0 - 1e-4, a0)
    from kinsym.minimax.certify import _combined

    got = _combined(k, [31.1918, 21.6, -24.5, -40.0], bb, aa, b0, a0 - 5e-5, DUD[0])
    assert got is not None and got[0] >= dud_2d.upper_deg - 2 * dud_2d.tol_deg
    single = max(float(V.box_lower_bound(k, w, bb, aa, DUD[0]))
                 for w in (31.1918, 21.6))
    assert math.degrees(single) < got[0]


# ------------------------------------------------------------- the upper bound

def test_range_bound_encloses_the_dense_maximum():
    rb = range_bound(-24.5, 0.3, *DUD)
    assert rb.proven
    m = true_max(*DUD, -24.5, 0.3)
    assert rb.lower_deg <= m + 1e-9 and m <= rb.upper_deg
    assert rb.upper_deg - m < 1e-6


def test_range_bound_refuses_a_design_that_does_not_assemble():
    rb = range_bound(75.0, 0.07, *FH)
    assert not rb.proven and rb.upper_deg is None


# ------------------------------------------------------------- the certificate

@pytest.mark.parametrize("name", ["dud_1d", "dud_2d", "fh_1d"])
def test_certificate_closes_and_its_log_reproves(name, request):
    c = request.getfixturevalue(name)
    assert c.closed and 0 <= c.lower_deg <= c.upper_deg
    v = verify_log(c.log())
    assert (v.lower_deg, v.upper_deg) == (c.lower_deg, c.upper_deg)
    assert c.box["beta_deg"][0] <= c.beta_deg <= c.box["beta_deg"][1]
    assert c.box["a2"][0] <= c.a2 <= c.box["a2"][1]


@pytest.mark.parametrize("name", ["dud_1d", "dud_2d", "fh_1d"])
def test_design_resimulated_maximum_equals_upper(name, request):
    c = request.getfixturevalue(name)
    m = true_max(c.rho, c.phi1_deg, c.beta_deg, c.a2)
    assert m <= c.upper_deg
    assert c.upper_deg - m <= 1e-6


@pytest.mark.parametrize("name", ["dud_1d", "dud_2d", "fh_1d"])
def test_dense_grid_and_local_search_do_not_beat_lower(name, request):
    """A dense grid of the box, then Nelder-Mead on the dense-grid maximum
    from its best points (kinsym's structural error throughout): no design
    found has a maximum below L."""
    c = request.getfixturevalue(name)
    rho, rng = c.rho, c.phi1_deg
    bb, aa = c.box["beta_deg"], c.box["a2"]

    def F(v, n=2001):
        b = min(max(v[0], bb[0]), bb[1])
        a = min(max(v[-1], aa[0]), aa[1]) if aa[0] < aa[1] else aa[0]
        se = structural_error(*_xy(b, a), rho, rng[0], rng[1], n)
        return se.max_deg if se.assemblable else 1e3

    nb, na = (401, 1) if aa[0] == aa[1] else (81, 41)
    pts = [(b, a) for b in np.linspace(*bb, nb) for a in np.linspace(*aa, na)]
    vals = np.array([F(p, 401) for p in pts])
    found = []
    for i in np.argsort(vals)[:3]:
        x0 = pts[i] if aa[0] < aa[1] else pts[i][:1]
        r = minimize(F, x0, method="Nelder-Mead",
                     options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 400})
        found.append(r.x)
    for v in found:
        b = min(max(v[0], bb[0]), bb[1])
        a = min(max(v[-1], aa[0]), aa[1]) if aa[0] < aa[1] else aa[0]
        assert true_max(rho, rng, b, a) >= c.lower_deg - 1e-9


def test_two_free_parameters_find_the_arm_length_bound(dud_2d, dud_1d):
    """With a2 free the optimum sits on its bound and beats the a2 = 0.3 one."""
    assert dud_2d.a2 >= dud_2d.box["a2"][1] - 1e-9
    assert dud_2d.upper_deg < dud_1d.lower_deg


def test_transmission_bound_is_a_constraint(dud_1d):
    """mu_min above the free optimum's own transmission angle: the certified
    design keeps it (dense check), and the optimum cannot improve."""
    c = certify_minimax(*DUD, **BOX_1D, mu_min_deg=35.0)
    assert c.closed and verify_log(c.log()).upper_deg == c.upper_deg
    phi = np.radians(np.linspace(*DUD[1], 20001))
    cm = np.asarray(float_kernels().cos_mu(phi, math.radians(c.beta_deg), c.a2))
    assert np.max(np.abs(cm)) <= math.cos(math.radians(35.0))
    assert c.upper_deg >= dud_1d.lower_deg
    free = np.asarray(float_kernels().cos_mu(phi, math.radians(dud_1d.beta_deg),
                                             dud_1d.a2))
    assert np.max(np.abs(free)) > math.cos(math.radians(35.0))  # it was active


def test_certificate_block_has_the_stated_fields(dud_1d):
    d = dud_1d.to_dict(proof_log="run/proof.json")
    assert set(d) >= {"lower_deg", "upper_deg", "box", "design", "proof_log"}
    assert d["box"] == {"beta_deg": [-60.0, -5.0], "a2": [0.3, 0.3]}
    assert set(d["design"]) == {"beta_deg", "a2"}
    assert d["proof_log"] == "run/proof.json"
    assert dud_1d.to_dict()["proof_log"]["format"] == V.FORMAT


# ------------------------------------------------------------- bad input

@pytest.mark.parametrize("kw, name", [
    ({"beta_deg": (-5.0, -60.0)}, "beta_deg"),
    ({"beta_deg": (-95.0, 0.0)}, "beta_deg[0]"),
    ({"a2": (0.0, 0.5)}, "a2[0]"),
    ({"a2": (float("nan"), 0.5)}, "a2[0]"),
    ({"mu_min_deg": 95.0}, "mu_min_deg"),
    ({"tol_deg": -1.0}, "tol_deg"),
    ({"tol_deg": 1e-12}, "tol_deg"),
    ({"max_boxes": 0}, "max_boxes"),
])
def test_bad_input_names_the_parameter(kw, name):
    with pytest.raises(InputError, match=name.replace("[", r"\[").replace("]", r"\]")):
        certify_minimax(*DUD, **{**BOX_1D, **kw})


def test_a_box_without_an_assembling_design_is_refused():
    with pytest.raises(NumericalError, match="could be certified"):
        certify_minimax(*FH, beta_deg=(60.0, 89.0), a2=(0.05, 0.1))


def test_low_ambient_precision_is_refused(monkeypatch):
    class Ctx:
        prec = 30

    class Flint:
        ctx = Ctx()

    from kinsym.minimax import balls

    monkeypatch.setattr(balls, "flint", Flint)  # the module's view only
    with pytest.raises(NumericalError, match="flint.ctx.prec is 30 bits"):
        V.check_precision()
    with pytest.raises(NumericalError, match="flint.ctx.prec is 30 bits"):
        certify_minimax(*DUD, **BOX_1D)


# ------------------------------------------------------------- the checker

def test_checker_imports_nothing_of_the_solver():
    """The checker's modules (four-bar and rack-and-pinion) import the
    derivations and each other, never a search."""
    from kinsym.minimax import balls, rack_bounds, verify_rack

    allowed = {"kinsym.derived", "kinsym.errors", "kinsym.minimax.derive",
               "kinsym.symbols", "kinsym.minimax.balls", "kinsym.minimax.verify",
               "kinsym.minimax.verify_rack", "kinsym.minimax.rack_bounds",
               "kinsym.rack.derivation", "kinsym.rack.derive"}
    for mod in (V, balls, rack_bounds, verify_rack):
        src = Path(mod.__file__).read_text(encoding="utf-8")
        mods = {m for m, _ in _walk.statements(src, "kinsym.minimax")}
        kin = {m for m in mods if m and m.startswith("kinsym")}
        assert kin <= allowed, (mod.__name__, kin - allowed)


def _bounded_index(log):
    return next(i for i, b in enumerate(log["boxes"]) if "lower_deg" in b)


def test_checker_rejects_an_altered_box_bound(dud_1d):
    log = dud_1d.log()
    i = _bounded_index(log)
    log["boxes"][i]["lower_deg"] = log["boxes"][i]["lower_deg"] + 1.0
    with pytest.raises(ProofFailure, match=f"box {i} does not re-prove"):
        verify_log(log)


def test_checker_rejects_a_removed_box(dud_2d):
    for i in (0, len(dud_2d.boxes) // 2, len(dud_2d.boxes) - 1):
        log = dud_2d.log()
        del log["boxes"][i]
        with pytest.raises(ProofFailure, match="do not cover"):
            verify_log(log)


def test_checker_rejects_altered_claims_and_design(dud_1d):
    bad = []
    log = dud_1d.log()
    log["claim"]["upper_deg"] = dud_1d.lower_deg
    bad.append(log)
    log = dud_1d.log()
    log["claim"]["lower_deg"] = dud_1d.upper_deg
    bad.append(log)
    log = dud_1d.log()
    log["design"]["beta_deg"] = 10.0
    bad.append(log)
    log = dud_1d.log()
    del log["design"]["cells_phi1_deg"][3]
    log["design"]["cells_phi1_deg"][0] += 1e-6
    bad.append(log)
    log = dud_1d.log()
    log["problem"]["rho"] = 0.47
    bad.append(log)
    for doc in bad:
        with pytest.raises(ProofFailure):
            verify_log(doc)


@pytest.mark.parametrize("mutate", [
    lambda d: d.pop("boxes"),
    lambda d: d.update(format="something else"),
    lambda d: d.update(version=3),
    lambda d: d["boxes"][0].update(weights=["x"]),
    lambda d: d["boxes"][0].update(weights=[1.0] * 70),
    lambda d: d["problem"].update(rho="0.46"),
    lambda d: d["problem"].update(phi1_deg=[10.0, -10.0]),
    lambda d: d["boxes"][0].update(beta_deg=[1.0]),
    lambda d: d["boxes"][0].update(witness_phi1_deg=[500.0]),
    lambda d: d["boxes"][0].update(excluded="magic"),
    lambda d: d["claim"].update(lower_deg=True),
    lambda d: d.update(boxes={"not": "a list"}),
    lambda d: d["boxes"][0].update(lower_deg=10**400),
    lambda d: d["boxes"].__setitem__(0, "box"),
    lambda d: d["design"].update(cells_phi1_deg=[]),
])
def test_checker_names_a_malformed_log(dud_1d, mutate):
    doc = copy.deepcopy(dud_1d.log())
    mutate(doc)
    with pytest.raises(ProofLogError, match="proof log"):
        verify_log(doc)


def test_checker_refuses_damaged_and_hostile_files(tmp_path, dud_1d):
    import json

    good = json.dumps(dud_1d.log())
    cases = {"truncated.json": good[: len(good) // 2],
             "nan.json": good.replace('"upper_deg": ', '"upper_deg": NaN, "x": ', 1),
             "deep.json": "[" * 100_000 + "]" * 100_000,
             "binary.json": None, "list.json": "[1, 2, 3]"}
    for name, text in cases.items():
        p = tmp_path / name
        if text is None:
            p.write_bytes(b"\xff\xfe\x00garbage")
        else:
            p.write_text(text)
        with pytest.raises(ProofLogError):
            V.verify_file(p)
    with pytest.raises(ProofLogError, match="cannot read"):
        V.verify_file(tmp_path / "missing.json")


def test_a_search_stopped_early_still_proves_what_it_claims():
    c = certify_minimax(*DUD, **BOX_1D, max_boxes=3)
    assert not c.closed and c.lower_deg <= c.upper_deg
    v = verify_log(c.log())
    assert (v.lower_deg, v.upper_deg) == (c.lower_deg, c.upper_deg)


def test_fourbar_minimax_text_reports_both_optima(cli):
    code, out, err = cli(["fourbar", "--rho", "0.46", "--digits", "none",
                          "--minimax", "--minimax-beta", "-60", "-5",
                          "--minimax-a2", "0.3", "0.3"])
    assert code == 0, err
    assert "max error in [" in out and "least-squares optimum" in out
