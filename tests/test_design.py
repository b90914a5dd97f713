"""Vehicle-level design (kinsym.design) and ``kinsym design``."""

from __future__ import annotations

import contextlib
import io
import json
import math
import subprocess
import sys

import pytest
import sympy as sp

from kinsym.cli import main
from kinsym.design import design_vehicle, phi1_range_deg
from kinsym.design.derive import derive_range, symmetry_residual
from kinsym.errors import InputError
from kinsym.fourbar.derive_steering import steering_condition
from kinsym.symbols import phi1, phi2, rho

ARGS = ["design", "--wheelbase", "2.6", "--track", "1.5", "--max-inner", "40"]


def test_symmetry_of_the_steering_condition():
    assert symmetry_residual() == 0


def test_phi1_of_phi2_solves_eq_3a():
    t = derive_range()["tan_phi1"]
    S = sp.expand_trig(steering_condition())
    # substitute tan(phi1) = t: S / cos(phi1) must vanish identically
    check = sp.expand(S.subs(sp.sin(phi1), t * sp.cos(phi1)) / sp.cos(phi1))
    assert sp.simplify(check) == 0


def test_cached_range_equals_fresh():
    from kinsym.design.derive import range_expressions

    fresh, cached = derive_range(), range_expressions()
    assert all(sp.simplify(fresh[k] - cached[k]) == 0 for k in fresh)


def test_range_ends_two_paths():
    lo, hi = phi1_range_deg(0.5, 35.0)
    assert lo == -35.0
    # cot(phi1) = cot(phi2) + rho at the right end
    assert math.isclose(1 / math.tan(math.radians(hi)),
                        1 / math.tan(math.radians(35.0)) + 0.5, rel_tol=1e-12)
    # steering condition holds at the mirrored left end (-delta, -hi)
    S = sp.lambdify((phi1, phi2, rho), steering_condition())
    assert abs(S(math.radians(lo), -math.radians(hi), 0.5)) < 1e-14


@pytest.fixture(scope="module")
def design():
    return design_vehicle(2.6, 1.5, 40.0, spherical=False)


def test_design_recommendation_rule(design):
    assert math.isclose(design.rho, 1.5 / 2.6)
    c = design.choice
    ok = [k for k in design.candidates if k.built_balance <= 5.0]
    assert ok and c.max_deg == min(k.max_deg for k in ok)
    assert c.a1 == 1.5
    sb = design.sixbar
    assert sb is not None and math.isclose(sb.s, 0.75)
    assert design.io_deviation_deg < 1e-8  # six-bar reproduces the four-bar
    d = design.to_dict()
    assert d["phi2_range_deg"][1] == pytest.approx(40.0)


@pytest.mark.parametrize("kw, name", [
    ({"wheelbase": -1.0, "track": 1.5, "max_inner_deg": 40}, "wheelbase"),
    ({"wheelbase": 2.6, "track": 30.0, "max_inner_deg": 40}, "track"),
    ({"wheelbase": 2.6, "track": 1.5, "max_inner_deg": 89.5}, "max_inner"),
    ({"wheelbase": 2.6, "track": 1.5, "max_inner_deg": float("nan")}, "max_inner"),
])
def test_bad_inputs_raise(kw, name):
    with pytest.raises(InputError, match=name):
        design_vehicle(**kw)


def test_cli_in_process_writes_three_files(tmp_path):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main([*ARGS, "--out", str(tmp_path), "--json"])
    assert rc == 0
    out = json.loads(buf.getvalue())
    for key in ("rho", "phi1_range_deg", "recommended", "fourbar", "sixbar",
                "spherical", "rules", "files"):
        assert key in out
    for f in ("design.md", "design.png", "design.json"):
        assert (tmp_path / f).stat().st_size > 0
    assert json.loads((tmp_path / "design.json").read_text())["rho"] == out["rho"]
    assert "| a2 = a4 |" in (tmp_path / "design.md").read_text()


def test_cli_subprocess_bad_input_exits_2():
    p = subprocess.run([sys.executable, "-m", "kinsym", "design", "--wheelbase",
                        "2.6", "--track", "1.5", "--max-inner", "95"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "max_inner" in lines[0]


def test_cli_in_process_bad_track_exits_2(capsys):
    rc = main(["design", "--wheelbase", "1", "--track", "0", "--max-inner", "40"])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "track" in err[0]


def test_cli_subprocess_writes_files(tmp_path):
    p = subprocess.run([sys.executable, "-m", "kinsym", *ARGS, "--no-refine",
                        "--out", str(tmp_path)], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    assert "recommended:" in p.stdout and "wrote" in p.stdout
    assert {f.name for f in tmp_path.iterdir()} >= {"design.md", "design.png",
                                                    "design.json"}
