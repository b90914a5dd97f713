"""Golden numbers of Sec. 3.1 and the input contract."""

import json

import numpy as np
import pytest

import kinsym.focal as f
from kinsym.cli import main
from kinsym.errors import InputError


def test_paper_example_golden():
    sb = f.paper_example()
    # paper: lambda = 15.2971, m = n = 0.1602, p = q = 0.6056, r = 0.3774
    assert round(sb.lambda_, 4) == 15.2971
    assert round(sb.m, 4) == round(sb.n, 4) == 0.1602
    assert round(sb.p, 4) == round(sb.q, 4) == 0.6056
    assert round(sb.r, 4) == 0.3774
    assert sb.lambdas[1] == pytest.approx(1.56984, abs=1e-5)
    assert np.degrees(sb.fourbar.beta) == pytest.approx(51.86, abs=5e-3)


def test_other_root_is_a_focal_six_bar_too():
    sb = f.paper_example(root="long")
    assert sb.lambda_ < 2
    assert f.io_check(sb).max_io_deviation_deg < 1e-10


def test_lambda_roots_match_kernel():
    l1, l2 = f.lambda_roots(2.4502, 2.4502, 2.8543, 1.0, 0.5)
    # quadratic: l^2 - (E + mu b^2 + a^2/mu) l + (a^2 + b^2 + mu b^2 + a^2/mu)
    a, c = 2.4502, 2.8543
    coeffs = [1.0, -(4 * a**2 - c**2 + 1), 4 * a**2]
    assert sorted(np.roots(coeffs)) == pytest.approx(sorted([l1, l2]), rel=1e-12)


@pytest.mark.parametrize("kw", [dict(s=0.0), dict(s=1.0), dict(s=-1),
                                dict(s=float("nan"))])
def test_bad_s(kw):
    with pytest.raises(InputError, match="s="):
        f.synthesize(f.paper_example().fourbar, **kw)


def test_bad_lengths_named_together():
    with pytest.raises(InputError, match="a=.*c="):
        f.fourbar_from_lengths(-1, 1, float("inf"), 1)


def test_cli_json(capsys):
    rc = main(["focal", "--a", "2.4502", "--b", "2.4502", "--c", "2.8543", "--d", "1",
               "--s", "0.5", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    for k in ("lambda", "lambda_chosen", "m", "n", "p", "q", "r", "mu",
              "transmission_quality", "joints", "max_io_deviation_deg"):
        assert k in out
    assert len(out["lambda"]) == 2
    assert set(out["joints"]) == set("ADSPQF")
    assert out["max_io_deviation_deg"] < 1e-10
    assert round(out["r"], 4) == 0.3774


def test_cli_from_fourbar(tmp_path, capsys):
    doc = {"global_minimum": 1, "critical_points": [
        {"a1": 1.0, "a2": 2.2771, "a3": -1.4745, "a4": 2.2771, "beta_deg": 32.91},
        {"a1": 1.0, "a2": 2.4502, "a3": -2.8543, "a4": 2.4502, "beta_deg": 51.8622}]}
    path = tmp_path / "fb.json"
    path.write_text(json.dumps(doc))
    assert main(["focal", "--from-fourbar", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert round(out["lambda_chosen"], 3) == 15.297
    assert out["source"]["index"] == 1
    assert main(["focal", "--from-fourbar", str(path), "--index", "7"]) == 2
    assert "index=7" in capsys.readouterr().err


def test_cli_bad_input(capsys):
    assert main(["focal", "--s", "2"]) == 2
    err = capsys.readouterr().err
    assert "s=2" in err and err.count("\n") == 1
