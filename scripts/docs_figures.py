"""``make figures``: write the README's pictures into docs/ and their manifest.

    python scripts/docs_figures.py [OUT_DIR]      # default docs/

Each picture is drawn by the same plotting function the CLI and the notebooks
use, from fixed inputs (:data:`FIGURES`), and ``OUT_DIR/figures.json`` records
every picture's manifest (titles, labels, legend texts and quantised data;
:mod:`kinsym.plotting.manifest`). ``tests/test_docs_figures.py`` redraws each
figure and compares its manifest with the committed one, so a picture that no
longer matches what the code draws fails the tests. Files are written beside
their target and renamed into place.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
MANIFEST = "figures.json"
DPI = 110  # on-screen size in the README; a few tens of KB each
GIF = {"frames": 24, "dpi": 60}
# name -> what it shows (the inputs are in the functions below)
FIGURES = {
    "design.png": "kinsym design --wheelbase 2.6 --track 1.2 --max-inner 45",
    "design.gif": "the same design, the four-bar and the six-bar moving",
    "chart.png": "kinsym chart --rho 0.3:0.8:26 --max-inner 30:50:21, max_err",
    "explorer.png": "the explorer panel at rho 0.46, phi1 in [-40, 31.1918], n 40",
}


def _design():
    from kinsym.design import design_vehicle

    return design_vehicle(2.6, 1.2, 45.0)


def draw(name: str, design=None):
    """The figure ``name`` of :data:`FIGURES` (a matplotlib Figure; for the GIF,
    the manifest of its first frame)."""
    if name == "design.png":
        from kinsym.plotting.design import plot_design

        return plot_design(design or _design(), name=None)[0]
    if name == "design.gif":
        from kinsym.plotting.design import design_animation_manifest

        return design_animation_manifest(design or _design())
    if name == "chart.png":
        from kinsym.charts import design_chart
        from kinsym.plotting.charts import plot_design_chart

        chart = design_chart(np.linspace(0.3, 0.8, 26), np.linspace(30.0, 50.0, 21),
                             n=40)
        return plot_design_chart(chart, "max_err")[0]
    if name == "explorer.png":
        from kinsym.explorer import explore
        from kinsym.explorer.panel import plot_explorer

        return plot_explorer(explore(0.46, -40.0, 31.1918, 40, draw=False))[0]
    raise KeyError(f"figure={name!r} is unknown; allowed: {', '.join(FIGURES)}")


def manifests() -> dict[str, dict]:
    """Every figure's manifest as the current code draws it (nothing written)."""
    from kinsym.plotting.manifest import figure_manifest

    design = _design()
    out = {}
    for name in FIGURES:
        fig = draw(name, design)
        if isinstance(fig, dict):
            out[name] = fig
        else:
            out[name] = figure_manifest(fig)
            plt.close(fig)
    return out


def _shrink(path: Path) -> None:
    """The PNG as a 256-colour palette image when smaller (scripts/notebooks.py
    does the same to the notebooks' figures)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "kinsym_notebooks_script", Path(__file__).with_name("notebooks.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    path.write_bytes(mod.shrink_png(path.read_bytes()))


def _replace(tmp: Path, dst: Path) -> Path:
    os.replace(tmp, dst)
    return dst


def main(out: Path) -> list[Path]:
    from kinsym.plotting.design import design_animation
    from kinsym.plotting.manifest import figure_manifest

    out.mkdir(parents=True, exist_ok=True)
    design = _design()
    paths, record = [], {}
    for name, what in FIGURES.items():
        dst = out / name
        tmp = out / f".{name}.tmp{dst.suffix}"
        if name.endswith(".gif"):
            anim = design_animation(design, tmp, **GIF)
            manifest = anim.manifest
        else:
            fig = draw(name, design)
            fig.savefig(tmp, dpi=DPI, bbox_inches="tight")
            _shrink(tmp)
            manifest = figure_manifest(fig)
            plt.close(fig)
        paths.append(_replace(tmp, dst))
        record[name] = {"shows": what, "manifest": manifest}
    tmp = out / f".{MANIFEST}.tmp"
    tmp.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n",
                   encoding="utf-8")
    paths.append(_replace(tmp, out / MANIFEST))
    return paths


if __name__ == "__main__":
    for p in main(Path(sys.argv[1]) if len(sys.argv) > 1 else DOCS):
        print(f"wrote {p} ({p.stat().st_size // 1024} KiB)")
