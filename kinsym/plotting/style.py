"""kinsym's one house style for every figure.

Plot helpers follow ``plot_<what>(..., ax=None) -> (fig, ax)``. With
``KINSYM_SAVE_FIGS=1`` (set by ``make reproduce``) :func:`save` writes a 200 dpi
PNG and an SVG to ``$KINSYM_FIG_DIR`` (default ``build/figures``).

The pieces every figure shares:

- :data:`COLORS`, and :func:`cp_color` -- one fixed colour per critical-point
  index (#0 has the same colour in every figure);
- :data:`SYMBOLS` and :func:`label` -- the paper's symbols written one way
  (``label("phi1", "deg")`` gives φ1 [deg]; units always in square brackets);
- :func:`fit_title` -- a title wrapped at its commas and shrunk until it fits
  over its axes;
- :func:`figure_problems` -- what a reader would trip over (an axis without a
  label, overlapping text, text cut off at the figure edge), for tests.
"""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import matplotlib as mpl
import matplotlib.pyplot as plt

__all__ = ["COLORS", "SYMBOLS", "PNG_DPI", "house_style", "new_axes", "save",
           "finish", "cp_color", "label", "sym", "fit_title", "figure_problems"]

# Colour-blind-safe cycle (Okabe & Ito), one colour per linkage or root.
COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
          "#F0E442", "#000000"]

PNG_DPI = 200  # written figures; the on-screen (notebook) dpi is figure.dpi

# The paper's symbols, one spelling each (matplotlib mathtext).
SYMBOLS = {
    "phi1": r"$\varphi_1$", "phi2": r"$\varphi_2$", "theta": r"$\vartheta$",
    "gamma": r"$\gamma$", "rho": r"$\rho$", "beta": r"$\beta$",
    "kappa": r"$\kappa$", "lambda": r"$\lambda$", "mu": r"$\mu$",
    "theta2": r"$\theta_2$", "sigma2": r"$\sigma_2$", "x": r"$x$", "y": r"$y$",
    "z": r"$z$", "s": r"$s$", "n": r"$n$", "a1": r"$a_1$", "b": r"$b$",
    "Q": r"$Q$", "Q_l": r"$Q_l$", "Q_r": r"$Q_r$",
    "varphi1": r"$\varphi_1'$", "varphi2": r"$\varphi_2'$",
}

_RC = {
    "figure.figsize": (6.4, 4.0),
    "figure.dpi": 100,  # inline notebook figures: modest size
    "savefig.dpi": PNG_DPI,
    "savefig.bbox": "tight",
    "svg.hashsalt": "kinsym",  # reproducible SVG ids
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "legend.fontsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": mpl.cycler(color=COLORS),
    "lines.linewidth": 1.6,
    "legend.frameon": False,
}


def house_style() -> None:
    """Apply the house style globally (idempotent); in IPython, also attach
    each displayed figure's manifest (:mod:`kinsym.plotting.manifest`)."""
    from kinsym.plotting.manifest import register_ipython

    mpl.rcParams.update(_RC)
    register_ipython()


def cp_color(index: int) -> str:
    """The colour of critical point ``index`` in every figure (0-based, as in
    ``result.critical_points``)."""
    return COLORS[int(index) % len(COLORS)]


def sym(name: str) -> str:
    """The paper's symbol ``name`` ('phi1', 'theta', 'gamma', ...) in mathtext;
    an unknown name is returned as is."""
    return SYMBOLS.get(name, name)


def label(quantity: str, unit: str | None = None) -> str:
    """Axis label in the house style: ``label("phi1", "deg")`` -> φ1 [deg];
    ``label("structural error", "deg")`` -> structural error [deg]. Known
    symbols (:data:`SYMBOLS`) are written as the paper writes them; ``unit``
    "-" marks a dimensionless quantity."""
    text = sym(quantity)
    return f"{text} [{unit}]" if unit else text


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
    house_style()  # again: the first figure may have started the inline backend
    return fig, ax


def _renderer(fig):
    try:
        return fig.canvas.get_renderer()
    except AttributeError:  # a canvas without a renderer (rare backends)
        return None


def fit_title(ax, text: str, *, min_size: float = 7.0, width: float = 0.98,
              **kw):
    """Set ``text`` as the title of ``ax`` so that it fits over the axes: first
    wrapped at ", " into up to three lines, then shrunk down to ``min_size``
    points. ``width`` is the allowed fraction of the axes' width."""
    size = kw.pop("fontsize", mpl.rcParams["axes.titlesize"])
    if isinstance(size, str):
        size = mpl.font_manager.FontProperties(size=size).get_size_in_points()
    t = ax.set_title(text, fontsize=size, **kw)
    r = _renderer(ax.figure)
    if r is None:
        return t
    room = width * ax.get_window_extent(r).width

    def fits() -> bool:
        return t.get_window_extent(r).width <= room

    if fits():
        return t
    parts = text.split(", ")

    def wrap(lines: int) -> None:
        per = -(-len(parts) // lines)
        t.set_text("\n".join(", ".join(parts[i:i + per])
                             for i in range(0, len(parts), per)))

    for lines in range(2, min(3, len(parts)) + 1):
        wrap(lines)
        if fits():
            return t
    if len(parts) == 1:
        t.set_text(textwrap.fill(text, max(20, len(text) // 2 + 1)))
    while not fits() and size > min_size:
        size -= 0.5
        t.set_fontsize(size)
    if not fits() and len(parts) > 3:  # last resort: one line per part
        wrap(len(parts))
    return t


def save(fig, name: str) -> list[Path]:
    """Write ``name``.png (200 dpi) and .svg when KINSYM_SAVE_FIGS=1; return
    the paths."""
    if os.environ.get("KINSYM_SAVE_FIGS") != "1":
        return []
    out = Path(os.environ.get("KINSYM_FIG_DIR", "build/figures"))
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{name}.png", out / f"{name}.svg"]
    fig.savefig(paths[0], dpi=PNG_DPI, bbox_inches="tight")
    fig.savefig(paths[1], bbox_inches="tight", metadata={"Date": None})
    return paths


def finish(fig, ax, name: str | None = None):
    """Common last step of every plot helper: save if asked, return (fig, ax).
    In IPython it (re)attaches the manifest formatter: the inline backend
    drops every Figure formatter when it starts with the first figure."""
    from kinsym.plotting.manifest import register_ipython

    register_ipython()
    if name:
        save(fig, name)
    return fig, ax


# ------------------------------------------------------------------ checks


def _is_colorbar(ax) -> bool:
    return ax.get_label() == "<colorbar>"


def _hidden_tick_labels(fig) -> set[int]:
    """ids of tick labels whose tick lies outside the view (never drawn)."""
    hidden: set[int] = set()
    for ax in fig.axes:
        for axis in (getattr(ax, n) for n in ("xaxis", "yaxis", "zaxis")
                     if hasattr(ax, n)):
            lo, hi = sorted(axis.get_view_interval())
            tol = 1e-9 * max(1.0, abs(hi - lo))
            for ticks, locs in ((axis.get_major_ticks(), axis.get_majorticklocs()),
                                (axis.get_minor_ticks(), axis.get_minorticklocs())):
                for tick, loc in zip(ticks, locs, strict=False):
                    if not lo - tol <= loc <= hi + tol:
                        hidden.update({id(tick.label1), id(tick.label2)})
    return hidden


def _texts(fig, r):
    """Visible, non-empty text artists of ``fig`` with their window boxes."""
    from matplotlib.text import Text

    hidden = _hidden_tick_labels(fig)
    out = []
    for t in fig.findobj(Text):
        if not t.get_visible() or not t.get_text().strip() or id(t) in hidden:
            continue
        if t.figure is None:
            continue
        try:
            bb = t.get_window_extent(r)
        except (RuntimeError, ValueError):
            continue
        if bb.width > 0 and bb.height > 0:
            out.append((t, bb))
    return out


def _overlap(a, b) -> float:
    """Intersection area of boxes a and b over the smaller box's area."""
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    if w <= 0 or h <= 0:
        return 0.0
    return w * h / min(a.width * a.height, b.width * b.height)


def figure_problems(fig, *, overlap: float = 0.05, zlabel: bool = True
                    ) -> list[str]:
    """What a reader would trip over in ``fig``, as messages (empty: none).

    - an axes (colorbars and switched-off axes aside) without an x or y label
      (or, for 3-D axes, a z label);
    - two pieces of text whose boxes overlap by more than ``overlap`` of the
      smaller one (tick labels, labels, titles, annotations, legend entries);
    - an annotation reaching outside its axes (a neighbour may hide it).

    Figures are written with a tight bounding box, so text beyond the
    figure's nominal edge is kept and not reported.
    """
    problems: list[str] = []
    for i, ax in enumerate(fig.axes):
        if _is_colorbar(ax) or not ax.axison:
            continue
        need = [("x", ax.get_xlabel()), ("y", ax.get_ylabel())]
        if zlabel and hasattr(ax, "get_zlabel"):
            need.append(("z", ax.get_zlabel()))
        for axis, text in need:
            if not text.strip():
                problems.append(f"axes {i} ({ax.get_title()!r}): no {axis} label")
    fig.canvas.draw()
    r = _renderer(fig)
    if r is None:
        return problems
    texts = _texts(fig, r)
    from matplotlib.text import Annotation

    for t, bb in texts:
        ax = t.axes
        if isinstance(t, Annotation) and ax is not None and not _is_colorbar(ax):
            ab = ax.get_window_extent(r)
            if (bb.x0 < ab.x0 - 2 or bb.x1 > ab.x1 + 2 or bb.y0 < ab.y0 - 2
                    or bb.y1 > ab.y1 + 2):
                problems.append(f"annotation {t.get_text()!r} reaches outside "
                                "its axes")
    for j, (t1, b1) in enumerate(texts):
        for t2, b2 in texts[j + 1:]:
            if _overlap(b1, b2) > overlap:
                problems.append(f"text {t1.get_text()!r} overlaps "
                                f"{t2.get_text()!r}")
    return problems
