"""Print kinsym's package graph by layer, read from the real imports (the
walker of tests/_imports.py, which the layer tests use): one line per layer
with its packages, then one line per package with the packages it imports.
The README's Layout block is pasted from this output.

    python scripts/layers.py
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

WALKER = Path(__file__).resolve().parents[1] / "tests" / "_imports.py"


def _walker():
    spec = importlib.util.spec_from_file_location("_kinsym_imports", WALKER)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _name(node: str, walker) -> str:
    """``kinsym.fourbar`` -> ``fourbar/``, ``kinsym.cli`` -> ``cli.py``."""
    if node == "kinsym":
        return "kinsym/__init__.py"
    short = node.removeprefix("kinsym.")
    return f"{short}/" if (walker.ROOT / short).is_dir() else f"{short}.py"


def render() -> str:
    """The layers (bottom first) and the arrows between packages; imports of
    the ground floor are summed up as ``ground``."""
    w = _walker()
    graph = w.package_graph()
    ground = set(w.LAYERS[0][1])
    order = [p for _, pkgs in w.LAYERS for p in pkgs]
    width = max(len(title) for title, _ in w.LAYERS) + 2
    lines = [f"{title:<{width}}" + " ".join(_name(p, w) for p in pkgs if p in graph)
             for title, pkgs in w.LAYERS]
    lines.append("")
    for _, pkgs in w.LAYERS[1:]:
        for p in pkgs:
            if p not in graph:
                continue
            up = sorted(graph[p] - ground, key=order.index)
            arrow = [_name(t, w) for t in up] + (["ground"] if graph[p] & ground
                                                 else [])
            lines.append(f"{_name(p, w):<{width}}-> " + " ".join(arrow))
    unplaced = sorted(set(graph) - {p for _, q in w.LAYERS for p in q})
    if unplaced:
        lines.append("not in a layer: " + " ".join(unplaced))
    return "\n".join(lines)


if __name__ == "__main__":
    print(render())
