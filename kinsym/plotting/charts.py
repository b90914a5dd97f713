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


def plot_design_chart(data, quantity: str, ax=None, name: str | None = None,
                      levels: int = 10):
    """Heat map + contours of ``quantity`` ('beta', 'a2', 'max_err',
    'rms_err'; see kinsym.charts.QUANTITIES) against rho (x axis) and the
    maximum inner-wheel angle in degrees (y axis)."""
    from kinsym.charts.chart import QUANTITIES

    values = data.quantity(quantity)  # raises InputError for unknown names
    qlabel = QUANTITIES[quantity][1]
    fig, ax = new_axes(ax)
    X, Y = _edges(data.rho), _edges(data.max_inner_deg)
    mesh = ax.pcolormesh(X, Y, values.T, cmap="viridis", shading="flat")
    fig.colorbar(mesh, ax=ax, label=qlabel)
    handles = []
    if (~data.valid).any():
        grey = np.ma.MaskedArray(np.ones(data.shape), mask=data.valid)
        ax.pcolormesh(X, Y, grey.T, cmap="Greys", vmin=0, vmax=2.5, shading="flat")
        handles.append(Patch(color="0.6", label=f"no valid optimum "
                             f"({int((~data.valid).sum())} cells, see reason)"))
    if min(data.shape) >= 2 and data.valid.sum() >= 4:
        vmin, vmax = float(values.min()), float(values.max())
        if vmax > vmin:
            cs = ax.contour(data.rho, data.max_inner_deg, values.T, levels=levels,
                            colors="w", linewidths=0.8)
            ax.clabel(cs, fontsize=7, fmt="%.3g")
    if handles:
        ax.legend(handles=handles, loc="best", fontsize=8)
    ax.set_xlabel(label("rho", "-") + " = track / wheelbase (eq. 3b)")
    ax.set_ylabel(label("max inner-wheel angle", "deg"))
    ax.set_title(f"{qlabel}, n = {data.n}")
    ax.grid(False)
    return finish(fig, ax, name)
