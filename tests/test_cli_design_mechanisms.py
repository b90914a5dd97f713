"""kinsym design --mechanism trapezoid | rack-and-pinion | all: the JSON's
hardpoints re-simulated by an independent vector loop, the box, the exports,
the certified minimax and the refusals."""

from __future__ import annotations

import contextlib
import io
import json
import math
import subprocess
import sys

import pytest
from _vector_loop import simulate

from kinsym.cli import main
from kinsym.design import mechanisms as M

# Duditia's specification (track / wheelbase 0.46, inner 40 deg) at mu_min 35,
# where the trapezoid's transmission limit is active at the end of the travel
CAR = ("--wheelbase", "3.4783", "--track", "1.6", "--max-inner", "40",
       "--mu-min", "35")
WB, TR, MI, MU = 3.4783, 1.6, 40.0, 35.0


@pytest.fixture(scope="module")
def designs():
    """The one computed trapezoid (certified) and rack of the module."""
    return {"trapezoid": M.design_trapezoid(WB, TR, MI, mu_min_deg=MU,
                                            certify=True),
            "rack-and-pinion": M.design_rack(WB, TR, MI, mu_min_deg=MU)}


@pytest.fixture(scope="module")
def cli(designs):
    """Run ``kinsym design`` in process; the trapezoid and the rack of the
    default box come from ``designs`` (other inputs are computed)."""
    real_t, real_r = M.design_trapezoid, M.design_rack

    def trap(wb, tr, mi, *, mu_min_deg, box, target, certify):
        if (wb, tr, mi, mu_min_deg, box) == (WB, TR, MI, MU, M.rack_box()):
            return designs["trapezoid"]
        return real_t(wb, tr, mi, mu_min_deg=mu_min_deg, box=box, target=target,
                      certify=certify)

    def rack(wb, tr, mi, *, mu_min_deg, box, target):
        if (wb, tr, mi, mu_min_deg, box) == (WB, TR, MI, MU, M.rack_box()) \
                and target.is_paper:
            return designs["rack-and-pinion"]
        return real_r(wb, tr, mi, mu_min_deg=mu_min_deg, box=box, target=target)

    def run(*args):
        buf, err = io.StringIO(), io.StringIO()
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(M, "design_trapezoid", trap)
            mp.setattr(M, "design_rack", rack)
            with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
                rc = main(["design", *CAR, "--quiet", *args])
        return rc, buf.getvalue(), err.getvalue()

    return run


@pytest.fixture(scope="module")
def rack_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("rack")
    rc, text, err = cli("--mechanism", "rack-and-pinion", "--json", "--out",
                        str(out), "--dxf")
    assert rc == 0, err
    return json.loads(text), out


@pytest.fixture(scope="module")
def trap_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("trap")
    log = out.parent / "proof.json"
    rc, text, err = cli("--mechanism", "trapezoid", "--certify-minimax",
                        "--minimax-log", str(log), "--json", "--out", str(out),
                        "--dxf", "--tolerance", "ISO2768-m",
                        "--tolerance-samples", "300")
    assert rc == 0, err
    return json.loads(text), out, log


def test_rack_hardpoints_resimulated_independently(rack_run):
    r = rack_run[0]["rack_and_pinion"]
    hp = r["hardpoints_m"]
    assert set(hp) == {"K_L", "K_R", "A_L", "A_R", "R_L", "R_R"}
    assert all(len(p) == 2 for p in hp.values())
    err, mu, stroke = simulate(hp, WB, MI)
    assert abs(err - r["max_error_deg"]) <= 1e-4
    assert abs(mu - r["min_transmission_angle_deg"]) <= 1e-4
    assert math.isclose(stroke, r["rack_stroke_m"], rel_tol=1e-6)
    assert r["min_transmission_angle_deg"] >= MU - M.MU_TOL_DEG and r["buildable"]


def test_trapezoid_hardpoints_resimulated_independently(trap_run):
    r = trap_run[0]["trapezoid"]
    hp = r["hardpoints_m"]
    assert set(hp) == {"K_L", "K_R", "A_L", "A_R"}
    err, mu, _ = simulate(hp, WB, MI)
    assert abs(err - r["max_error_deg"]) <= 1e-4
    assert abs(mu - r["min_transmission_angle_deg"]) <= 1e-4
    assert r["min_transmission_angle_deg"] >= MU - M.MU_TOL_DEG


@pytest.mark.parametrize("key", ["rack", "trap"])
def test_conventions_and_the_box(rack_run, trap_run, key):
    r = (rack_run[0]["rack_and_pinion"] if key == "rack"
         else trap_run[0]["trapezoid"])
    hp, t = r["hardpoints_m"], TR
    assert hp["K_L"] == [-t / 2, 0.0] and hp["K_R"] == [t / 2, 0.0]
    # symmetric about x = 0
    for a, b in (("A_L", "A_R"), ("R_L", "R_R")):
        if a in hp:
            assert math.isclose(hp[a][0], -hp[b][0], abs_tol=1e-12)
            assert math.isclose(hp[a][1], hp[b][1], abs_tol=1e-12)
    lo, hi = r["box_t"]["arm"]
    arm = math.dist(hp["A_L"], hp["K_L"]) / t
    assert lo - 1e-9 <= arm <= hi + 1e-9
    assert math.isclose(arm * t, r["arm_m"], rel_tol=1e-12)
    if key == "rack":
        j0, j1 = r["box_t"]["joint"]
        o0, o1 = r["box_t"]["offset"]
        assert j0 - 1e-9 <= abs(hp["R_L"][0]) / t <= j1 + 1e-9
        assert o0 - 1e-9 <= hp["R_L"][1] / t <= o1 + 1e-9
        assert math.isclose(math.dist(hp["A_L"], hp["R_L"]), r["tie_rod_m"],
                            rel_tol=1e-12)
        assert r["local_optima"] and r["local_optima"][0]["max_error_deg"] <= \
            min(o["max_error_deg"] for o in r["local_optima"]) + 1e-12


def test_rack_files_and_dxf_read_back(rack_run):
    ezdxf = pytest.importorskip("ezdxf")
    out, d = rack_run[1], rack_run[0]
    names = {p.rsplit("/", 1)[-1] for p in d["files"]}
    assert names == {"design.md", "design.json", "design.png", "design.dxf"}
    on_disk = json.loads((out / "design.json").read_text())
    assert on_disk["hardpoints_m"] == d["rack_and_pinion"]["hardpoints_m"]
    md = (out / "design.md").read_text()
    assert "**Maximum steering error:" in md and "| R_L |" in md
    assert "Every local optimum found in the box" in md and "nan" not in md.lower()
    doc = ezdxf.readfile(out / "design.dxf")
    lines = [e for e in doc.modelspace() if e.dxftype() == "LINE"
             and e.dxf.layer == "LINKS"]
    got = sorted(math.dist((e.dxf.start.x, e.dxf.start.y),
                           (e.dxf.end.x, e.dxf.end.y)) for e in lines)
    r = d["rack_and_pinion"]
    want = sorted([r["arm_m"] * 1e3] * 2 + [r["tie_rod_m"] * 1e3] * 2)
    assert len(got) == 4
    assert all(abs(a - b) <= 0.01 for a, b in zip(got, want, strict=True))
    assert {ly.dxf.name for ly in doc.layers} >= {"LINKS", "RACK", "JOINTS",
                                                  "LEFT_LOCK", "RIGHT_LOCK"}


def test_certificate_beside_the_least_squares_optimum(trap_run, designs):
    from kinsym.minimax import verify_file

    d, out, log = trap_run
    c = d["minimax_certificate"]
    assert c["lower_deg"] <= c["upper_deg"] and c["closed"]
    assert set(c["box"]) == {"beta_deg", "a2"} and c["proof_log"] == str(log)
    assert c["box"]["a2"] == d["trapezoid"]["box_t"]["arm"]
    # the trapezoid built is the design that attains U
    assert c["design"] == {"beta_deg": d["trapezoid"]["beta_deg"],
                           "a2": d["trapezoid"]["a2_t"]}
    assert math.isclose(d["trapezoid"]["structural_max_deg"], c["upper_deg"])
    assert verify_file(log).upper_deg == c["upper_deg"]
    ls = c["least_squares"]
    assert ls["max_error_deg"] > 0 and ls["a2"] > c["box"]["a2"][1]
    md = (out / "design.md").read_text()
    assert "## Certified minimax" in md and f"{c['lower_deg']:.6f}" in md
    assert "Least-squares optimum" in md


def test_trapezoid_tolerance_block_and_sensitivity_table(trap_run):
    d, out, _ = trap_run
    t = d["tolerance"]
    assert t["class"] == "ISO2768-m" and t["samples"] == 300
    assert t["mechanism"] == "trapezoid (built)"
    md = (out / "design.md").read_text()
    assert "## Tolerances" in md and "| tie_rod |" in md
    head = md.split("## Tolerances", 1)[1]
    assert "share (%)" in head


def test_rack_tolerance_block_and_sensitivity_table(cli, tmp_path):
    rc, text, err = cli("--mechanism", "rack-and-pinion", "--json", "--out",
                        str(tmp_path / "out"), "--tolerance", "ISO2768-m",
                        "--toe-set", "--tolerance-samples", "300")
    assert rc == 0, err
    t = json.loads(text)["tolerance"]
    assert t["class"] == "ISO2768-m" and t["samples"] == 300
    assert t["mode"] != "as made" and "rack" in t["mechanism"]
    q = t["max_error_deg"]
    assert 0 <= q["p50"] <= q["p95"] <= q["p99"] <= q["max"]
    md = (tmp_path / "out" / "design.md").read_text()
    assert "## Tolerances" in md and "share (%)" in md.split("## Tolerances", 1)[1]


@pytest.fixture(scope="module")
def all_run(cli, tmp_path_factory):
    """--compare with the certificate, a tolerance study and every file."""
    out = tmp_path_factory.mktemp("all")
    rc, text, err = cli("--compare", "--no-refine", "--json", "--certify-minimax",
                        "--out", str(out), "--tolerance", "ISO2768-c",
                        "--tolerance-samples", "200")
    assert rc == 0, err
    return json.loads(text), out, text


def test_compare_side_by_side(all_run):
    d, _out, text = all_run
    assert d["mechanism"] == "all"
    assert {"focal_sixbar", "trapezoid", "rack_and_pinion"} <= set(d)
    rows = {r["mechanism"]: r for r in d["comparison"]}
    assert set(rows) == set(M.MECHANISMS)
    assert rows["rack-and-pinion"]["max_error_deg"] == \
        d["rack_and_pinion"]["max_error_deg"]
    assert rows["trapezoid"]["max_error_deg"] == d["trapezoid"]["max_error_deg"]
    six = d["focal_sixbar"]["built"]["metrics"]["ackermann_error"]["deg"]
    assert rows["focal-sixbar"]["max_error_deg"] == six
    assert "rack stroke" in rows["rack-and-pinion"]["size"]
    assert "NaN" not in text


def test_compare_files_and_blocks(all_run):
    d, out, _ = all_run
    names = {p.rsplit("/", 1)[-1] for p in d["files"]}
    assert {"design.md", "design.json", "trapezoid.md", "trapezoid.png",
            "rack-and-pinion.md", "rack-and-pinion.json"} <= names
    on_disk = json.loads((out / "design.json").read_text())
    assert on_disk["rack_and_pinion"]["hardpoints_m"] == \
        d["rack_and_pinion"]["hardpoints_m"]
    assert on_disk["comparison"] == d["comparison"]
    md = (out / "design.md").read_text()
    assert "## The mechanisms side by side" in md and "## Certified minimax" in md
    # the six-bar's, the trapezoid's and the rack's tolerance studies, ranked
    assert md.count("## Tolerances") == 3 and "| AP (m) |" in md
    assert d["tolerance"]["mechanism"] == "focal six-bar (built)"
    assert d["trapezoid_tolerance"]["mechanism"] == "trapezoid (built)"
    assert d["rack_and_pinion_tolerance"]["mechanism"] == "rack-and-pinion (built)"
    c = d["minimax_certificate"]
    ls = c["least_squares"]
    g = d["focal_sixbar"]["candidates"]
    assert ls["max_error_deg"] is not None and g  # from the six-bar's synthesis
    assert "(rack-and-pinion.png)" in (out / "rack-and-pinion.md").read_text()


def test_compare_text(cli):
    rc, text, _ = cli("--mechanism", "all", "--no-refine")
    assert rc == 0
    head = text.splitlines()[:6]
    assert head[0] == "mechanisms side by side:"
    assert any(line.startswith("| rack-and-pinion |") for line in head)
    assert "nan" not in text.lower()


@pytest.mark.parametrize("args, needle", [
    (["--rack-offset", "-0.1", "0.1"], "--rack-offset with --mechanism focal"),
    (["--mechanism", "trapezoid", "--rack-joint", "0.2", "0.3"], "--rack-joint"),
    (["--mechanism", "rack-and-pinion", "--arm-length", "0.2", "0.1"],
     "--arm-length=0.2 0.1"),
    (["--mechanism", "rack-and-pinion", "--arm-length", "nan", "0.1"],
     "--arm-length=nan"),
    (["--mechanism", "rack-and-pinion", "--rack-joint", "0.2", "0.5"],
     "0 < LO <= HI < 0.5"),
    (["--mechanism", "rack-and-pinion", "--certify-minimax"],
     "--mechanism rack-and-pinion is not supported"),
    (["--mechanism", "rack-and-pinion", "--tolerance", "ISO2768-x"],
     "--tolerance"),
    (["--mechanism", "trapezoid", "--target", "ackermann:80"], "ackermann:100"),
    (["--mechanism", "trapezoid", "--compare"], "--compare"),
    (["--mechanism", "trapezoid", "--minimax-log", "x.json"], "--minimax-log"),
    (["--mechanism", "trapezoid", "--mu-min", "95"], "--mu-min"),
    (["--mechanism", "stroke"], "--mechanism"),
    (["--mechanism", "all", "--max-inner", "85"],
     "--max-inner=85.0 is out of range for the rack and pinion"),
])
def test_bad_input_one_line_exit_2(cli, args, needle):
    rc, text, err = cli(*args)
    assert rc == 2 and text == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], err


def test_subprocess_refusal_as_users_run_it():
    p = subprocess.run([sys.executable, "-m", "kinsym", "design", *CAR,
                        "--mechanism", "rack-and-pinion", "--rack-offset", "0.3",
                        "0.2"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "--rack-offset=0.3 0.2" in lines[0]


@pytest.mark.parametrize("name", M.MECHANISMS[1:])
def test_poses_keep_every_link_length(designs, name):
    """The drawing's and the DXF's lock poses: arms rigid, tie rods of
    constant length, the rack a translation, on both turns."""
    hd = designs[name]
    hp = hd.hardpoints_m
    links = [("K_L", "A_L"), ("K_R", "A_R")] + (
        [("A_L", "R_L"), ("A_R", "R_R"), ("R_L", "R_R")] if "R_L" in hp
        else [("A_L", "A_R")])
    for turn in ("left", "right"):
        js = M.joint_positions(hd, [0.0, MI / 2, MI], turn)
        for u, v in links:
            want = math.dist(hp[u], hp[v])
            for i in range(3):
                assert math.isclose(math.dist(js[u][i], js[v][i]), want,
                                    rel_tol=1e-9), (turn, u, v, i)
        inner = js["delta_L"] if turn == "left" else -js["delta_R"]
        outer = js["delta_R"] if turn == "left" else -js["delta_L"]
        assert list(inner) == pytest.approx([0.0, MI / 2, MI])
        assert 0 < outer[1] < inner[1] and 0 < outer[2] < inner[2]
        if "R_L" in hp:
            assert js["R_L"][2][1] == pytest.approx(hp["R_L"][1])
