"""``kinsym fourbar``: JSON schema, table, errors (exit 2, one stderr line)."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import pytest

GOLDEN_ARGS = ["fourbar", "--rho", "0.46", "--phi1", "-40", "31.1918", "--n", "40"]
CP_KEYS = {"x", "y", "k2", "beta_deg", "a1", "a2", "a3", "a4", "kind", "z",
           "residual", "structural_error_rms_deg", "structural_error_max_deg",
           "assemblable"}


def _finite_everywhere(obj) -> bool:
    if isinstance(obj, float):
        return math.isfinite(obj)
    if isinstance(obj, dict):
        return all(_finite_everywhere(v) for v in obj.values())
    if isinstance(obj, list):
        return all(_finite_everywhere(v) for v in obj)
    return True


def test_json_schema(cli):
    code, out, err = cli([*GOLDEN_ARGS, "--json"])
    assert code == 0 and err == ""
    d = json.loads(out)
    assert {"input", "octic", "critical_points", "global_minimum"} <= set(d)
    assert d["input"]["rho"] == 0.46 and d["input"]["n"] == 40
    assert d["input"]["phi1_deg"] == [-40.0, 31.1918]
    assert len(d["octic"]) == 9 and all(isinstance(v, float) for v in d["octic"])
    assert len(d["critical_points"]) == 4
    for cp in d["critical_points"]:
        assert CP_KEYS <= set(cp)
        assert cp["kind"] in ("minimum", "saddle", "maximum", "degenerate")
        assert cp["residual"] <= 1e-30
        assert cp["a2"] == cp["a4"]
    g = d["global_minimum"]
    assert d["critical_points"][g]["kind"] == "minimum"
    assert d["critical_points"][g]["y"] == pytest.approx(1.2568, rel=0.02)
    assert _finite_everywhere(d)


def test_json_certify_and_float_path(cli):
    code, out, _ = cli([*GOLDEN_ARGS, "--json", "--digits", "none", "--certify"])
    assert code == 0
    d = json.loads(out)
    assert d["certificate"]["real_roots_proven"] == 4
    assert all(cp["residual"] < 1e-12 for cp in d["critical_points"])


def test_table_output(cli):
    code, out, err = cli(GOLDEN_ARGS)
    assert code == 0 and err == ""
    lines = out.strip().splitlines()
    assert lines[0].startswith("steering four-bar: rho=0.46")
    rows = [ln for ln in lines if ln[:3].strip().rstrip("*").isdigit()]
    assert len(rows) == 4 and sum("*" in r[:3] for r in rows) == 1
    assert "nan" not in out.lower() and "inf" not in out.lower()


def test_a1_scales_lengths(cli):
    _, out1, _ = cli([*GOLDEN_ARGS, "--json", "--digits", "none"])
    _, out2, _ = cli([*GOLDEN_ARGS, "--json", "--digits", "none", "--a1", "2.5"])
    c1, c2 = (json.loads(o)["critical_points"] for o in (out1, out2))
    for p, q in zip(c1, c2, strict=True):
        assert q["a2"] == pytest.approx(2.5 * p["a2"], rel=1e-12)
        assert q["a3"] == pytest.approx(2.5 * p["a3"], rel=1e-12)
        assert q["x"] == p["x"]


BAD_ARGS = [
    (["--rho", "0"], "rho"), (["--rho", "-1"], "rho"), (["--rho", "nan"], "rho"),
    (["--rho", "inf"], "rho"), (["--rho", "1e400"], "rho"), (["--rho", "abc"], "rho"),
    (["--rho", "0.46", "--phi1", "1", "30"], "lo"),
    (["--rho", "0.46", "--phi1", "-40", "-1"], "hi"),
    (["--rho", "0.46", "--phi1", "-91", "30"], "lo"),
    (["--rho", "0.46", "--phi1", "-40", "70"], "acot"),
    (["--rho", "0.46", "--n", "2"], "n=2"), (["--rho", "0.46", "--n", "-4"], "n"),
    (["--rho", "0.46", "--n", "3.5"], "3.5"),
    (["--rho", "0.46", "--digits", "14"], "digits"),
    (["--rho", "0.46", "--digits", "5000"], "digits"),
    (["--rho", "0.46", "--a1", "0"], "a1"), (["--rho", "0.46", "--a1", "-2"], "a1"),
    (["--rho", "0.46", "--a1", "nan"], "a1"),
    ([], "--rho"), (["--rho"], "--rho"), (["--rho", "0.46", "--phi1", "-40"], "phi1"),
    (["--rho", "0.46", "--bogus"], "bogus"),
]


@pytest.mark.parametrize("extra, needle", BAD_ARGS, ids=[" ".join(a) or "none"
                                                         for a, _ in BAD_ARGS])
def test_bad_input_in_process(cli, extra, needle):
    code, out, err = cli(["fourbar", *extra])
    assert code == 2
    assert out == ""
    assert len(err.splitlines()) == 1 and err.endswith("\n")
    assert needle in err and "Traceback" not in err


@pytest.mark.parametrize("extra", [["--rho", "-1"], ["--rho", "0.46", "--n", "x"],
                                   ["--rho", "0.46", "--phi1", "-40", "80"]])
def test_bad_input_subprocess(kinsym_proc, extra):
    res = kinsym_proc(["-m", "kinsym", "fourbar", *extra])
    assert res.returncode == 2 and res.stdout == ""
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr


def test_help_exits_zero(cli, kinsym_proc):
    for argv in (["--help"], ["fourbar", "--help"]):
        code, out, _ = cli(argv)
        assert code == 0 and "usage: kinsym" in out
    _, out, _ = cli(["fourbar", "--help"])
    for opt in ("--rho", "--phi1", "--n", "--digits", "--a1", "--certify", "--json"):
        assert opt in out
    assert "degrees" in out and "metres" in out  # units stated
    res = kinsym_proc(["-m", "kinsym", "fourbar", "--help"])
    assert res.returncode == 0 and "--rho" in res.stdout


def test_python_m_equals_console_script(kinsym_proc):
    script = Path(sys.executable).with_name("kinsym")
    if not script.exists():
        pytest.skip("kinsym console script not installed")
    args = [*GOLDEN_ARGS, "--json", "--digits", "none"]
    a = kinsym_proc(["-m", "kinsym", *args])
    b = kinsym_proc([str(script), *args])  # a script is also runnable by python
    assert a.returncode == b.returncode == 0
    assert json.loads(a.stdout) == json.loads(b.stdout)


def test_table_never_prints_inf(cli):
    code, out, _ = cli(["fourbar", "--rho", "0.46", "--digits", "none",
                        "--a1", "1e308"])
    assert code == 2 or ("inf" not in out.lower() and "nan" not in out.lower())


def test_usage_error_with_newline_is_one_line(cli):
    code, _, err = cli(["fourbar", "--rho", "0.46", "a\nb"])
    assert code == 2
    assert len(err.splitlines()) == 1


def test_certificate_is_opt_in(cli):
    _, plain, _ = cli([*GOLDEN_ARGS, "--json", "--digits", "none"])
    assert "certificate" not in json.loads(plain)
    _, table, _ = cli([*GOLDEN_ARGS, "--digits", "none"])
    _, proof, _ = cli([*GOLDEN_ARGS, "--digits", "none", "--certify"])
    assert "certificate:" not in table and proof.startswith(table.rstrip("\n"))
    assert "4 real roots proven" in proof and proof.count("y in [") == 4
    _, out, _ = cli(["fourbar", "--help"])
    out = " ".join(out.split())
    assert "always" in out and "(default: 40)" in out


# -- spherical: a table by default, --json for JSON ------------------------------

def test_spherical_table_by_default_and_json_on_request(cli):
    code, table, err = cli(["spherical", "--n", "20"])
    assert code == 0 and err == ""
    assert table.startswith("spherical drive (Sec. 4)")
    assert "structural error: max" in table and "transmission quality" in table
    code, out, _ = cli(["spherical", "--n", "20", "--json"])
    d = json.loads(out)
    keys = {"k1", "k2", "k3", "k4", "alpha1", "alpha2", "alpha3", "alpha4",
            "theta0", "gamma0", "transmission_quality", "input_is_crank",
            "output_is_crank", "max_error_deg", "rms_error_deg", "z", "n",
            "spacing", "gamma_source"}
    assert keys <= set(d)
    assert f"{d['max_error_deg']:.5f}" in table


def test_spherical_help_units(cli):
    _, out, _ = cli(["spherical", "--help"])
    out = " ".join(out.split())
    assert "[-]" not in out and "(default: 50.0)" in out
    assert "in deg" in out and "1/(m rad)" in out
