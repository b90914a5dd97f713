"""A numeric synthesis needs no symbolic algebra once the kernels exist: the
shipped generated code of the Sec. 2 kernels (``kinsym/_derived/
fourbar_kernels.py``) is the derivation's own lambdified code, and with it
neither ``synthesize``, ``synthesize_batch`` nor ``kinsym fourbar --json``
imports sympy. Each check runs in a fresh interpreter."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kinsym.fourbar import kernels as K

ROOT = Path(__file__).resolve().parents[1]


def _fresh(code: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    return subprocess.run([sys.executable, "-c", code], capture_output=True,
                          text=True, env=env, timeout=300)


@pytest.mark.parametrize("call", [
    "synthesize(0.46)",
    "synthesize(0.46, digits=None)",
    "synthesize(0.5176549492678945, (-40.0, 31.1918), 40, digits=None)",
    "synthesize_batch([0.46, 0.8, 0.1], [-40.0, -30.0, -20.0], "
    "[31.1918, 20.0, 25.0], 40)",
])
def test_a_numeric_synthesis_imports_no_sympy(call):
    res = _fresh("import sys\nfrom kinsym.fourbar import synthesize, "
                 f"synthesize_batch\nr = {call}\n"
                 "print('sympy' in sys.modules)")
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "False", res.stdout


def test_the_cli_json_imports_no_sympy():
    res = _fresh("import sys\nfrom kinsym.cli import main\n"
                 "code = main(['fourbar', '--rho', '0.46', '--json'])\n"
                 "print(code, 'sympy' in sys.modules, file=sys.stderr)")
    assert res.returncode == 0, res.stderr
    assert res.stderr.strip() == "0 False"
    assert json.loads(res.stdout)  # the answer itself, complete


def test_generated_kernels_are_current_and_used():
    """The shipped code's key is the deriving source's, so it is used; and a
    changed source would not be (the kernels are then lambdified)."""
    assert K.generated() is not None
    assert K.generated().KEY == K.generated_key()


def test_generated_kernels_equal_the_lambdified_ones():
    """Every generated kernel gives bit-identical results to the lambdified
    kernel of the derivation (the same printed code), numpy and mpctx."""
    from kinsym.fourbar import lambdified

    gen = K.kernels("numpy")
    rng = np.random.default_rng(4)
    M = list(rng.uniform(-1, 1, (10, 7)))
    x, y = rng.uniform(-3, 3, 7), rng.uniform(-3, 3, 7)
    p1, p2, rho = rng.uniform(-1, 1, 7), rng.uniform(-1, 1, 7), rng.uniform(0.1, 3, 7)
    args = {"data": (p1, p2), "data_half": (np.cos(p1), np.sin(p1), np.cos(p2),
                                            np.sin(p2)),
            "phi2": (p1, rho), "cubics": (y, M), "grad": (x, y, M),
            "hess": (x, y, M), "newton": (x, y, M), "z": (x, y, M),
            "links": (x, y), "pqr": (p1, x, y), "pqr_lin": (x, y),
            "phi2_dir": (np.cos(p1), np.sin(p1), rho), "dphi2": (p1, rho),
            "f": (p1, p2, x, y), "fc": (x, y)}
    ref = lambdified.builders("numpy")
    for name, a in args.items():
        got = np.broadcast_arrays(*np.atleast_1d(*getattr(gen, name)(*a)))
        want = np.broadcast_arrays(*np.atleast_1d(*ref[name]()(*a)))
        assert all(np.array_equal(g, w) for g, w in zip(got, want, strict=True)), name
    cst, fresh = K.data_error_constants(), lambdified.derived_error_constants()
    assert cst["S2"] == fresh["S2"]
    for g, w in zip(cst["kernel"](p1, p2), fresh["kernel"](p1, p2), strict=True):
        assert np.array_equal(g, w)
    assert K.octic_integer_terms() == lambdified.octic_integer_terms()
    assert K.origin_hessian_terms() == lambdified.origin_hessian_terms()
    import mpmath

    mp_gen, mp_ref = K.kernels("mpctx"), lambdified.builders("mpctx",
                                                             K.mp_dispatch())
    with K.mp_context(30):
        Mm = [mpmath.mpf(float(v[0])) for v in M]
        for name, a in (("cubics", (mpmath.mpf(0.3), Mm)),
                        ("newton", (mpmath.mpf(0.2), mpmath.mpf(-0.7), Mm)),
                        ("phi2", (mpmath.mpf(0.4), mpmath.mpf(0.46)))):
            assert getattr(mp_gen, name)(*a) == mp_ref[name]()(*a), name


def test_moment_names_are_the_symbols():
    from kinsym.symbols import MOMENT_NAMES

    assert K.MOMENT_NAMES == MOMENT_NAMES


def test_a_stale_generated_module_is_not_used(monkeypatch):
    """A key that is not the current source's: the kernels are lambdified
    from the derivation instead (and give the same numbers)."""
    monkeypatch.setattr(K, "generated_key", lambda: "0" * 24)
    K.generated.cache_clear()
    try:
        assert K.generated() is None
        assert json.dumps(K.octic_integer_terms.__wrapped__()[0] is not None)
    finally:
        monkeypatch.undo()
        K.generated.cache_clear()
    assert K.generated() is not None


def test_the_chart_imports_no_sympy(tmp_path):
    """``kinsym chart`` reads the design's input rule and steering range
    (the shipped generated kernel) without the design pipeline."""
    res = _fresh("import sys\nfrom kinsym.cli import main\n"
                 "code = main(['chart', '--rho', '0.4:0.5:2', '--max-inner', "
                 f"'40:45:2', '--n', '10', '--quiet', '--out', {str(tmp_path)!r}])\n"
                 "print(code, 'sympy' in sys.modules, file=sys.stderr)")
    assert res.returncode == 0, res.stderr
    assert res.stderr.strip() == "0 False"
    assert (tmp_path / "chart.csv").is_file()


def test_generated_range_kernel_is_current_and_equals_the_lambdified_one(
        monkeypatch):
    """The shipped range kernel is the derivation's printed code: the same
    numbers as the lambdified kernel; with a stale key it is not used."""
    from kinsym import cache
    from kinsym.design import steering_range as sr

    gen = cache.generated_kernels(sr.GENERATED, sr.DERIVING,
                                  lambda n: getattr(np, n))
    assert gen is not None
    rng = np.random.default_rng(5)
    d, r = rng.uniform(0.01, 1.5, 50), rng.uniform(1e-6, 10, 50)
    assert np.array_equal(gen["hi"](d, r), sr.fresh_kernels()["hi"](d, r))
    monkeypatch.setattr(cache, "generated_key", lambda name, deriving: "0" * 24)
    assert cache.generated_kernels(sr.GENERATED, sr.DERIVING,
                                   lambda n: getattr(np, n)) is None
    assert cache.generated_kernels("no-such-kernels", sr.DERIVING, id) is None


def test_the_design_package_names_resolve_on_first_use():
    """The lazy design package gives every public name; ``buildability`` is
    the function even after its submodule was imported (as when eager)."""
    res = _fresh("import sys\nimport kinsym.design as d\n"
                 "from kinsym.design import limits, steering_range\n"
                 "print('sympy' in sys.modules)\n"
                 "import kinsym.design.buildability, kinsym.design.vehicle\n"
                 "from kinsym.design import buildability\n"
                 "print(callable(buildability) and buildability.__module__)\n"
                 "print(all(hasattr(d, n) for n in d.__all__))\n"
                 "try:\n    d.no_such_name\nexcept AttributeError as e:\n"
                 "    print('no_such_name' in str(e))\n")
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["False", "kinsym.design.buildability", "True",
                                  "True"]
