"""Each rule is written in one place: the angle wrap, Dudita's range, the
spherical joint axes, the notebook runner, the Markdown table writer, and the
sections' public APIs that the beyond-the-paper packages build on."""

from __future__ import annotations

import ast
import importlib.util
import math
import re
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
PKG = REPO / "kinsym"
SECTIONS = ("fourbar", "focal", "spherical")


def _rel(p: Path) -> str:
    return p.relative_to(REPO).as_posix()


def _trees(root: Path):
    for p in sorted(root.rglob("*.py")):
        yield p, ast.parse(p.read_text(encoding="utf-8"), str(p))


# --- the angle wrap -------------------------------------------------------------

# fourbar/structural.py keeps its own rint form (to [-pi, pi], 3x faster than %):
# the one wrap still outside kinsym.angles.
OTHER_WRAPS = {"kinsym/fourbar/structural.py"}


def test_one_angle_wrap():
    from kinsym.angles import wrap
    from kinsym.spherical import position

    defs = {_rel(p) for p, tree in _trees(PKG) for n in ast.walk(tree)
            if isinstance(n, ast.FunctionDef) and n.name.lstrip("_") == "wrap"
            and _rel(p) != "kinsym/plotting/style.py"}  # a text-line wrapper
    assert defs == {"kinsym/angles.py"} | OTHER_WRAPS
    assert position.wrap is wrap
    x = np.array([-3 * math.pi, -math.pi, -1.0, 0.0, math.pi, 7.0, 1e3])
    w = wrap(x)
    assert np.all((w >= -math.pi) & (w < math.pi))
    assert np.allclose(np.exp(1j * w), np.exp(1j * x), atol=1e-12)
    assert wrap(math.pi) == -math.pi and wrap(0.5) == 0.5


# --- Dudita's range ------------------------------------------------------------

def test_dudita_range_is_typed_only_with_the_printed_numbers():
    from kinsym.fourbar.paper import DUDITA

    hi = DUDITA["phi1_deg"][1]
    # a float literal is code, never a docstring: docstring examples may print it
    typed = {_rel(p) for p, tree in _trees(PKG) for n in ast.walk(tree)
             if isinstance(n, ast.Constant) and type(n.value) is float
             and n.value == hi}
    assert typed == {"kinsym/fourbar/printed.py"}


def test_dudita_defaults_read_from_the_paper():
    from kinsym.cli import fourbar as cli
    from kinsym.explorer import DEFAULTS
    from kinsym.fourbar.paper import DUDITA
    from kinsym.plotting.focal import plot_focal_strip

    assert (DEFAULTS["rho"], (DEFAULTS["lo"], DEFAULTS["hi"]), DEFAULTS["n"]) == (
        DUDITA["rho"], DUDITA["phi1_deg"], DUDITA["n"])
    import argparse

    p = argparse.ArgumentParser()
    cli.register(p.add_subparsers())
    args = p.parse_args(["fourbar", "--rho", "0.5"])
    assert tuple(args.phi1) == DUDITA["phi1_deg"] and args.n == DUDITA["n"]
    strip = plot_focal_strip.__defaults__[0]
    assert (strip[0], strip[-1]) == DUDITA["phi1_deg"]
    from kinsym.fourbar import synthesize

    default, given = synthesize(0.46, digits=None), synthesize(
        0.46, DUDITA["phi1_deg"], digits=None)
    assert (default.problem.lo_deg, default.problem.hi_deg) == DUDITA["phi1_deg"]
    assert [c.y for c in default.critical_points] == [c.y for c in
                                                      given.critical_points]


# --- the spherical joint axes ---------------------------------------------------

def test_quality_axes_are_the_derived_unit_vectors():
    """quality.axes against the sympy unit vectors of derivation Step 1,
    evaluated by substitution (no lambdify) at a generic configuration."""
    from kinsym.spherical import derive_io as d
    from kinsym.spherical.quality import axes
    from kinsym.spherical.synthesis import SphericalLinkage

    L = SphericalLinkage(0.31, 0.52, 0.73, 0.44, 0.9, -1.2)
    Th, Ga = np.array([0.1, 1.3, -2.0]), np.array([0.7, -0.4, 2.9])
    ax = axes(L, Th, Ga)
    uv = d.unit_vectors()
    for i in range(Th.size):
        at = {d.Th: Th[i], d.Ga: Ga[i], **dict(zip(d.ALPHAS, L.alphas, strict=True))}
        for ours, theirs in (("T", "eT"), ("W", "eW"), ("U", "u"), ("V", "v")):
            ref = np.array([float(c.evalf(subs=at)) for c in uv[theirs]])
            assert ax[ours][i] == pytest.approx(ref, abs=1e-14), ours
    assert np.allclose(np.linalg.norm(ax["V"], axis=-1), 1.0)
    assert axes(L, 0.2, 0.3)["T"].shape == (3,)
    assert axes(L, Th, 0.0)["W"].shape == (3, 3)


# --- the notebook runner --------------------------------------------------------

def _notebooks_script():
    spec = importlib.util.spec_from_file_location(
        "kinsym_notebooks_one_rule", REPO / "scripts" / "notebooks.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_make_notebooks_runs_through_the_one_runner(monkeypatch, tmp_path):
    from kinsym.report import reproduce

    calls = []

    def fake(src, dst, fig_dir=None, **kw):
        calls.append((src, dst, fig_dir, kw))
        return reproduce.NotebookRun(src.name, src, dst, ok=True)

    monkeypatch.setattr(reproduce, "run_notebook", fake)
    script = _notebooks_script()
    nb = tmp_path / "01-x.ipynb"
    run = script.execute(nb, timeout=7)
    assert run.ok
    ((src, dst, fig_dir, kw),) = calls
    assert src == dst == nb and fig_dir is None
    assert kw["in_place"] and kw["kernel"] == script.KERNEL
    assert kw["timeout"] == 7 and kw["record_timing"] is False
    assert kw["write"] is script.write
    assert kw["env"]["MPLBACKEND"] == script.INLINE
    assert kw["env"]["KINSYM_SAVE_FIGS"] is None
    assert script.find([]) == reproduce.find_notebooks(REPO / "notebooks")
    assert "NotebookClient" not in (REPO / "scripts" / "notebooks.py").read_text()


# --- the Markdown table writer --------------------------------------------------

def test_one_markdown_table_writer():
    """Every Markdown table row of kinsym and the benchmarks comes from
    kinsym.markdown_table."""
    files = [*PKG.rglob("*.py"), *(REPO / "benchmarks").glob("*.py")]
    for p in files:
        if p.name == "markdown_table.py":
            continue
        text = p.read_text(encoding="utf-8")
        assert not re.search(r"""["']\|-{3}""", text), p
        assert not re.search(r"""f?["']\| \{""", text), p
    assert not (PKG / "report" / "tables.py").exists()


# --- the sections' public APIs --------------------------------------------------

BEYOND = ("design", "refine", "charts", "explorer")
def _private_section_imports() -> set[tuple[str, str]]:
    """(file, module) for every import, function-level ones included (the one
    walker, tests/_imports.py), of a section's module other than its package
    and its printed numbers (paper), or of a private name through the package."""
    from tests import _imports as imp

    mods = imp.modules(PKG)
    out = set()
    for m, p in mods.items():
        if (m.split(".") + [""])[1] not in BEYOND:
            continue
        for t in imp.imported(p, m, mods):
            parts = t.split(".")
            if parts[0] == "kinsym" and len(parts) > 2 and parts[1] in SECTIONS \
                    and parts[2] != "paper":
                out.add((_rel(p), t))
        for n in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if isinstance(n, ast.ImportFrom) and n.module in {
                    f"kinsym.{s}" for s in SECTIONS}:
                out |= {(_rel(p), f"{n.module}.{a.name}") for a in n.names
                        if a.name.startswith("_")}
    return out


def test_beyond_the_paper_imports_only_public_section_apis():
    found = _private_section_imports()
    for internal in ("kinsym.fourbar.kernels", "kinsym.fourbar.structural",
                     "kinsym.fourbar.engine", "kinsym.focal.position"):
        assert not [f for f, m in found if m == internal], internal
    assert found == set()


def test_public_reexports_are_the_section_functions():
    import kinsym.fourbar as fb
    from kinsym.fourbar import kernels, structural

    assert fb.fourbar_kernels is kernels.kernels
    assert fb.structural_error is structural.structural_error
    assert isinstance(fb.kernels, type(math))  # the submodule stays reachable
    for name in fb.__all__:
        assert hasattr(fb, name), name
    import kinsym.spherical as sph
    from kinsym.fourbar import derivation, derive_freudenstein, derive_steering
    from kinsym.spherical import kernels as sk

    assert fb.f_xy is derive_freudenstein.f_xy
    assert fb.steering_condition is derive_steering.steering_condition
    assert fb.steering_reference is derivation.steering_reference
    assert fb.BATCH_REASONS is fb.batch.REASONS
    assert sph.spherical_kernels is sk.kernels
    with pytest.raises(AttributeError, match="no_such_name"):
        fb.no_such_name  # noqa: B018
