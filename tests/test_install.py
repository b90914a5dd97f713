"""A bare install, as a new user makes it: ``pip wheel`` builds kinsym's wheel
from a copy of the sources, a fresh ``python -m venv`` gets it with its
required dependencies and no extra, and then ``kinsym --help``, every
subcommand's ``--help`` and one real run of each work there. The optional
parts (kinsym reproduce, Dask) are refused in one line naming their extra.

pip uses this machine's configured index. The module takes about 2 minutes
on a 2-core machine (the install 40-70 s of it), hence ``slow``.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

from tests.conftest import REPO

pytestmark = [pytest.mark.slow, pytest.mark.install]

SUBCOMMANDS = ["fourbar", "focal", "spherical", "design", "chart", "reproduce"]


def _env() -> dict:
    """The user's environment without this checkout on the path."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["MPLBACKEND"] = "Agg"
    return env


def _copy_sources(dst: Path) -> Path:
    """What the sdist holds, copied: pip's in-tree build must not write into
    the checkout."""
    src = dst / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "setup.py"):
        shutil.copy2(REPO / name, src / name)
    shutil.copytree(REPO / "kinsym", src / "kinsym",  # no built extension either
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.so",
                                                  "*.pyd"))
    return src


@pytest.fixture(scope="module")
def bare(tmp_path_factory):
    """(venv bin folder, pip's build log, seconds per step)."""
    tmp = tmp_path_factory.mktemp("bare")
    src, wheels, venv = _copy_sources(tmp), tmp / "wheels", tmp / "venv"
    env, took = _env(), {}
    t0 = time.monotonic()
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "-v",
                            "--no-deps", "-w", str(wheels), str(src)],
                           capture_output=True, text=True, env=env, timeout=600)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    took["pip wheel"] = time.monotonic() - t0
    (wheel,) = wheels.glob("kinsym-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        for name in ("_cstructural", "_cengine"):
            built = [n for n in zf.namelist()
                     if n.startswith(f"kinsym/fourbar/{name}") and n.endswith(".so")]
            assert len(built) == 1, f"the wheel holds no compiled {name}"
    t0 = time.monotonic()
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, env=env,
                   timeout=300)
    inst = subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install",
                           "--quiet", str(wheel)], capture_output=True, text=True,
                          env=env, timeout=900)
    assert inst.returncode == 0, inst.stderr[-3000:]
    took["venv + pip install"] = time.monotonic() - t0
    print("bare install:", ", ".join(f"{k} {v:.0f} s" for k, v in took.items()))
    return venv / "bin", build.stdout + build.stderr, tmp


def _kinsym(bare, *args, timeout=600):
    bindir, _log, tmp = bare
    work = tmp / "work"
    work.mkdir(exist_ok=True)
    return subprocess.run([str(bindir / "kinsym"), *args], capture_output=True,
                          text=True, env=_env(), cwd=work, timeout=timeout)


def test_no_extra_is_installed(bare):
    bindir, _log, _tmp = bare
    probe = subprocess.run(
        [str(bindir / "python"), "-c", "import importlib.util as u, kinsym; "
         "print(kinsym.__file__); print([m for m in ('markdown', 'nbclient', "
         "'distributed', 'pytest') if u.find_spec(m)])"],
        capture_output=True, text=True, env=_env(), cwd=bindir, timeout=120)
    where, extras = probe.stdout.splitlines()
    assert str(bindir.parent) in where  # the installed copy, not the checkout
    assert extras == "[]"


def test_the_build_prints_no_license_deprecation(bare):
    _bindir, log, _tmp = bare
    assert "Successfully built kinsym" in log or "kinsym-" in log
    assert "project.license" not in log and "License classifiers" not in log
    assert "Deprecat" not in log and "BuildBackendWarning" not in log


def test_the_installed_extension_synthesizes(bare):
    """The wheel's C extensions import in the bare venv and the engine uses
    them: a synthesis there warns of no missing kernel and matches the numpy
    reference path of the same install."""
    bindir, _log, _tmp = bare
    code = ("import warnings, os\n"
            "warnings.simplefilter('error')\n"
            "from kinsym.fourbar import structural, synthesize\n"
            "mod = structural.compiled()\n"
            "eng = structural.compiled('_cengine')\n"
            "a = synthesize(0.46).global_minimum.structural_error_max_deg\n"
            "f = synthesize(0.46, digits=None).global_minimum\n"
            "os.environ['KINSYM_NO_COMPILED'] = '1'\n"
            "b = synthesize(0.46).global_minimum.structural_error_max_deg\n"
            "g = synthesize(0.46, digits=None).global_minimum\n"
            "print(mod.__file__, eng.__file__, a, b, f.x, g.x, f.y, g.y)")
    res = subprocess.run([str(bindir / "python"), "-c", code], capture_output=True,
                         text=True, env=_env(), cwd=bindir, timeout=300)
    assert res.returncode == 0, res.stderr
    where, where_eng, a, b, *xy = res.stdout.split()
    assert str(bindir.parent) in where and "_cstructural" in where
    assert str(bindir.parent) in where_eng and "_cengine" in where_eng
    assert float(a) == pytest.approx(float(b), rel=1e-9)
    fx, gx, fy, gy = map(float, xy)
    assert fx == pytest.approx(gx, rel=1e-9) and fy == pytest.approx(gy, rel=1e-9)


def test_help_of_kinsym_and_every_subcommand(bare):
    top = _kinsym(bare, "--help")
    assert top.returncode == 0, top.stderr
    assert top.stderr == "" and all(c in top.stdout for c in SUBCOMMANDS)
    for cmd in SUBCOMMANDS:
        res = _kinsym(bare, cmd, "--help")
        assert res.returncode == 0 and res.stderr == "", (cmd, res.stderr)
        assert res.stdout.startswith(f"usage: kinsym {cmd}")
    unknown = _kinsym(bare, "fourbr")
    assert unknown.returncode == 2 and "did you mean fourbar" in unknown.stderr


def test_one_real_run_of_each_subcommand(bare):
    fb = _kinsym(bare, "fourbar", "--rho", "0.46", "--json")
    assert fb.returncode == 0, fb.stderr
    assert len(json.loads(fb.stdout)["critical_points"]) >= 1
    focal = _kinsym(bare, "focal", "--json")
    assert focal.returncode == 0, focal.stderr
    assert json.loads(focal.stdout)
    sph = _kinsym(bare, "spherical", "--theta0", "50", "--gamma0", "-80", "--json")
    assert sph.returncode == 0, sph.stderr
    assert json.loads(sph.stdout)
    out = bare[2] / "work"
    des = _kinsym(bare, "design", "--wheelbase", "2.6", "--track", "1.2",
                  "--max-inner", "45", "--no-refine", "--quiet", "--out", "design")
    assert des.returncode == 0, des.stderr
    assert sorted(p.name for p in (out / "design").iterdir()) == sorted(
        ["design.md", "design.json", "joints.csv", "design.png", "design.svg",
         "design.gif"])
    ch = _kinsym(bare, "chart", "--rho", "0.4:0.5:2", "--max-inner", "30:40:2",
                 "--n", "20", "--quiet", "--out", "chart", "--json")
    assert ch.returncode == 0, ch.stderr
    assert json.loads(ch.stdout)["valid"] == 4
    assert (out / "chart" / "chart.csv").read_text().count("\n") == 5


@pytest.mark.parametrize("args, extra", [
    (["reproduce"], "notebooks"),
    (["reproduce", "--report-only"], "notebooks"),
    (["chart", "--rho", "0.4", "--max-inner", "40", "--scheduler",
      "tcp://127.0.0.1:8786"], "dask"),
])
def test_optional_parts_name_their_extra(bare, args, extra):
    res = _kinsym(bare, *args)
    assert res.returncode == 2
    (line,) = res.stderr.splitlines()
    assert f"pip install 'kinsym[{extra}]'" in line and "Traceback" not in line
    assert res.stdout == ""
