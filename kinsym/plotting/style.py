"""kinsym's one house style for every figure.

Plot helpers follow ``plot_<what>(..., ax=None) -> (fig, ax)``. With
``KINSYM_SAVE_FIGS=1`` (set by ``make reproduce``) :func:`save` writes PNG and
SVG copies to ``$KINSYM_FIG_DIR`` (default ``build/figures``).
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib as mpl
import matplotlib.pyplot as plt

__all__ = ["COLORS", "house_style", "new_axes", "save", "finish"]

# Colour-blind-safe cycle (Okabe & Ito), one colour per linkage or root.
COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
          "#F0E442", "#000000"]

_RC = {
    "figure.figsize": (6.4, 4.0),
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "savefig.bbox": "tight",
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": mpl.cycler(color=COLORS),
    "lines.linewidth": 1.6,
    "legend.frameon": False,
}


def house_style() -> None:
    """Apply the house style globally (idempotent)."""
    mpl.rcParams.update(_RC)


def new_axes(ax=None, *, figsize=None, equal: bool = False, projection=None):
    """Return ``(fig, ax)``: the given axes, or fresh ones in the house style."""
    house_style()
    if ax is None:
        fig = plt.figure(figsize=figsize or _RC["figure.figsize"])
        ax = fig.add_subplot(111, projection=projection)
    else:
        fig = ax.figure
    if equal and projection is None:
        ax.set_aspect("equal", adjustable="datalim")
    return fig, ax


def save(fig, name: str) -> list[Path]:
    """Write ``name``.png and .svg when KINSYM_SAVE_FIGS=1; return the paths."""
    if os.environ.get("KINSYM_SAVE_FIGS") != "1":
        return []
    out = Path(os.environ.get("KINSYM_FIG_DIR", "build/figures"))
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{name}.png", out / f"{name}.svg"]
    for p in paths:
        fig.savefig(p)
    return paths


def finish(fig, ax, name: str | None = None):
    """Common last step of every plot helper: save if asked, return (fig, ax)."""
    if name:
        save(fig, name)
    return fig, ax
