"""The Sec. 2 engine as stage modules: one entry point, typed stage results,
and a synthesis that enters the engine once and shapes what it returns."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import numpy as np
import pytest

from kinsym.fourbar import engine, synthesize, synthesize_batch
from kinsym.fourbar.engine import (
    data,
    kind,
    links,
    moments,
    octic,
    polish,
    roots,
    xcubic,
)
from kinsym.fourbar.engine import structural as stage_structural
from tests import _imports as _walk

ENGINE = Path(engine.__file__).parent
FOURBAR = ENGINE.parent


def _imports(path: Path) -> set[str]:
    """Every module and ``module.name`` the file imports (the one walker)."""
    out = set()
    for base, names in _walk.statements(path.read_text(), "kinsym.fourbar.engine"):
        out |= {base} | {f"{base}.{n}" for n in names}
    return out


@pytest.mark.parametrize("path", sorted(ENGINE.glob("*.py")), ids=lambda p: p.name)
def test_engine_never_imports_its_callers(path):
    bad = {f"kinsym.fourbar.{m}" for m in ("synthesis", "batch", "cli", "paper")}
    assert not (_imports(path) & bad)


def _engine_calls(fn_names: set[str], module: Path) -> set[str]:
    """engine.<name> called inside the functions fn_names of module."""
    tree = ast.parse(module.read_text())
    out = set()
    for f in tree.body:
        if isinstance(f, ast.FunctionDef) and f.name in fn_names:
            for node in ast.walk(f):
                if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                        and isinstance(node.func.value, ast.Name)
                        and node.func.value.id == "engine"):
                    out.add(node.func.attr)
    return out


def test_callers_use_one_engine_entry_point():
    assert _engine_calls({"synthesize", "_shape"}, FOURBAR / "synthesis.py") \
        == {"solve"}
    assert _engine_calls({"synthesize_batch", "_optimum"}, FOURBAR / "batch.py") \
        == {"solve"}


def _regions(call) -> list[str]:
    """The sequence of regions (caller module or engine) whose Python
    functions run during call(), consecutive repeats collapsed."""
    seq: list[str] = []
    tracked = {str(FOURBAR / "synthesis.py"): "synthesis",
               str(FOURBAR / "batch.py"): "batch"}

    def prof(frame, event, _arg):
        if event != "call":
            return
        f = frame.f_code.co_filename
        r = "engine" if f.startswith(str(ENGINE)) else tracked.get(f)
        if r and (not seq or seq[-1] != r):
            seq.append(r)

    sys.setprofile(prof)
    try:
        call()
    finally:
        sys.setprofile(None)
    return seq


@pytest.mark.parametrize("digits", [None, 20])
def test_synthesize_enters_the_engine_once(digits):
    seq = _regions(lambda: synthesize(0.46, (-40.0, 31.1918), 40, digits=digits))
    assert seq == ["synthesis", "engine", "synthesis"]


def test_batch_enters_the_engine_once_per_chunk():
    seq = _regions(lambda: synthesize_batch([0.46, 0.5], -40.0, 31.1918, 40))
    assert seq == ["batch", "engine", "batch"]


def test_solve_ends_with_links_and_structural_errors():
    sol = engine.solve([0.46, 0.5], [-40.0, -30.0], [31.1918, 25.0], 40)
    p, lk, se = sol.points, sol.links, sol.structural
    assert lk.a3.shape == se.rms_deg.shape == p.x.shape and se.evaluated.all()
    _k2, beta, _a2, a3 = links.links(p.x, p.y)
    assert np.array_equal(lk.beta, beta) and np.array_equal(lk.a3, a3)
    for c in range(2):  # the optimum: the first usable assembling minimum
        rows = np.flatnonzero(p.case == c)
        good = [i for i in rows if p.kind[i] == 0 and lk.shape_ok[i]
                and se.assemblable[i]]
        assert se.optimum[c] == good[0]
    # the batch's shorter search finds the same optimum and errors
    opt = engine.solve([0.46, 0.5], [-40.0, -30.0], [31.1918, 25.0], 40,
                       structural="optimum")
    assert np.array_equal(opt.structural.optimum, se.optimum)
    i = se.optimum
    assert np.array_equal(opt.structural.rms_deg[i], se.rms_deg[i])
    assert not opt.structural.evaluated.all()


def test_stages_return_typed_results():
    rho, lo, hi = np.array([0.46]), np.array([-40.0]), np.array([31.1918])
    d = data.float_data(rho, lo, hi, 40)
    assert isinstance(d, data.Data) and d.W.shape == (4, 1, 40)
    m = moments.float_moments(d)
    o = octic.float_octic(m, d)
    r = roots.float_roots(o, m.M)
    assert isinstance(r, roots.Roots) and r.proven[0] and r.n_real[0] == 4
    case, slot = np.nonzero(np.isfinite(r.y))
    cand = xcubic.x_candidates(case, r.y[case, slot], m.M)
    pol = polish.polish(cand, m.M, r.y)
    assert isinstance(pol, polish.Polished) and pol.x.size == 4
    k = kind.float_kinds(pol.x, pol.y, m.M[:, pol.case])
    assert sorted(kind.KINDS[int(v)] for v in k.kind) == ["minimum"] * 2 + \
        ["saddle"] * 2
    lk = links.point_links(pol.x, pol.y)
    se = stage_structural.structural_all(pol.case, pol.x, pol.y, k.kind,
                                         lk.shape_ok, rho, lo, hi, 1)
    assert se.optimum[0] >= 0 and se.assemblable.sum() == 3


def test_one_x_rule_and_one_merge_rule_for_both_routes():
    import mpmath

    rel = np.array([1e-9, 5e-9, 2e-8, np.nan])
    assert xcubic.x_kept(rel, 1e-9).tolist() == [True, True, False, False]
    assert xcubic.x_kept(mpmath.mpf("2e-8"), mpmath.mpf("1e-9")) is False
    assert polish.same_point(mpmath.mpf(1), 2, mpmath.mpf(1) + 1e-9, 2, 1e-7)
    assert not polish.new_y(mpmath.mpf(1) + 1e-9, 1, 1e-7)
    assert bool(polish.new_y(np.array([2.0]), np.array([1.0]), 1e-7)[0])


def test_words_name_what_proved_and_what_computed():
    from kinsym.fourbar import certify

    hp = synthesize(0.46, (-40.0, 31.1918), 40, digits=20)
    prec = hp.to_dict()["precision"]
    assert prec["arithmetic"] == "Arb" and prec["route"].startswith("Arb")
    assert hp.root_method == certify.BALLS
    assert certify.BALLS.startswith("inclusion discs")
    fast = synthesize(0.46, (-40.0, 31.1918), 40, digits=None)
    assert fast.root_method.startswith("inclusion discs")
    gm = fast.global_minimum
    assert gm.usable and fast.to_dict()["critical_points"][0]["assemblable"]
