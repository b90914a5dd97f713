"""The derivation data can neither lie nor hang.

* The shipped derivations (``kinsym/_derived``) are the fresh derivation.
* Beside them the user cache is never read; without a matching shipped entry
  (an edited derivation), a file that lies, written with the library's own
  ``dump()`` and its hash recomputed, is refused at load and replaced, with
  one warning, for every section alike.
* A file built to hang the loader is refused quickly (checked in a subprocess
  with a generous timeout, so a regression fails instead of hanging).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
import sympy as sp

from kinsym import _exprdata, cache
from kinsym.design import derive as design
from kinsym.fourbar import derivation, derive_freudenstein, derive_steering
from kinsym.symbols import max_inner as delta
from kinsym.symbols import phi1, phi2, rho
from tests._cache import derive_fourbar


def _derive_range() -> dict:
    return design.derive_range().exprs()


ROOT = Path(__file__).resolve().parents[1]
FOURBAR = ("fourbar", "--rho", "0.46", "--json", "--digits", "none")
DESIGN = ("design", "--wheelbase", "2.6", "--track", "1.2", "--max-inner", "40",
          "--json", "--no-refine")
#: python -c: the CLI with the shipped data at argv[1] (a missing folder: none)
CLI = ("import sys; from pathlib import Path; import kinsym.cache as c; "
       "c.SHIPPED_DIR = Path(sys.argv[1]) if sys.argv[1] else c.SHIPPED_DIR; "
       "from kinsym.cli import main; sys.exit(main(sys.argv[2:]))")


pytestmark = pytest.mark.usefixtures("fresh_warnings")


@pytest.fixture
def user_cache(tmp_path, monkeypatch):
    """No shipped entry matches (as after an edit of a derivation): the user
    cache serves every entry."""
    monkeypatch.setenv("KINSYM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("KINSYM_NO_CACHE", raising=False)
    monkeypatch.setattr(cache, "SHIPPED_DIR", tmp_path / "none")
    return tmp_path / "cache"


def _forge(directory: Path, name: str, modules, exprs: dict) -> Path:
    """A crafted user-cache file as an attacker writes it: the library's own
    dump(), under the current key, with the content hash recomputed."""
    key = cache.cache_key(name, modules)
    payload = _exprdata.dump(exprs)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{name}-{key}.json"
    path.write_text(json.dumps({"format": cache._FORMAT, "name": name, "key": key,
                                "sha256": cache._digest(payload),
                                "payload": payload}))
    return path


@pytest.fixture(scope="module")
def fresh_fourbar():
    return derivation.derive().exprs()


@pytest.fixture(scope="module")
def fresh_range():
    return design.derive_range().exprs()


def _switch(g):
    """pi * sign(g) written with atan2 alone (no Piecewise to spot)."""
    return sp.atan2(g, -1) + sp.atan2(g, 1)


def _lying_fourbar(e: dict, lie: str) -> dict:
    U, V = sp.sin(phi1), sp.cos(phi1) - rho * sp.sin(phi1)
    return {**e, **{
        # the steering condition changed for phi1 < 0 only, three ways
        "phi2 piecewise": {"phi2": sp.Piecewise((e["phi2"], phi1 >= 0),
                                                (e["phi2"] + sp.Rational(1, 50),
                                                 True))},
        "phi2 atan2 switch": {"phi2": e["phi2"] + (sp.pi - _switch(U)) / 100},
        "phi2 other branch": {"phi2": sp.atan2(U * U, V * U)},  # cot still holds
        # a sign flipped in a2 (alone, and with a4 so that a2 = a4 still holds)
        "a2 sign": {"a2": -e["a2"]},
        "a2 and a4 sign": {"a2": -e["a2"], "a4": -e["a4"]},
    }[lie]}


def _lying_range(e: dict, lie: str) -> dict:
    U, V = sp.sin(phi2), rho * sp.sin(phi2) + sp.cos(phi2)
    return {**e, **{
        "hi": {"hi": sp.atan2(sp.sin(delta), 2 * rho * sp.sin(delta)
                              + sp.cos(delta))},
        "hi piecewise": {"hi": sp.Piecewise((e["hi"], delta < 1),
                                            (e["hi"] + sp.Rational(1, 10), True))},
        "lo": {"lo": -delta * sp.Rational(9, 10)},
        "phi1 other branch": {"phi1_of_phi2": sp.atan2(U * U, V * U)},
    }[lie]}


FOURBAR_LIES = ["phi2 piecewise", "phi2 atan2 switch", "phi2 other branch",
                "a2 sign", "a2 and a4 sign"]
RANGE_LIES = ["hi", "hi piecewise", "lo", "phi1 other branch"]


def test_the_lies_are_real(fresh_fourbar, fresh_range):
    """Each forged file really changes an answer (the steering ones only at
    phi1 < 0), so refusing it is what keeps the answers right."""
    at = {phi1: sp.Rational(-3, 10), rho: sp.Rational(46, 100)}
    pos = {phi1: sp.Rational(3, 10), rho: sp.Rational(46, 100)}
    good = fresh_fourbar["phi2"]
    for lie in FOURBAR_LIES[:3]:
        bad = _lying_fourbar(fresh_fourbar, lie)["phi2"]
        assert abs(sp.N((bad - good).xreplace(at))) > 1e-3, lie
        assert abs(sp.N((bad - good).xreplace(pos))) < 1e-30, lie
    pt = {delta: sp.Rational(13, 10), phi2: sp.Rational(-7, 10), rho: sp.Rational(1, 2)}
    for lie in RANGE_LIES:
        bad = _lying_range(fresh_range, lie)
        assert any(abs(sp.N((bad[k] - fresh_range[k]).xreplace(pt))) > 1e-3
                   for k in bad), lie


def _replaced_once(path, load, fresh):
    """One warning on the forged file, the fresh result, the file replaced:
    the next load is silent and right."""
    with pytest.warns(cache.CacheWarning, match="spot check failed") as rec:
        got = load()
    assert len([w for w in rec if str(path) in str(w.message)]) == 1
    assert set(got) == set(fresh) and all(got[k] == fresh[k] for k in fresh)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = load()
    assert all(again[k] == fresh[k] for k in fresh)


@pytest.mark.parametrize("lie", FOURBAR_LIES)
def test_lying_fourbar_file_is_refused_and_replaced(user_cache, fresh_fourbar, lie):
    path = _forge(user_cache, "fourbar", derivation._MODULES,
                  _lying_fourbar(fresh_fourbar, lie))
    _replaced_once(path, lambda: cache.cached_expressions(
        "fourbar", derive_fourbar, derivation._MODULES,
        validate=derivation.check_equations), fresh_fourbar)


@pytest.mark.parametrize("lie", RANGE_LIES)
def test_lying_range_file_is_refused_and_replaced(user_cache, fresh_range, lie):
    modules = (derivation.symbols, derive_steering, design)
    path = _forge(user_cache, "design-range", modules,
                  _lying_range(fresh_range, lie))
    _replaced_once(path, lambda: cache.cached_expressions(
        "design-range", _derive_range, modules,
        validate=design.check_range), fresh_range)


def test_lying_refine_file_is_refused_and_replaced(user_cache):
    from kinsym.refine import derive as refine

    fresh = refine.derive_sensitivities().exprs()
    modules = (derivation.symbols, derive_freudenstein, refine)
    lie = {**fresh, "dphi2_dx": -fresh["dphi2_dx"]}
    path = _forge(user_cache, "refine-sensitivities", modules, lie)
    _replaced_once(path, lambda: cache.cached_expressions(
        "refine-sensitivities", lambda: refine.derive_sensitivities().exprs(),
        modules,
        validate=refine.check_sensitivities), fresh)


@pytest.mark.parametrize("section", ["focal", "spherical"])
def test_lying_section_file_is_replaced_with_one_warning(user_cache, section):
    """Secs. 3-4 take the same path as Sec. 2: refused, re-derived, replaced
    with one warning, and the next process loads the repaired file."""
    import dataclasses
    import importlib

    mod = importlib.import_module(f"kinsym.{section}.derivation")
    fresh = mod._derive()
    if section == "focal":
        lie = dataclasses.replace(fresh, sin_beta=-fresh.sin_beta)
    else:
        v = fresh.vehicle
        lie = dataclasses.replace(fresh, vehicle=dataclasses.replace(
            v, kappa=v.kappa * sp.Rational(101, 100)))
    mod.derivation.cache_clear()
    modules = _section_modules(mod)
    path = _forge(user_cache, section, modules, lie.exprs())
    try:
        with pytest.warns(cache.CacheWarning, match="spot check failed") as rec:
            got = mod.derivation()
        assert len([w for w in rec if str(path) in str(w.message)]) == 1
        assert got.exprs() == fresh.exprs()
        mod.derivation.cache_clear()
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert mod.derivation().exprs() == fresh.exprs()
    finally:
        mod.derivation.cache_clear()


def _section_modules(mod):
    """The deriving modules a section passes to the cache (recorded by a
    fresh run, so the test forges the very key the section reads)."""
    mod.derivation.cache_clear()
    with cache.recording() as record:
        mod.derivation()
    mod.derivation.cache_clear()
    name = mod.__name__.split(".")[1]
    return record[name][0]


def test_lying_files_are_never_read_beside_the_shipped_data(tmp_path, monkeypatch,
                                                             fresh_fourbar,
                                                             fresh_range):
    monkeypatch.setenv("KINSYM_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("KINSYM_NO_CACHE", raising=False)
    modules = (derivation.symbols, derive_steering, design)
    _forge(tmp_path, "fourbar", derivation._MODULES,
           _lying_fourbar(fresh_fourbar, "a2 sign"))
    _forge(tmp_path, "design-range", modules, _lying_range(fresh_range, "hi"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = cache.cached_expressions("fourbar", derive_fourbar,
                                       derivation._MODULES,
                                       validate=derivation.check_equations)
        rng = cache.cached_expressions("design-range", _derive_range,
                                       modules, validate=design.check_range)
    assert all(got[k] == fresh_fourbar[k] for k in fresh_fourbar)
    assert rng == fresh_range


def _run(argv, env, timeout=300):
    full = {k: v for k, v in os.environ.items() if k != "KINSYM_NO_CACHE"}
    return subprocess.run([sys.executable, *argv], capture_output=True, text=True,
                          env={**full, **env}, cwd=ROOT, timeout=timeout)


@pytest.mark.slow
@pytest.mark.parametrize("command", ["fourbar", "design"])
def test_lying_files_never_change_the_cli(tmp_path, fresh_fourbar, fresh_range,
                                          command):
    """The reported attack end to end: forged fourbar and range files in the
    user cache. Beside the shipped data: never read. Without them: one
    warning line each, and the answer of a run without any cache."""
    argv = {"fourbar": FOURBAR, "design": DESIGN}[command]
    env = {"KINSYM_CACHE_DIR": str(tmp_path)}
    reference = _run(["-c", CLI, "", *argv], {**env, "KINSYM_NO_CACHE": "1"})
    assert reference.returncode == 0, reference.stderr
    modules = (derivation.symbols, derive_steering, design)

    def forge():
        _forge(tmp_path, "fourbar", derivation._MODULES,
               _lying_fourbar(fresh_fourbar, "phi2 other branch"))
        _forge(tmp_path, "design-range", modules,
               _lying_range(fresh_range, "phi1 other branch"))

    forge()
    shipped = _run(["-c", CLI, "", *argv], env)
    assert (shipped.returncode, shipped.stdout, shipped.stderr) == (
        0, reference.stdout, "")
    forge()
    alone = _run(["-c", CLI, str(tmp_path / "none"), *argv], env)
    assert alone.returncode == 0 and alone.stdout == reference.stdout
    lines = [ln for ln in alone.stderr.splitlines() if "spot check failed" in ln]
    assert len(lines) == (2 if command == "design" else 1), alone.stderr


_BATCH = ("import sys, json; from pathlib import Path; import kinsym.cache as c; "
          "c.SHIPPED_DIR = Path(sys.argv[1]); "
          "from kinsym.fourbar import synthesize_batch; "
          "r = synthesize_batch([0.3, 0.46, 0.6], -30.0, 25.0, n=20); "
          "print(json.dumps([repr(v) for v in r.z.tolist()]))")


@pytest.mark.slow
def test_lying_file_never_changes_the_batch(tmp_path, fresh_fourbar):
    env = {"KINSYM_CACHE_DIR": str(tmp_path)}
    none = str(tmp_path / "none")
    reference = _run(["-c", _BATCH, none], {**env, "KINSYM_NO_CACHE": "1"})
    assert reference.returncode == 0, reference.stderr
    _forge(tmp_path, "fourbar", derivation._MODULES,
           _lying_fourbar(fresh_fourbar, "phi2 atan2 switch"))
    res = _run(["-c", _BATCH, none], env)
    assert res.returncode == 0 and res.stdout == reference.stdout
    assert "spot check failed" in res.stderr


# -- files that would hang the loader ---------------------------------------------


def _dag(depth: int = 60) -> list:
    """Each node takes the one before twice: 2**depth nodes as a tree."""
    nodes = [["Symbol", "phi1", {"real": True}]]
    for i in range(depth):
        nodes.append([("atan2", "Max", "Min")[i % 3], len(nodes) - 1,
                      len(nodes) - 1])
    return nodes


def _digit_growth(depth: int = 60) -> list:
    """Arithmetic between nodes: a 3999-digit factor distributed again and
    again over a sum (each literal within the bound)."""
    nodes = [["Integer", "9" * 3999], ["Symbol", "x", {}], ["Integer", "1"],
             ["Add", 1, 2]]
    for _ in range(depth):
        nodes.append(["Mul", 0, len(nodes) - 1])
    return nodes


_HOSTILE = {
    "dag": _dag(),
    "digits": _digit_growth(),
    # a nested power: small on disk, 2**(10**6) once x is given a value
    "degree": [["Symbol", "x", {}], ["Integer", "100"], ["Pow", 0, 1],
               ["Pow", 2, 1], ["Pow", 3, 1]],
    # exp(n log x) would evaluate to x**n
    "exp_log": [["Symbol", "x", {}], ["log", 0]],
    "symbolic_exponent": [["Symbol", "x", {}], ["Symbol", "n", {}], ["Pow", 0, 1]],
}


def test_hostile_tables_are_refused_quickly():
    code = ("import json, sys; from kinsym import _exprdata\n"
            "for name, nodes in json.loads(sys.argv[1]).items():\n"
            "    try:\n"
            "        _exprdata.load({'nodes': nodes, 'exprs': {'e': len(nodes) - 1}})\n"
            "        print(name, 'LOADED')\n"
            "    except _exprdata.FormatError as exc:\n"
            "        print(name, 'refused:', exc)\n")
    res = _run(["-c", code, json.dumps(_HOSTILE)], {}, timeout=60)
    assert res.returncode == 0, res.stderr
    out = dict(line.split(" ", 1) for line in res.stdout.splitlines())
    assert set(out) == set(_HOSTILE)
    assert all(v.startswith("refused:") for v in out.values()), out
    assert "as a tree" in out["dag"] and "digits" in out["digits"]
    assert "degree" in out["degree"]


def test_hanging_fourbar_file_is_replaced_with_one_warning(tmp_path):
    """The reported file: the four-bar entry with a depth-60 shared DAG as
    phi2, hash recomputed. The run re-derives, warns once, and the next run
    loads the repaired file silently (a hang fails at the timeout)."""
    shipped = json.loads((cache.SHIPPED_DIR / "fourbar.json").read_text())
    payload = shipped["payload"]
    base = len(payload["nodes"])
    nodes = [*payload["nodes"], *([k, *(a + base for a in args)] if k != "Symbol"
                                  else [k, *args] for k, *args in _dag())]
    exprs = {**payload["exprs"], "phi2": len(nodes) - 1}
    hostile = {"nodes": nodes, "exprs": exprs}
    key = cache.cache_key("fourbar", derivation._MODULES)
    path = tmp_path / f"fourbar-{key}.json"
    path.write_text(json.dumps({"format": cache._FORMAT, "name": "fourbar",
                                "key": key, "sha256": cache._digest(hostile),
                                "payload": hostile}))
    assert path.stat().st_size < 64_000
    code = ("import sys; from pathlib import Path; import kinsym.cache as c; "
            "c.SHIPPED_DIR = Path(sys.argv[1]); "
            "from kinsym.fourbar import derivation; "
            "print(len(derivation.fourbar_derivation().exprs()))")
    env = {"KINSYM_CACHE_DIR": str(tmp_path)}
    first = _run(["-c", code, str(tmp_path / "none")], env, timeout=120)
    assert first.returncode == 0, first.stderr
    (line,) = [ln for ln in first.stderr.splitlines() if "CacheWarning" in ln]
    assert str(path) in line and "as a tree" in line
    again = _run(["-c", code, str(tmp_path / "none")], env, timeout=120)
    assert again.returncode == 0 and again.stderr == ""


# -- the shipped data ---------------------------------------------------------------


@pytest.mark.slow
def test_shipped_derivations_are_the_fresh_derivation():
    """Every shipped file is the fresh, proven derivation of the current
    source (``scripts/derive_shipped.py --check``)."""
    res = _run([str(ROOT / "scripts" / "derive_shipped.py"), "--check"],
               {"PYTHONPATH": str(ROOT)}, timeout=900)
    assert res.returncode == 0, res.stderr


def test_shipped_files_are_declared_package_data():
    import tomllib

    conf = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "_derived/*.json" in conf["tool"]["setuptools"]["package-data"]["kinsym"]
    names = {p.stem for p in cache.SHIPPED_DIR.glob("*.json")}
    assert names == {"fourbar", "octic-cse", "focal", "spherical", "design-range",
                     "refine-sensitivities", "data-bound", "design-metrics",
                     "rack", "minimax", "tolerance-trapezoid", "tolerance-sixbar",
                     "tolerance-rack"}


def _copy_shipped(tmp_path, monkeypatch, edit) -> Path:
    shipped = tmp_path / "shipped"
    shipped.mkdir()
    doc = json.loads((cache.SHIPPED_DIR / "design-range.json").read_text())
    (shipped / "design-range.json").write_text(json.dumps(edit(doc)))
    monkeypatch.setattr(cache, "SHIPPED_DIR", shipped)
    monkeypatch.setenv("KINSYM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("KINSYM_NO_CACHE", raising=False)
    return shipped / "design-range.json"


def _range():
    modules = (derivation.symbols, derive_steering, design)
    return cache.cached_expressions("design-range", _derive_range, modules,
                                    validate=design.check_range)


def test_stale_shipped_entry_hands_over_to_the_user_cache(tmp_path, monkeypatch,
                                                          fresh_range):
    """After an edit of the deriving source the shipped key no longer matches:
    silently derived and kept in the user cache."""
    _copy_shipped(tmp_path, monkeypatch, lambda d: {**d, "key": "0" * 24})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert _range() == fresh_range
    assert len(list((tmp_path / "cache").glob("design-range-*.json"))) == 1


def test_damaged_shipped_entry_is_not_used(tmp_path, monkeypatch, fresh_range):
    payload = _exprdata.dump(_lying_range(fresh_range, "lo"))
    path = _copy_shipped(tmp_path, monkeypatch, lambda d: {
        **d, "payload": payload, "sha256": cache._digest(payload)})
    with pytest.warns(cache.CacheWarning, match=f"shipped.*{path.name}.*spot check"):
        assert _range() == fresh_range


# -- one cache path, and what a warm load costs ------------------------------------

_CPU = ("import importlib, sys, time\n"
        "mod = importlib.import_module(sys.argv[1])\n"
        "t = time.process_time()\n"
        "getattr(mod, sys.argv[2])()\n"
        "print(time.process_time() - t)\n")
SECTIONS = {"fourbar": ("kinsym.fourbar.derivation", "fourbar_derivation"),
            "focal": ("kinsym.focal.derivation", "derivation"),
            "spherical": ("kinsym.spherical.derivation", "derivation"),
            "design": ("kinsym.design.derive", "range_expressions"),
            "refine": ("kinsym.refine.derive", "sensitivities")}


@pytest.mark.slow
def test_warm_loads_cost_no_more_than_one_and_a_half_times_sec2s(tmp_path):
    """Process CPU time of each section's warm load (its own process, modules
    imported first), against Sec. 2's: a spot check at random rational points
    that states each identity without re-deriving (no solve, no coefficient
    extraction), never a symbolic proof. The best of two runs, so one
    scheduling hiccup cannot decide."""
    env = {"KINSYM_CACHE_DIR": str(tmp_path)}

    def cpu(name):
        runs = [_run(["-c", _CPU, *SECTIONS[name]], env, timeout=300)
                for _ in range(2)]
        assert all(r.returncode == 0 for r in runs), runs[0].stderr
        return min(float(r.stdout) for r in runs)

    sec2 = cpu("fourbar")
    for name in ("focal", "spherical", "design", "refine"):
        assert cpu(name) <= 1.5 * sec2, name


def test_derived_load_replaces_a_wrong_or_incomplete_file(user_cache):
    """derived.load, the path of every Derivation: a cached file that is wrong
    or incomplete is refused with one warning and replaced; a fresh
    derivation that fails its proof is a bug and raises."""
    from kinsym import derived
    from kinsym.linkage import Dyad, derive_dyad

    good = derive_dyad()
    for bad in ({**good.exprs(), "K3": good.K3 + 1}, {"K1": sp.Integer(0)}):
        path = _forge(user_cache, "dyad", (), bad)
        with pytest.warns(cache.CacheWarning, match="spot check failed") as rec:
            assert derived.load(Dyad, "dyad", derive_dyad, ()).exprs() == good.exprs()
        assert len([w for w in rec if str(path) in str(w.message)]) == 1
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert derived.load(Dyad, "dyad", derive_dyad, ()).exprs() == good.exprs()
    wrong = lambda: Dyad(good.closure, good.K1, good.K2, good.K3 + 1)  # noqa: E731
    with pytest.raises(ArithmeticError, match="Dyad.linear in cos, sin"):
        derived.load(Dyad, "dyad-wrong", wrong, ())


# -- the user cache from the CLI (what a developer who edited a derivation sees) --

_PLAIN = ("fourbar", "--rho", "0.46", "--digits", "none")


@pytest.mark.slow
def test_cli_cache_repair_is_one_warning_line(tmp_path):
    env = {"KINSYM_CACHE_DIR": str(tmp_path)}
    none = str(tmp_path / "none")
    first = _run(["-c", CLI, none, *_PLAIN], env)
    assert first.returncode == 0 and first.stderr == ""
    (path,) = tmp_path.glob("fourbar-*.json")
    path.write_text(json.dumps({"exprs": [1, 2]}))
    res = _run(["-c", CLI, none, *_PLAIN], env)
    assert res.returncode == 0 and res.stdout == first.stdout
    (line,) = res.stderr.splitlines()
    assert str(path) in line and "re-derived" in line
    again = _run(["-c", CLI, none, *_PLAIN], env)  # repaired: silent again
    assert again.returncode == 0 and again.stderr == ""
    # beside the shipped data the user cache is not even looked at
    path.write_text("{}")
    shipped = _run(["-c", CLI, "", *_PLAIN], env)
    assert (shipped.returncode, shipped.stdout, shipped.stderr) == (
        0, first.stdout, "")


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_cli_fifo_in_the_cache_does_not_hang(tmp_path):
    env = {"KINSYM_CACHE_DIR": str(tmp_path)}
    none = str(tmp_path / "none")
    first = _run(["-c", CLI, none, *_PLAIN], env)
    for path in tmp_path.glob("*.json"):
        path.unlink()
        os.mkfifo(path)
    res = _run(["-c", CLI, none, *_PLAIN], env, timeout=120)
    assert res.returncode == 0 and res.stdout == first.stdout
    lines = res.stderr.splitlines()
    assert lines and all("not a regular file" in ln for ln in lines)
    assert "Traceback" not in res.stderr


def test_no_cache_derives_afresh_past_the_shipped_data(tmp_path, monkeypatch,
                                                       fresh_range):
    """KINSYM_NO_CACHE means a fresh derivation: neither the shipped data nor
    the user cache is read, and nothing is written."""
    monkeypatch.setenv("KINSYM_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("KINSYM_NO_CACHE", "1")
    calls = []

    def derive():
        calls.append(1)
        return design.derive_range().exprs()

    modules = (derivation.symbols, derive_steering, design)
    assert (cache.SHIPPED_DIR / "design-range.json").is_file()
    got = cache.cached_expressions("design-range", derive, modules,
                                   validate=design.check_range)
    assert got == fresh_range and calls == [1] and not list(tmp_path.iterdir())


def test_lying_octic_cse_file_is_refused_and_replaced(user_cache):
    """A common subexpression that is right for M_AA > 0 only."""
    from kinsym.fourbar import lambdified as kernels  # the deriving module

    modules = (*derivation._MODULES, kernels)
    fresh = kernels._derive_octic_cse()
    sym, expr = fresh["sub0"]
    m_aa = next(m for m in derivation.moment_symbols() if str(m) == "M_AA")
    lie = {**fresh, "sub0": sp.Tuple(sym, sp.Piecewise((expr, m_aa > 0),
                                                       (expr + 1, True)))}
    path = _forge(user_cache, "octic-cse", modules, lie)
    _replaced_once(path, lambda: cache.cached_expressions(
        "octic-cse", kernels._derive_octic_cse, modules,
        validate=derivation.check_octic_cse), fresh)
