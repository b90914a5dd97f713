"""The compiled float64 engine stages (kinsym.fourbar._cengine, C generated
from the derivation by scripts/gen_ckernels.py) against the numpy reference
stages, the 50-digit route and damaged inputs. The full-size check (2,000
problems, every one also at digits=50) is scripts/check_compiled_engine.py."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

from kinsym.fourbar import engine
from kinsym.fourbar import structural as S
from kinsym.fourbar.engine.data import float_data
from kinsym.fourbar.engine.moments import float_moments
from kinsym.fourbar.engine.octic import float_octic

REPO = Path(__file__).resolve().parents[1]
C_FILE = REPO / "kinsym" / "fourbar" / "_cengine.c"


def _script(name: str):
    spec = importlib.util.spec_from_file_location(name, REPO / "scripts" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


CHECK = _script("check_compiled_engine")


@pytest.fixture(scope="module")
def mod():
    m = S.compiled("_cengine")
    assert m is not None, "build it: python scripts/build_inplace.py"
    return m


def _front(mod, rho, lo, hi, n):
    c = rho.size
    out = {k: np.empty((c, 10)) for k in ("M", "Mlo", "sigma", "box")}
    out |= {k: np.empty((c, 9)) for k in ("r", "err", "shift")}
    out["W"] = np.empty((c, 4, n))
    out |= {"y": np.empty((c, 8)), "radius": np.empty((c, 8)),
            "count": np.empty((c, 3))}
    mod.front(c, n, rho, lo, hi, *out.values())
    return out


def _rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return np.max(np.abs(a - b) / np.maximum(np.maximum(np.abs(a), np.abs(b)),
                                             1e-300))


def test_the_extension_is_built_from_the_committed_file(mod):
    (key,) = re.findall(r'#define KEY "([0-9a-f]+)"', C_FILE.read_text())
    assert mod.KEY == key, "stale build: python scripts/build_inplace.py"


@pytest.mark.parametrize("n", [3, 40, 301, 2100])  # 2100: two blocks of points
def test_front_is_the_numpy_stages(mod, n):
    """Data, moments, the octic and every bound: the same arithmetic in the
    same order (equal but for libm's last bits, which may differ from
    numpy's own sin and cos)."""
    groups = CHECK.problems(40, seed=n)
    rho, lo, hi, _ = groups[0]
    got = _front(mod, rho, lo, hi, n)
    d = float_data(rho, lo, hi, n)
    m = float_moments(d)
    o = float_octic(m, d)
    assert _rel(got["W"], d.W.transpose(1, 0, 2)) < 1e-13
    for k, ref in (("M", m.M), ("r", o.r)):
        assert _rel(got[k], ref.T) < 1e-12, k
    for k, ref in (("sigma", m.sigma), ("box", m.box), ("err", o.err),
                   ("shift", o.shift)):  # bounds: close, and never below
        assert _rel(got[k], ref.T) < 1e-9, k
    assert np.all(got["err"] >= got["shift"]) and np.all(got["shift"] > 0)


def test_compiled_and_numpy_paths_agree_on_2000_random_problems():
    groups = CHECK.problems(2000)
    assert sum(g[0].size for g in groups) == 2000
    bad, esc, cases, pts = [], 0, 0, 0
    for rho, lo, hi, n in groups:
        a = engine.solve(rho, lo, hi, n, structural="optimum")
        with CHECK.numpy_engine():
            b = engine.solve(rho, lo, hi, n, structural="optimum")
        bad += CHECK.compare(a, b)
        esc += int(np.count_nonzero(a.escalated))
        cases += rho.size
        pts += a.points.x.size
    assert not bad, bad[:10]
    assert cases == 2000 and pts > 4000
    assert 0 < esc < 0.1 * cases  # the escalation decisions were exercised


def test_compiled_path_agrees_with_50_digits_on_a_seeded_subset():
    bad = []
    for rho, lo, hi, n in CHECK.problems(75, seed=7):
        a = engine.solve(rho, lo, hi, n)
        h = engine.solve(rho, lo, hi, n, digits=50)
        bad += CHECK.compare(a, h, escalation=False)
    assert not bad, bad[:10]


def test_the_numpy_path_is_what_kinsym_no_compiled_selects(monkeypatch):
    monkeypatch.setenv("KINSYM_NO_COMPILED", "1")
    assert S.compiled("_cengine") is None
    a = engine.solve([0.46], [-40.0], [31.1918], 40)
    monkeypatch.delenv("KINSYM_NO_COMPILED")
    b = engine.solve([0.46], [-40.0], [31.1918], 40)
    assert not CHECK.compare(a, b)


def test_damaged_buffers_are_refused(mod):
    one = np.ones(1)
    good = _front(mod, 0.46 * one, -40.0 * one, 31.1918 * one, 40)
    args = list(good.values())
    with pytest.raises(ValueError, match="W"):
        mod.front(1, 40, 0.46 * one, -40.0 * one, 31.1918 * one,
                  *args[:7], np.empty((1, 4, 39)), *args[8:])
    with pytest.raises(ValueError, match="rho"):
        mod.front(1, 40, np.ones(1, dtype=np.float32), -40.0 * one,
                  31.1918 * one, *args)
    with pytest.raises(ValueError, match="n must be"):
        mod.front(1, 2, 0.46 * one, -40.0 * one, 31.1918 * one, *args)
    with pytest.raises(ValueError, match="points"):
        mod.back(1, 40, 1e-8, 1e-10, good["M"], good["box"], good["y"], one, one,
                 good["W"], np.empty(9), np.empty((1, 2)))


def test_non_finite_data_prove_nothing_and_write_no_points(mod):
    """A NaN or infinite input (never past the API's validation) gives no
    proof and no point: the caller's tiers decide, nothing is invented."""
    v = np.array([np.nan, 0.46, 0.46])
    got = _front(mod, v, np.array([-40.0, -np.inf, -40.0]),
                 np.array([31.0, 31.0, np.nan]), 40)
    assert np.all(got["count"][:, 2] == 0)
    pts = np.empty((3 * 24, 9))
    per = np.empty((3, 2))
    k = mod.back(3, 40, 1e-8, 1e-10, got["M"], got["box"], got["y"],
                 got["count"][:, 0].copy(),
                 got["count"][:, 2].copy(), got["W"], pts, per)
    assert k == 0 and np.all(per[:, 0] == 0)


def test_threads_give_the_serial_answer(mod):
    """The loops run with the GIL released: concurrent calls on separate
    buffers give each the answer it gets alone."""
    from concurrent.futures import ThreadPoolExecutor

    groups = CHECK.problems(100, seed=3)
    serial = [_front(mod, r, lo, hi, 60) for r, lo, hi, _ in groups]
    with ThreadPoolExecutor(4) as ex:
        para = list(ex.map(lambda g: _front(mod, g[0], g[1], g[2], 60), groups * 2))
    for s, p in zip(serial * 2, para, strict=True):
        for k in s:
            assert np.array_equal(s[k], p[k], equal_nan=True), k


_BLOCKED = """
import sys, warnings
sys.modules["kinsym.fourbar._cengine"] = None  # as if never built
warnings.simplefilter("always")
with warnings.catch_warnings(record=True) as seen:
    from kinsym.fourbar import synthesize
    a = synthesize(0.46, digits=None)
    b = synthesize(0.5, digits=None)
names = [str(w.message) for w in seen if issubclass(w.category, RuntimeWarning)]
print(sum("engine kernel" in m for m in names), a.global_minimum.x)
"""


def test_without_the_extension_the_numpy_stages_run_and_say_so_once(kinsym_proc):
    from kinsym.fourbar import synthesize

    res = kinsym_proc(["-c", _BLOCKED])
    assert res.returncode == 0, res.stderr
    count, x = res.stdout.split()
    assert count == "1"
    want = synthesize(0.46, digits=None).global_minimum.x
    assert float(x) == pytest.approx(want, rel=1e-9)
