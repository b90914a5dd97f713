"""The report's sections: Table 1's e_rms reading, Fahey & Huston's 0.7 deg,
Sec. 4's transmission quality, and the layering around them."""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import kinsym
from kinsym.cli import main
from kinsym.fourbar import paper
from kinsym.fourbar.structural import structural_error
from kinsym.spherical import io_pairs, quality, synthesize
from kinsym.spherical.synthesis import SphericalLinkage, transmission_quality
from tests import _imports as imp

ROOT = Path(kinsym.__file__).parent
D = paper.DUDITA


# ------------------------------------------------------------ Table 1, e_rms


def test_printed_linkage_path_agrees_with_structural_error():
    """The dyad path (printed lengths) equals kinsym's loop closure (x, y) on a
    linkage whose lengths satisfy eq. (6)."""
    x, y = 3.6218, 1.2529
    row = {"a2": math.hypot(x, y), "a3": 1 - 2 * x,
           "beta": math.degrees(math.atan2(x, y))}
    e1 = paper.printed_linkage_error(row["a2"], row["a3"], row["beta"], D["rho"],
                                     *D["phi1_deg"], D["n"])
    e2 = np.degrees(structural_error(x, y, D["rho"], *D["phi1_deg"],
                                     n_eval=D["n"]).error)
    assert np.max(np.abs(e1 - e2)) < 1e-10


def test_erms_candidate_reading():
    sums = [paper.erms_sum_of_squares(t) for t in paper.TABLE1[:3]]
    # the sum of squares over the 40 points (deg^2), Table 1 as printed
    assert sums == pytest.approx([0.1745, 0.0810, 0.0029], abs=6e-5)
    assert [round(v, 2) for v in sums[:2]] == [0.17, 0.08]  # to the printed digits
    lo, hi = paper.erms_rounding_range(paper.TABLE1[2])
    assert lo < sums[2] < hi and lo < 0.01 < hi and hi / lo > 20
    for t, v in zip(paper.TABLE1[:2], sums[:2], strict=True):
        lo, hi = paper.erms_rounding_range(t)
        assert lo < v < hi and hi - lo < 0.06


def test_erms_linear_measures_cannot_give_the_printed_ratio():
    res = paper.dudita(digits=None)
    cps = sorted(res.critical_points, key=lambda c: -c.y)
    d = [paper.erms_definitions(c.x, c.y, D["rho"], *D["phi1_deg"], D["n"])
         for c in cps[:2]]
    for name in d[0]:
        if "deg)" in name and "^2" not in name:  # linear in degrees
            assert 1.3 < d[0][name] / d[1][name] < 1.6, name
    sq = paper.ERMS_CANDIDATE
    assert 2.0 < d[0][sq] / d[1][sq] < 2.5  # printed 0.17 / 0.08 = 2.1


def test_fahey_huston_nearest_reading():
    R = paper.fahey_huston_readings()
    base = [r for r in R if r["data"] == "n = 40"]
    glob = next(r for r in base if r["global"])
    assert glob["max_sub"] < 0.1 and glob["max_full"] < 0.2
    saddle = next(r for r in base if r["kind"] == "saddle"
                  and abs(r["beta_deg"] - 51.1) < 0.5)
    assert 0.74 < saddle["max_full"] < 0.77
    # no minimum under any variant gives 0.7 deg over [-60, 0]
    assert all(abs(r["max_sub"] - 0.7) > 0.2 for r in R if r["kind"] == "minimum")


# ------------------------------------------------- Sec. 4 transmission quality


@pytest.fixture(scope="module")
def table2():
    return synthesize(50, -80, pairs=io_pairs())


def test_quality_two_paths(table2):
    # closed form (derivation Step 6) vs the angle between arcs at V
    assert quality.mean_sin2_at_V(table2) == pytest.approx(table2.quality, abs=1e-7)


def test_quality_alternatives(table2):
    alt = quality.alternatives(table2)
    assert list(alt) == list(quality.CONVENTIONS)
    assert alt[quality.PRIMARY] == table2.quality
    assert all(0 < v <= 1 for v in alt.values())
    # the sign slip is the printed value's nearest reading, and still above it
    assert alt["pi_minus_theta_dtheta"] > paper.TABLE2["quality"] > table2.quality


def test_sign_slip_is_not_the_geometry_of_34(table2):
    ev = quality.slip_evidence(table2)
    assert ev["closure"] < 1e-12  # the axes are the linkage of (34)
    assert ev["diagonal_deg"] > 5  # the slip uses another arc U-W
    assert ev["mirror_quality"] == pytest.approx(
        quality.alternatives(table2)["pi_minus_theta_dtheta"], abs=1e-12)
    assert ev["mirror_residual"] > 0.1  # the mirror linkage is another motion


def test_quality_invariant_under_equivalent_linkage(table2):
    """gamma0 + pi with supplementary alpha3, alpha4 is the same linkage."""
    L = table2.linkage
    twin = SphericalLinkage(L.alpha1, L.alpha2, math.pi - L.alpha3,
                            math.pi - L.alpha4, L.theta0, L.gamma0 + math.pi)
    Th = table2.pairs.total_input(L.theta0)
    q = transmission_quality(twin, float(Th.min()), float(Th.max()))
    assert q == pytest.approx(table2.quality, abs=1e-12)


@pytest.mark.parametrize("extra", [[], ["--n", "12"]])
def test_cli_json_alternatives(capsys, extra):
    assert main(["spherical", "--json", *extra]) == 0
    out = json.loads(capsys.readouterr().out)
    alt = out["transmission_quality_alternatives"]
    assert set(alt) == set(quality.CONVENTIONS)
    assert alt["mu_V_dtheta"] == out["transmission_quality"]
    assert all(isinstance(v, float) and math.isfinite(v) for v in alt.values())


# ------------------------------------------------------------ report records


def test_fourbar_rows():
    from kinsym.paper import sec2_rows as fourbar

    rows = {c.quantity: c for c in fourbar.comparisons()}
    cand = [rows[f"linkage {i}: e_rms candidate: sum of e_i^2, Table 1 dimensions "
                 "as printed"] for i in (1, 2, 3)]
    assert [c.verdict for c in cand] == ["match", "match", "differs"]
    assert "within rounding, not a reproduction" in cand[2].note
    near = next(c for q, c in rows.items() if q.startswith("nearest reading"))
    assert near.verdict == "differs" and "not a match" in near.note
    # the data note's stated spread agrees with the rows that cite it
    data = fourbar.assumptions()[0]
    stated = float(re.search(r"and ([\d.]+) % in the roots", data).group(1))
    worst = max(abs(c.difference / c.paper) * 100 for q, c in rows.items()
                if q.startswith(("linkage 1", "linkage 2", "linkage 3"))
                and "kinsym data" in q)
    assert worst == pytest.approx(stated, abs=0.006)
    assert all(data in c.cites for q, c in rows.items() if "kinsym data" in q)


def test_spherical_rows_and_erratum():
    from kinsym.paper import sec4_rows as spherical

    rows = spherical.comparisons()
    q = [c for c in rows if c.quantity.startswith("transmission quality")]
    assert len(q) == 4 and all(c.verdict == "differs" for c in q)
    assert all(c.note and c.cites for c in q)
    (es4,) = [e for e in spherical.errata() if e.id == "E-S4"]
    assert "pi - theta" in es4.evidence and "mirror" in es4.evidence
    assert "common angle" in es4.evidence


# ------------------------------------------------------------------ layering

DOMAIN = ("fourbar", "focal", "spherical", "paper")
GROUND = ("symbols.py", "cache.py", "errors.py", "angles.py", "markdown_table.py")


def _imports(path: Path) -> set[str]:
    """What the module at ``path`` imports (the one walker: tests/_imports.py)."""
    mods = imp.modules(ROOT)
    return imp.imported(path, next(m for m, p in mods.items() if p == path), mods)


def test_domain_imports_neither_report_nor_plotting():
    files = [p for d in DOMAIN for p in (ROOT / d).glob("*.py")]  # CLI: kinsym/cli/
    files += [ROOT / g for g in GROUND]
    bad = {str(p.relative_to(ROOT)): sorted(m for m in _imports(p) if m.startswith(
        ("kinsym.report", "kinsym.plotting"))) for p in files}
    assert {k: v for k, v in bad.items() if v} == {}


def test_alternatives_without_a_full_motion(table2):
    """A drive that cannot follow the whole input range: the readings that
    need the motion are left out, never NaN."""
    import dataclasses

    L = table2.linkage
    broken = dataclasses.replace(
        table2, linkage=SphericalLinkage(L.alpha1, L.alpha2, math.radians(1.0),
                                         L.alpha4, L.theta0, L.gamma0))
    alt = quality.alternatives(broken)
    assert set(alt) == {"mu_V_dtheta", "pi_minus_theta_dtheta"}
    assert all(math.isfinite(v) for v in alt.values())


def test_audits_are_domain_not_report():
    """The audits live in kinsym.paper (below plotting and the report); the
    report package computes no search of its own."""
    files = list((ROOT / "paper").glob("*.py"))
    assert files
    for p in files:
        assert not {m for m in _imports(p) if m.startswith(
            ("kinsym.report", "kinsym.plotting"))}, p
    for p in (ROOT / "report").rglob("*.py"):
        mods = _imports(p)
        assert not {m for m in mods if m.startswith("scipy")}, p
        text = p.read_text(encoding="utf-8")
        for word in ("np.arange(", "minimize_scalar(", "optimize_offsets(", "dudita(",
                     "fahey_huston("):
            assert word not in text, (p, word)


def _notebook_code(path: Path) -> str:
    nb = json.loads(path.read_text(encoding="utf-8"))
    return "\n".join("".join(c["source"]) for c in nb["cells"]
                     if c["cell_type"] == "code")


NOTEBOOKS = sorted((ROOT.parent / "notebooks").glob("[0-9][0-9]-*.ipynb"))


def test_notebooks_read_the_domain_not_the_report():
    """Every kinsym name a notebook imports exists, none is the report's
    (the report presents the notebooks), and notebook 03's audit keys are
    the audit's."""
    from kinsym.paper import sec2
    from tests._imports import statements

    assert NOTEBOOKS
    for path in NOTEBOOKS:
        for module, names in statements(_notebook_code(path)):
            if module.split(".")[0] != "kinsym":
                continue
            assert not module.startswith("kinsym.report"), path.name
            mod = importlib.import_module(module)
            for name in names:
                assert hasattr(mod, name) or importlib.util.find_spec(
                    f"{module}.{name}"), (path.name, module, name)
    code = _notebook_code(ROOT.parent / "notebooks" / "03-numerical-examples.ipynb")
    used = set(re.findall(r'\bA\["(\w+)"\]', code))
    assert used and used <= set(sec2.audit().as_dict())


# ------------------------------------------------------- the report as built


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The report built from the committed (executed) notebooks."""
    from kinsym.report import build

    res = build.write_report(tmp_path_factory.mktemp("report"),
                             notebooks=NOTEBOOKS)
    return res, res.markdown.read_text(encoding="utf-8")


def _fig(res, paper_figure="", text=""):
    return next(f for c in res.chapters for f in c.figures
                if f.paper_figure == paper_figure and text in f.caption)


def _row(md: str, quantity: str) -> str:
    return next(L for L in md.splitlines() if L.startswith("| <a id=")
                and f"| {quantity} |" in L)


@pytest.mark.slow
def test_every_section_builds_and_every_figure_is_shown_once_with_its_caption(
        built):
    """Each figure a notebook displays is in the report once (a repeat refers
    to it), in its own file, with a caption that names its legend entries."""
    from kinsym.plotting.manifest import MIME
    from kinsym.report.chapters import caption, plain

    res, md = built
    assert {s.number: s.error for s in res.sections if s.status != "ok"} == {}
    shown = {}
    for path in NOTEBOOKS:
        for c in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            for o in c.get("outputs", []):
                m = o.get("data", {}).get(MIME)
                if m is not None:
                    shown[json.dumps(m, sort_keys=True)] = m
    figs = [f for c in res.chapters for f in c.figures]
    assert len(figs) == len(shown) and len(figs) >= 20
    for f in figs:
        assert md.count(f"](figures/report/{f.path.name})") == 1
        assert md.count(f"*{f.label} (") == 1
    digests = [hashlib.sha256(f.path.read_bytes()).hexdigest() for f in figs]
    assert len(set(digests)) == len(digests)
    for m in shown.values():
        f = next(f for f in figs if f.caption == caption(m))
        for ax in m["axes"]:
            assert all(plain(t) in f.caption for t in ax["legend"]), f.label


@pytest.mark.slow
def test_captions_name_exactly_what_is_drawn(built):
    res, md = built
    f = _fig(res, "Fig. 4")  # Table 1's linkages 1-3
    assert set(re.findall(r"#\d+", f.caption)) == {"#0", "#1", "#2"}
    assert f.label.startswith("Figure 3.")
    f = _fig(res, "", "joint axes on the unit sphere")  # the three inputs drawn
    assert len(re.findall(r"ϑ = [-\d.]+°", f.caption)) == 3
    f = _fig(res, "", "DQ vs four-bar DC angle")
    assert "|θ2 - σ2|" in f.caption and "phi2" not in f.caption
    f = _fig(res, "Fig. 12")  # phi1 is the left wheel
    assert "left-wheel angle φ1" in f.caption.lower() and "inner" not in f.caption
    for fig, text in (("Fig. 6", "ρ = 0.6"), ("Fig. 11", "paper 0.83"),
                      ("Fig. 15", "Table 2"), ("Fig. 16", "offsets optimised"),
                      ("Fig. 10", "Extreme positions")):
        assert text in _fig(res, fig).caption, fig


@pytest.mark.slow
def test_built_report_prints_counts_flags_and_no_negative_zero(built):
    _, md = built
    md = md.split("\n## Errata\n", 1)[0]  # the records, not the notebooks' prints
    assert "| 4 | 4 | 0 |" in _row(md, "number of real roots of the octic")
    assert "| yes | yes | same |" in _row(md, "input is a crank")
    assert "| yes | no | opposite |" in _row(md, "output is a crank")
    assert "(-0.00031 %)" in _row(md, "lambda (chosen root)")
    assert "| 30 | 30.00 | 0 |" in _row(md, "varphi1 of equilateral general form "
                                          "(deg)")
    for bad in ("-0.000 %", "+0.000 %", "4.00 |", "1.00 |", "| -0.00 |", "True",
                "False"):
        assert bad not in md, bad
    # round-off is printed as 0 or as a bound (E1 quotes 1e-15 in words)
    assert not re.search(r"\de-1[3-9]", md.replace("vanishes to 1e-15", ""))
    assert "| 0.0000000000 | 0.000000000000 | 0 |" in _row(
        md, "six-bar vs four-bar IO deviation (deg)")


@pytest.mark.slow
def test_built_report_headline_contents_and_links(built):
    res, md = built
    secs = res.sections
    head, rest = md.split("\n## Contents\n", 1)
    n = sum(len(s.comparisons) for s in secs)
    v = [c.verdict for s in secs for c in s.comparisons]
    assert (f"Of the {n} numbers compared with the paper, {v.count('match')} "
            "reproduce") in head
    assert f"| **total** |  | {n} | {v.count('match')} | {v.count('close')} | " \
        f"{v.count('differs')} |" in head
    assert "Every number of [Sec. 3](#sec-3) matches." in head
    toc = rest.split("\n## ", 1)[0]
    for s in secs:
        assert f"(#sec-{s.number})" in toc
    assert [c.anchor for c in res.chapters] == [f"nb-{p.name[:2]}"
                                                for p in NOTEBOOKS]
    for c in res.chapters:
        assert f"(#{c.anchor})" in toc and f'<a id="{c.anchor}"></a>' in md
    targets = set(re.findall(r"\]\(#([\w-]+)\)", md))
    anchors = set(re.findall(r'<a id="([\w-]+)"></a>', md))
    assert targets <= anchors, targets - anchors
    diffs = md.split("\n## Differences and their explanations\n", 1)[1].split(
        "\n## ", 1)[0]
    assert "| " not in diffs and len(diffs.splitlines()) < 40  # links, no copy


@pytest.mark.slow
def test_the_design_chapter_states_its_vehicle(built):
    """The vehicle design is notebook 06's chapter: its vehicle, the links of
    what gets built in mm and the design figure."""
    res, md = built
    ch = next(c for c in res.chapters if c.name.startswith("06-"))
    assert "Wheelbase 2.6 m, kingpin track 1.5 m, maximum inner-wheel angle 40 " \
        "deg" in ch.markdown
    assert "kinsym design" in ch.markdown
    assert re.search(r"AD \(track\)\s+1500\.0 mm", ch.markdown)
    assert any("wheelbase 2.6 m, track 1.5 m" in f.caption for f in ch.figures)
    assert any("Ackermann" in f.caption for f in ch.figures)
