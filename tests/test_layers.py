"""The layers of kinsym, read from the real imports (module- and
function-level alike): no cycle between modules or between packages, and no
import that goes up a layer."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests import _imports as imp

LAYER_OF = {pkg: i for i, (_, pkgs) in enumerate(imp.LAYERS) for pkg in pkgs}


def test_every_package_has_a_layer():
    assert set(imp.package_graph()) == set(LAYER_OF)


def test_no_upward_import():
    up = sorted(f"{m} -> {t}" for m, deps in imp.module_graph().items() for t in deps
                if LAYER_OF[imp.package_of(t)] > LAYER_OF[imp.package_of(m)])
    assert up == []


def test_no_package_cycle():
    assert imp.cycles(imp.package_graph()) == []


@pytest.mark.parametrize("prefix", ["kinsym.focal", "kinsym.spherical",
                                    "kinsym.linkage", "kinsym.derived",
                                    "kinsym"])
def test_no_import_cycle(prefix):
    bad = [c for c in imp.cycles(imp.module_graph())
           if any(m.startswith(prefix) for m in c)]
    assert bad == []


def _plant(root: Path, upper: str) -> Path:
    """A two-package kinsym whose fourbar imports plotting inside a function,
    relatively; plotting/b.py holds ``upper``."""
    pkg = root / "kinsym"
    for d in ("fourbar", "plotting"):
        (pkg / d).mkdir(parents=True)
        (pkg / d / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "fourbar" / "a.py").write_text("def f():\n    from ..plotting import b\n")
    (pkg / "plotting" / "b.py").write_text(upper)
    return pkg


def test_the_checks_can_fail(tmp_path):
    """A planted cycle and a planted upward import are seen, including a
    relative import inside a function."""
    pkg = _plant(tmp_path / "cycle", "from kinsym.fourbar.a import f\n")
    assert imp.module_graph(pkg)["kinsym.fourbar.a"] == {"kinsym.plotting.b"}
    assert imp.cycles(imp.module_graph(pkg)) == [{"kinsym.fourbar.a",
                                                  "kinsym.plotting.b"}]
    assert imp.cycles(imp.package_graph(pkg)) == [{"kinsym.fourbar",
                                                   "kinsym.plotting"}]
    pkg = _plant(tmp_path / "up", "")  # only the upward import is left
    g = imp.module_graph(pkg)
    assert imp.cycles(imp.package_graph(pkg)) == []
    assert [(m, t) for m, deps in g.items() for t in deps
            if LAYER_OF[imp.package_of(t)] > LAYER_OF[imp.package_of(m)]] == [
        ("kinsym.fourbar.a", "kinsym.plotting.b")]


def test_the_layer_script_prints_every_package():
    res = subprocess.run([sys.executable, str(imp.ROOT.parent / "scripts" /
                                              "layers.py")],
                         capture_output=True, text=True, check=True)
    names = set(res.stdout.split())
    assert "not in a layer:" not in res.stdout
    for p in imp.package_graph():
        short = p.removeprefix("kinsym.")
        assert {f"{short}/", f"{short}.py", "kinsym/__init__.py"} & names, p
    assert "cli/" in names and "plotting/" in names


def test_readme_layout_lists_every_package():
    """The README's Layout block names every package and top-level module that
    ``scripts/layers.py`` finds (its output is what the block is pasted from)."""
    readme = (Path(imp.ROOT).parent / "README.md").read_text(encoding="utf-8")
    block = re.search(r"## Layout\n.*?```\n(.*?)```", readme, re.S).group(1)
    words = set(re.findall(r"[\w.]+", block.replace("/", " ")))
    missing = sorted(p for p in imp.package_graph()
                     if p.removeprefix("kinsym.") not in words
                     and p.removeprefix("kinsym.") + ".py" not in words
                     and p != "kinsym")
    assert missing == []


def test_the_cli_imports_every_subcommand_plainly():
    """kinsym.cli names each subcommand module in an import statement (so the
    graph above sees the CLI stand over every section) and each of those
    imports is cheap: no section, sympy, numpy or matplotlib until a
    subcommand's parser is built, and then only that subcommand's section."""
    from kinsym.cli import SUBCOMMANDS

    assert {m.__name__ for m in SUBCOMMANDS.values()} <= imp.module_graph()[
        "kinsym.cli"]
    code = (
        "import sys, contextlib, io\n"
        "import kinsym.cli as c\n"
        "heavy = ('sympy', 'numpy', 'matplotlib', 'kinsym.fourbar', "
        "'kinsym.focal', 'kinsym.spherical', 'kinsym.design', 'kinsym.charts', "
        "'kinsym.report', 'kinsym.plotting')\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    c.main(['fourbar', '--help'])\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True,
                         text=True, check=True)
    before, after = res.stdout.splitlines()
    assert before == "[]"
    assert "'kinsym.fourbar'" in after
    for other in ("focal", "spherical", "design", "charts", "report", "plotting"):
        assert f"'kinsym.{other}'" not in after, after
