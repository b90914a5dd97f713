"""Design charts: range convention, agreement with synthesize, masking, CSV,
CLI contract and the full example."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import sys

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from kinsym.charts import CSV_COLUMNS, QUANTITIES, design_chart, range_for_max_inner
from kinsym.design.derive import delta as m
from kinsym.design.derive import range_ends, symmetry_residual
from kinsym.errors import InputError
from kinsym.fourbar import synthesize
from kinsym.fourbar.derive_steering import steering_condition
from kinsym.fourbar.kernels import kernels
from kinsym.symbols import phi1, phi2, rho

# -- the range convention, derived -------------------------------------------

def test_mirror_symmetry_of_steering_condition():
    assert symmetry_residual() == 0


def test_range_ends_satisfy_steering_condition_and_cot_form():
    lo, hi = range_ends()
    assert sp.simplify(lo + m) == 0
    on_curve = steering_condition().subs({phi1: hi, phi2: m})
    assert sp.simplify(sp.expand_trig(on_curve)) == 0
    assert sp.simplify(sp.cot(hi) - (sp.cot(m) + rho)) == 0


@settings(derandomize=True, max_examples=60, deadline=None)
@given(st.floats(0.01, 10.0), st.floats(0.5, 88.9))
def test_range_numeric_two_paths(r, mdeg):
    lo, hi = (float(v) for v in range_for_max_inner(r, mdeg))
    assert lo == -mdeg
    # path 2: cot(hi) = cot(m) + rho directly, and phi2(hi) = m by the kernel
    hi2 = math.degrees(math.atan2(1.0, 1 / math.tan(math.radians(mdeg)) + r))
    assert hi == pytest.approx(hi2, abs=1e-10)
    p2 = float(kernels("numpy").phi2(math.radians(hi), r))
    assert math.degrees(p2) == pytest.approx(mdeg, abs=1e-9)
    assert 0 < hi < math.degrees(math.atan2(1.0, r))


# -- agreement with the scalar route ------------------------------------------

@pytest.fixture(scope="module")
def small():
    return design_chart([0.3, 0.46, 0.7], [30.0, 40.0, 50.0], n=40)


@pytest.mark.parametrize("i,j", [(0, 0), (1, 1), (2, 2), (0, 2), (2, 0)])
def test_cells_match_synthesize(small, i, j):
    assert small.valid[i, j]
    res = synthesize(float(small.rho[i]), (float(small.lo_deg[i, j]),
                     float(small.hi_deg[i, j])), 40, digits=None)
    cp = res.critical_points[res.global_minimum_index]
    assert small.beta_deg[i, j] == pytest.approx(cp.beta_deg, abs=1e-6)
    assert small.a2[i, j] == pytest.approx(cp.a2, rel=1e-8)
    assert small.a3[i, j] == pytest.approx(cp.a3, rel=1e-8)
    assert small.error_max_deg[i, j] == pytest.approx(cp.structural_error_max_deg,
                                                      rel=1e-6, abs=1e-9)
    assert small.error_rms_deg[i, j] == pytest.approx(cp.structural_error_rms_deg,
                                                      rel=1e-6, abs=1e-9)
    assert small.n_real[i, j] == len({round(c.y, 9) for c in res.critical_points})


def test_paper_cell_is_table1_best_linkage(small):
    # rho = 0.46, m = 40 deg: the range of Sec. 4.1 ([-40, 31.1918] deg)
    assert small.hi_deg[1, 1] == pytest.approx(31.1918, abs=1e-3)
    assert small.beta_deg[1, 1] == pytest.approx(70.63, abs=0.5)  # Table 1 no. 3


def test_masked_cell_has_reason_and_no_value():
    d = design_chart([0.1, 0.4], [40.0, 85.0], n=40)
    assert not d.valid[0, 1] and d.reason[0, 1] == "no_acceptable_minimum"
    assert d.valid[1, 0] and d.reason[1, 0] == "ok"
    res = synthesize(0.1, (-85.0, float(d.hi_deg[0, 1])), 40, digits=None)
    assert res.global_minimum_index is None  # the scalar route agrees: nothing to show
    for q in QUANTITIES:
        v = d.quantity(q)
        assert v.mask[0, 1] and np.isfinite(v.data).all()
    assert d.masked_counts() == {"no_acceptable_minimum": 1}


@pytest.mark.parametrize("kwargs, word", [
    ({"rho_values": [0.0, 0.5], "max_inner_values": [40]}, "rho[0]"),
    ({"rho_values": [0.5, 11.0], "max_inner_values": [40]}, "rho[1]"),
    ({"rho_values": [0.5], "max_inner_values": [89.0]}, "max_inner_deg[0]"),
    ({"rho_values": [0.5, 0.4], "max_inner_values": [40]}, "increasing"),
    ({"rho_values": [0.5], "max_inner_values": [40], "n": 2}, "n=2"),
    ({"rho_values": np.linspace(0.1, 1, 1001),
      "max_inner_values": np.linspace(1, 80, 1001)}, "at most 1000000"),
    ({"rho_values": np.linspace(0.1, 1, 2002), "max_inner_values": [40]},
     "1..2001"),
])
def test_design_chart_input_contract(kwargs, word):
    with pytest.raises(InputError, match="allowed") as exc:
        design_chart(**kwargs)
    assert word in str(exc.value)


def test_plot_every_quantity(small):
    import matplotlib.pyplot as plt

    from kinsym.plotting.charts import plot_design_chart

    for q in QUANTITIES:
        fig, ax = plot_design_chart(small, q)
        assert ax.get_xlabel().startswith(r"$\rho$") and len(ax.collections) >= 1
        plt.close(fig)
    with pytest.raises(InputError, match="quantity"):
        plot_design_chart(small, "gamma")


# -- CLI -----------------------------------------------------------------------

def _read(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_cli_csv_and_json(cli, tmp_path):
    code, out, err = cli(["chart", "--rho", "0.1:0.4:2", "--max-inner", "40:85:2",
                          "--n", "40", "--out", str(tmp_path), "--json"])
    assert code == 0, err
    info = json.loads(out)
    assert info["grid"] == [2, 2] and info["valid"] == 3
    assert info["masked"] == {"no_acceptable_minimum": 1}
    rows = _read(tmp_path / "chart.csv")
    assert tuple(rows[0]) == CSV_COLUMNS and len(rows) == 4
    bad = [r for r in rows if r["valid"] == "0"]
    assert len(bad) == 1 and bad[0]["reason"] == "no_acceptable_minimum"
    assert bad[0]["beta_deg"] == "" and "nan" not in open(tmp_path / "chart.csv").read()
    for q in QUANTITIES:
        assert (tmp_path / f"chart_{q}.png").stat().st_size > 1000
        assert info["figures"][q].endswith(f"chart_{q}.png")


@pytest.mark.parametrize("argv, word", [
    (["--rho", "0:1:5"], "--rho[0]=0.0"),
    (["--rho", "0.3:0.8"], "--rho"),
    (["--rho", "0.3:0.8:1"], "count=1"),
    (["--rho", "0.3:0.8:2.5"], "--rho"),
    (["--rho", "0.8:0.3:5"], "START >= STOP"),
    (["--rho", "nan"], "not finite"),
    (["--max-inner", "30:90:3"], "--max-inner[2]=90.0"),
    (["--max-inner", "abc"], "--max-inner"),
    (["--n", "2"], "n=2"),
    (["--n", "x"], "--n"),
    (["--rho", "0.1:1:2001", "--max-inner", "1:80:1000"], "at most 1000000"),
])
def test_cli_bad_specs_exit_2(cli, tmp_path, argv, word):
    code, out, err = cli(["chart", *argv, "--out", str(tmp_path)])
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and word in err and "allowed" in err
    assert not (tmp_path / "chart.csv").exists()


def test_cli_subprocess_bad_spec(kinsym_proc, tmp_path):
    p = kinsym_proc(["-m", "kinsym", "chart", "--max-inner", "0:40:3",
                     "--out", str(tmp_path)])
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    assert "--max-inner[0]=0.0" in p.stderr


def test_cli_full_example(cli, tmp_path):
    code, out, err = cli(["chart", "--rho", "0.3:0.8:101", "--max-inner",
                          "30:50:41", "--n", "40", "--out", str(tmp_path)])
    assert code == 0, err
    assert out.startswith("design chart: 101 rho x 41 max-inner = 4141 cells")
    rows = _read(tmp_path / "chart.csv")
    assert len(rows) == 4141
    assert {r["reason"] for r in rows if r["valid"] == "1"} == {"ok"}
    # rho-major order and the grid values themselves
    assert float(rows[0]["rho"]) == 0.3 and float(rows[0]["max_inner_deg"]) == 30.0
    assert float(rows[41]["rho"]) == pytest.approx(0.305)
    assert float(rows[-1]["max_inner_deg"]) == 50.0


class _Tty(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize("quiet", [False, True])
def test_chart_progress_on_a_terminal_only(monkeypatch, tmp_path, quiet):
    from kinsym.cli import main

    tty = _Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    args = ["chart", "--rho", "0.3:0.6:4", "--max-inner", "30:40:3", "--n", "20",
            "--out", str(tmp_path), "--json", *(["--quiet"] if quiet else [])]
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(args) == 0
    assert ("cell" in tty.getvalue()) is not quiet


# -- the grid as typed, and design's input rule -----------------------------------

def test_grid_values_are_the_typed_decimals():
    from fractions import Fraction

    from kinsym.charts import parse_spec

    v = parse_spec("rho", "0.3:0.8:101")
    assert repr(float(v[32])) == "0.46"  # linspace gives 0.45999999999999996
    exact = [float(Fraction("0.3") + k * Fraction("0.005")) for k in range(101)]
    assert v.tolist() == exact
    assert parse_spec("m", "0:1:4").tolist() == [0.0, 1 / 3, 2 / 3, 1.0]
    assert parse_spec("m", "1e-3:2e-3:3").tolist() == [0.001, 0.0015, 0.002]


@pytest.mark.parametrize("n", [3, 4])
def test_chart_refuses_the_n_design_refuses(n):
    with pytest.raises(InputError, match=f"n={n}"):
        design_chart([0.46], [40.0], n=n)
    with pytest.raises(InputError, match=f"n={n}"):
        from kinsym.design import design_vehicle

        design_vehicle(2.6, 1.2, 40.0, n=n)


def test_chart_rho_range_is_design_rho_range():
    from kinsym.design.limits import RHO_RANGE

    d = design_chart([RHO_RANGE[0], RHO_RANGE[1]], [40.0], n=20)
    assert d.shape == (2, 1)
    for bad in (RHO_RANGE[0] * 0.999, RHO_RANGE[1] * 1.001):
        with pytest.raises(InputError, match="rho"):
            design_chart([bad], [40.0], n=20)
