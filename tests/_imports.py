"""kinsym's import graph, read from the source: the one walker every layer and
cycle test (and ``scripts/layers.py``) uses. Module- and function-level imports
alike; relative imports resolved."""

from __future__ import annotations

import ast
import functools
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "kinsym"

# bottom to top; a package or top-level module imports only its own layer or
# lower ones. Within a layer the package-cycle test orders them.
LAYERS = (
    ("ground", ("kinsym", "kinsym.symbols", "kinsym.errors", "kinsym.cache",
                "kinsym._exprdata", "kinsym.fmt", "kinsym.export",
                "kinsym.jsoninput", "kinsym.progress", "kinsym.angles",
                "kinsym.markdown_table", "kinsym._derived")),
    ("derivations", ("kinsym.derived", "kinsym.linkage", "kinsym.derive_dyad")),
    ("sections", ("kinsym.fourbar", "kinsym.focal", "kinsym.spherical")),
    ("beyond the paper", ("kinsym.design", "kinsym.refine", "kinsym.charts",
                          "kinsym.paper", "kinsym.tolerance",
                          "kinsym.rack", "kinsym.minimax")),
    ("plotting", ("kinsym.plotting",)),
    ("faces", ("kinsym.exports", "kinsym.explorer", "kinsym.report",
               "kinsym.cli", "kinsym.__main__")),
)


@functools.cache
def modules(root: Path = ROOT) -> dict[str, Path]:
    """Dotted module name -> source file, for every module of the package."""
    mods = {}
    for p in sorted(root.rglob("*.py")):
        parts = ("kinsym",) + p.relative_to(root).with_suffix("").parts
        mods[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = p
    return mods


def statements(source: str, pkg: str = "") -> list[tuple[str, tuple[str, ...]]]:
    """(module, names) of every import in ``source``, function-level ones
    included: ``import a.b`` is ("a.b", ()), ``from a import b, c`` is ("a",
    ("b", "c")), a relative one resolved against the package ``pkg``."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out += [(a.name, ()) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            out.append((base, tuple(a.name for a in node.names)))
    return out


def imported(path: Path, module: str, known: dict | None = None) -> set[str]:
    """Every dotted name that ``module`` (read from ``path``) imports.
    ``from a import b`` gives ``a.b`` when that is a module of ``known`` (the
    package's own ``__init__`` is then not an edge), else ``a``."""
    known = modules() if known is None else known
    pkg = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    out = set()
    for base, names in statements(path.read_text(encoding="utf-8"), pkg):
        out |= {f"{base}.{n}" if f"{base}.{n}" in known else base
                for n in names} if names else {base}
    return out


@functools.cache
def module_graph(root: Path = ROOT) -> dict[str, set[str]]:
    """kinsym module -> the kinsym modules it imports."""
    mods = modules(root)
    return {m: {t for t in imported(p, m, mods) if t in mods and t != m}
            for m, p in mods.items()}


def package_of(module: str) -> str:
    """The node a module collapses to: its subpackage (``kinsym.plotting``), or
    the module itself when it sits at the top (``kinsym.cli``, ``kinsym``)."""
    parts = module.split(".")
    return ".".join(parts[:2])


def package_graph(root: Path = ROOT) -> dict[str, set[str]]:
    """Package -> the packages it imports (self-imports dropped)."""
    graph: dict[str, set[str]] = {}
    for m, deps in module_graph(root).items():
        node = package_of(m)
        graph.setdefault(node, set())
        graph[node] |= {package_of(t) for t in deps} - {node}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[set[str]]:
    """Strongly connected components with more than one node."""
    reach = {}
    for m in graph:
        seen, todo = set(), [m]
        while todo:
            for t in graph[todo.pop()] - seen:
                seen.add(t)
                todo.append(t)
        reach[m] = seen
    comps = {frozenset({m} | {t for t in reach[m] if m in reach[t]}) for m in graph}
    return [set(c) for c in comps if len(c) > 1]
