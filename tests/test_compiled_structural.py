"""The compiled structural error (kinsym.fourbar._cstructural) against the
numpy reference: the C file is the fresh generation from the derivation, the
built extension is that file, the literal C loop is the numpy loop, and the
fast path (about 100 evaluations instead of 1001) gives the literal grid's
answer: assemblability identical, rms and max within 1e-9 relative."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
import threading

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinsym.fourbar import engine
from kinsym.fourbar import structural as S
from tests.conftest import REPO

C_FILE = REPO / "kinsym" / "fourbar" / "_cstructural.c"
GEN = REPO / "scripts" / "gen_ckernels.py"


def _generator():
    spec = importlib.util.spec_from_file_location("gen_ckernels", GEN)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _numpy(*a, n_eval=S.N_EVAL):
    return S.structural_many(*a, n_eval=n_eval, method="numpy")


def _rel(a, b):
    return np.abs(a - b) / np.maximum(np.abs(b), 1e-300)


# numpy's sin/cos (SIMD on some CPUs) and libm's may differ in the last bit:
# each error value then moves by ~1e-16 rad, which is more than 1e-12 of a
# tiny rms; the literal loops agree to 1e-12 relative above that floor (deg)
ULP_FLOOR_DEG = 2e-14


def _close_literal(a, b):
    return np.all(np.abs(a - b) <= np.maximum(1e-12 * np.abs(b), ULP_FLOOR_DEG))


# --- the generated file and the built extension --------------------------------


def test_the_committed_c_is_the_fresh_generation():
    res = subprocess.run([sys.executable, str(GEN), "--check"], capture_output=True,
                         text=True, cwd=REPO, timeout=300)
    assert res.returncode == 0, res.stderr


def test_the_check_fails_on_a_changed_file(tmp_path, monkeypatch, capsys):
    gen = _generator()
    damaged = tmp_path / "_cstructural.c"
    damaged.write_text(C_FILE.read_text().replace("MARGIN_TOL 1e-12",
                                                  "MARGIN_TOL 1e-11"))
    monkeypatch.setattr(gen, "TARGET", damaged)
    assert gen.main(["--check"]) == 1
    assert "run scripts/gen_ckernels.py" in capsys.readouterr().err
    assert gen.key() in C_FILE.read_text()


def test_the_extension_is_built_from_the_committed_file():
    mod = S.compiled()
    assert mod is not None, "build it: python scripts/build_inplace.py"
    (key,) = re.findall(r'#define KEY "([0-9a-f]+)"', C_FILE.read_text())
    assert mod.KEY == key, "stale build: python scripts/build_inplace.py"


def test_a_stale_build_is_not_used(tmp_path, monkeypatch):
    """A built extension whose key is not the source's beside it (the C file
    was regenerated, the build was not): the numpy path, with a warning."""
    other = tmp_path / "_cstructural.c"
    other.write_text(re.sub(r'#define KEY "[0-9a-f]+"', '#define KEY "0123abcd"',
                            C_FILE.read_text()))
    monkeypatch.setattr(S, "_C_SOURCE", other)
    monkeypatch.setattr(S, "_STATE", {})
    with pytest.warns(S.NoCompiledKernel, match="0123abcd.*rebuild"):
        assert S.compiled() is None
    assert S.compiled() is None  # said once
    ok, rms, _mx = S.structural_many(np.array([0.05]), np.array([0.75]), 0.46,
                                     -40.0, 31.1918)
    assert ok[0] and rms[0] > 0
    monkeypatch.setattr(S, "_C_SOURCE", tmp_path / "absent.c")  # an installed wheel
    monkeypatch.setattr(S, "_STATE", {})
    assert S.compiled() is not None


def test_the_extension_needs_no_sympy(kinsym_proc, golden_float):
    """The extension alone, loaded from its file (the package itself still
    imports its other kernels): it computes without sympy or kinsym."""
    path = S.compiled().__file__
    best = golden_float.global_minimum
    res = kinsym_proc(["-c", "import sys, importlib.util as u, numpy as np\n"
                       f"spec = u.spec_from_file_location('_cstructural', {path!r})\n"
                       "mod = u.module_from_spec(spec); spec.loader.exec_module(mod)\n"
                       "ok, r, m, e = (np.zeros(1, bool), np.zeros(1), np.zeros(1),"
                       " np.zeros(1))\n"
                       "one = np.ones(1)\n"
                       f"mod.structural({best.x!r} * one, {best.y!r} * one,"
                       " 0.46 * one, -40 * one, 31.1918 * one, 1001, 0,"
                       " np.zeros(0), np.zeros(0),"
                       " np.zeros(0), ok, r, m, e, np.zeros(1))\n"
                       "print(ok[0], r[0] > 0, [k for k in sys.modules if "
                       "k.startswith(('sympy', 'kinsym'))])"])
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["True", "True", "[]"]


# --- random syntheses: every critical point ------------------------------------


@pytest.fixture(scope="module")
def linkages():
    """Every critical point of random syntheses: rho 0.05-5 (log-uniform),
    ranges 0.5-85 deg on each side (within acot(rho)), n 3-300."""
    rng = np.random.default_rng(20261217)
    parts = []
    while sum(p[0].size for p in parts) < 2500:
        c, n = 25, int(rng.integers(3, 301))
        rho = np.exp(rng.uniform(np.log(0.05), np.log(5.0), c))
        top = np.minimum(85.0, np.degrees(np.arctan2(1.0, rho)) - 0.01)
        lo = -rng.uniform(0.5, 85.0, c)
        hi = np.maximum(rng.uniform(0.0, 1.0, c) * top, np.minimum(0.5, top / 2))
        p = engine.solve(rho, lo, hi, n).points
        parts.append((p.x, p.y, rho[p.case], lo[p.case], hi[p.case]))
    return tuple(np.concatenate([p[k] for p in parts]) for k in range(5))


def test_literal_c_loop_is_the_numpy_loop(linkages):
    ref = _numpy(*linkages)
    ok, rms, mx, evals, fallbacks = S.structural_compiled(*linkages, fast=False)
    assert np.array_equal(ok, ref[0]) and 0 < ok.sum() < ok.size
    assert _close_literal(rms[ok], ref[1][ok]) and _close_literal(mx[ok], ref[2][ok])
    assert np.sum(ref[1][ok] * 1e-12 > ULP_FLOOR_DEG) > 0.5 * ok.sum()
    assert np.all(rms[~ok] == 0) and np.all(mx[~ok] == 0)
    assert np.all(evals == S.N_EVAL) and fallbacks == 0


def test_fast_path_gives_the_literal_grids_answer(linkages):
    assert linkages[0].size >= 2000
    ref = _numpy(*linkages)
    ok, rms, mx, evals, fallbacks = S.structural_compiled(*linkages)
    assert np.array_equal(ok, ref[0])
    assert np.all(_rel(rms[ok], ref[1][ok]) <= 1e-9)
    assert np.all(_rel(mx[ok], ref[2][ok]) <= 1e-9)
    assert np.all(rms[~ok] == 0) and np.all(mx[~ok] == 0)
    # the point of it: about a tenth of the evaluations
    assert np.median(evals) <= 170 and evals.mean() <= 250
    assert fallbacks <= 0.1 * ok.size


def test_near_exact_linkages_keep_the_literal_grids_rms():
    """Optima over narrow ranges have errors of 1e-9 rad and less, where each
    value's rounding (~1e-16 rad) is no longer 1e-10 of the rms: the grid's
    own sum of that noise is the answer, and the fast path hands those to the
    literal loop."""
    rng = np.random.default_rng(5)
    rho = np.exp(rng.uniform(np.log(0.05), np.log(5.0), 80))
    lo, hi = -rng.uniform(0.5, 12.0, 80), rng.uniform(0.5, 3.0, 80)
    p = engine.solve(rho, lo, hi, 40).points
    args = (p.x, p.y, rho[p.case], lo[p.case], hi[p.case])
    ref = _numpy(*args)
    ok, rms, mx, evals, _fb = S.structural_compiled(*args)
    assert np.array_equal(ok, ref[0])
    tiny = ok & (np.radians(ref[1]) < 1e-6)
    assert tiny.sum() >= 10
    assert np.all(evals[tiny] >= S.N_EVAL)  # decided by the literal loop
    assert np.all(_rel(rms[ok], ref[1][ok]) <= 1e-9)
    assert np.all(_rel(mx[ok], ref[2][ok]) <= 1e-9)


def test_the_engine_uses_it_with_the_same_optimum(monkeypatch):
    rng = np.random.default_rng(3)
    rho = rng.uniform(0.2, 1.5, 60)
    lo, hi = -rng.uniform(20, 60, 60), rng.uniform(10, 35, 60)
    fast = engine.solve(rho, lo, hi, 40, structural="optimum")
    real = S.compiled  # the structural kernel off, the engine's points the same
    monkeypatch.setattr(S, "compiled", lambda name="_cstructural": (
        None if name == "_cstructural" else real(name)))
    assert S.compiled() is None
    ref = engine.solve(rho, lo, hi, 40, structural="optimum")
    assert np.array_equal(fast.points.x, ref.points.x)
    a, b = fast.structural, ref.structural
    assert np.array_equal(a.optimum, b.optimum) and (a.optimum >= 0).sum() > 30
    assert np.array_equal(a.evaluated, b.evaluated)
    assert np.array_equal(a.assemblable, b.assemblable)
    for u, v in ((a.rms_deg, b.rms_deg), (a.max_deg, b.max_deg)):
        assert np.all(_rel(u[a.assemblable], v[a.assemblable]) <= 1e-9)


# --- properties and attacks -----------------------------------------------------


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(x=st.floats(-4, 4), y=st.floats(-4, 4), rho=st.floats(0.05, 5),
       lo=st.floats(-89.9, -1e-3), frac=st.floats(1e-4, 1.0),
       n_eval=st.sampled_from([2, 3, 7, 100, 515, 516, 700, 1001, 2001]))
def test_fast_equals_literal_equals_numpy(x, y, rho, lo, frac, n_eval):
    hi = frac * np.degrees(np.arctan2(1.0, rho))
    args = (np.array([x]), np.array([y]), np.array([rho]), np.array([lo]),
            np.array([hi]))
    ref = _numpy(*args, n_eval=n_eval)
    lit = S.structural_compiled(*args, n_eval=n_eval, fast=False)
    fast = S.structural_compiled(*args, n_eval=n_eval)
    assert lit[0][0] == ref[0][0] == fast[0][0]
    for k in (1, 2):
        assert _close_literal(lit[k], ref[k])
        assert fast[k][0] == pytest.approx(ref[k][0], rel=1e-9, abs=1e-300)


def _min_margin(x, y, rho, lo, hi):
    return S.structural_error(x, y, rho, lo, hi).min_margin


def test_assemblability_at_the_dead_centre_threshold():
    """Linkages whose grid minimum margin sits at the -1e-12 threshold (a
    dead centre touching the range): the fast path's verdict is the literal
    grid's, on both sides of it."""
    rng = np.random.default_rng(8)
    xs, ys, rhos, los, his = [], [], [], [], []
    for _ in range(12):
        x, rho = rng.uniform(-1.5, 0.45), rng.uniform(0.2, 1.2)
        lo, hi = -rng.uniform(20, 70), rng.uniform(10, 40)
        a, b = 1e-3, 6.0  # y: from a linkage that assembles to one that does not
        ma, mb = _min_margin(x, a, rho, lo, hi), _min_margin(x, b, rho, lo, hi)
        if not (np.isfinite(ma) and np.isfinite(mb)) or (ma >= -1e-12) == (
                mb >= -1e-12):
            continue
        for _ in range(80):
            mid = 0.5 * (a + b)
            if (_min_margin(x, mid, rho, lo, hi) >= -1e-12) == (ma >= -1e-12):
                a = mid
            else:
                b = mid
        for yv in np.linspace(a - 1e-12, b + 1e-12, 9):
            xs.append(x), ys.append(yv), rhos.append(rho), los.append(lo)
            his.append(hi)
    args = tuple(np.array(v) for v in (xs, ys, rhos, los, his))
    assert args[0].size >= 40
    ref = _numpy(*args)
    lit = S.structural_compiled(*args, fast=False)
    fast = S.structural_compiled(*args)
    assert 0 < lit[0].sum() < lit[0].size  # both verdicts occur
    # the same arithmetic as the literal C loop: the same verdict, bit for bit
    assert np.array_equal(fast[0], lit[0])
    # numpy's sin/cos may differ from libm's in the last bit: its verdict is
    # the same wherever the margin is not within rounding of the threshold
    margin = np.array([_min_margin(*(a[i] for a in args))
                       for i in range(args[0].size)])
    clear = np.abs(margin + 1e-12) > 1e-14
    assert clear.sum() >= 20
    assert np.array_equal(fast[0][clear], ref[0][clear])
    ok = ref[0] & fast[0]
    assert np.all(_rel(fast[1][ok], ref[1][ok]) <= 1e-9)
    assert np.all(_rel(fast[2][ok], ref[2][ok]) <= 1e-9)


def test_non_finite_and_huge_linkages_are_not_assemblable_as_in_numpy():
    x = np.array([np.nan, np.inf, -np.inf, 1e200, 0.0, 1e-300, 0.3, 0.0])
    y = np.array([0.5, 0.5, 0.5, 1e200, 0.0, 1e-300, np.nan, 1.0])
    one = np.ones(x.size)
    args = (x, y, 0.46 * one, -40 * one, 31.1918 * one)
    ref = _numpy(*args)
    for fast in (False, True):
        ok, rms, mx, _e, _f = S.structural_compiled(*args, fast=fast)
        assert np.array_equal(ok, ref[0])
        assert np.all(np.isfinite(rms)) and np.all(np.isfinite(mx))
        assert np.all(rms[~ok] == 0) and np.all(mx[~ok] == 0)


def test_threads_give_the_serial_answer(linkages):
    args = tuple(v[:600] for v in linkages)
    serial = S.structural_compiled(*args)
    out = [None] * 4

    def run(i):
        out[i] = S.structural_compiled(*args)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for res in out:
        for a, b in zip(res[:4], serial[:4], strict=True):
            assert np.array_equal(a, b)


def test_the_compiled_freudenstein_solution_is_numpys():
    mod = S.compiled()
    phi1 = np.radians(np.linspace(-40, 31.1918, 301))
    for x, y in ((0.2, 0.9), (-0.7, 1.3), (0.05, 0.4)):
        want, _margin, sign = S.output_angle(phi1, x, y)
        got = np.empty_like(phi1)
        mod.output_angle(phi1, x, y, float(sign), got)
        fin = np.isfinite(want)
        assert fin.sum() > 100
        assert np.max(np.abs(got[fin] - want[fin])) <= 1e-12


def test_bad_buffers_are_refused():
    mod = S.compiled()
    one, b = np.ones(3), np.zeros(3, dtype=bool)
    nodes, w, sizes = S.quadrature_rules(S.N_EVAL)
    with pytest.raises(TypeError, match="x"):
        mod.structural(one.astype(np.float32), one, one, -one, one, 1001, 1,
                       nodes, w, sizes, b, one.copy(), one.copy(), one.copy(),
                       np.zeros(1))
    with pytest.raises(ValueError, match="rms has 2 items"):
        mod.structural(one, one, one, -one, one, 1001, 1, nodes, w, sizes, b,
                       np.zeros(2), one.copy(), one.copy(), np.zeros(1))
    with pytest.raises(ValueError, match="increasing grid indices"):
        mod.structural(one, one, one, -one, one, 1001, 1, nodes[::-1].copy(), w,
                       sizes, b, one.copy(), one.copy(), one.copy(), np.zeros(1))
    with pytest.raises(ValueError, match="increasing grid indices"):  # off the grid
        mod.structural(one, one, one, -one, one, 500, 1, nodes, w, sizes, b,
                       one.copy(), one.copy(), one.copy(), np.zeros(1))
    with pytest.raises(ValueError, match="n_eval"):
        mod.structural(one, one, one, -one, one, 0, 0, nodes, w, sizes, b,
                       one.copy(), one.copy(), one.copy(), np.zeros(1))
    with pytest.raises(ValueError, match="method"):
        S.structural_many(one, one, one, -one, one, method="quick")


def test_rules_are_exact_on_the_grid():
    nodes, w, sizes = S.quadrature_rules(S.N_EVAL)
    assert list(sizes) == [d + 1 for d in S.RULE_DEGREES]
    t = np.linspace(-1, 1, S.N_EVAL)
    start = 0
    for deg, m in zip(S.RULE_DEGREES, sizes.astype(int), strict=True):
        idx, wk = nodes[start:start + m].astype(int), w[start:start + m]
        start += m
        assert np.all(np.diff(idx) > 0) and idx[0] == 0 and idx[-1] == S.N_EVAL - 1
        for p in range(deg + 1):  # the discrete mean of t^p, not the integral
            f = np.polynomial.chebyshev.chebval(t, [0] * p + [1])
            assert wk @ f[idx] == pytest.approx(f.mean(), abs=1e-13)
        f = np.polynomial.chebyshev.chebval(t, [0] * (deg + 2) + [1])
        assert abs(wk @ f[idx] - f.mean()) > 1e-6  # and not beyond its degree
    assert S.quadrature_rules(100) is None  # too small a grid: literal only


# --- without the extension --------------------------------------------------------


_BLOCKED = """
import sys, warnings
sys.modules["kinsym.fourbar._cstructural"] = None  # as if never built
warnings.simplefilter("always")
with warnings.catch_warnings(record=True) as seen:
    from kinsym.fourbar import synthesize
    a = synthesize(0.46)
    b = synthesize(0.5)
names = [type(w.message).__name__ for w in seen.__iter__()
         if issubclass(w.category, RuntimeWarning)]
print(names.count("NoCompiledKernel"), a.global_minimum.structural_error_max_deg)
"""


def test_without_the_extension_the_numpy_path_runs_and_says_so_once(kinsym_proc,
                                                                     golden_float):
    res = kinsym_proc(["-c", _BLOCKED])
    assert res.returncode == 0, res.stderr
    count, err_max = res.stdout.split()
    assert count == "1"
    want = golden_float.global_minimum.structural_error_max_deg
    assert float(err_max) == pytest.approx(want, rel=1e-9)
    quiet = kinsym_proc(["-W", "error", "-c", "import sys\n"
                         "sys.modules['kinsym.fourbar._cstructural'] = None\n"
                         "from kinsym.fourbar import synthesize\n"
                         "print(synthesize(0.46).global_minimum.structural_error_max_deg)"],
                        env={"KINSYM_NO_COMPILED": "1"})
    assert quiet.returncode == 0, quiet.stderr
    assert float(quiet.stdout) == pytest.approx(float(err_max), rel=1e-9)


def test_a_failed_compile_leaves_the_install_working(tmp_path):
    """No working C compiler: the extension is optional, so the build says so
    and succeeds without it (the package then runs the numpy path)."""
    src = tmp_path / "src"
    (src / "kinsym" / "fourbar").mkdir(parents=True)
    (src / "scripts").mkdir()
    for rel in ("setup.py", "scripts/build_inplace.py",
                "kinsym/fourbar/_cstructural.c"):
        (src / rel).write_bytes((REPO / rel).read_bytes())
    env = {"PATH": "/usr/bin:/bin", "CC": "false", "LDSHARED": "false"}
    res = subprocess.run([sys.executable, str(src / "scripts" / "build_inplace.py")],
                         capture_output=True, text=True, cwd=src, env=env,
                         timeout=300)
    assert res.returncode == 0, res.stderr
    assert "failed" in (res.stdout + res.stderr).lower()
    assert not list(src.rglob("_cstructural*.so"))
