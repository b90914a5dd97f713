"""Design-chart pictures: one quantity of the optimum over (rho, max inner angle).

A heat map of the cells (masked cells drawn grey, never as a value) with
contour lines where the grid allows them (both axes with >= 2 values).
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Patch

from kinsym.plotting.style import finish, label, new_axes

__all__ = ["plot_design_chart"]


def _edges(v: np.ndarray) -> np.ndarray:
    """Cell edges around the centres v (a lone value gets a unit-free +-2 %)."""
    if v.size == 1:
        half = 0.02 * max(abs(float(v[0])), 1e-3)
        return np.array([v[0] - half, v[0] + half])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


def _norm(values):
    """A colour scale that shows a wide range: logarithmic when the valid values
    are positive and span more than ``_LOG_SPAN`` (an error over a wide grid
    spans decades), else linear between the 2nd and 98th percentiles (an outlier
    cell does not flatten the rest; the colour bar marks clipped ends)."""
    from matplotlib.colors import LogNorm, Normalize

    v = np.ma.compressed(values)
    if v.size == 0:
        return Normalize(0.0, 1.0), "neither"
    lo, hi = float(v.min()), float(v.max())
    if lo > 0 and hi / lo > _LOG_SPAN:
        return LogNorm(lo, hi), "neither"
    plo, phi = (float(p) for p in np.percentile(v, [2, 98]))
    if not phi > plo:
        plo, phi = lo, hi if hi > lo else lo + 1.0
    extend = {(False, False): "neither", (True, False): "min",
              (False, True): "max", (True, True): "both"}[(lo < plo, hi > phi)]
    return Normalize(plo, phi), extend


_LOG_SPAN = 30.0


def plot_design_chart(data, quantity: str, ax=None, name: str | None = None,
                      levels: int = 6):
    """Heat map + contours of ``quantity`` ('beta', 'a2', 'max_err',
    'rms_err'; see kinsym.charts.QUANTITIES, labelled by ``data.label``)
    against rho (x axis) and the maximum inner-wheel angle in degrees (y
    axis). The colour scale is logarithmic for a quantity spanning decades,
    else robust (2nd-98th percentile); at most ``levels`` contour lines,
    labelled inline in two significant digits, with labels dropped where
    they would crowd."""
    from matplotlib.colors import LogNorm
    from matplotlib.ticker import LogLocator, MaxNLocator

    values = data.quantity(quantity)  # raises InputError for unknown names
    qlabel = data.label(quantity)
    fig, ax = new_axes(ax)
    X, Y = _edges(data.rho), _edges(data.max_inner_deg)
    norm, extend = _norm(values)
    mesh = ax.pcolormesh(X, Y, values.T, cmap="viridis", norm=norm,
                         shading="flat")
    fig.colorbar(mesh, ax=ax, label=qlabel, extend=extend)
    handles = []
    if (~data.valid).any():
        grey = np.ma.MaskedArray(np.ones(data.shape), mask=data.valid)
        ax.pcolormesh(X, Y, grey.T, cmap="Greys", vmin=0, vmax=2.5, shading="flat")
        handles.append(Patch(color="0.6", label=f"no valid optimum "
                             f"({int((~data.valid).sum())} cells, see reason)"))
    if min(data.shape) >= 3 and data.valid.sum() >= 9:
        vmin, vmax = norm.vmin, norm.vmax
        if vmax > vmin:
            if isinstance(norm, LogNorm):
                lev = LogLocator(numticks=levels + 1).tick_values(vmin, vmax)
            else:
                lev = MaxNLocator(levels).tick_values(vmin, vmax)
            lev = [v for v in lev if vmin < v < vmax]
            if lev:
                cs = ax.contour(data.rho, data.max_inner_deg, values.T,
                                levels=lev, colors="w", linewidths=0.8,
                                norm=norm)
                _label_contours(ax, cs)
    if handles:
        ax.legend(handles=handles, loc="best", fontsize=8)
    ax.set_xlabel(label("rho", "-") + " = track / wheelbase (eq. 3b)")
    ax.set_ylabel(label("max inner-wheel angle", "deg"))
    ax.set_title(f"{qlabel}, n = {data.n}")
    ax.grid(False)
    return finish(fig, ax, name)


def _label_contours(ax, cs) -> None:
    """Inline labels in two significant digits; a label whose box overlaps an
    earlier one is removed (dense contours would pile them up)."""
    texts = ax.clabel(cs, fontsize=7, inline=True, inline_spacing=3,
                      fmt=lambda v: f"{v:.2g}")
    r = ax.figure.canvas.get_renderer()
    kept = []
    for t in texts:
        bb = t.get_window_extent(r).expanded(1.15, 1.3)
        if any(bb.overlaps(k) for k in kept):
            t.remove()
            cs.labelTexts.remove(t)
        else:
            kept.append(bb)
